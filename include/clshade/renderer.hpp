// renderer.hpp: rendering a scene. A Renderer owns (or borrows) an OpenCL device and
// queue, or is the plain C++ reference; upload() sends the scene's geometry, materials
// and lights once, render() draws it from a camera and returns host images.
#pragma once

#include <cstdint>
#include <exception>
#include <future>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "clshade/image.hpp"
#include "clshade/outputs.hpp"
#include "clshade/scene.hpp"

namespace clshade {

// One OpenCL device, as `clshade devices` lists it.
struct DeviceInfo {
    int platform = 0, device = 0;  // the indices that "P:D" takes
    std::string platform_name, name, type, version, opencl_c_version, driver;
    unsigned compute_units = 0;
    uint64_t global_memory = 0, local_memory = 0;
    size_t max_work_group_size = 0;
    bool int64_atomics = false;
};

// Every device of every platform. Throws DeviceError when OpenCL itself fails.
std::vector<DeviceInfo> list_devices();

// The kind of device the kernels are built for (prefetching and register shuffles in
// the kernels, the default lanes and work-group sizes): `automatic` takes `cpu` on a CPU
// device and `gpu` on any other. Naming one builds it for any device, e.g. `gpu` to test
// a GPU's kernels on PoCL's CPU device. Results do not depend on it.
enum class KernelTarget { automatic, cpu, gpu };

struct RenderOptions {
    KernelTarget target = KernelTarget::automatic;
    // Work-group size of the per-vertex, per-triangle and per-pixel kernels; 0 = 64
    // (the per-vertex and per-triangle ones for the cpu target: 16), clamped to what
    // the device and kernel allow. Results do not depend on it.
    size_t local_size = 0;
    // Items (vertices, triangles, pixels) per work-item (1, 4, 8 or 16); 0 = 16 for the
    // cpu target, 1 for the gpu one. Results do not depend on it.
    int lanes = 0;
    Outputs outputs;
    // Device memory for the scene's textures (their mip chains, 4 bytes a texel at 8 bits,
    // 16 as float), in bytes; 0 = the
    // largest buffer the device allows. Textures that do not fit are downscaled (the
    // largest first, a level at a time), each with an upload warning.
    uint64_t texture_memory = 0;
};

// What one render did.
struct RenderStats {
    std::string device;
    uint64_t triangles_in = 0;
    uint64_t culled_nonfinite = 0, culled_degenerate = 0, culled_facing = 0;
    uint64_t clipped_out = 0;    // wholly outside the view volume
    uint64_t clipped_split = 0;  // cut by the near/far plane or the guard band (and drawn)
    uint64_t drawn = 0;          // triangles_in = drawn + culled_* + clipped_out
    uint64_t setup_triangles = 0;
    uint64_t fragments = 0;       // covered pixel centres tested for depth (the OpenCL renderer
                                  // skips triangles wholly behind a tile first; the reference not;
                                  // which it skips depends on the order of a tile's list: piece
                                  // order, where the pieces of clipped triangles are placed by an
                                  // atomic, so with clipping this count may differ between runs:
                                  // the image and every other counter do not)
    uint64_t pixels_covered = 0;  // pixels with a triangle after the depth test
    uint64_t tile_pairs = 0;      // (16 x 16 tile, setup triangle) pairs binned (0 on the reference)
    std::vector<std::pair<std::string, double>> stage_ms;  // device time per stage
    // stage_ms was measured: false on a caller's queue without CL_QUEUE_PROFILING_ENABLE
    // (then stage_ms is empty, not zero).
    bool stage_times = false;
};

// One render's outputs (CLSHADE_OUTPUTS, clshade/outputs.hpp: each empty when not made)
// and counters.
struct Frame {
#define CLSHADE_OUTPUT_IMAGE(name, on, frame_t, ...) frame_t name;
    CLSHADE_OUTPUTS(CLSHADE_OUTPUT_IMAGE)
#undef CLSHADE_OUTPUT_IMAGE
    RenderStats stats;
};

// One view of a batch: a camera, and optionally a transform per object (the same
// meshes in other poses, e.g. per-frame animation); empty = the scene's transforms.
struct View {
    Camera camera;
    std::vector<glm::mat4> world_from_object;
};

// Thread safety: a Renderer is used by one thread at a time. Distinct renderers may
// render concurrently on distinct threads (each owns its queue; renderers opened on the
// caller's context must be given distinct queues). Scenes and meshes are never changed
// by rendering: one Scene (and its shared meshes) may be uploaded to several renderers.

namespace detail {
class DeviceRendering;
}

class Renderer {
  public:
    virtual ~Renderer() = default;
    // A short description of the device ("reference" for the C++ renderer).
    virtual std::string device_name() const = 0;
    // The outputs it makes (RenderOptions::outputs).
    virtual Outputs outputs() const = 0;
    // Validate the scene and upload it; replaces any previous scene. Uploading a scene
    // whose objects have the same meshes (the same shared_ptrs, in the same order) as
    // the previous one sends only its materials (and its textures, if they changed):
    // change lights, materials, transforms or the camera that way without sending the
    // geometry again. An OpenCL renderer builds (or loads) its program here, the first
    // time a scene needs it: one variant for scenes with textures or the alpha test, one
    // for scenes with neither (smaller: it compiles faster). A program that does not
    // build throws KernelBuildError here.
    virtual void upload(const Scene& scene) = 0;
    // What the last upload found but did not refuse: textures downscaled to fit the
    // device (RenderOptions::texture_memory), one line each naming the texture.
    virtual std::vector<std::string> upload_warnings() const { return {}; }
    // Render the uploaded scene from its own camera, or from `camera`.
    virtual Frame render() = 0;
    virtual Frame render(const Camera& camera) = 0;
    // Render many views of the uploaded scene in order. The OpenCL renderer queues them
    // back to back with one wait at the end (a view whose bins outgrow the buffers is
    // drawn again), two views in flight where their buffers fit the device twice (each
    // other view on a second queue of the renderer's own, with buffers of its own); the
    // frames equal one-at-a-time renders. Throws InputError for a
    // transform list of the wrong length or with non-finite values.
    virtual std::vector<Frame> render_batch(const std::vector<View>& views) = 0;
    // The same, asynchronously: the OpenCL renderer enqueues the whole batch and returns
    // at once; the device renders while the caller goes on (and may enqueue the next
    // batch: the queue is in order), and get() waits for the frames, redrawing any view
    // that outgrew the buffers. The renderer owns outstanding batches: a future may be
    // dropped without get() or outlive the renderer, and upload() and the destructor
    // finish outstanding batches first (their frames are those of the scene they were
    // enqueued with). (The reference renders at once and returns a ready future.)
    virtual std::future<std::vector<Frame>> render_async(const std::vector<View>& views) {
        std::promise<std::vector<Frame>> done;
        try {
            done.set_value(render_batch(views));
        } catch (...) {
            done.set_exception(std::current_exception());
        }
        return done.get_future();
    }
    // render_batch with the outputs put into the caller's memory (targets[i] for view i);
    // the returned frames hold the outputs that have no target, and the counters (an
    // output with a target keeps its size in the frame, and no pixels). The OpenCL
    // renderer reads each output straight into its target, and on a device that shares
    // the host's memory (PoCL's CPU device) its kernels write the 8-bit colour there
    // themselves: a target kept from frame to frame costs no allocation and no copy (the
    // fastest way to draw many frames to the host). No other thread may touch the
    // memory until the call returns; any alignment will do.
    std::vector<Frame> render_into(const std::vector<View>& views, const std::vector<HostTargets>& targets);
    // Outputs that stay on the device, and renders chained to the caller's OpenCL work
    // by events: clshade/interop.hpp (render_to_device, render_async with a wait list).

    // Not for callers: how the functions of clshade/interop.hpp, render_into and warmup()
    // reach an OpenCL renderer (null: the reference renderer).
    virtual detail::DeviceRendering* device_rendering() { return nullptr; }
};

// Open a renderer: "cpu" (first OpenCL CPU device), "gpu" (first GPU), "P:D" (platform
// and device index), "reference" (the C++ reference, no OpenCL), or "" for the default
// (CLSHADE_DEVICE if set, else a GPU if there is one, else the CPU device).
// Throws InputError for a malformed spec, DeviceError when no such device exists.
std::unique_ptr<Renderer> open_renderer(const std::string& device = "", const RenderOptions& options = {});
// The C++ reference renderer (what "reference" opens).
std::unique_ptr<Renderer> open_reference_renderer(const Outputs& outputs = {});
// Renderers on the caller's own OpenCL context and queue: clshade/interop.hpp.

// Compiled programs are kept between processes (docs/library.md, "Start-up"): in
// $CLSHADE_CACHE_DIR, else $XDG_CACHE_HOME/clshade, else ~/.cache/clshade (set
// CLSHADE_CACHE_DIR empty to turn it off). warmup() fills that cache for a device: it
// builds the two programs for `options` (lanes; one for scenes with textures or the
// alpha test, one for scenes with neither) or loads them, runs every kernel of each
// once on a small built-in scene (every shading mode, 1 and 4 samples, every output,
// device geometry; textured and alpha-tested for the first), then stores both compiled
// programs. Throws like open_renderer, and InputError for "reference".
struct WarmupResult {
    std::string device;     // the device's description
    std::string cache_dir;  // where the programs went ("" when the cache is off)
    bool stored = false;    // both programs' binaries were written
    std::string cache_off;  // why the cache is off ("" when it is on)
};
WarmupResult warmup(const std::string& device = "", const RenderOptions& options = {});

}  // namespace clshade
