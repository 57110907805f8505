// view_drawer.cpp: a view's inputs, stages and read-back on a queue, in one slot's arrays.
#include "render/view_drawer.hpp"

#include "pipeline.hpp"
#include "render/read_back.hpp"

namespace clshade {

DeviceFacts DeviceFacts::of(const Queue& q) {
    DeviceFacts d;
    d.name = q.device.getInfo<CL_DEVICE_NAME>() + " (" +
             cl::Platform(q.device.getInfo<CL_DEVICE_PLATFORM>()).getInfo<CL_PLATFORM_NAME>() + ")";
    d.profiling = (q.queue.getInfo<CL_QUEUE_PROPERTIES>() & CL_QUEUE_PROFILING_ENABLE) != 0;
    d.host_unified_memory = q.device.getInfo<CL_DEVICE_HOST_UNIFIED_MEMORY>() == CL_TRUE;
    d.global_memory = q.device.getInfo<CL_DEVICE_GLOBAL_MEM_SIZE>();
    d.max_buffer = q.device.getInfo<CL_DEVICE_MAX_MEM_ALLOC_SIZE>();
    return d;
}

void check_view_memory(const ClsView& view, const DeviceMemory& m, const DeviceFacts& device) {
    if (m.total <= device.global_memory && m.largest <= device.max_buffer) return;
    auto mib = [](uint64_t bytes) { return std::to_string((bytes + (1u << 20) - 1) >> 20) + " MiB"; };
    throw DeviceError("a " + std::to_string(view.width) + " x " + std::to_string(view.height) + " view at " +
                      std::to_string(view.samples) + " sample(s) per pixel needs " + mib(m.total) +
                      " of device memory (the largest buffer, " + m.largest_name + ", " + mib(m.largest) + "); " +
                      device.name + " has " + mib(device.global_memory) + ", at most " + mib(device.max_buffer) +
                      " per buffer");
}

ViewDrawer::ViewDrawer(Queue& q, const SceneArrays& scene, const DeviceFacts& device)
    : q_(q), scene_(scene), device_(device) {}

// With `two_slots`, a batch of several views whose arrays fit the device twice
// alternates its views between slot 0 on the renderer's queue and slot 1 on second_, so
// that two views are in flight: one view's kernels fill the other's launch gaps and the
// tails where a kernel's last work-groups leave the device's other threads idle (PoCL's
// pthread device runs the next ready command of either queue). The batch stays in order
// on q_ as a whole: slot 1's first view waits for what q_ held before it, and q_'s next
// command for slot 1's last (the caller's later work on their queue, and their device
// geometry, see the same order as with one queue).
void ViewDrawer::enqueue_all(std::vector<ViewJob>& jobs, const std::vector<cl::Event>& wait, bool two_slots) {
    if (jobs.empty()) return;
    two_slots = two_slots && jobs.size() > 1 && fits_twice(jobs.front());
    if (two_slots) {
        // (The marker waits for `wait`, and slot 0's views come after it on q_.)
        cl::Event before;
        q_.queue.enqueueMarkerWithWaitList(wait.empty() ? nullptr : &wait, &before);
        jobs[1].wait = {before};
    } else {
        jobs.front().wait = wait;
    }
    for (size_t i = 0; i < jobs.size(); ++i) {
        ViewJob& job = jobs[i];
        job.slot = two_slots ? int(i % 2) : 0;
        enqueue(job, job.slot ? own_queue(second_) : q_);
    }
    if (two_slots) {
        std::vector<cl::Event> last(1);
        second_->queue.enqueueMarkerWithWaitList(nullptr, &last[0]);
        q_.queue.enqueueBarrierWithWaitList(&last);
        second_->queue.flush();
    }
    q_.queue.flush();
}

Frame ViewDrawer::take_frame(ViewJob& job, Queue& redraw) {
    while (!fits(job)) {
        enqueue(job, redraw);
        redraw.queue.finish();
    }
    Frame frame = finish_frame(job, device_.name, device_.profiling);
    job.pipe->first_frames_done();
    return frame;
}

void ViewDrawer::finish_all() {
    q_.queue.finish();
    if (second_) second_->queue.finish();
}

// Its inputs, from memory that lives until the view is finished, the stages, then the
// read-back (nothing here waits).
void ViewDrawer::enqueue(ViewJob& job, Queue& q) {
    const ClsView& view = job.view.params;
    ViewArrays& a = arrays_[job.slot];
    job.events.clear();
    q.events = &job.events;
    room_.guess_pairs(view);
    job.room = room_;
    check_view_memory(view, ViewArrays::need(view, job.room, job.want, job.needs()), device_);
    if (!job.wait.empty()) q.queue.enqueueBarrierWithWaitList(&job.wait);
    job.wait.clear();
    write_array(q, a.objects, job.view.objects, CL_FALSE);
    write_array(q, a.lights, job.view.lights, CL_FALSE);
    a.reserve(q.context, view, job.room, job.want, job.needs());
    direct_colour8(job, q, device_.host_unified_memory);
    a.colour8_host = job.colour8_host;
    job.pipe->enqueue(q, job, scene_, a);
    q.events = nullptr;
    enqueue_read_back(job, q.queue, a);
    a.colour8_host = cl::Buffer();  // (every view sets it; this drops the frame's buffer early)
}

// Do two views' arrays fit the device at once (with the capacities `job` would get)?
bool ViewDrawer::fits_twice(const ViewJob& job) const {
    Capacities room = room_;
    room.guess_pairs(job.view.params);
    return 2 * ViewArrays::need(job.view.params, room, job.want, job.needs()).total <= device_.global_memory;
}

Queue& ViewDrawer::own_queue(std::optional<Queue>& q) {
    if (!q) {
        q = Queue{q_.context, q_.device,
                  cl::CommandQueue(q_.context, q_.device, device_.profiling ? CL_QUEUE_PROFILING_ENABLE : 0),
                  q_.local_size};
    }
    return *q;
}

}  // namespace clshade
