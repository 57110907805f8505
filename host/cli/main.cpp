// main.cpp: the clshade command line, a thin client of include/clshade. The only
// place that prints errors and chooses exit codes: 0 success, 2 bad usage or bad
// input, 3 an OpenCL or device failure, 1 anything else.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <regex>
#include <sstream>

#include <unistd.h>
#include <vector>
#include <filesystem>
#include <optional>
#include <iostream>

#include <CLI/CLI.hpp>

#include "clshade/clshade.hpp"

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitDevice = 3;

void print_stats(const clshade::RenderStats& s) {
    std::printf("device: %s\n", s.device.c_str());
    if (!s.stage_times) std::printf("stage times: not measured (a queue without profiling)\n");
    for (const auto& [stage, ms] : s.stage_ms) std::printf("stage %-8s %10.3f ms\n", stage.c_str(), ms);
    std::printf("triangles in:        %llu\n", (unsigned long long)s.triangles_in);
    std::printf("  drawn:             %llu (%llu cut by clipping; %llu pieces after clipping)\n",
                (unsigned long long)s.drawn, (unsigned long long)s.clipped_split,
                (unsigned long long)s.setup_triangles);
    std::printf("  clipped away:      %llu\n", (unsigned long long)s.clipped_out);
    std::printf("  culled (facing):   %llu\n", (unsigned long long)s.culled_facing);
    std::printf("  culled (degenerate or no pixel centre): %llu\n", (unsigned long long)s.culled_degenerate);
    std::printf("  culled (NaN/Inf):  %llu\n", (unsigned long long)s.culled_nonfinite);
    std::printf("fragments:           %llu\n", (unsigned long long)s.fragments);
    std::printf("pixels covered:      %llu\n", (unsigned long long)s.pixels_covered);
    if (s.tile_pairs) std::printf("tile pairs:          %llu\n", (unsigned long long)s.tile_pairs);
}

// A warning on stderr; with --strict, an error (bad input, exit 2).
void warn(bool strict, const std::string& what) {
    if (strict) throw clshade::InputError(what + " (--strict makes warnings errors)");
    std::fprintf(stderr, "clshade: warning: %s\n", what.c_str());
}

int cmd_warmup(const std::string& device) {
    const clshade::WarmupResult w = clshade::warmup(device);
    if (w.cache_dir.empty()) {
        std::fprintf(stderr, "clshade: warning: the program cache is off (%s)\n", w.cache_off.c_str());
        return 0;
    }
    if (!w.stored) throw clshade::Error("warmup: could not write the program cache in " + w.cache_dir);
    std::printf("%s: kernels compiled and kept in %s\n", w.device.c_str(), w.cache_dir.c_str());
    return 0;
}

int cmd_devices() {
    auto devices = clshade::list_devices();
    if (devices.empty()) {
        std::printf(
            "no OpenCL devices (install an OpenCL driver, e.g. pocl-opencl-icd); --device reference still works\n");
        return 0;
    }
    for (const auto& d : devices) {
        std::printf("%d:%d  %s [%s]\n", d.platform, d.device, d.name.c_str(), d.type.c_str());
        std::printf("     platform: %s; %s; %s; driver %s\n", d.platform_name.c_str(), d.version.c_str(),
                    d.opencl_c_version.c_str(), d.driver.c_str());
        std::printf(
            "     compute units: %u; global memory: %llu MiB; local memory: %llu KiB; max work-group: %zu; "
            "64-bit atomics: %s\n",
            d.compute_units, (unsigned long long)(d.global_memory >> 20), (unsigned long long)(d.local_memory >> 10),
            d.max_work_group_size, d.int64_atomics ? "yes" : "no");
    }
    return 0;
}

struct RenderArgs {
    std::string scene, output, depth, coverage, device, shading, up, normals, asset_root;
    std::optional<float> azimuth, elevation, fovy;
    std::optional<std::vector<float>> eye, target;
    int width = 0, height = 0, samples = 0, frames = 0, orbit = 0;
    bool stats = false, strict = false;
};

struct BatchArgs {
    std::string jobs, outdir, device, shard;
    bool force = false, strict = false;
    int views = 8;
};

// "cpu", "0:1,0:2", "all" -> one device spec per renderer.
std::vector<std::string> device_list(const std::string& spec) {
    std::vector<std::string> out;
    if (spec == "all") {
        for (const auto& d : clshade::list_devices())
            out.push_back(std::to_string(d.platform) + ":" + std::to_string(d.device));
        if (out.empty()) throw clshade::DeviceError("--device all: no OpenCL devices");
        return out;
    }
    std::stringstream ss(spec);
    std::string item;
    while (std::getline(ss, item, ',')) out.push_back(item);
    if (out.empty()) out.push_back("");
    return out;
}

// Progress: a bar redrawn in place on a terminal, a plain line now and then otherwise.
void show_progress(const clshade::BatchProgress& p) {
    static double last = -1.0;
    bool tty = isatty(fileno(stderr));
    double rate = p.seconds > 0 ? p.done / p.seconds : 0.0;
    double eta = rate > 0 ? (p.todo - p.done) / rate : 0.0;
    if (tty) {
        int width = 30, filled = p.todo ? int(width * p.done / p.todo) : width;
        std::fprintf(stderr, "\r[%s%s] %zu/%zu frames, %.1f frames/s, ETA %.0f s ", std::string(filled, '#').c_str(),
                     std::string(width - filled, '-').c_str(), p.done, p.todo, rate, eta);
        if (p.done == p.todo) std::fprintf(stderr, "\n");
    } else if (p.done == p.todo || p.seconds - last >= 2.0) {
        std::fprintf(stderr, "batch: %zu/%zu frames, %.1f frames/s, ETA %.0f s\n", p.done, p.todo, rate, eta);
        last = p.seconds;
    }
}

int run_plan(const clshade::BatchPlan& plan, const std::string& device, bool force, const std::string& shard, int views,
             bool strict) {
    clshade::BatchOptions o;
    o.strict = strict;
    o.devices = device_list(device);
    o.force = force;
    o.views_per_call = size_t(views);
    if (!shard.empty()) {
        // At most 9 digits each: every such number fits, and a longer one is no shard.
        std::smatch m;
        if (!std::regex_match(shard, m, std::regex(R"((\d{1,9})/(\d{1,9}))")) || std::stoul(m[2]) == 0 ||
            std::stoul(m[1]) >= std::stoul(m[2])) {
            throw clshade::InputError("--shard \"" + shard + "\": expected K/N with 0 <= K < N <= 999999999");
        }
        o.shard = std::stoul(m[1]);
        o.shards = std::stoul(m[2]);
    }
    o.progress = show_progress;
    clshade::BatchSummary s = clshade::run_batch(plan, o);
    for (const std::string& w : s.warnings) warn(false, w);  // (strict batches stopped at the first)
    double per_frame = s.rendered ? 1000.0 * s.seconds / s.rendered : 0.0;
    std::printf(
        "batch: %zu frames in all, %zu in this shard, %zu already there (skipped), %zu rendered in %.2f s "
        "(%.1f ms per frame, %.2f Mtriangles/s, %.2f Mpixels/s)\n",
        s.total, s.in_shard, s.skipped, s.rendered, s.seconds, per_frame,
        s.seconds > 0 ? s.triangles / s.seconds * 1e-6 : 0.0, s.seconds > 0 ? s.pixels / s.seconds * 1e-6 : 0.0);
    if (!s.blank_frames.empty()) {
        std::string list;
        for (size_t i = 0; i < s.blank_frames.size() && i < 10; ++i)
            list += (i ? ", " : "") + std::to_string(s.blank_frames[i]);
        if (s.blank_frames.size() > 10) list += ", ...";
        std::fprintf(stderr,
                     "clshade: warning: %zu frame(s) cover no pixel (every triangle culled, clipped or off "
                     "screen): %s\n",
                     s.blank_frames.size(), list.c_str());
    }
    return 0;
}

int cmd_batch(const BatchArgs& a) {
    clshade::BatchPlan plan = clshade::load_batch(a.jobs, a.outdir);
    for (const clshade::BatchJob& j : plan.jobs)
        for (const std::string& w : j.scene.warnings) warn(a.strict, w);
    return run_plan(plan, a.device, a.force, a.shard, a.views, a.strict);
}

glm::vec3 point(const std::vector<float>& v, const char* what) {
    if (v.size() != 3) throw clshade::InputError(std::string(what) + ": expected X,Y,Z");
    return glm::vec3(v[0], v[1], v[2]);
}

// The scene file, or a model file with the default scene; then the framing options.
clshade::Scene load_input(const RenderArgs& a) {
    const bool model = !clshade::is_scene_file(a.scene);
    if (!model && (!a.up.empty() || !a.normals.empty())) {
        throw clshade::InputError(
            "--up and --normals are for model files; a scene file gives \"up\" and \"normals\" "
            "per object");
    }
    clshade::MeshOptions mesh;
    if (!a.up.empty()) mesh.up = clshade::parse_up_axis(a.up);
    if (!a.normals.empty()) mesh.normals = clshade::parse_normals(a.normals);
    mesh.asset_root = a.asset_root;
    clshade::Scene scene = model ? clshade::model_scene(a.scene, mesh) : clshade::load_scene(a.scene, a.asset_root);
    if (a.width) scene.image.width = a.width;
    if (a.height) scene.image.height = a.height;
    if (a.samples) scene.image.samples = a.samples;
    if (model || a.azimuth || a.elevation || a.fovy || a.eye || a.target) {
        clshade::Framing f;
        f.azimuth = a.azimuth.value_or(f.azimuth);
        f.elevation = a.elevation.value_or(f.elevation);
        f.fovy = a.fovy.value_or(model ? f.fovy : scene.camera.fovy);
        if (a.eye) f.eye = point(*a.eye, "--eye");
        if (a.target) f.target = point(*a.target, "--target");
        scene.camera = clshade::frame_camera(scene, f);
    }
    return scene;
}

int cmd_render(const RenderArgs& a) {
    // Check the output names before any work, so a typo costs nothing.
    clshade::check_image_path(a.output, "-o");
    if (a.orbit > 0 && (a.frames > 0 || a.stats))
        throw clshade::InputError("--orbit does not go with --frames or --stats");
    if (!a.depth.empty()) clshade::check_image_path(a.depth, "--depth", true);
    if (!a.coverage.empty()) clshade::check_image_path(a.coverage, "--coverage", true);
    if (a.orbit > 0 && !a.coverage.empty()) throw clshade::InputError("--orbit does not go with --coverage");
    clshade::Scene scene = load_input(a);
    for (const std::string& w : scene.warnings) warn(a.strict, w);
    if (!a.shading.empty()) {
        // --shading wins over the scene's and every object's own choice.
        scene.shading = clshade::parse_shading(a.shading);
        for (clshade::Object& o : scene.objects) o.shading.reset();
    }
    // --orbit N: N frames around the target, -o (and --depth) being frame-number patterns.
    if (a.orbit > 0) {
        clshade::validate_scene(scene);
        return run_plan(clshade::orbit_batch(a.scene, scene, size_t(a.orbit), a.output, a.depth), a.device, true, "", 8,
                        a.strict);
    }

    // Read back only what will be written: 8-bit colour for 8-bit files.
    clshade::RenderOptions options;
    bool float_colour = clshade::is_float_image_path(a.output);
    options.outputs.colour = float_colour;
    options.outputs.colour8 = !float_colour;
    options.outputs.depth = !a.depth.empty();
    options.outputs.coverage = !a.coverage.empty();
    options.outputs.triangle = false;
    auto renderer = clshade::open_renderer(a.device, options);
    renderer->upload(scene);
    for (const std::string& w : renderer->upload_warnings()) warn(a.strict, w);
    clshade::Frame frame = renderer->render();
    if (a.frames > 0) {
        // The first render above was the warm-up; time N more with everything uploaded.
        std::vector<double> ms;
        for (int i = 0; i < a.frames; ++i) {
            auto t0 = std::chrono::steady_clock::now();
            frame = renderer->render();
            ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        }
        std::vector<double> sorted = ms;
        std::sort(sorted.begin(), sorted.end());
        size_t n = sorted.size();
        double median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
        std::printf("ms_per_frame=%.3f min_ms=%.3f max_ms=%.3f frames=%d\n", median, sorted.front(), sorted.back(),
                    a.frames);
    }
    if (frame.stats.pixels_covered == 0) {
        warn(a.strict, a.scene + ": the render covers no pixel (every triangle is culled, clipped or off screen)");
    }
    // Every output or none.
    std::vector<clshade::EncodedImage> files;
    files.push_back(float_colour ? clshade::encode_image(a.output, frame.colour)
                                 : clshade::encode_image(a.output, frame.colour8));
    if (!a.depth.empty()) files.push_back(clshade::encode_image(a.depth, frame.depth));
    if (!a.coverage.empty()) files.push_back(clshade::encode_image(a.coverage, frame.coverage));
    clshade::write_images(files);
    if (a.stats) print_stats(frame.stats);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"clshade: OpenGL-style Blinn-Phong shading on OpenCL devices"};
    app.set_version_flag("--version", std::string("clshade ") + clshade::version());
    app.require_subcommand(1);
    RenderArgs ra;
    CLI::App* render = app.add_subcommand("render", "render a scene file to an image");
    render
        ->add_option("scene", ra.scene,
                     "scene file (.json, see docs/scene-format.md) or a model file (.glb, .gltf, "
                     ".obj, .fbx, .dae, .ply, .stl, ...: rendered with the default scene)")
        ->required();
    render->add_option("-o,--output", ra.output, "output image: .png .jpg .tif (8-bit) or .exr (float)")->required();
    render->add_option("--depth", ra.depth, "also write window depth as a one-channel float .exr");
    render->add_option("--coverage", ra.coverage,
                       "also write coverage (per pixel the fraction of samples a triangle owns: a matte) as a "
                       "one-channel float .exr");
    render->add_option("--device", ra.device,
                       "cpu, gpu, P:D (see `clshade devices`) or reference; default: "
                       "$CLSHADE_DEVICE, else a GPU, else the CPU device");
    render->add_option("--shading", ra.shading, "override the shading of the scene and of every object")
        ->check(CLI::IsMember({"flat", "gouraud", "phong"}));
    render->add_option("--width", ra.width, "override image.width")->check(CLI::Range(1, clshade::kMaxImageSize));
    render->add_option("--height", ra.height, "override image.height")->check(CLI::Range(1, clshade::kMaxImageSize));
    render->add_option("--samples", ra.samples, "override image.samples: samples per pixel, 1, 2, 4, 8 or 16")
        ->check(CLI::IsMember({1, 2, 4, 8, 16}));
    render
        ->add_option("--frames", ra.frames,
                     "after the first (warm-up) frame, time N more and print "
                     "ms_per_frame=<median> min_ms= max_ms= frames=")
        ->check(CLI::Range(1, 1000000));
    render
        ->add_option("--orbit", ra.orbit,
                     "render N frames turning the camera once around its target; -o and "
                     "--depth are then patterns such as frames/%04d.png")
        ->check(CLI::Range(1, 10000000));
    render
        ->add_option("--up", ra.up, "model files: the file's up axis, turned to +Y (default: the file's own, else +y)")
        ->check(CLI::IsMember({"+x", "-x", "+y", "-y", "+z", "-z"}));
    render->add_option("--normals", ra.normals, "model files: auto (the file's, else smooth), file, smooth or flat")
        ->check(CLI::IsMember({"auto", "file", "smooth", "flat"}));
    render->add_option("--asset-root", ra.asset_root,
                       "a folder holding the model(s) inside which they may read their files (default: each "
                       "model's own folder; over a scene file's \"asset_root\")");
    render->add_option("--azimuth", ra.azimuth,
                       "frame the camera from this azimuth, degrees about +Y from +Z towards "
                       "+X (default 35)");
    render->add_option("--elevation", ra.elevation, "frame the camera from this elevation, degrees (default 25)");
    render->add_option("--fovy", ra.fovy, "the framed camera's vertical field of view, degrees (default 45)");
    render->add_option("--eye", ra.eye, "the framed camera's eye, X,Y,Z")->delimiter(',')->expected(3);
    render->add_option("--target", ra.target, "the framed camera's target, X,Y,Z (default: the box's centre)")
        ->delimiter(',')
        ->expected(3);
    render->add_flag("--stats", ra.stats, "print per-stage device times and triangle/fragment counts");
    render->add_flag("--strict", ra.strict,
                     "treat every warning (culled triangles, a render that covers no pixel) "
                     "as an error");
    CLI::App* devices = app.add_subcommand("devices", "list OpenCL platforms and devices");
    BatchArgs ba;
    CLI::App* batch = app.add_subcommand("batch", "render the frames of a jobs file (docs/batch-format.md)");
    batch->add_option("jobs", ba.jobs, "jobs file (JSON)")->required();
    batch->add_option("-o,--output", ba.outdir, "folder the output patterns are relative to")->required();
    batch->add_option("--device", ba.device,
                      "cpu, gpu, P:D, a comma-separated list of them, or all (frames are "
                      "split among the devices)");
    batch->add_flag("--force", ba.force,
                    "render frames whose outputs exist too (default: skip them, so an "
                    "interrupted batch resumes)");
    batch->add_option("--shard", ba.shard, "K/N: render only the frames with index % N == K (0 <= K < N)");
    batch->add_flag("--strict", ba.strict,
                    "treat every warning (culled triangles, a frame that covers no pixel) as "
                    "an error");
    batch->add_option("--views", ba.views, "views per render call (default 8)")->check(CLI::Range(1, 4096));

    std::string warm_device;
    CLI::App* warm = app.add_subcommand("warmup",
                                        "compile the kernels for a device and keep them in the program cache "
                                        "($CLSHADE_CACHE_DIR, else ~/.cache/clshade), so that later processes start "
                                        "without compiling");
    warm->add_option("--device", warm_device, "cpu, gpu or P:D; default: as for render");

    const std::string command = argc > 1 ? argv[1] : "";
    if (argc > 1 && argv[1][0] != '-' && command != "render" && command != "devices" && command != "batch" &&
        command != "warmup") {
        std::fprintf(stderr,
                     "clshade: error: unknown command \"%s\"; use render, batch, devices or warmup (see --help)\n",
                     argv[1]);
        return kExitBadInput;
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return kExitBadInput;
    }
    try {
        if (devices->parsed()) return cmd_devices();
        if (warm->parsed()) return cmd_warmup(warm_device);
        if (batch->parsed()) return cmd_batch(ba);
        return cmd_render(ra);
    } catch (const clshade::InputError& e) {
        std::fprintf(stderr, "clshade: error: %s\n", e.what());
        return kExitBadInput;
    } catch (const clshade::DeviceError& e) {
        std::fprintf(stderr, "clshade: OpenCL error: %s\n", e.what());
        return kExitDevice;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "clshade: error: %s\n", e.what());
        return 1;
    }
}
