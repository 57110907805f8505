// async_batches.hpp (internal): render_async's batches (and render_batch's, which waits at
// once). A batch belongs to the renderer until it is collected; its future only refers to
// it. get() collects it if nothing has yet; drain() (upload and the destructor) collects
// every outstanding batch first, so a future may be dropped without get(), or outlive
// the renderer, and a redraw after an overflow always uses the scene the batch was
// enqueued with.
#pragma once

#include <exception>
#include <future>
#include <list>
#include <memory>

#include "render/chained_batches.hpp"

namespace clshade {

class AsyncBatches {
  public:
    AsyncBatches(ViewDrawer& drawer, ChainedBatches& chained, Queue& q) : drawer_(drawer), chained_(chained), q_(q) {}

    // Enqueue prepared views (after the last chained batch), two views in flight where
    // they fit; the future takes their frames.
    std::future<std::vector<Frame>> start(std::vector<ViewJob> jobs);
    // Collect every outstanding batch (and the chained ones), in the order they were
    // enqueued.
    void drain();

  private:
    // Owned while in flight (the device reads its inputs from and writes its results into
    // this memory), then until the future takes the frames.
    struct Batch {
        std::vector<ViewJob> jobs;
        bool done = false;
        std::vector<Frame> frames;
        std::exception_ptr error;  // what collecting it threw, for get()
    };

    // Collect a batch (redrawing what overflowed) and let it go from in_flight_.
    void complete(Batch& b);

    ViewDrawer& drawer_;
    ChainedBatches& chained_;
    Queue& q_;
    std::list<std::shared_ptr<Batch>> in_flight_;  // not yet collected, in order
};

}  // namespace clshade
