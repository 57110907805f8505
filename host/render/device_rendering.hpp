// device_rendering.hpp (internal): what the OpenCL renderer offers beyond Renderer, for
// the entry points of clshade/interop.hpp, render_into and warmup(). They reach it
// through Renderer::device_rendering() (null on the reference renderer).
#pragma once

#include <vector>

#include "cl/cl.hpp"
#include "clshade/interop.hpp"

namespace clshade {
namespace detail {

class DeviceRendering {
  public:
    // render_into's batch: the outputs that have a target go straight into it (the frames
    // keep their sizes and no pixels).
    virtual std::vector<Frame> render_batch_into(const std::vector<View>& views,
                                                 const std::vector<HostTargets>& targets) = 0;
    // render_to_device (targets) and the event form of render_async (targets null).
    virtual DeviceRender render_chained(const std::vector<View>& views, const std::vector<DeviceTargets>* targets,
                                        const std::vector<cl_event>& wait_for) = 0;
    virtual void set_device_geometry(size_t object, const DeviceGeometry& geometry) = 0;
    virtual cl_context context() const = 0;
    // warmup(): ProgramVariants::hold_binaries and store_binaries.
    virtual void hold_binaries() = 0;
    virtual bool store_binaries() = 0;

  protected:
    ~DeviceRendering() = default;
};

}  // namespace detail

// A caller's buffer: InputError "<name> belongs to another OpenCL context than the
// renderer's" or "<name> has N bytes; <needs>" unless it is on `context` and holds
// `bytes`; DeviceError if it is not a buffer.
void check_caller_buffer(cl_mem buffer, cl_context context, size_t bytes, const std::string& name,
                         const std::string& needs);
// render_to_device: check_caller_buffer for each target of view `view` (of `pixels`
// pixels at `samples` samples) against its output's size.
void check_device_targets(const DeviceTargets& targets, cl_context context, size_t pixels, int samples, size_t view);

}  // namespace clshade
