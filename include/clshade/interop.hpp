// interop.hpp: clshade with the caller's own OpenCL objects, for callers who bring their
// own context and queue or keep results on the device. The only public header that
// includes <CL/cl.h>; clshade.hpp does not include it.
#pragma once

#ifndef CL_TARGET_OPENCL_VERSION
#define CL_TARGET_OPENCL_VERSION 120
#endif
#include <CL/cl.h>

#include <memory>

#include "clshade/renderer.hpp"

namespace clshade {

// Buffers on the renderer's own context (see open_renderer below) that
// Renderer::render_to_device() fills, so that results stay on the device: RGBA8 colour
// (4 bytes per pixel), float RGBA colour (16), window depth (4), triangle ids (4). Null:
// not wanted. The fill is a copy on the device; on devices that share host memory
// (PoCL), targets made with CL_MEM_USE_HOST_PTR are the caller's own memory, and
// mapping them is free.
struct DeviceTargets {
    cl_mem colour8 = nullptr, colour = nullptr, depth = nullptr, triangle = nullptr;
};

// Bring your own OpenCL: render on `queue` of `context` and `device`. clshade retains
// them and leaves the queue as it found it (it only enqueues and finishes its work).
std::unique_ptr<Renderer> open_renderer(cl_context context, cl_device_id device, cl_command_queue queue,
                                        const RenderOptions& options = {});

}  // namespace clshade
