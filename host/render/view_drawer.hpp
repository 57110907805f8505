// view_drawer.hpp (internal): puts views on the device. Each view's inputs, its stages
// (the uploaded scene's Pipeline) and its read-back go on a queue, in the arrays of one
// of two slots; a view whose pieces or bins outgrew the buffers is drawn again with room
// until it fits. A batch of several views alternates the slots on two queues, so that
// two views are in flight.
#pragma once

#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "render/view_job.hpp"

namespace clshade {

// What the renderer knows of its device.
struct DeviceFacts {
    std::string name;                  // "<device> (<platform>)"
    bool profiling = false;            // the queue records stage times
    bool host_unified_memory = false;  // the device's memory is the host's (direct_colour8)
    uint64_t global_memory = 0, max_buffer = 0;

    static DeviceFacts of(const Queue& q);
};

// A view whose arrays (`need`) cannot fit `device` fails before anything is allocated:
// DeviceError with the memory it needs.
void check_view_memory(const ClsView& view, const DeviceMemory& need, const DeviceFacts& device);

class ViewDrawer {
  public:
    // Draws on `q` (the renderer's queue) with the scene's arrays; both outlive it.
    ViewDrawer(Queue& q, const SceneArrays& scene, const DeviceFacts& device);

    // A batch's views back to back, the first after `wait`; with `two_slots`, a batch of
    // several views whose arrays fit the device twice alternates its views between two
    // slots and queues (view_drawer.cpp). Hold state() while calling.
    void enqueue_all(std::vector<ViewJob>& jobs, const std::vector<cl::Event>& wait, bool two_slots);
    // A drawn view's frame: drawn again on `redraw` (and waited for) until it fits, then
    // read. Hold state() while calling.
    Frame take_frame(ViewJob& job, Queue& redraw);
    // Wait for everything enqueued on either slot's queue.
    void finish_all();
    // A new scene's geometry: the pair capacity is guessed again from its first view.
    void new_geometry() { room_.pairs = 0; }

    // Guards the arrays and capacities between a caller's thread enqueuing and a worker
    // drawing again.
    std::mutex& state() { return state_; }
    // A queue of the renderer's own beside the caller's, for redraws that must not wait
    // behind the caller's work (made when first needed).
    Queue& redraw_queue() { return own_queue(redraw_); }
    const DeviceFacts& device() const { return device_; }

  private:
    void enqueue(ViewJob& job, Queue& q);
    bool fits(const ViewJob& job) { return room_.fit(job.room, job.st.extra_pieces, job.pairs); }
    bool fits_twice(const ViewJob& job) const;
    Queue& own_queue(std::optional<Queue>& q);

    Queue& q_;
    const SceneArrays& scene_;
    const DeviceFacts& device_;
    ViewArrays arrays_[2];  // slot 0's on q_, slot 1's on second_
    std::optional<Queue> second_, redraw_;
    Capacities room_;
    std::mutex state_;
};

}  // namespace clshade
