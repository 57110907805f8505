// targets.cpp: outputs where the caller wants them: render_into() checks the targets,
// and copies into them what the renderer left in the frames (the OpenCL renderer puts
// every output with a target straight into it: pipeline.cpp); device targets are
// checked here (pipeline.cpp fills them).
#include <cstring>

#include "cl/cl.hpp"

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
        const std::pair<bool, const char*> asked[] = {{t.colour8 && !made.colour8, "colour8"},
                                                      {t.colour && !made.colour, "colour"},
                                                      {t.depth && !made.depth, "depth"},
                                                      {t.triangle && !made.triangle, "triangle"},
                                                      {t.object && !made.object, "object"},
                                                      {t.eye_distance && !made.eye_distance, "eye_distance"},
                                                      {t.normal_eye && !made.normal_eye, "normal_eye"},
                                                      {t.normal_world && !made.normal_world, "normal_world"},
                                                      {t.barycentric && !made.barycentric, "barycentric"},
                                                      {t.coverage && !made.coverage, "coverage"},
                                                      {t.sample_triangle && !made.sample_triangle, "sample_triangle"}};
        for (const auto& [missing, name] : asked) {
            if (missing) {
                throw InputError("render_into: targets[" + std::to_string(i) + "]." + name +
                                 ": the renderer does not make this output (RenderOptions::outputs)");
            }
        }
    }
    std::vector<Frame> frames = render_batch_into(*this, views, targets);
    for (size_t i = 0; i < frames.size(); ++i) {
        Frame& f = frames[i];
        const HostTargets& t = targets[i];
        move_into(f.colour8.pixels, t.colour8);
        move_into(f.colour.pixels, t.colour);
        move_into(f.depth.pixels, t.depth);
        move_into(f.triangle, t.triangle);
        move_into(f.object, t.object);
        move_into(f.eye_distance.pixels, t.eye_distance);
        move_into(f.normal_eye.pixels, t.normal_eye);
        move_into(f.normal_world.pixels, t.normal_world);
        move_into(f.barycentric.pixels, t.barycentric);
        move_into(f.coverage.pixels, t.coverage);
        move_into(f.sample_triangle, t.sample_triangle);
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
    check(targets.colour8, pixels * 4, "colour8");
    check(targets.colour, pixels * 16, "colour");
    check(targets.depth, pixels * 4, "depth");
    check(targets.triangle, pixels * 4, "triangle");
    check(targets.object, pixels * 4, "object");
    check(targets.eye_distance, pixels * 4, "eye_distance");
    check(targets.normal_eye, pixels * 16, "normal_eye");
    check(targets.normal_world, pixels * 16, "normal_world");
    check(targets.barycentric, pixels * 16, "barycentric");
    check(targets.coverage, pixels * 4, "coverage");
    check(targets.sample_triangle, pixels * size_t(samples) * 4, "sample_triangle");
}

}  // namespace clshade
