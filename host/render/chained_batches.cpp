// chained_batches.cpp: event-chained batches and the worker thread that finishes them.
#include "render/chained_batches.hpp"

#include "render/device_rendering.hpp"

namespace clshade {

ChainedBatches::~ChainedBatches() {
    wait();
    {
        std::lock_guard<std::mutex> hold(lock_);
        stop_ = true;
    }
    cv_.notify_all();
    if (worker_.joinable()) worker_.join();
}

DeviceRender ChainedBatches::start(std::vector<ViewJob> jobs, const std::vector<DeviceTargets>* targets,
                                   const std::vector<cl_event>& wait_for, const char* call) {
    auto b = std::make_shared<Batch>();
    b->jobs = std::move(jobs);
    if (targets) b->targets = *targets;
    std::vector<cl::Event> wait;
    cl_guard([&] {
        for (size_t i = 0; targets && i < b->jobs.size(); ++i) {
            ViewJob& job = b->jobs[i];
            const DeviceTargets& t = b->targets[i];
            const ClsView& v = job.view.params;
            check_device_targets(t, q_.context(), size_t(v.width) * v.height, int(v.samples), i);
            job.want = Outputs::none();
            // Retained until the worker is done (a redraw writes them again).
#define CLSHADE_OUTPUT_TARGET(name, ...)                \
    if (t.name) b->retained.emplace_back(t.name, true); \
    job.want.name = t.name != nullptr;
            CLSHADE_OUTPUTS(CLSHADE_OUTPUT_TARGET)
#undef CLSHADE_OUTPUT_TARGET
            job.read_outputs = false;
            job.targets = &t;
        }
        for (size_t i = 0; i < wait_for.size(); ++i) {
            if (!wait_for[i]) throw InputError(std::string(call) + ": wait_for[" + std::to_string(i) + "] is null");
            wait.emplace_back(wait_for[i], true);
        }
        for (const cl::Event& e : gate()) wait.push_back(e);
        b->done = cl::UserEvent(q_.context);
        b->released = cl::UserEvent(q_.context);
    });
    {
        std::lock_guard<std::mutex> hold(lock_);
        if (!worker_.joinable()) worker_ = std::thread([this] { work(); });
    }
    {
        std::unique_lock<std::mutex> hold(drawer_.state());
        try {
            cl_guard([&] {
                drawer_.enqueue_all(b->jobs, wait, false);  // (the worker's redraws use slot 0)
                q_.queue.enqueueMarkerWithWaitList(b->jobs.empty() ? &wait : nullptr, &b->last);
                q_.queue.flush();
            });
        } catch (...) {
            // Part of the batch may be queued, waiting for the caller's events (which
            // the caller completes only after this call): the worker waits for it,
            // then fails `done`, while this call throws.
            b->failure = std::current_exception();
            hold.unlock();
            try {
                cl_guard([&] { q_.queue.enqueueMarkerWithWaitList(nullptr, &b->last); });
            } catch (...) {
                q_.queue.finish();  // the queue refuses even a marker: nothing is left
            }
        }
    }
    gate_ = b->released;
    DeviceRender out;
    out.frames = b->frames.get_future();
    clRetainEvent(b->done());
    out.done = b->done();
    {
        std::lock_guard<std::mutex> hold(lock_);
        batches_.push_back(b);
    }
    cv_.notify_all();
    if (b->failure) std::rethrow_exception(b->failure);
    return out;
}

std::vector<cl::Event> ChainedBatches::gate() {
    if (!gate_() || gate_.getInfo<CL_EVENT_COMMAND_EXECUTION_STATUS>() == CL_COMPLETE) return {};
    return {gate_};
}

void ChainedBatches::wait() {
    std::unique_lock<std::mutex> hold(lock_);
    cv_.wait(hold, [&] { return batches_.empty(); });
}

// Each batch in order, once the device has finished it.
void ChainedBatches::work() {
    for (;;) {
        std::shared_ptr<Batch> b;
        {
            std::unique_lock<std::mutex> hold(lock_);
            cv_.wait(hold, [&] { return stop_ || !batches_.empty(); });
            if (batches_.empty()) return;
            b = batches_.front();
        }
        finish(*b);
        {
            std::lock_guard<std::mutex> hold(lock_);
            batches_.pop_front();
        }
        cv_.notify_all();
    }
}

void ChainedBatches::finish(Batch& b) {
    cl_int status = CL_COMPLETE;
    std::vector<Frame> frames;
    std::exception_ptr error;
    try {
        cl_guard([&] {
            b.last.wait();
            if (b.failure) std::rethrow_exception(b.failure);
            std::lock_guard<std::mutex> hold(drawer_.state());
            // Drawn again on the renderer's own queue: the caller's may hold work that
            // waits for `done`.
            for (ViewJob& job : b.jobs) frames.push_back(drawer_.take_frame(job, drawer_.redraw_queue()));
        });
    } catch (...) {
        status = CL_OUT_OF_RESOURCES;  // a negative status: work waiting for `done` fails
        error = std::current_exception();
    }
    // The buffers are free for later batches whatever happened (they wait for
    // `released`, which never fails); then the caller's event, then the frames (so that
    // frames.get() returning means `done` has completed).
    for (cl::UserEvent* e : {&b.released, &b.done}) {
        try {
            e->setStatus(e == &b.released ? CL_COMPLETE : status);
        } catch (const cl::Error&) {}
    }
    if (error)
        b.frames.set_exception(error);
    else
        b.frames.set_value(std::move(frames));
}

}  // namespace clshade
