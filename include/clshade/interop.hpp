// interop.hpp: clshade with the caller's own OpenCL objects, for callers who bring their
// own context and queue, keep results on the device, or chain their own kernels before
// and after a render by events. The only public header that includes <CL/cl.h>;
// clshade.hpp does not include it. docs/library.md has the whole contract.
#pragma once

// Only the types of <CL/cl.h> are used here, which are the same in every version: the
// version is the caller's. Unset, it is the headers' own default (3.0, as <CL/cl.h> and
// <CL/opencl.hpp> with its defaults take it), so that <CL/opencl.hpp> included before or
// after this header finds what it expects; define CL_TARGET_OPENCL_VERSION (120, say)
// before including either to write to an older API without deprecation warnings.
#ifndef CL_TARGET_OPENCL_VERSION
#define CL_TARGET_OPENCL_VERSION 300
#endif
#include <CL/cl.h>

#include <future>
#include <memory>
#include <vector>

#include "clshade/renderer.hpp"

namespace clshade {

// Buffers on the renderer's context that render_to_device() fills, so that results stay
// on the device; null: not wanted. Per pixel (row 0 at the top, as the Frame), each
// holds an element of the output's device type in CLSHADE_OUTPUTS (clshade/outputs.hpp):
// 16 bytes for cls_float4 (float RGBA, or x, y, z, 0 for the three-channel outputs:
// OpenCL C's float3 and float4 arrays both have this layout), 4 for the others, and
// sample_triangle one per sample (pixel * samples + s).
// A buffer smaller than its output is an InputError naming it. The fill is a copy on the
// device; on devices that share host memory (PoCL), targets made with
// CL_MEM_USE_HOST_PTR are the caller's own memory, and mapping them is free.
struct DeviceTargets {
#define CLSHADE_OUTPUT_BUFFER(name, ...) cl_mem name = nullptr;
    CLSHADE_OUTPUTS(CLSHADE_OUTPUT_BUFFER)
#undef CLSHADE_OUTPUT_BUFFER
};

// A render enqueued by render_to_device() or the event form of render_async().
struct DeviceRender {
    // Completes when every view is done: its targets filled (or, for render_async, its
    // frames in host memory), after any view that outgrew the renderer's buffers was
    // drawn again. A failed render completes it with a negative status, so that work
    // waiting for it fails rather than reading a half-drawn image. Owned by this object
    // (released by its destructor): clRetainEvent it to keep it longer.
    cl_event done = nullptr;
    // The frames, once `done` completed: the counters and stage times, and for
    // render_async the host outputs. get() throws what failed.
    std::future<std::vector<Frame>> frames;

    DeviceRender() = default;
    DeviceRender(DeviceRender&& other) noexcept;
    DeviceRender& operator=(DeviceRender&& other) noexcept;
    DeviceRender(const DeviceRender&) = delete;
    DeviceRender& operator=(const DeviceRender&) = delete;
    ~DeviceRender();
};

// Render views[i] into targets[i] on the device and return at once: the views start
// when every event of `wait_for` has completed (the caller's kernel that wrote the data
// they show, say), and `done` completes when they are finished, so the caller can chain
// work on the device with no host wait. The renderer's own later work waits for `done`
// too. Throws InputError (the reference renderer, a target too small, the counts
// differing), DeviceError.
DeviceRender render_to_device(Renderer& renderer, const std::vector<View>& views,
                              const std::vector<DeviceTargets>& targets, const std::vector<cl_event>& wait_for = {});

// Renderer::render_async() that starts after `wait_for` and gives back the event that
// completes the views (the frames read back into host memory).
DeviceRender render_async(Renderer& renderer, const std::vector<View>& views, const std::vector<cl_event>& wait_for);

// One object's mesh read from the caller's device buffers, so that a simulation that
// deforms a mesh on the device renders each step with no host copy. Before every view,
// vertex i of the object's mesh (its index in Mesh::positions) takes positions[i].xyz
// and, if normals is not null, normals[i].xyz (unit length; else the uploaded normals
// stay); w is ignored. Both are float4 arrays (16 bytes per vertex, OpenCL C's float4
// and float3 layout) of at least the mesh's vertex count, on the renderer's context.
// The triangles, colours, texture coordinates and materials stay the uploaded ones.
// The buffers are read on the device when a view starts (after its wait_for events) and
// again if the view is drawn again, so they must hold the positions until its `done`.
struct DeviceGeometry {
    cl_mem positions = nullptr, normals = nullptr;
};

// Take scene object `object`'s geometry from `geometry` from now on (null positions:
// the uploaded geometry again). upload() ends every such binding. Throws InputError
// (nothing uploaded, no such object, a buffer too small or of another context, the
// reference renderer).
void set_device_geometry(Renderer& renderer, size_t object, const DeviceGeometry& geometry);

// Bring your own OpenCL: render on `queue` of `context` and `device`. clshade retains
// them and leaves the queue as it found it (it only enqueues its work; it may wait for
// it). The queue must be in order (InputError otherwise). A view that outgrew the
// renderer's buffers is drawn again on a queue of the renderer's own, on the same
// context and device, and render_batch, render_async and render_into put every other
// view of a batch on a second such queue; the batch as a whole keeps its place on
// `queue` (its views see what the queue did before it, and the queue's next command
// waits for all of them).
std::unique_ptr<Renderer> open_renderer(cl_context context, cl_device_id device, cl_command_queue queue,
                                        const RenderOptions& options = {});

}  // namespace clshade
