// interop.cpp: the entry points of clshade/interop.hpp, through Renderer::device_rendering().
#include "render/device_rendering.hpp"

namespace clshade {
namespace {

detail::DeviceRendering& device_rendering(Renderer& r, const char* call) {
    detail::DeviceRendering* d = r.device_rendering();
    if (!d) throw InputError(std::string(call) + ": " + r.device_name() + " has no OpenCL device");
    return *d;
}

}  // namespace

DeviceRender render_to_device(Renderer& renderer, const std::vector<View>& views,
                              const std::vector<DeviceTargets>& targets, const std::vector<cl_event>& wait_for) {
    return device_rendering(renderer, "render_to_device").render_chained(views, &targets, wait_for);
}

DeviceRender render_async(Renderer& renderer, const std::vector<View>& views, const std::vector<cl_event>& wait_for) {
    return device_rendering(renderer, "render_async").render_chained(views, nullptr, wait_for);
}

void set_device_geometry(Renderer& renderer, size_t object, const DeviceGeometry& geometry) {
    device_rendering(renderer, "set_device_geometry").set_device_geometry(object, geometry);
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

}  // namespace clshade
