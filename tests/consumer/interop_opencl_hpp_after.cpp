// clshade/interop.hpp, then <CL/opencl.hpp> with its defaults (OpenCL 3.0), in one
// translation unit: interop.hpp must not have read <CL/cl.h> for an older version.
#include <clshade/interop.hpp>
#include <CL/opencl.hpp>

bool interop_compiles_with_opencl_hpp_after() {
    cl::Event done;  // as a caller keeps DeviceRender::done: clRetainEvent'ed by the wrapper
    clshade::DeviceRender render;
    if (render.done != nullptr) done = cl::Event(render.done, true);
    cl::CommandQueue queue;  // open_renderer(cl_context, cl_device_id, cl_command_queue) takes these
    auto open = static_cast<std::unique_ptr<clshade::Renderer> (*)(
        cl_context, cl_device_id, cl_command_queue, const clshade::RenderOptions&)>(&clshade::open_renderer);
    return queue() == nullptr && open != nullptr;
}
