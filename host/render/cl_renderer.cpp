// cl_renderer.cpp: the OpenCL renderer, the facade that Renderer's callers see. It holds
// the device's queue and hands the work to the parts that do it: the program variants,
// the uploaded scene, the view drawer (stages and read-back, pipeline.cpp has the table
// of stages) and the two kinds of batches.
#include "cl/program_cache.hpp"
#include "reference/reference.hpp"
#include "render/async_batches.hpp"
#include "render/device_rendering.hpp"
#include "render/uploaded_scene.hpp"

namespace clshade {
namespace {

class ClRenderer final : public Renderer, private detail::DeviceRendering {
  public:
    ClRenderer(cl::Context ctx, cl::Device dev, cl::CommandQueue queue, const RenderOptions& opt)
        : q_{std::move(ctx), std::move(dev), std::move(queue), opt.local_size},
          device_(DeviceFacts::of(q_)),
          programs_(q_, opt),
          outputs_(opt.outputs),
          texture_memory_{opt.texture_memory ? opt.texture_memory : device_.max_buffer, opt.texture_memory != 0},
          drawer_(q_, scene_.arrays(), device_),
          chained_(drawer_, q_),
          async_(drawer_, chained_, q_) {}

    ~ClRenderer() override { async_.drain(); }

    std::string device_name() const override { return device_.name; }
    Outputs outputs() const override { return outputs_; }
    std::vector<std::string> upload_warnings() const override { return scene_.warnings(); }

    void upload(const Scene& scene) override {
        validate_scene(scene);
        async_.drain();  // outstanding batches first: their redraws need the scene they were enqueued with
        if (scene_.upload(scene, q_, programs_, texture_memory_)) drawer_.new_geometry();
    }

    Frame render() override { return render(scene_.scene().camera); }
    // Moved out of the batch: front() of the temporary would copy every output.
    Frame render(const Camera& camera) override { return std::move(render_batch({View{camera, {}}}).front()); }
    std::vector<Frame> render_batch(const std::vector<View>& views) override { return render_async(views).get(); }
    std::future<std::vector<Frame>> render_async(const std::vector<View>& views) override {
        return async_.start(prepare(views, nullptr));
    }

    detail::DeviceRendering* device_rendering() override { return this; }

  private:
    // render_into: the outputs with a target are read (and on a device that shares the
    // host's memory, the 8-bit colour written by the kernels) straight into it.
    std::vector<Frame> render_batch_into(const std::vector<View>& views,
                                         const std::vector<HostTargets>& targets) override {
        return async_.start(prepare(views, &targets)).get();
    }

    DeviceRender render_chained(const std::vector<View>& views, const std::vector<DeviceTargets>* targets,
                                const std::vector<cl_event>& wait_for) override {
        scene_.require();
        const char* call = targets ? "render_to_device" : "render_async";
        if (targets && targets->size() != views.size()) {
            throw InputError(std::string(call) + ": " + std::to_string(targets->size()) + " targets for " +
                             std::to_string(views.size()) + " views");
        }
        return chained_.start(prepare(views, nullptr), targets, wait_for, call);
    }

    void set_device_geometry(size_t object, const DeviceGeometry& geometry) override {
        scene_.bind_geometry(object, geometry, q_.context());
    }
    cl_context context() const override { return q_.context(); }
    void hold_binaries() override { programs_.hold_binaries(); }
    bool store_binaries() override { return programs_.store_binaries(); }

    // The views' jobs, with the renderer's outputs and device geometry as they are now,
    // and each view's host targets if given (render_into).
    std::vector<ViewJob> prepare(const std::vector<View>& views, const std::vector<HostTargets>* host) const {
        scene_.require();
        std::vector<ViewJob> jobs(views.size());
        for (size_t i = 0; i < views.size(); ++i) {
            scene_.prepare(jobs[i], views[i], outputs_);
            if (host) jobs[i].host = (*host)[i];
        }
        return jobs;
    }

    Queue q_;
    DeviceFacts device_;
    ProgramVariants programs_;
    Outputs outputs_;
    TextureBudget texture_memory_;  // for the texel array
    UploadedScene scene_;
    ViewDrawer drawer_;
    ChainedBatches chained_;
    AsyncBatches async_;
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
