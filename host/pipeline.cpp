// pipeline.cpp: the OpenCL renderer. enqueue() is the table of stages in launch order
// (host/stages/, one file per kernel file); the rest is what a renderer does around
// them: upload, the render entry points, async batches, and the read-back. Scene
// buffers stay on the device between renders; the buffers between stages grow as
// needed. Two small reads per view (the extra pieces and the pairs it needed) say
// whether it fit; a view that did not is drawn again with room.
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <exception>
#include <list>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "cl/cl.hpp"
#include "cl/program_cache.hpp"
#include "reference/reference.hpp"
#include "scene_buffers.hpp"
#include "stages/stages.hpp"

namespace clshade {
namespace {

class ClRenderer final : public Renderer {
  public:
    ClRenderer(cl::Context ctx, cl::Device dev, cl::CommandQueue queue, const RenderOptions& opt)
        : ClRenderer(Queue{std::move(ctx), std::move(dev), std::move(queue), opt.local_size}, opt) {}

    std::string device_name() const override { return name_; }

    Outputs outputs() const override { return outputs_; }

    std::vector<std::string> upload_warnings() const override { return upload_warnings_; }

    void upload(const Scene& scene) override {
        validate_scene(scene);
        drain();  // outstanding batches first: their redraws need the scene they were enqueued with
        // The same meshes again: only the materials go to the device (lights, transforms
        // and the camera go with every render anyway), and the textures if they changed
        // (compared while both scenes hold theirs).
        device_geometry_.clear();  // the caller's device geometry ends here
        bool keep_geometry = same_meshes(scene_, scene);
        std::vector<const Texture*> before, after;
        flatten_materials(scene_, nullptr, &before);
        std::vector<ClsMaterial> materials = flatten_materials(scene, nullptr, &after);
        const bool textures = std::any_of(materials.begin(), materials.end(), [](const ClsMaterial& m) {
            return m.texture >= 0 || m.alpha_cutoff >= 0.0f;
        });
        Pipeline* pipe = nullptr;
        guard([&] { pipe = &pipeline(textures); });  // built (or loaded) when first needed
        const bool keep_textures = keep_geometry && before == after;
        scene_ = scene;
        if (keep_geometry) {
            buffers_.materials = std::move(materials);
            if (!keep_textures) flatten_textures(after, buffers_);
        } else {
            buffers_ = flatten_scene(scene_);
            room_.pairs = 0;
        }
        if (!keep_textures) upload_warnings_ = fit_textures(buffers_, after, texture_memory_ / sizeof(cls_float4));
        guard([&] {
            if (!keep_geometry) {
                write(q_, scene_arrays_.vertices, buffers_.vertices, CL_TRUE);
                write(q_, scene_arrays_.vertex_attrs, buffers_.vertex_attrs, CL_TRUE);
                write(q_, scene_arrays_.triangles, buffers_.triangles, CL_TRUE);
            }
            if (!keep_textures) {
                write(q_, scene_arrays_.textures, buffers_.textures, CL_TRUE);
                write(q_, scene_arrays_.texels, buffers_.texels, CL_TRUE);
            }
            write(q_, scene_arrays_.materials, buffers_.materials, CL_TRUE);
        });
        pipeline_ = pipe;
        uploaded_ = true;
    }

    Frame render() override { return render(scene_.camera); }

    // Moved out of the batch: front() of the temporary would copy every output.
    Frame render(const Camera& camera) override { return std::move(render_batch({View{camera, {}}}).front()); }

    std::vector<Frame> render_batch(const std::vector<View>& views) override { return render_async(views).get(); }

    // The batch belongs to the renderer (in_flight_) until it is collected; the future
    // only refers to it. get() collects it if nothing has yet; upload() and the
    // destructor collect every outstanding batch first (drain), so a future may be
    // dropped without get(), or outlive the renderer, and a redraw after an overflow
    // always uses the scene the batch was enqueued with.
    std::future<std::vector<Frame>> render_async(const std::vector<View>& views) override {
        return start_batch(views, nullptr);
    }

    // render_into: the outputs with a target are read (and on a device that shares the
    // host's memory, the 8-bit colour written by the kernels) straight into it.
    std::vector<Frame> render_batch_into(const std::vector<View>& views, const std::vector<HostTargets>& targets) {
        return start_batch(views, &targets).get();
    }

    // render_async, with each view's host targets if given (render_into).
    std::future<std::vector<Frame>> start_batch(const std::vector<View>& views, const std::vector<HostTargets>* host) {
        if (!uploaded_) throw InputError(kNothingUploaded);
        // Batches whose futures are gone: finish them now, so that they do not pile up.
        for (auto it = in_flight_.begin(); it != in_flight_.end();) {
            std::shared_ptr<Batch> b = *it++;
            if (b.use_count() == 2) complete(*b);  // only in_flight_ and `b` hold it
        }
        auto batch = std::make_shared<Batch>();
        batch->pending.resize(views.size());
        for (size_t i = 0; i < views.size(); ++i) {
            prepare(batch->pending[i], views[i]);
            if (host) batch->pending[i].host = (*host)[i];
        }
        in_flight_.push_back(batch);
        try {
            std::lock_guard<std::mutex> hold(state_);
            guard([&] { enqueue_all(batch->pending, gate(), true); });
        } catch (...) {
            // Nothing usable was enqueued: wait for what was, then forget the batch.
            finish_all();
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

    ~ClRenderer() override {
        drain();
        {
            std::lock_guard<std::mutex> hold(worker_lock_);
            worker_stop_ = true;
        }
        worker_cv_.notify_all();
        if (worker_.joinable()) worker_.join();
    }

    const cl::Context& context() const { return q_.context; }

    void bind_geometry(size_t object, const DeviceGeometry& g) {
        if (!uploaded_) throw InputError(std::string("set_device_geometry: ") + kNothingUploaded);
        if (object >= scene_.objects.size()) {
            throw InputError("set_device_geometry: object " + std::to_string(object) + " of a scene with " +
                             std::to_string(scene_.objects.size()) + " objects");
        }
        const cl_uint first = buffers_.first_vertex[object];
        const cl_uint count = cl_uint(scene_.objects[object].mesh->positions.size());
        auto checked = [&](cl_mem m, const char* what) {
            const size_t bytes = size_t(count) * 16;
            check_caller_buffer(
                m, q_.context(), bytes,
                "set_device_geometry: object " + std::to_string(object) + "'s " + what + " buffer",
                "its " + std::to_string(count) + " vertices need " + std::to_string(bytes) + " (a float4 each)");
            return cl::Buffer(m, true);
        };
        DeviceGeometryRange bound{object, first, count, {}, {}};
        if (g.positions) {
            bound.positions = checked(g.positions, "positions");
            if (g.normals) bound.normals = checked(g.normals, "normals");
        } else if (g.normals) {
            throw InputError("set_device_geometry: normals without positions");
        }
        device_geometry_.erase(std::remove_if(device_geometry_.begin(), device_geometry_.end(),
                                              [&](const DeviceGeometryRange& b) { return b.object == object; }),
                               device_geometry_.end());
        if (g.positions) device_geometry_.push_back(std::move(bound));
    }

    // render_to_device (targets) and the event form of render_async (targets null):
    // the batch is enqueued after `wait_for` and handed to the worker thread, which
    // waits for it, draws again what outgrew the buffers and then completes `done`.
    DeviceRender enqueue_chained(const std::vector<View>& views, const std::vector<DeviceTargets>* targets,
                                 const std::vector<cl_event>& wait_for) {
        if (!uploaded_) throw InputError(kNothingUploaded);
        const char* call = targets ? "render_to_device" : "render_async";
        if (targets && targets->size() != views.size()) {
            throw InputError(std::string(call) + ": " + std::to_string(targets->size()) + " targets for " +
                             std::to_string(views.size()) + " views");
        }
        auto b = std::make_shared<Chained>();
        b->pending.resize(views.size());
        if (targets) b->targets = *targets;
        std::vector<cl::Event> wait;
        guard([&] {
            for (size_t i = 0; i < views.size(); ++i) {
                Pending& p = b->pending[i];
                prepare(p, views[i]);
                if (targets) {
                    const DeviceTargets& t = b->targets[i];
                    const ClsView& v = p.view.params;
                    check_device_targets(t, q_.context(), size_t(v.width) * v.height, int(v.samples), i);
                    // Retained until the worker is done (a redraw writes them again).
                    for (cl_mem m : {t.colour8, t.colour, t.depth, t.triangle, t.object, t.eye_distance, t.normal_eye,
                                     t.normal_world, t.barycentric, t.coverage, t.sample_triangle})
                        if (m) b->retained.emplace_back(m, true);
                    p.want = wanted(t);
                    p.read_outputs = false;
                    p.targets = &t;
                }
            }
            for (size_t i = 0; i < wait_for.size(); ++i) {
                if (!wait_for[i]) throw InputError(std::string(call) + ": wait_for[" + std::to_string(i) + "] is null");
                wait.emplace_back(wait_for[i], true);
            }
            for (const cl::Event& e : gate()) wait.push_back(e);
            b->done = cl::UserEvent(q_.context);
            b->released = cl::UserEvent(q_.context);
        });
        start_worker();
        {
            std::unique_lock<std::mutex> hold(state_);
            try {
                guard([&] {
                    enqueue_all(b->pending, wait, false);  // (the worker's redraws use slot 0)
                    q_.queue.enqueueMarkerWithWaitList(b->pending.empty() ? &wait : nullptr, &b->last);
                    q_.queue.flush();
                });
            } catch (...) {
                // Part of the batch may be queued, waiting for the caller's events (which
                // the caller completes only after this call): the worker waits for it,
                // then fails `done`, while this call throws.
                b->failure = std::current_exception();
                hold.unlock();
                try {
                    guard([&] { q_.queue.enqueueMarkerWithWaitList(nullptr, &b->last); });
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
            std::lock_guard<std::mutex> hold(worker_lock_);
            chained_.push_back(b);
        }
        worker_cv_.notify_all();
        if (b->failure) std::rethrow_exception(b->failure);
        return out;
    }

    // clshade::warmup(): no binary until store_binary() (a driver may serialize a
    // program once, so the first frames' binary would lack the later ones' kernels).
    void hold_binary() {
        hold_binaries_ = true;
        for (auto& p : pipelines_)
            if (p) p->binary_asked = true;
    }
    // Store the binaries of the programs it built or loaded, whatever their origin.
    bool store_binary() {
        bool stored = true;
        for (auto& p : pipelines_)
            if (p) stored = keep_program_binary(p->program.program, true) && stored;
        return stored;
    }

  private:
    ClRenderer(Queue q, const RenderOptions& opt)
        : q_(std::move(q)),
          variant_(program_variant(q_, opt.lanes)),
          outputs_(opt.outputs),
          profiling_((q_.queue.getInfo<CL_QUEUE_PROPERTIES>() & CL_QUEUE_PROFILING_ENABLE) != 0),
          host_unified_memory_(q_.device.getInfo<CL_DEVICE_HOST_UNIFIED_MEMORY>() == CL_TRUE),
          global_memory_(q_.device.getInfo<CL_DEVICE_GLOBAL_MEM_SIZE>()),
          max_buffer_(q_.device.getInfo<CL_DEVICE_MAX_MEM_ALLOC_SIZE>()),
          texture_memory_(opt.texture_memory ? opt.texture_memory : max_buffer_),
          name_(q_.device.getInfo<CL_DEVICE_NAME>() + " (" +
                cl::Platform(q_.device.getInfo<CL_DEVICE_PLATFORM>()).getInfo<CL_PLATFORM_NAME>() + ")") {}

    // The program variant for `lanes` (0: 16 on a CPU device, else 1); pipeline() builds it.
    static ProgramInfo program_variant(const Queue& q, int lanes) {
        const bool cpu = (q.device.getInfo<CL_DEVICE_TYPE>() & CL_DEVICE_TYPE_CPU) != 0;
        if (lanes == 0) lanes = cpu ? 16 : 1;
        if (lanes != 1 && lanes != 4 && lanes != 8 && lanes != 16) {
            throw InputError("lanes: " + std::to_string(lanes) + " is not one of 1, 4, 8, 16");
        }
        // With a full tile row of lanes, one work-item rasterizes the whole tile.
        const int raster_rows = lanes == CLS_TILE_SIZE ? CLS_TILE_SIZE : 1;
        return ProgramInfo{nullptr, q.device, lanes, raster_rows};
    }

    // The stages of one program variant, and whether its binary was offered to the cache.
    struct Pipeline {
        explicit Pipeline(const ProgramInfo& p) : program(p), vertex(p), setup(p), bin(p), raster(p), shade(p) {}
        // After its first frames every kernel they needed has run, so the program's
        // binary holds those kernels compiled.
        void first_frames_done() {
            if (!binary_asked.exchange(true)) keep_program_binary(program.program);
        }
        ProgramInfo program;
        VertexStage vertex;
        SetupStage setup;
        BinStage bin;
        RasterStage raster;
        ShadeStage shade;
        std::atomic<bool> binary_asked{false};  // set from either thread
    };

    // The stages for scenes with textures or the alpha test (CLS_TEXTURES), or for those
    // without: the program is built (or loaded) the first time a scene needs it, so a
    // renderer builds only the variants its scenes use. The signatures are checked then.
    Pipeline& pipeline(bool textures) {
        std::unique_ptr<Pipeline>& p = pipelines_[textures];
        if (!p) {
            ProgramInfo info = variant_;
            info.program = shared_program(q_.context, q_.device, info.lanes, info.raster_rows, textures);
            p = std::make_unique<Pipeline>(info);
            p->binary_asked = hold_binaries_;
        }
        return *p;
    }

    // Turn OpenCL C++ exceptions into DeviceError naming the call.
    template <typename F>
    void guard(F&& f) {
        try {
            f();
        } catch (const cl::Error& e) {
            throw cl_failure(e.what(), e.err());
        }
    }

    // With CL_FALSE, `data` must stay alive until the queue has finished.
    template <typename T>
    static void write(Queue& q, DeviceArray<T>& to, const std::vector<T>& data, cl_bool blocking) {
        to.reserve(q.context, data.size());
        if (!data.empty()) q.queue.enqueueWriteBuffer(to.buffer(), blocking, 0, data.size() * sizeof(T), data.data());
    }

    template <typename T, typename H>
    static void read(cl::CommandQueue& q, const DeviceArray<T>& from, size_t count, H* to) {
        q.enqueueReadBuffer(from.buffer(), CL_FALSE, 0, count * sizeof(T), to);
    }

    // One view in flight: its inputs, the capacities it was enqueued with, and the host
    // memory its results are read into.
    struct Pending {
        PreparedView view;
        Pipeline* pipe = nullptr;  // the stages of the scene it was enqueued with
        Outputs want;              // what the shade kernels write
        bool read_outputs = true;  // read them back into `out` (false: they go to device targets)
        const DeviceTargets* targets = nullptr;
        int slot = 0;      // its arrays_ (and in a batch, its queue: q_ or second_)
        HostTargets host;  // the caller's memory for outputs (render_into); null: into `out`
        Capacities room;
        Frame out;
        ClsStats st{};
        uint32_t pairs = 0;  // (tile, piece) pairs the view needed
        std::vector<uint32_t> per_tile;
        std::vector<std::vector<cls_float4>> staging;  // float4 extras before they become 3-channel images
        StageEvents events;
        std::vector<cl::Event> wait;                // what its first command waits for (then cleared)
        std::vector<DeviceGeometryRange> geometry;  // the caller's device geometry when it was enqueued
        // The 8-bit colour written straight into host.colour8 or out.colour8
        // (direct_colour8), mapped for reading on map_queue once the view is drawn.
        cl::Buffer colour8_host;
        void* colour8_mapped = nullptr;
        cl::CommandQueue map_queue;
    };

    // A batch chained by events (enqueue_chained), the worker's until `done`.
    struct Chained {
        std::vector<Pending> pending;
        std::vector<DeviceTargets> targets;  // Pending::targets point in here
        std::vector<cl::Buffer> retained;    // the targets, while the worker may write them
        cl::Event last;                      // the batch's last command
        cl::UserEvent done;                  // the caller's: fails if the batch failed
        cl::UserEvent released;              // the renderer's: completes when the worker is done with it
        std::exception_ptr failure;          // enqueuing it failed
        std::promise<std::vector<Frame>> frames;
    };

    // A render_async() batch: owned by the renderer while in flight (the device reads
    // its inputs from and writes its results into this memory), then until the future
    // takes the frames.
    struct Batch {
        std::vector<Pending> pending;
        bool done = false;
        std::vector<Frame> frames;
        std::exception_ptr error;  // what collecting it threw, for get()
    };

    // Collect a batch (redrawing what overflowed) and let it go from in_flight_.
    void complete(Batch& b) {
        try {
            guard([&] { b.frames = collect(b.pending); });
        } catch (...) {
            b.error = std::current_exception();
        }
        b.done = true;
        b.pending.clear();
        in_flight_.remove_if([&](const std::shared_ptr<Batch>& p) { return p.get() == &b; });
    }

    // Collect every outstanding batch, in the order they were enqueued.
    void drain() {
        wait_for_worker();
        while (!in_flight_.empty()) complete(*in_flight_.front());
    }

    // What later work waits for: the last chained batch's `released`, until it completed.
    std::vector<cl::Event> gate() {
        if (!gate_() || gate_.getInfo<CL_EVENT_COMMAND_EXECUTION_STATUS>() == CL_COMPLETE) return {};
        return {gate_};
    }

    // Until the worker has finished every chained batch.
    void wait_for_worker() {
        std::unique_lock<std::mutex> hold(worker_lock_);
        worker_cv_.wait(hold, [&] { return chained_.empty(); });
    }

    void start_worker() {
        std::lock_guard<std::mutex> hold(worker_lock_);
        if (!worker_.joinable()) worker_ = std::thread([this] { work(); });
    }

    // The worker thread: each chained batch in order, once the device has finished it.
    void work() {
        for (;;) {
            std::shared_ptr<Chained> b;
            {
                std::unique_lock<std::mutex> hold(worker_lock_);
                worker_cv_.wait(hold, [&] { return worker_stop_ || !chained_.empty(); });
                if (chained_.empty()) return;
                b = chained_.front();
            }
            cl_int status = CL_COMPLETE;
            std::vector<Frame> frames;
            std::exception_ptr error;
            try {
                guard([&] {
                    b->last.wait();
                    if (b->failure) std::rethrow_exception(b->failure);
                    std::lock_guard<std::mutex> hold(state_);
                    for (Pending& p : b->pending) {
                        // Drawn again on the renderer's own queue: the caller's may hold
                        // work that waits for `done`.
                        while (!fits(p)) {
                            enqueue(p, redraw_queue());
                            redraw_queue().queue.finish();
                        }
                        frames.push_back(finish(p));
                        p.pipe->first_frames_done();
                    }
                });
            } catch (...) {
                status = CL_OUT_OF_RESOURCES;  // a negative status: work waiting for `done` fails
                error = std::current_exception();
            }
            // The buffers are free for later batches whatever happened (they wait for
            // `released`, which never fails); then the caller's event, then the frames
            // (so that frames.get() returning means `done` has completed).
            for (cl::UserEvent* e : {&b->released, &b->done}) {
                try {
                    e->setStatus(e == &b->released ? CL_COMPLETE : status);
                } catch (const cl::Error&) {}
            }
            if (error)
                b->frames.set_exception(error);
            else
                b->frames.set_value(std::move(frames));
            {
                std::lock_guard<std::mutex> hold(worker_lock_);
                chained_.pop_front();
            }
            worker_cv_.notify_all();
        }
    }

    // A queue of the renderer's own beside q_, made when first needed.
    Queue& own_queue(std::optional<Queue>& q) {
        if (!q) {
            q = Queue{q_.context, q_.device,
                      cl::CommandQueue(q_.context, q_.device, profiling_ ? CL_QUEUE_PROFILING_ENABLE : 0),
                      q_.local_size};
        }
        return *q;
    }
    Queue& redraw_queue() { return own_queue(redraw_); }
    Queue& second_queue() { return own_queue(second_); }

    // The outputs a view's device targets ask for.
    static Outputs wanted(const DeviceTargets& t) {
        Outputs o = Outputs::none();
        o.colour8 = t.colour8, o.colour = t.colour, o.depth = t.depth, o.triangle = t.triangle;
        o.object = t.object, o.eye_distance = t.eye_distance, o.normal_eye = t.normal_eye;
        o.normal_world = t.normal_world, o.barycentric = t.barycentric, o.coverage = t.coverage;
        o.sample_triangle = t.sample_triangle;
        return o;
    }

    // Every view was enqueued back to back (each queue is in order, so the views of a
    // slot reuse its device buffers): wait once, then take the frames.
    std::vector<Frame> collect(std::vector<Pending>& pending) {
        wait_for_worker();  // then nothing else uses the buffers
        finish_all();
        std::vector<Frame> frames;
        for (Pending& p : pending) {
            // A view whose pieces or bins outgrew the buffers is drawn again with room.
            while (!fits(p)) {
                enqueue(p, q_);
                q_.queue.finish();
            }
            frames.push_back(finish(p));
            p.pipe->first_frames_done();
        }
        return frames;
    }

    bool fits(const Pending& p) { return room_.fit(p.room, p.st.extra_pieces, p.pairs); }

    // A view's inputs, with the renderer's outputs and device geometry as they are now.
    void prepare(Pending& p, const View& view) {
        p.view = prepare_view(scene_, buffers_, view);
        p.pipe = pipeline_;
        p.want = outputs_;
        p.geometry = device_geometry_;
    }

    // A batch's views back to back, the first after `wait`. With `two_slots`, a batch of
    // several views whose arrays fit the device twice alternates its views between slot 0
    // on the renderer's queue and slot 1 on second_, so that two views are in flight: one
    // view's kernels fill the other's launch gaps and the tails where a kernel's last
    // work-groups leave the device's other threads idle (PoCL's pthread device runs the
    // next ready command of either queue). The batch stays in order on q_ as a whole:
    // slot 1's first view waits for what q_ held before it, and q_'s next command for
    // slot 1's last (the caller's later work on their queue, and their device geometry,
    // see the same order as with one queue).
    void enqueue_all(std::vector<Pending>& pending, const std::vector<cl::Event>& wait, bool two_slots) {
        if (pending.empty()) return;
        two_slots = two_slots && pending.size() > 1 && fits_twice(pending.front());
        if (two_slots) {
            // (The marker waits for `wait`, and slot 0's views come after it on q_.)
            cl::Event before;
            q_.queue.enqueueMarkerWithWaitList(wait.empty() ? nullptr : &wait, &before);
            pending[1].wait = {before};
        } else {
            pending.front().wait = wait;
        }
        for (size_t i = 0; i < pending.size(); ++i) {
            Pending& p = pending[i];
            p.slot = two_slots ? int(i % 2) : 0;
            enqueue(p, p.slot ? second_queue() : q_);
        }
        if (two_slots) {
            std::vector<cl::Event> last(1);
            second_->queue.enqueueMarkerWithWaitList(nullptr, &last[0]);
            q_.queue.enqueueBarrierWithWaitList(&last);
            second_->queue.flush();
        }
        q_.queue.flush();
    }

    // Do two views' arrays fit the device at once (with the capacities `p` would get)?
    bool fits_twice(const Pending& p) const {
        Capacities room = room_;
        room.guess_pairs(p.view.params);
        return 2 * ViewArrays::need(p.view.params, room, p.want, needs(p)).total <= global_memory_;
    }

    // Wait for everything enqueued on either queue.
    void finish_all() {
        q_.queue.finish();
        if (second_) second_->queue.finish();
    }

    // The stages on `q`, in launch order, then the read-back (nothing here waits).
    void enqueue(Pending& p, Queue& q) {
        const ClsView& view = p.view.params;
        ViewArrays& a = arrays_[p.slot];
        p.events.clear();
        q.events = &p.events;
        room_.guess_pairs(view);
        p.room = room_;
        check_memory(p);
        if (!p.wait.empty()) q.queue.enqueueBarrierWithWaitList(&p.wait);
        p.wait.clear();
        // Per-view inputs, from memory that lives until the view is finished.
        write(q, a.objects, p.view.objects, CL_FALSE);
        write(q, a.lights, p.view.lights, CL_FALSE);
        a.reserve(q.context, view, p.room, p.want, needs(p));
        direct_colour8(p, q);
        a.colour8_host = p.colour8_host;
        Pipeline& s = *p.pipe;
        if (!p.geometry.empty()) s.vertex.gather(q, view, p.geometry, scene_arrays_, a);

        s.vertex.run(q, view, scene_arrays_, a, !p.geometry.empty());
        s.setup.run(q, view, scene_arrays_, a, p.room);
        s.bin.run(q, view, a, p.room);
        if (view.samples == 1) {
            s.raster.run(q, view, scene_arrays_, a, p.room, p.want);
            s.shade.triangles(q, view, scene_arrays_, a);
            s.shade.pixels(q, view, scene_arrays_, a, p.want);
        } else {
            // Shading records first (every drawn triangle's), then the samples resolved.
            s.shade.triangles(q, view, scene_arrays_, a);
            s.raster.run_samples(q, view, scene_arrays_, a, p.room, p.want);
        }
        s.shade.extras(q, view, scene_arrays_, a, p.want, p.view.world_from_eye);

        q.events = nullptr;
        read_back(p, q.queue, a);
        a.colour8_host = cl::Buffer();  // (every view sets it; this drops the frame's buffer early)
    }

    // On a device that shares the host's memory, a frame read back to the host gets its
    // 8-bit colour written by the kernels straight into its pixels, or into the caller's
    // memory: no read-back copy (8 MB a 1080p frame).
    void direct_colour8(Pending& p, Queue& q) {
        release_colour8(p);
        if (!host_unified_memory_ || !p.want.colour8 || !p.read_outputs || p.targets) return;
        const ClsView& view = p.view.params;
        const size_t bytes = size_t(view.width) * view.height * 4;
        p.colour8_host = cl::Buffer(q.context, CL_MEM_WRITE_ONLY | CL_MEM_USE_HOST_PTR, bytes,
                                    place(p.host.colour8, p.out.colour8, int(view.width), int(view.height), 4));
    }

    // Where an output of w x h x `channels` elements goes: the caller's memory if given
    // (the frame's image keeps its size and no pixels), else the frame's image.
    template <typename I, typename T>
    static T* place(T* target, I& image, int w, int h, int channels) {
        image.width = w, image.height = h, image.channels = channels;
        return place(target, image.pixels, size_t(w) * h * channels);
    }
    template <typename T>
    static T* place(T* target, std::vector<T>& pixels, size_t n) {
        if (target) return target;
        pixels.assign(n, T());
        return pixels.data();
    }

    // Once the view's map has completed, the frame's pixels hold what the kernels wrote
    // (a mapping of a CL_MEM_USE_HOST_PTR buffer is its host memory: clEnqueueMapBuffer);
    // the buffer goes.
    void release_colour8(Pending& p) {
        if (!p.colour8_host()) return;
        if (p.colour8_mapped) p.map_queue.enqueueUnmapMemObject(p.colour8_host, p.colour8_mapped);
        p.colour8_host = cl::Buffer();
        p.colour8_mapped = nullptr;
    }

    static ViewNeeds needs(const Pending& p) {
        return ViewNeeds{p.view.textured_gouraud, !p.geometry.empty(), p.view.gouraud};
    }

    // A view whose arrays cannot fit the device fails before anything is allocated, with
    // the memory it needs.
    void check_memory(const Pending& p) const {
        const ClsView& view = p.view.params;
        const DeviceMemory m = ViewArrays::need(view, p.room, p.want, needs(p));
        if (m.total <= global_memory_ && m.largest <= max_buffer_) return;
        auto mib = [](uint64_t bytes) { return std::to_string((bytes + (1u << 20) - 1) >> 20) + " MiB"; };
        throw DeviceError("a " + std::to_string(view.width) + " x " + std::to_string(view.height) + " view at " +
                          std::to_string(view.samples) + " sample(s) per pixel needs " + mib(m.total) +
                          " of device memory (the largest buffer, " + m.largest_name + ", " + mib(m.largest) + "); " +
                          name_ + " has " + mib(global_memory_) + ", at most " + mib(max_buffer_) + " per buffer");
    }

    // The counters, then the outputs (from the view's arrays `a`): into the caller's device
    // buffers, or into `out`.
    void read_back(Pending& p, cl::CommandQueue& q, const ViewArrays& a) {
        const ClsView& view = p.view.params;
        const size_t pixels = size_t(view.width) * view.height, tiles = size_t(view.tiles_x) * view.tiles_y;
        const int w = int(view.width), h = int(view.height);
        p.per_tile.resize(tiles * 2);
        read(q, a.stats, 1, &p.st);
        read(q, a.pairs_needed, 1, &p.pairs);
        read(q, a.tile_stats, tiles * 2, p.per_tile.data());
        if (p.targets) {
            const DeviceTargets& t = *p.targets;
            auto copy = [&](cl_mem to, const cl::Buffer& from, size_t bytes) {
                if (to) q.enqueueCopyBuffer(from, cl::Buffer(to, true), 0, 0, bytes);
            };
            copy(t.colour8, a.colour8_target(), pixels * 4);
            copy(t.colour, a.colour.buffer(), pixels * 16);
            copy(t.depth, a.depth.buffer(), pixels * 4);
            copy(t.triangle, a.triangle.buffer(), pixels * 4);
            copy(t.object, a.object.buffer(), pixels * 4);
            copy(t.eye_distance, a.eye_distance.buffer(), pixels * 4);
            copy(t.normal_eye, a.normal_eye.buffer(), pixels * 16);
            copy(t.normal_world, a.normal_world.buffer(), pixels * 16);
            copy(t.barycentric, a.barycentric.buffer(), pixels * 16);
            copy(t.coverage, a.coverage.buffer(), pixels * 4);
            copy(t.sample_triangle, (view.samples > 1 ? a.sample_triangle : a.triangle).buffer(),
                 pixels * view.samples * 4);
        }
        if (!p.read_outputs) return;
        const Outputs& want = p.want;
        const HostTargets& to = p.host;
        Frame& out = p.out;
        if (want.colour) read(q, a.colour, pixels, place(to.colour, out.colour, w, h, 4));
        if (p.colour8_host()) {
            p.map_queue = q;
            p.colour8_mapped = q.enqueueMapBuffer(p.colour8_host, CL_FALSE, CL_MAP_READ, 0, pixels * 4);
        } else if (want.colour8) {
            read(q, a.colour8, pixels, place(to.colour8, out.colour8, w, h, 4));
        }
        if (want.depth) read(q, a.depth, pixels, place(to.depth, out.depth, w, h, 1));
        if (want.triangle) read(q, a.triangle, pixels, place(to.triangle, out.triangle, pixels));
        if (want.object) read(q, a.object, pixels, place(to.object, out.object, pixels));
        if (want.eye_distance) read(q, a.eye_distance, pixels, place(to.eye_distance, out.eye_distance, w, h, 1));
        if (want.coverage) read(q, a.coverage, pixels, place(to.coverage, out.coverage, w, h, 1));
        if (want.sample_triangle) {
            // One sample per pixel: the sample is the centre.
            const size_t n = pixels * view.samples;
            read(q, view.samples > 1 ? a.sample_triangle : a.triangle, n,
                 place(to.sample_triangle, out.sample_triangle, n));
        }
        // Three-channel images from float4 buffers: read into staging, repacked by finish().
        const std::pair<bool, const DeviceArray<cls_float4>*> three[3] = {
            {want.normal_eye, &a.normal_eye}, {want.normal_world, &a.normal_world}, {want.barycentric, &a.barycentric}};
        p.staging.assign(3, {});
        for (int k = 0; k < 3; ++k) {
            if (three[k].first)
                read(q, *three[k].second, pixels, (p.staging[k] = std::vector<cls_float4>(pixels)).data());
        }
    }

    // The finished view's frame, with its counters and stage times.
    Frame finish(Pending& p) {
        release_colour8(p);
        Frame out = std::move(p.out);
        const int w = int(p.view.params.width), h = int(p.view.params.height);
        Image* three[3] = {&out.normal_eye, &out.normal_world, &out.barycentric};
        float* targets[3] = {p.host.normal_eye, p.host.normal_world, p.host.barycentric};
        for (int k = 0; k < 3; ++k) {
            if (p.staging.size() <= size_t(k) || p.staging[k].empty()) continue;
            float* to = place(targets[k], *three[k], w, h, 3);
            for (const cls_float4& v : p.staging[k]) {
                to[0] = v.x, to[1] = v.y, to[2] = v.z;
                to += 3;
            }
        }
        const ClsStats& st = p.st;
        RenderStats& s = out.stats;
        s.device = name_;
        s.triangles_in = st.triangles_in;
        s.culled_nonfinite = st.culled_nonfinite;
        s.culled_degenerate = st.culled_degenerate;
        s.culled_facing = st.culled_facing;
        s.clipped_out = st.clipped_out;
        s.clipped_split = st.clipped_split;
        s.drawn = st.drawn;
        s.setup_triangles = st.setup_tris;
        s.tile_pairs = p.pairs;
        for (size_t t = 0; t * 2 < p.per_tile.size(); ++t) {
            s.fragments += p.per_tile[2 * t];
            s.pixels_covered += p.per_tile[2 * t + 1];
        }
        s.stage_times = profiling_;
        if (profiling_) {
            std::map<std::string, double> ms;
            std::vector<std::string> order;
            for (auto& [stage, ev] : p.events) {
                double t = (ev.getProfilingInfo<CL_PROFILING_COMMAND_END>() -
                            ev.getProfilingInfo<CL_PROFILING_COMMAND_START>()) *
                           1e-6;
                if (!ms.count(stage)) order.push_back(stage);
                ms[stage] += t;
            }
            for (const std::string& stage : order) s.stage_ms.emplace_back(stage, ms[stage]);
        }
        return out;
    }

    Queue q_;
    ProgramInfo variant_;                     // lanes and raster rows; no program
    std::unique_ptr<Pipeline> pipelines_[2];  // [CLS_TEXTURES], each once a scene needed it
    Pipeline* pipeline_ = nullptr;            // the uploaded scene's
    bool hold_binaries_ = false;              // warmup(): no binary until store_binary()
    Outputs outputs_;
    bool profiling_;
    bool host_unified_memory_;             // the device's memory is the host's (direct_colour8)
    uint64_t global_memory_, max_buffer_;  // the device's memory, and its largest buffer
    uint64_t texture_memory_;              // bytes for the texel array
    std::vector<std::string> upload_warnings_;
    std::string name_;
    Scene scene_;
    bool uploaded_ = false;
    SceneBuffers buffers_;
    SceneArrays scene_arrays_;
    // The views' buffers: slot 0's on q_; a batch of several views alternates slot 0 on
    // q_ and slot 1 on second_ (enqueue_all).
    ViewArrays arrays_[2];
    std::optional<Queue> second_;
    Capacities room_;
    std::list<std::shared_ptr<Batch>> in_flight_;  // render_async() batches not yet collected, in order
    // Chained batches: the worker thread finishes them, in order, while the caller goes
    // on. state_ guards the buffers and capacities between the caller's thread
    // enqueuing and the worker drawing again; worker_lock_ guards chained_.
    std::mutex state_, worker_lock_;
    std::condition_variable worker_cv_;
    std::deque<std::shared_ptr<Chained>> chained_;
    bool worker_stop_ = false;
    std::thread worker_;                                // started by the first chained batch
    std::optional<Queue> redraw_;                       // the renderer's own queue, for the worker's redraws
    cl::Event gate_;                                    // the last chained batch's `done`: later batches wait for it
    std::vector<DeviceGeometryRange> device_geometry_;  // set_device_geometry's bindings, until upload()
};

// warmup()'s scene: a cube in each shading mode under a point light and a spot light,
// textured and alpha-tested (or, for the other program variant, neither), so that every
// kernel and every branch a scene can need runs.
Scene warmup_scene(bool textures) {
    auto texture = std::make_shared<Texture>();
    texture->width = texture->height = 4;
    texture->source = "warmup texture";
    for (int i = 0; i < 16; ++i) texture->texels.push_back(glm::vec4(i & 1, (i >> 1) & 1, 1, (i & 3) ? 1.0f : 0.0f));
    auto cube = std::make_shared<Mesh>(make_cube(1.0f));
    for (const glm::vec3& p : cube->positions) cube->uvs.emplace_back(p.x + p.z, p.y + p.z);
    Scene scene;
    scene.image.width = 64, scene.image.height = 48;
    scene.camera.eye = {0, 1, 4};
    Light point, spot;
    point.position = {2, 2, 2, 1};
    point.attenuation = {1, 0.1f, 0.01f};
    spot.position = {0, 3, 3, 1};
    spot.spot_direction = {0, -1, -1};
    spot.spot_cutoff = 40, spot.spot_exponent = 8;
    scene.lights = {point, spot};
    const Shading modes[3] = {Shading::Flat, Shading::Gouraud, Shading::Phong};
    for (int i = 0; i < 3; ++i) {
        Object o;
        o.mesh = cube;
        o.world_from_object = make_transform({1.2f * (i - 1), 0, 0}, {30, 1, 1, 0});
        o.material.specular = glm::vec4(0.5f);
        o.material.shininess = 20;
        if (textures) {
            o.material.texture = texture;
            o.material.alpha_cutoff = 0.5f;
        }
        o.shading = modes[i];
        scene.objects.push_back(o);
    }
    return scene;
}

}  // namespace

std::unique_ptr<Renderer> open_renderer(const std::string& device, const RenderOptions& options) {
    const std::string spec = device_spec(device);
    if (spec == "reference") return open_reference_renderer(options.outputs);
    // The ICD loader's first calls are not safe from several threads at once.
    static std::mutex opening;
    std::lock_guard<std::mutex> lock(opening);
    cl::Device dev = select_device(spec);
    try {
        cl::Context ctx(dev);
        cl::CommandQueue queue(ctx, dev, CL_QUEUE_PROFILING_ENABLE);
        return std::make_unique<ClRenderer>(ctx, dev, queue, options);
    } catch (const cl::Error& e) {
        throw cl_failure(e.what(), e.err());
    }
}

WarmupResult warmup(const std::string& device, const RenderOptions& options) {
    RenderOptions all = options;
    all.outputs = Outputs::all();
    std::unique_ptr<Renderer> renderer = open_renderer(device, all);
    auto* cl = dynamic_cast<ClRenderer*>(renderer.get());
    if (!cl) throw InputError("warmup: the reference renderer has no kernels to compile");
    cl->hold_binary();
    for (bool textures : {true, false}) {  // both program variants
        Scene scene = warmup_scene(textures);
        for (int samples : {1, 4}) {
            scene.image.samples = samples;
            cl->upload(scene);
            cl->render();
        }
        // And with device geometry (vertex_gather).
        std::vector<cls_float4> positions;
        for (const glm::vec3& p : scene.objects[0].mesh->positions) positions.push_back(cls_float4{p.x, p.y, p.z, 1});
        try {
            cl::Buffer buffer(cl->context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
                              positions.size() * sizeof(cls_float4), positions.data());
            cl->bind_geometry(0, DeviceGeometry{buffer(), nullptr});
            cl->render();
        } catch (const cl::Error& e) {
            throw cl_failure(e.what(), e.err());
        }
    }
    return WarmupResult{cl->device_name(), program_cache_dir(), cl->store_binary()};
}

namespace {

ClRenderer& chained_renderer(Renderer& r, const char* call) {
    auto* cl = dynamic_cast<ClRenderer*>(&r);
    if (!cl) throw InputError(std::string(call) + ": " + r.device_name() + " has no OpenCL device");
    return *cl;
}

}  // namespace

std::vector<Frame> render_batch_into(Renderer& renderer, const std::vector<View>& views,
                                     const std::vector<HostTargets>& targets) {
    if (auto* cl = dynamic_cast<ClRenderer*>(&renderer)) return cl->render_batch_into(views, targets);
    return renderer.render_batch(views);
}

DeviceRender render_to_device(Renderer& renderer, const std::vector<View>& views,
                              const std::vector<DeviceTargets>& targets, const std::vector<cl_event>& wait_for) {
    return chained_renderer(renderer, "render_to_device").enqueue_chained(views, &targets, wait_for);
}

DeviceRender render_async(Renderer& renderer, const std::vector<View>& views, const std::vector<cl_event>& wait_for) {
    return chained_renderer(renderer, "render_async").enqueue_chained(views, nullptr, wait_for);
}

void set_device_geometry(Renderer& renderer, size_t object, const DeviceGeometry& geometry) {
    chained_renderer(renderer, "set_device_geometry").bind_geometry(object, geometry);
}

DeviceRender::DeviceRender(DeviceRender&& other) noexcept : done(other.done), frames(std::move(other.frames)) {
    other.done = nullptr;
}

DeviceRender& DeviceRender::operator=(DeviceRender&& other) noexcept {
    if (this != &other) {
        if (done) clReleaseEvent(done);
        done = other.done;
        other.done = nullptr;
        frames = std::move(other.frames);
    }
    return *this;
}

DeviceRender::~DeviceRender() {
    if (done) clReleaseEvent(done);
}

std::unique_ptr<Renderer> open_renderer(cl_context context, cl_device_id device, cl_command_queue queue,
                                        const RenderOptions& options) {
    cl_command_queue_properties props = 0;
    if (clGetCommandQueueInfo(queue, CL_QUEUE_PROPERTIES, sizeof props, &props, nullptr) == CL_SUCCESS &&
        (props & CL_QUEUE_OUT_OF_ORDER_EXEC_MODE_ENABLE)) {
        throw InputError("open_renderer: the queue executes out of order; clshade needs an in-order queue");
    }
    try {
        // retainObject = true: the caller keeps its own references.
        return std::make_unique<ClRenderer>(cl::Context(context, true), cl::Device(device, true),
                                            cl::CommandQueue(queue, true), options);
    } catch (const cl::Error& e) {
        throw cl_failure(e.what(), e.err());
    }
}

}  // namespace clshade
