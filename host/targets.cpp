// targets.cpp: outputs where the caller wants them: render_into() checks the targets,
// and copies into them what the renderer left in the frames (the OpenCL renderer puts
// every output with a target straight into it: render/read_back.cpp); device targets
// are checked here (read_back.cpp fills them).
#include <cstring>

#include "render/device_rendering.hpp"
#include "render/output_table.hpp"

namespace clshade {
namespace {

template <typename T>
void move_into(std::vector<T>& from, T* to) {
    if (!to || from.empty()) return;
    std::memcpy(to, from.data(), from.size() * sizeof(T));
    from = {};
}

}  // namespace

std::vector<Frame> Renderer::render_into(const std::vector<View>& views, const std::vector<HostTargets>& targets) {
    if (targets.size() != views.size()) {
        throw InputError("render_into: " + std::to_string(targets.size()) + " targets for " +
                         std::to_string(views.size()) + " views");
    }
    const Outputs made = outputs();
    for (size_t i = 0; i < targets.size(); ++i) {
        const HostTargets& t = targets[i];
        auto refuse = [&](const char* name) {
            throw InputError("render_into: targets[" + std::to_string(i) + "]." + name +
                             ": the renderer does not make this output (RenderOptions::outputs)");
        };
#define CLSHADE_OUTPUT_MADE(name, ...) \
    if (t.name && !made.name) refuse(#name);
        CLSHADE_OUTPUTS(CLSHADE_OUTPUT_MADE)
#undef CLSHADE_OUTPUT_MADE
    }
    // An OpenCL renderer puts the outputs that have a target straight into it.
    detail::DeviceRendering* device = device_rendering();
    std::vector<Frame> frames = device ? device->render_batch_into(views, targets) : render_batch(views);
    for (size_t i = 0; i < frames.size(); ++i) {
        Frame& f = frames[i];
        const HostTargets& t = targets[i];
#define CLSHADE_OUTPUT_MOVE(name, ...) move_into(pixels_of(f.name), t.name);
        CLSHADE_OUTPUTS(CLSHADE_OUTPUT_MOVE)
#undef CLSHADE_OUTPUT_MOVE
    }
    return frames;
}

void check_caller_buffer(cl_mem buffer, cl_context context, size_t bytes, const std::string& name,
                         const std::string& needs) {
    size_t size = 0;
    cl_context of = nullptr;
    cl_int err = clGetMemObjectInfo(buffer, CL_MEM_SIZE, sizeof size, &size, nullptr);
    if (err == CL_SUCCESS) err = clGetMemObjectInfo(buffer, CL_MEM_CONTEXT, sizeof of, &of, nullptr);
    if (err != CL_SUCCESS) throw cl_failure("clGetMemObjectInfo(" + name + ")", err);
    if (of != context) throw InputError(name + " belongs to another OpenCL context than the renderer's");
    if (size < bytes) throw InputError(name + " has " + std::to_string(size) + " bytes; " + needs);
}

void check_device_targets(const DeviceTargets& targets, cl_context context, size_t pixels, int samples, size_t view) {
    auto check = [&](cl_mem m, size_t bytes, const char* what) {
        if (!m) return;
        check_caller_buffer(m, context, bytes,
                            std::string("render_to_device: the ") + what + " buffer of view " + std::to_string(view),
                            "it needs " + std::to_string(bytes));
    };
#define CLSHADE_OUTPUT_CHECK(name, on, frame_t, host_t, device_t, channels, per_sample) \
    check(targets.name, output_count(pixels, samples, per_sample) * sizeof(device_t), #name);
    CLSHADE_OUTPUTS(CLSHADE_OUTPUT_CHECK)
#undef CLSHADE_OUTPUT_CHECK
}

}  // namespace clshade
