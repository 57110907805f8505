// pipeline.cpp: the OpenCL renderer. render() reads as the table of stages, in launch
// order: vertex, setup (count, scan, emit), bin (count, scan, scatter), raster, shade.
// Scene buffers stay on the device between renders; per-frame buffers grow as needed.
// Two small reads per frame (the piece and bin totals) size the variable buffers.
#include <algorithm>
#include <exception>
#include <list>
#include <map>
#include <mutex>

#include "cl/cl.hpp"
#include "scene_buffers.hpp"
#include "reference/reference.hpp"

namespace clshade {
namespace {

// A device buffer that grows to the largest size asked of it.
struct GrowBuffer {
    cl::Buffer buffer;
    size_t bytes = 0;
    cl::Buffer& ensure(const cl::Context& ctx, size_t need) {
        need = std::max<size_t>(need, 16);  // zero-sized buffers are invalid in OpenCL
        if (need > bytes) {
            buffer = cl::Buffer(ctx, CL_MEM_READ_WRITE, need);
            bytes = need;
        }
        return buffer;
    }
};

size_t round_up(size_t n, size_t m) { return (n + m - 1) / m * m; }

class ClRenderer final : public Renderer {
  public:
    ClRenderer(cl::Context ctx, cl::Device dev, cl::CommandQueue queue, const RenderOptions& opt)
        : ctx_(std::move(ctx)), dev_(std::move(dev)), queue_(std::move(queue)) {
        bool cpu = (dev_.getInfo<CL_DEVICE_TYPE>() & CL_DEVICE_TYPE_CPU) != 0;
        lanes_ = opt.lanes ? opt.lanes : (cpu ? 16 : 1);
        if (lanes_ != 1 && lanes_ != 4 && lanes_ != 8 && lanes_ != 16) {
            throw InputError("lanes: " + std::to_string(lanes_) + " is not one of 1, 4, 8, 16");
        }
        local_ = opt.local_size ? opt.local_size : 64;
        outputs_ = opt.outputs;
        profiling_ = (queue_.getInfo<CL_QUEUE_PROPERTIES>() & CL_QUEUE_PROFILING_ENABLE) != 0;
        name_ = dev_.getInfo<CL_DEVICE_NAME>() + " (" + cl::Platform(dev_.getInfo<CL_DEVICE_PLATFORM>()).getInfo<CL_PLATFORM_NAME>() + ")";
        // With a full tile row of lanes, one work-item rasterizes the whole tile.
        int raster_rows = lanes_ == CLS_TILE_SIZE ? CLS_TILE_SIZE : 1;
        raster_local_ = CLS_TILE_PIXELS / size_t(lanes_ * raster_rows);
        cl::Program program = build_program(ctx_, dev_, lanes_, raster_rows);
        for (const char* k : {"vertex_transform", "setup_triangles", "setup_stats", "shade_triangles", "shade_extras", "scan_blocks", "scan_block_sums",
                              "scan_apply", "bin_count", "bin_scatter", "raster_tiles", "shade_pixels"}) {
            kernels_[k] = cl::Kernel(program, k);
        }
        size_t raster_max = kernels_["raster_tiles"].getWorkGroupInfo<CL_KERNEL_WORK_GROUP_SIZE>(dev_);
        if (raster_local_ > raster_max) {
            throw DeviceError("raster_tiles needs work-groups of " + std::to_string(raster_local_) +
                              " but the device allows " + std::to_string(raster_max) + "; use more lanes");
        }
    }

    std::string device_name() const override { return name_; }

    void upload(const Scene& scene) override {
        validate_scene(scene);
        drain();  // outstanding batches first: their redraws need the scene they were enqueued with
        // The same meshes again: only the materials go to the device (lights, transforms
        // and the camera go with every render anyway).
        bool keep_geometry = same_meshes(scene_, scene);
        scene_ = scene;
        if (keep_geometry) {
            buffers_.materials = flatten_materials(scene_);
        } else {
            buffers_ = flatten_scene(scene_);
            pair_capacity_ = 0;
        }
        guard([&] {
            if (!keep_geometry) {
                write(vin_, buffers_.vertices);
                write(tris_, buffers_.triangles);
            }
            write(materials_, buffers_.materials);
        });
    }

    Frame render() override { return render(scene_.camera); }

    Frame render(const Camera& camera) override { return render_batch({View{camera, {}}}).front(); }

    std::vector<Frame> render_batch(const std::vector<View>& views) override { return render_async(views).get(); }

    std::vector<RenderStats> render_to_device(const std::vector<View>& views,
                                              const std::vector<DeviceTargets>& targets) override {
        if (targets.size() != views.size()) {
            throw InputError("render_to_device: " + std::to_string(targets.size()) + " targets for " +
                             std::to_string(views.size()) + " views");
        }
        std::vector<Pending> pending(views.size());
        std::vector<RenderStats> stats;
        guard([&] {
            for (size_t i = 0; i < views.size(); ++i) {
                Pending& p = pending[i];
                p.fs = prepare_view(scene_, buffers_, views[i]);
                const size_t pixels = size_t(p.fs.frame.width) * p.fs.frame.height;
                const DeviceTargets& t = targets[i];
                // Each target must belong to this context and be large enough.
                auto check = [&](cl_mem m, size_t bytes, const char* what) {
                    if (!m) return;
                    size_t size = 0;
                    cl_int err = clGetMemObjectInfo(m, CL_MEM_SIZE, sizeof size, &size, nullptr);
                    if (err != CL_SUCCESS) throw cl_failure(std::string("clGetMemObjectInfo(") + what + ")", err);
                    if (size < bytes) {
                        throw InputError(std::string("render_to_device: the ") + what + " buffer of view " + std::to_string(i) +
                                         " has " + std::to_string(size) + " bytes; it needs " + std::to_string(bytes));
                    }
                };
                check(t.colour8, pixels * 4, "colour8");
                check(t.colour, pixels * 16, "colour");
                check(t.depth, pixels * 4, "depth");
                check(t.triangle, pixels * 4, "triangle");
                p.want = Outputs::none();
                p.want.colour = t.colour != nullptr;
                p.want.colour8 = t.colour8 != nullptr;
                p.read_outputs = false;
                p.targets = &t;
                enqueue(p);
            }
            queue_.finish();
            for (Pending& p : pending) {
                while (!fits(p)) {
                    enqueue(p);
                    queue_.finish();
                }
                stats.push_back(finish(p).stats);
            }
        });
        return stats;
    }

    // The batch belongs to the renderer (in_flight_) until it is collected; the future
    // only refers to it. get() collects it if nothing has yet; upload() and the
    // destructor collect every outstanding batch first (drain), so a future may be
    // dropped without get(), or outlive the renderer, and a redraw after an overflow
    // always uses the scene the batch was enqueued with.
    std::future<std::vector<Frame>> render_async(const std::vector<View>& views) override {
        // Batches whose futures are gone: finish them now, so that they do not pile up.
        for (auto it = in_flight_.begin(); it != in_flight_.end();) {
            std::shared_ptr<Batch> b = *it++;
            if (b.use_count() == 2) complete(*b);  // only in_flight_ and `b` hold it
        }
        auto batch = std::make_shared<Batch>();
        batch->pending.resize(views.size());
        for (size_t i = 0; i < views.size(); ++i) {
            batch->pending[i].fs = prepare_view(scene_, buffers_, views[i]);
            batch->pending[i].want = outputs_;
        }
        in_flight_.push_back(batch);
        try {
            guard([&] {
                for (Pending& p : batch->pending) enqueue(p);
                queue_.flush();
            });
        } catch (...) {
            // Nothing usable was enqueued: wait for what was, then forget the batch.
            queue_.finish();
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

    ~ClRenderer() override { drain(); }

  private:
    // Turn OpenCL C++ exceptions into DeviceError naming the call.
    template <typename F>
    void guard(F&& f) {
        try {
            f();
        } catch (const cl::Error& e) {
            throw cl_failure(e.what(), e.err());
        }
    }

    template <typename T>
    void write(GrowBuffer& b, const std::vector<T>& data) {
        b.ensure(ctx_, data.size() * sizeof(T));
        if (!data.empty()) queue_.enqueueWriteBuffer(b.buffer, CL_TRUE, 0, data.size() * sizeof(T), data.data());
    }

    // Without waiting: `data` must stay alive until the queue has finished.
    template <typename T>
    void write_async(GrowBuffer& b, const std::vector<T>& data) {
        b.ensure(ctx_, data.size() * sizeof(T));
        if (!data.empty()) queue_.enqueueWriteBuffer(b.buffer, CL_FALSE, 0, data.size() * sizeof(T), data.data());
    }

    void fill_zero(GrowBuffer& b, size_t bytes) {
        b.ensure(ctx_, bytes);
        queue_.enqueueFillBuffer(b.buffer, cl_uint(0), 0, round_up(bytes, 4));
    }

    // Set every argument in order and launch `n` work-items (rounded up to the local
    // size); the event is kept under `stage` for the per-stage times.
    template <typename... Args>
    void launch(const char* stage, const char* kernel, size_t n, size_t local, const Args&... args) {
        if (n == 0) return;
        cl::Kernel& k = kernels_.at(kernel);
        cl_uint i = 0;
        (k.setArg(i++, args), ...);
        cl::Event ev;
        queue_.enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(round_up(n, local)), cl::NDRange(local), nullptr, &ev);
        if (events_) events_->emplace_back(stage, ev);
    }

    // The local size for a 1-D kernel over items: the option, clamped to the kernel.
    size_t local_for(const char* kernel) {
        size_t max = kernels_.at(kernel).getWorkGroupInfo<CL_KERNEL_WORK_GROUP_SIZE>(dev_);
        return std::max<size_t>(1, std::min(local_, max));
    }

    // Exclusive scan of n uints from `in` into `out`; the total lands in total_.
    void scan(const char* stage, cl::Buffer& in, cl::Buffer& out, uint32_t n) {
        uint32_t blocks = (n + CLS_SCAN_BLOCK - 1) / CLS_SCAN_BLOCK;
        cl::Buffer& sums = block_sums_.ensure(ctx_, std::max<size_t>(blocks, 1) * 4);
        total_.ensure(ctx_, 4);
        launch(stage, "scan_blocks", blocks, local_for("scan_blocks"), n, in, sums);
        launch(stage, "scan_block_sums", 1, 1, blocks, sums, total_.buffer);
        launch(stage, "scan_apply", blocks, local_for("scan_apply"), n, in, sums, out);
    }

    // One view in flight: its inputs, the capacities it was enqueued with, and the host
    // memory its results are read into.
    struct Pending {
        PreparedView fs;
        Outputs want;              // what the shade kernels write
        bool read_outputs = true;  // read them back into `out` (false: they go to device targets)
        const DeviceTargets* targets = nullptr;
        Frame out;
        ClsStats st{};
        uint32_t pairs = 0;  // (tile, piece) pairs the view needed
        uint32_t extra_capacity = 0, pair_capacity = 0;
        std::vector<uint32_t> per_tile;
        std::vector<std::vector<float>> staging;  // float4 extras before they become 3-channel images
        std::vector<std::pair<std::string, cl::Event>> events;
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
        while (!in_flight_.empty()) complete(*in_flight_.front());
    }

    // Every view was enqueued back to back (the queue is in order, so the views reuse the
    // same device buffers): wait once, then take the frames.
    std::vector<Frame> collect(std::vector<Pending>& pending) {
        queue_.finish();
        std::vector<Frame> frames;
        for (Pending& p : pending) {
            // A view whose pieces or bins outgrew the buffers is drawn again with room.
            while (!fits(p)) {
                enqueue(p);
                queue_.finish();
            }
            frames.push_back(finish(p));
        }
        return frames;
    }

    // Did the view fit the capacities it was enqueued with? If not, grow them.
    bool fits(const Pending& p) {
        bool ok = true;
        if (p.st.extra_pieces > p.extra_capacity) {
            extra_capacity_ = std::max(extra_capacity_, p.st.extra_pieces + p.st.extra_pieces / 4);
            ok = false;
        }
        if (p.pairs > p.pair_capacity) {
            pair_capacity_ = std::max(pair_capacity_, p.pairs + p.pairs / 4);
            ok = false;
        }
        return ok;
    }

    void enqueue(Pending& p) {
        const ClsView& f = p.fs.frame;
        const size_t pixels = size_t(f.width) * f.height, tiles = size_t(f.tiles_x) * f.tiles_y;
        const size_t lanes = size_t(lanes_);
        p.events.clear();
        events_ = &p.events;
        p.extra_capacity = extra_capacity_;
        if (pair_capacity_ == 0) pair_capacity_ = uint32_t(std::max<size_t>(size_t(4) * f.num_triangles + tiles, 1024));
        p.pair_capacity = pair_capacity_;
        // Per-view inputs, from memory that lives until the view is finished.
        write_async(objects_, p.fs.objects);
        write_async(lights_, p.fs.lights);
        cl::Buffer& vout = vout_.ensure(ctx_, f.num_vertices * sizeof(ClsVertexOut));
        cl::Buffer& tri_shade = tri_shade_.ensure(ctx_, f.num_triangles * sizeof(ClsTriShade));
        const uint32_t extra = p.extra_capacity;
        cl::Buffer& setup = setup_.ensure(ctx_, (size_t(f.num_triangles) + extra) * sizeof(ClsSetupTri));
        fill_zero(stats_, sizeof(ClsStats));

        // 1. vertex: CLS_LANES vertices per work-item.
        launch("vertex", "vertex_transform", (f.num_vertices + lanes - 1) / lanes, local_for("vertex_transform"), f,
               vin_.buffer, objects_.buffer, materials_.buffer, lights_.buffer, vout);
        // 2. setup: cull, clip, project, snap; pieces in slot t (+ the extra region).
        cl::Buffer& outcome = outcome_.ensure(ctx_, f.num_triangles);
        launch("setup", "setup_triangles", (f.num_triangles + lanes - 1) / lanes, local_for("setup_triangles"), f,
               tris_.buffer, vout, extra, setup, outcome, stats_.buffer);
        launch("setup", "setup_stats", (f.num_triangles + CLS_SCAN_BLOCK - 1) / CLS_SCAN_BLOCK, local_for("setup_stats"), f,
               outcome, stats_.buffer);
        // 3. bin: count per tile, scan, scatter piece indices into each tile's segment
        //    (whatever lies past the pair capacity is dropped, and the view drawn again).
        const size_t max_pieces = size_t(f.num_triangles) + extra;
        fill_zero(tile_counts_, tiles * 4);
        const size_t bin_items = (max_pieces + CLS_BIN_RUN - 1) / CLS_BIN_RUN;
        launch("bin", "bin_count", bin_items, local_for("bin_count"), f, extra, stats_.buffer, setup, tile_counts_.buffer);
        cl::Buffer& tile_start = tile_start_.ensure(ctx_, tiles * 4);
        scan("bin", tile_counts_.buffer, tile_start, uint32_t(tiles));
        fill_zero(tile_fill_, tiles * 4);
        cl::Buffer& tile_tris = tile_tris_.ensure(ctx_, size_t(p.pair_capacity) * 4);
        launch("bin", "bin_scatter", bin_items, local_for("bin_scatter"), f, extra, stats_.buffer, setup, tile_start,
               tile_fill_.buffer, p.pair_capacity, tile_tris);
        // 4. raster: one work-group per tile.
        cl::Buffer& vis_depth = vis_depth_.ensure(ctx_, pixels * 4);
        cl::Buffer& vis_tri = vis_tri_.ensure(ctx_, pixels * 4);
        cl::Buffer& tile_stats = tile_stats_.ensure(ctx_, tiles * 8);
        fill_zero(visible_, f.num_triangles * 4ull);
        launch("raster", "raster_tiles", tiles * raster_local_, raster_local_, f, setup, p.pair_capacity, tile_tris,
               tile_start, tile_counts_.buffer, vis_depth, vis_tri, tile_stats, visible_.buffer);
        // 5. shade: the visible triangles' planes or flat colours, then CLS_LANES pixels per work-item.
        launch("shade", "shade_triangles", (f.num_triangles + lanes - 1) / lanes, local_for("shade_triangles"), f, tris_.buffer,
               vout, objects_.buffer, materials_.buffer, lights_.buffer, setup, visible_.buffer, tri_shade);
        const Outputs& want = p.want;
        cl::Buffer& colour = colour_.ensure(ctx_, want.colour ? pixels * 16 : 0);
        cl::Buffer& colour8 = colour8_.ensure(ctx_, want.colour8 ? pixels * 4 : 0);
        launch("shade", "shade_pixels", (pixels + lanes - 1) / lanes, local_for("shade_pixels"), f, vis_tri,
               materials_.buffer, lights_.buffer, tri_shade, cl_uint(want.colour), colour, cl_uint(want.colour8), colour8);

        // The optional per-pixel extras.
        const cl_uint extras = cl_uint(want.object) | cl_uint(want.eye_distance) << 1 | cl_uint(want.normal_eye) << 2 |
                               cl_uint(want.normal_world) << 3 | cl_uint(want.barycentric) << 4;
        cl::Buffer& object = object_.ensure(ctx_, want.object ? pixels * 4 : 0);
        cl::Buffer& distance = distance_.ensure(ctx_, want.eye_distance ? pixels * 4 : 0);
        cl::Buffer& normal_eye = normal_eye_.ensure(ctx_, want.normal_eye ? pixels * 16 : 0);
        cl::Buffer& normal_world = normal_world_.ensure(ctx_, want.normal_world ? pixels * 16 : 0);
        cl::Buffer& bary = bary_.ensure(ctx_, want.barycentric ? pixels * 16 : 0);
        if (extras) {
            const glm::dmat3& r = p.fs.world_from_eye;
            cls_float4 col[3];
            for (int c = 0; c < 3; ++c) col[c] = cls_make_float4(float(r[c].x), float(r[c].y), float(r[c].z), 0.0f);
            launch("shade", "shade_extras", pixels, local_for("shade_extras"), f, vis_tri, tris_.buffer, vout, objects_.buffer,
                   extras, col[0], col[1], col[2], object, distance, normal_eye, normal_world, bary);
        }

        // Read back what was asked for, and the counters (no wait here).
        const int w = int(f.width), h = int(f.height);
        Frame& out = p.out;
        p.per_tile.resize(tiles * 2);
        queue_.enqueueReadBuffer(stats_.buffer, CL_FALSE, 0, sizeof p.st, &p.st);
        queue_.enqueueReadBuffer(total_.buffer, CL_FALSE, 0, 4, &p.pairs);
        queue_.enqueueReadBuffer(tile_stats, CL_FALSE, 0, tiles * 8, p.per_tile.data());
        if (p.targets) {
            // Results that stay on the device: copies on the queue into the caller's buffers.
            auto copy = [&](cl_mem dst, cl::Buffer& src, size_t bytes) {
                if (dst) queue_.enqueueCopyBuffer(src, cl::Buffer(dst, true), 0, 0, bytes);
            };
            copy(p.targets->colour8, colour8, pixels * 4);
            copy(p.targets->colour, colour, pixels * 16);
            copy(p.targets->depth, vis_depth, pixels * 4);
            copy(p.targets->triangle, vis_tri, pixels * 4);
        }
        if (!p.read_outputs) {
            events_ = nullptr;
            return;
        }
        if (want.colour) {
            out.colour = Image(w, h, 4);
            queue_.enqueueReadBuffer(colour, CL_FALSE, 0, pixels * 16, out.colour.pixels.data());
        }
        if (want.colour8) {
            out.colour8 = Image8{w, h, 4, std::vector<unsigned char>(pixels * 4)};
            queue_.enqueueReadBuffer(colour8, CL_FALSE, 0, pixels * 4, out.colour8.pixels.data());
        }
        if (want.depth) {
            out.depth = Image(w, h, 1);
            queue_.enqueueReadBuffer(vis_depth, CL_FALSE, 0, pixels * 4, out.depth.pixels.data());
        }
        if (want.triangle) {
            out.triangle.resize(pixels);
            queue_.enqueueReadBuffer(vis_tri, CL_FALSE, 0, pixels * 4, out.triangle.data());
        }
        if (want.object) {
            out.object.resize(pixels);
            queue_.enqueueReadBuffer(object, CL_FALSE, 0, pixels * 4, out.object.data());
        }
        if (want.eye_distance) {
            out.eye_distance = Image(w, h, 1);
            queue_.enqueueReadBuffer(distance, CL_FALSE, 0, pixels * 4, out.eye_distance.pixels.data());
        }
        // Three-channel images from float4 buffers: read into the frame's staging space.
        auto read3 = [&](bool wanted, cl::Buffer& b, Image& img, std::vector<float>& staging) {
            if (!wanted) return;
            img = Image(w, h, 3);
            staging.resize(pixels * 4);
            queue_.enqueueReadBuffer(b, CL_FALSE, 0, pixels * 16, staging.data());
        };
        p.staging.resize(3);
        read3(want.normal_eye, normal_eye, out.normal_eye, p.staging[0]);
        read3(want.normal_world, normal_world, out.normal_world, p.staging[1]);
        read3(want.barycentric, bary, out.barycentric, p.staging[2]);
        events_ = nullptr;
    }

    // The finished view's frame, with its counters and stage times.
    Frame finish(Pending& p) {
        Frame out = std::move(p.out);
        Image* three[3] = {&out.normal_eye, &out.normal_world, &out.barycentric};
        for (int k = 0; k < 3; ++k) {
            if (p.staging.size() <= size_t(k) || p.staging[k].empty()) continue;
            for (size_t i = 0; i < three[k]->pixels.size() / 3; ++i)
                for (int c = 0; c < 3; ++c) three[k]->pixels[i * 3 + c] = p.staging[k][i * 4 + c];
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
        for (size_t t = 0; t * 2 < p.per_tile.size(); ++t) {
            s.fragments += p.per_tile[2 * t];
            s.pixels_covered += p.per_tile[2 * t + 1];
        }
        if (profiling_) {
            std::map<std::string, double> ms;
            std::vector<std::string> order;
            for (auto& [stage, ev] : p.events) {
                double t = (ev.getProfilingInfo<CL_PROFILING_COMMAND_END>() - ev.getProfilingInfo<CL_PROFILING_COMMAND_START>()) * 1e-6;
                if (!ms.count(stage)) order.push_back(stage);
                ms[stage] += t;
            }
            for (const std::string& stage : order) s.stage_ms.emplace_back(stage, ms[stage]);
        }
        return out;
    }

    cl::Context ctx_;
    cl::Device dev_;
    cl::CommandQueue queue_;
    std::string name_;
    int lanes_ = 1;
    size_t local_ = 64;
    bool profiling_ = false;
    std::map<std::string, cl::Kernel> kernels_;
    std::vector<std::pair<std::string, cl::Event>>* events_ = nullptr;  // the view being enqueued
    Scene scene_;
    SceneBuffers buffers_;
    size_t raster_local_ = 1;
    Outputs outputs_;
    std::list<std::shared_ptr<Batch>> in_flight_;  // render_async() batches not yet collected, in order
    uint32_t extra_capacity_ = 1024;  // room for clipped triangles' extra pieces; grows
    uint32_t pair_capacity_ = 0;      // room for (tile, piece) pairs; 0 = guess from the scene
    GrowBuffer vin_, tris_, materials_, objects_, lights_, vout_, tri_shade_, outcome_, visible_, stats_, setup_, tile_counts_, tile_start_,
        tile_fill_, tile_tris_, vis_depth_, vis_tri_, tile_stats_, colour_, colour8_, object_, distance_, normal_eye_, normal_world_, bary_, block_sums_, total_;
};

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

std::unique_ptr<Renderer> open_renderer(cl_context context, cl_device_id device, cl_command_queue queue,
                                        const RenderOptions& options) {
    try {
        // retainObject = true: the caller keeps its own references.
        return std::make_unique<ClRenderer>(cl::Context(context, true), cl::Device(device, true),
                                            cl::CommandQueue(queue, true), options);
    } catch (const cl::Error& e) {
        throw cl_failure(e.what(), e.err());
    }
}

}  // namespace clshade
