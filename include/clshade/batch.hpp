// batch.hpp: many frames from a jobs file (or an orbit around one scene), rendered on
// one or more devices, resumable, and splittable into deterministic shards. The job
// format is docs/batch-format.md.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "clshade/renderer.hpp"
#include "clshade/scene.hpp"

namespace clshade {

struct BatchJob {
    std::string scene_path;
    Scene scene;
    std::vector<Camera> cameras;  // one frame each
    std::string output, depth;    // frame-number patterns ("%04d"); depth may be empty
};

// One frame: its global index (jobs in order, then frames in order), its job, and the
// files it writes.
struct BatchFrame {
    size_t index = 0, job = 0;
    Camera camera;
    std::string output, depth;
};

struct BatchPlan {
    std::vector<BatchJob> jobs;
    std::vector<BatchFrame> frames;
    // The folder every output must stay in (a jobs file's OUTDIR): a frame whose file
    // would land outside it, through a symbolic link, is refused when it is written.
    // Empty: anywhere (the orbit of `clshade render`, whose -o is the user's own path).
    std::string outdir;
};

// A pattern with one printf-style frame number (%d, %4d, %04d; %% is a '%') -> a name.
// Throws InputError for a pattern without exactly one number.
std::string format_frame(const std::string& pattern, size_t frame);
// n cameras turning the scene camera's eye about its target around the up axis by
// `degrees` in all (frame i at degrees * i / n).
std::vector<Camera> orbit_cameras(const Camera& camera, size_t n, double degrees = 360.0);
// Read a jobs file; output patterns are relative to outdir and stay inside it (an
// absolute pattern or one with a ".." is an InputError), scenes are relative to the
// jobs file.
BatchPlan load_batch(const std::string& jobs_path, const std::string& outdir);
// The plan of `clshade render SCENE --orbit N -o PATTERN`.
BatchPlan orbit_batch(const std::string& scene_path, Scene scene, size_t frames, const std::string& output,
                      const std::string& depth = "");

struct BatchProgress {
    size_t done = 0, todo = 0;  // frames rendered so far / to render in this run
    double seconds = 0.0;       // since the run began
};

struct BatchOptions {
    std::vector<std::string> devices{""};                // one renderer (and thread) per entry; "" = default
    bool force = false;                                  // render frames whose outputs exist
    size_t shard = 0, shards = 1;                        // render frames with index % shards == shard
    size_t views_per_call = 8;                           // views per render_batch call
    bool strict = false;                                 // a frame that covers no pixel is an InputError
    std::function<void(const BatchProgress&)> progress;  // called after each written frame
};

struct BatchSummary {
    size_t total = 0, in_shard = 0, skipped = 0, rendered = 0;
    double seconds = 0.0;
    uint64_t triangles = 0, pixels = 0;   // triangles in and pixels written, all rendered frames
    std::vector<size_t> rendered_frames;  // the global indices rendered, in order
    std::vector<size_t> blank_frames;     // those of them that cover no pixel, in order
    std::vector<std::string> warnings;    // the renderers' upload warnings (Renderer::upload_warnings), once each
};

// Render the plan's frames of this shard whose outputs are missing (all with force).
// A frame's outputs are written all or none, each through a flushed temporary and a
// rename, so every file found under a final name is whole; temporaries of writers that
// provably died are removed first (docs/batch-format.md).
BatchSummary run_batch(const BatchPlan& plan, const BatchOptions& options);

}  // namespace clshade
