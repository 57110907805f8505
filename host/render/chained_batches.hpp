// chained_batches.hpp (internal): batches chained to the caller's OpenCL work by events
// (render_to_device, the event form of render_async). Each is enqueued after the
// caller's events and handed to a worker thread, which waits for it, draws again what
// outgrew the buffers and then completes the caller's `done` event; later work waits
// for the last one (gate()).
#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <future>
#include <memory>
#include <mutex>
#include <thread>

#include "render/view_drawer.hpp"

namespace clshade {

class ChainedBatches {
  public:
    explicit ChainedBatches(ViewDrawer& drawer, Queue& q) : drawer_(drawer), q_(q) {}
    ~ChainedBatches();  // waits for the worker to finish every batch

    // Enqueue prepared views after `wait_for`, with their device targets (null: the
    // frames are read back to the host), and hand them to the worker. `call` names the
    // entry point in messages.
    DeviceRender start(std::vector<ViewJob> jobs, const std::vector<DeviceTargets>* targets,
                       const std::vector<cl_event>& wait_for, const char* call);
    // What later work waits for: the last batch's `released`, until it completed.
    std::vector<cl::Event> gate();
    // Until the worker has finished every batch.
    void wait();

  private:
    // A batch, the worker's until `done`.
    struct Batch {
        std::vector<ViewJob> jobs;
        std::vector<DeviceTargets> targets;  // ViewJob::targets point in here
        std::vector<cl::Buffer> retained;    // the targets, while the worker may write them
        cl::Event last;                      // the batch's last command
        cl::UserEvent done;                  // the caller's: fails if the batch failed
        cl::UserEvent released;              // the renderer's: completes when the worker is done with it
        std::exception_ptr failure;          // enqueuing it failed
        std::promise<std::vector<Frame>> frames;
    };

    void work();
    void finish(Batch& b);

    ViewDrawer& drawer_;
    Queue& q_;
    std::mutex lock_;  // guards batches_ and stop_
    std::condition_variable cv_;
    std::deque<std::shared_ptr<Batch>> batches_;
    bool stop_ = false;
    std::thread worker_;  // started by the first batch
    cl::Event gate_;      // the last batch's `released`
};

}  // namespace clshade
