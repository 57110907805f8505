// async_batches.cpp: batches enqueued at once and collected when their frames are asked for.
#include "render/async_batches.hpp"

namespace clshade {

std::future<std::vector<Frame>> AsyncBatches::start(std::vector<ViewJob> jobs) {
    // Batches whose futures are gone: finish them now, so that they do not pile up.
    for (auto it = in_flight_.begin(); it != in_flight_.end();) {
        std::shared_ptr<Batch> b = *it++;
        if (b.use_count() == 2) complete(*b);  // only in_flight_ and `b` hold it
    }
    auto batch = std::make_shared<Batch>();
    batch->jobs = std::move(jobs);
    in_flight_.push_back(batch);
    try {
        std::lock_guard<std::mutex> hold(drawer_.state());
        cl_guard([&] { drawer_.enqueue_all(batch->jobs, chained_.gate(), true); });
    } catch (...) {
        // Nothing usable was enqueued: wait for what was, then forget the batch.
        drawer_.finish_all();
        in_flight_.remove(batch);
        throw;
    }
    return std::async(std::launch::deferred, [this, batch] {
        // The renderer is alive while the batch is not done (its destructor drains).
        if (!batch->done) complete(*batch);
        if (batch->error) std::rethrow_exception(batch->error);
        return std::move(batch->frames);
    });
}

void AsyncBatches::drain() {
    chained_.wait();
    while (!in_flight_.empty()) complete(*in_flight_.front());
}

// Every view was enqueued back to back (each queue is in order, so the views of a slot
// reuse its device buffers): wait once, then take the frames.
void AsyncBatches::complete(Batch& b) {
    try {
        cl_guard([&] {
            chained_.wait();  // then nothing else uses the buffers
            drawer_.finish_all();
            std::vector<Frame> frames;
            for (ViewJob& job : b.jobs) frames.push_back(drawer_.take_frame(job, q_));
            b.frames = std::move(frames);
        });
    } catch (...) {
        b.error = std::current_exception();
    }
    b.done = true;
    b.jobs.clear();
    in_flight_.remove_if([&](const std::shared_ptr<Batch>& p) { return p.get() == &b; });
}

}  // namespace clshade
