// bench_render: clshade on an OpenCL device, the C++ reference and Mesa llvmpipe (OSMesa)
// rendering the same scenes side by side, rounds alternating so that machine noise
// hits all of them. Prints a table and the clshade/llvmpipe ratio per row; writes CSV
// and JSON. Usage: clshade_bench [--quick] [--device SPEC] [--csv F] [--json F] [--only TEXT]
// (--only: rows whose "scene shading" name contains TEXT). clshade makes 8-bit colour
// only, and is timed rendering it into the caller's memory (render_into, one buffer kept
// from frame to frame) as llvmpipe renders into its OSMesa buffer, and through render()
// (a new frame each time).
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include <CL/cl.h>
#include <clshade/clshade.hpp>

#include "bench_scenes.hpp"
#include "bench_util.hpp"
#include "gl_harness.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

using bench::median;

// Peak resident memory since the last reset, in MiB (Linux: VmHWM, reset by clear_refs).
void reset_peak_memory() { std::ofstream("/proc/self/clear_refs") << "5"; }
double peak_memory_mib() {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
    return NAN;
}

struct Row {
    std::string name;
    std::function<clshade::Scene()> make;
    clshade::Shading shading;
    bool llvmpipe = true, reference = true;
};

struct Result {
    std::string name, shading;
    size_t triangles = 0, pixels = 0;
    bool accounted = false;  // triangles in = drawn + culled + clipped away
    double cl_ms = NAN, render_ms = NAN, ref_ms = NAN, gl_ms = NAN, peak_mib = NAN, agree = NAN;
    uint64_t covered = 0;
    std::vector<std::pair<std::string, double>> stages;
};

// Share of pixels whose RGB differs by at most 8/255 between clshade and llvmpipe.
double agreement(const clshade::Image8& colour, const std::vector<unsigned char>& gl) {
    size_t ok = 0, n = size_t(colour.width) * colour.height;
    for (size_t p = 0; p < n; ++p) {
        int worst = 0;
        for (int c = 0; c < 3; ++c)
            worst = std::max(worst, std::abs(int(colour.pixels[p * 4 + c]) - int(gl[p * 4 + c])));
        ok += worst <= 8;
    }
    return double(ok) / double(n);
}

}  // namespace

int main(int argc, char** argv) {
    std::string device = "cpu", csv = "bench/latest.csv", json = "bench/latest.json", only;
    bool quick = false;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        if (a == "--quick")
            quick = true;
        else if (a == "--device" && i + 1 < argc)
            device = argv[++i];
        else if (a == "--csv" && i + 1 < argc)
            csv = argv[++i];
        else if (a == "--json" && i + 1 < argc)
            json = argv[++i];
        else if (a == "--only" && i + 1 < argc)
            only = argv[++i];
        else {
            std::fprintf(stderr,
                         "usage: clshade_bench [--quick] [--device SPEC] [--csv FILE] [--json FILE] [--only TEXT]\n");
            return 2;
        }
    }
    const int frames = quick ? 4 : 10, rounds = quick ? 2 : 5, ref_frames = quick ? 1 : 3;
    const int W = 1920, H = 1080;
    using clshade::Shading;
    std::vector<Row> rows;
    for (Shading s : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
        rows.push_back({"engine 1080p", [&] { return bench::engine_scene(W, H); }, s});
        rows.push_back({"sphere 1M 1080p", [&] { return bench::sphere_scene(W, H, 1000000); }, s});
        rows.push_back({"8 lights 1080p", [&] { return bench::lights_scene(W, H, 8); }, s});
    }
    // Multisampled: the three 1080p scenes at 4 samples (against llvmpipe's own 4x) and 16.
    for (int n : {4, 16}) {
        auto at = [n](clshade::Scene s) {
            s.image.samples = n;
            return s;
        };
        const std::string x = " 1080p " + std::to_string(n) + "x";
        const bool gl = n == 4;
        rows.push_back({"engine" + x, [=] { return at(bench::engine_scene(W, H)); }, Shading::Phong, gl, false});
        rows.push_back(
            {"sphere 1M" + x, [=] { return at(bench::sphere_scene(W, H, 1000000)); }, Shading::Phong, gl, false});
        rows.push_back({"8 lights" + x, [=] { return at(bench::lights_scene(W, H, 8)); }, Shading::Phong, gl, false});
    }
    const std::string models = "/usr/share/assimp/models/";
    for (const char* model : {"glTF/CesiumMilkTruck/CesiumMilkTruck.gltf", "Collada/duck.dae"}) {
        const std::string path = models + model, name = std::filesystem::path(path).stem().string();
        for (Shading s : {Shading::Gouraud, Shading::Phong}) {
            for (bool textured : {true, false}) {
                // llvmpipe's harness does not texture, and the reference at 1080p is slow.
                rows.push_back({name + (textured ? " textured" : " untextured") + " 1080p",
                                [path, textured] { return bench::model_scene(path, 1920, 1080, textured); }, s, false,
                                false});
            }
        }
    }
    // PBR: the engine and the textured milk truck with every material PBR, against
    // their Blinn-Phong phong rows above (llvmpipe's fixed function has no PBR).
    rows.push_back({"engine PBR 1080p", [&] { return bench::pbr_scene(bench::engine_scene(W, H)); }, Shading::Phong,
                    false, false});
    rows.push_back({"engine PBR 1080p 4x",
                    [&] {
                        clshade::Scene s = bench::pbr_scene(bench::engine_scene(W, H));
                        s.image.samples = 4;
                        return s;
                    },
                    Shading::Phong, false, false});
    rows.push_back({"CesiumMilkTruck textured PBR 1080p",
                    [models] {
                        return bench::pbr_scene(
                            bench::model_scene(models + "glTF/CesiumMilkTruck/CesiumMilkTruck.gltf", 1920, 1080, true));
                    },
                    Shading::Phong, false, false});
    if (!quick) {
        rows.push_back(
            {"sphere 10M 1080p", [&] { return bench::sphere_scene(W, H, 10000000); }, Shading::Phong, true, false});
        rows.push_back(
            {"engine 3840x2160", [&] { return bench::engine_scene(3840, 2160); }, Shading::Phong, true, false});
        rows.push_back(
            {"engine 16384x16384", [&] { return bench::engine_scene(16384, 16384); }, Shading::Phong, false, false});
        for (int n : {1, 8, 64, 256})
            rows.push_back({std::to_string(n) + " lights 1080p", [n] { return bench::lights_scene(1920, 1080, n); },
                            Shading::Phong, n <= 8, false});
    }

    if (!only.empty()) {
        std::vector<Row> keep;
        for (const Row& r : rows)
            if ((r.name + " " + clshade::to_string(r.shading)).find(only) != std::string::npos) keep.push_back(r);
        rows = keep;
    }
    clshade::RenderOptions options;
    options.outputs = clshade::Outputs::none();
    options.outputs.colour8 = true;
    auto cl = clshade::open_renderer(device, options);
    auto ref = clshade::open_renderer("reference");
    bench::GlHarness gl;
    std::string gl_name;
    const char* lp_threads = std::getenv("LP_NUM_THREADS");
    const char* pocl_threads = std::getenv("POCL_MAX_PTHREAD_COUNT");
    std::printf("clshade device: %s\nLP_NUM_THREADS=%s POCL_MAX_PTHREAD_COUNT=%s\n", cl->device_name().c_str(),
                lp_threads ? lp_threads : "(unset: all cores)", pocl_threads ? pocl_threads : "(unset: all cores)");

    std::vector<Result> results;
    std::map<std::string, clshade::Scene> cache;
    for (const Row& row : rows) {
        if (!cache.count(row.name)) {
            cache.clear();
            cache[row.name] = row.make();
        }
        clshade::Scene scene = cache[row.name];
        scene.shading = row.shading;
        Result r;
        r.name = row.name;
        r.shading = clshade::to_string(row.shading);
        r.pixels = size_t(scene.image.width) * scene.image.height;
        reset_peak_memory();
        cl->upload(scene);
        clshade::Frame frame = cl->render();  // warm-up
        const clshade::RenderStats& st = frame.stats;
        r.triangles = st.triangles_in;
        r.covered = st.pixels_covered;
        r.accounted = st.triangles_in ==
                      st.drawn + st.culled_nonfinite + st.culled_degenerate + st.culled_facing + st.clipped_out;
        bool use_gl = row.llvmpipe;
        if (use_gl) {
            try {
                gl.upload(scene);
                gl.render(row.shading);  // warm-up (compiles the shaders)
                if (gl_name.empty()) gl_name = gl.renderer();
                r.agree = agreement(frame.colour8, gl.pixels());
            } catch (const std::exception& e) {
                std::fprintf(stderr, "llvmpipe skipped for %s: %s\n", row.name.c_str(), e.what());
                use_gl = false;
            }
        }
        std::vector<double> cl_ms, render_ms, gl_ms, ref_ms;
        std::map<std::string, std::vector<double>> stages;
        std::vector<unsigned char> into(r.pixels * 4);
        clshade::HostTargets target;
        target.colour8 = into.data();
        const std::vector<clshade::View> view = {clshade::View{scene.camera, {}}};
        for (int round = 0; round < rounds; ++round) {
            for (int i = 0; i < frames / rounds; ++i) {
                auto t0 = Clock::now();
                frame = std::move(cl->render_into(view, {target}).front());
                cl_ms.push_back(ms_since(t0));
                for (auto& [stage, ms] : frame.stats.stage_ms) stages[stage].push_back(ms);
            }
            for (int i = 0; i < frames / rounds; ++i) {
                auto t0 = Clock::now();
                frame = cl->render();
                render_ms.push_back(ms_since(t0));
            }
            if (use_gl) {
                for (int i = 0; i < frames / rounds; ++i) {
                    auto t0 = Clock::now();
                    gl.render(row.shading);
                    gl_ms.push_back(ms_since(t0));
                }
            }
        }
        r.peak_mib = peak_memory_mib();
        if (row.reference) {
            ref->upload(scene);
            for (int i = 0; i < ref_frames; ++i) {
                auto t0 = Clock::now();
                ref->render();
                ref_ms.push_back(ms_since(t0));
            }
        }
        r.cl_ms = median(cl_ms);
        r.render_ms = median(render_ms);
        r.gl_ms = median(gl_ms);
        r.ref_ms = median(ref_ms);
        for (auto& [stage, v] : stages) r.stages.emplace_back(stage, median(v));
        std::sort(r.stages.begin(), r.stages.end(), [&](auto& a, auto& b) {
            const char* order[] = {"vertex", "setup", "bin", "raster", "shade"};
            auto idx = [&](const std::string& s) {
                return std::find(std::begin(order), std::end(order), s) - std::begin(order);
            };
            return idx(a.first) < idx(b.first);
        });
        std::printf(
            "%-20s %-8s clshade %8.2f ms  llvmpipe %8.2f ms  ratio %5.2fx  render() %8.2f ms  reference %8.1f ms  | ",
            r.name.c_str(), r.shading.c_str(), r.cl_ms, r.gl_ms, r.gl_ms / r.cl_ms, r.render_ms, r.ref_ms);
        for (auto& [stage, ms] : r.stages) std::printf("%s %.2f ", stage.c_str(), ms);
        std::printf("| %.1f Mtri/s %.1f Mpix/s peak %.0f MiB agree %.3f%s\n", r.triangles / r.cl_ms / 1e3,
                    r.covered / r.cl_ms / 1e3, r.peak_mib, r.agree, r.accounted ? "" : " TRIANGLES NOT ACCOUNTED FOR");
        std::fflush(stdout);
        results.push_back(r);
    }

    // Machine-readable copies.
    std::ofstream c(csv);
    c << "scene,shading,triangles,pixels,covered,clshade_ms,llvmpipe_ms,reference_ms,speedup_vs_llvmpipe,"
         "vertex_ms,setup_ms,bin_ms,raster_ms,shade_ms,mtri_per_s,mpix_per_s,peak_mib,agree_8_255,triangles_"
         "accounted,render_ms\n";
    std::ostringstream j;
    j << "{\n  \"clshade_device\": \"" << cl->device_name() << "\",\n  \"llvmpipe\": \"" << gl_name
      << "\",\n  \"rows\": [\n";
    for (size_t i = 0; i < results.size(); ++i) {
        const Result& r = results[i];
        std::map<std::string, double> st(r.stages.begin(), r.stages.end());
        c << r.name << "," << r.shading << "," << r.triangles << "," << r.pixels << "," << r.covered << "," << r.cl_ms
          << "," << r.gl_ms << "," << r.ref_ms << "," << r.gl_ms / r.cl_ms << "," << st["vertex"] << "," << st["setup"]
          << "," << st["bin"] << "," << st["raster"] << "," << st["shade"] << "," << r.triangles / r.cl_ms / 1e3 << ","
          << r.covered / r.cl_ms / 1e3 << "," << r.peak_mib << "," << r.agree << "," << r.accounted << ","
          << r.render_ms << "\n";
        j << "    {\"scene\": \"" << r.name << "\", \"shading\": \"" << r.shading
          << "\", \"triangles\": " << r.triangles << ", \"pixels\": " << r.pixels << ", \"clshade_ms\": " << r.cl_ms
          << ", \"render_ms\": " << r.render_ms
          << ", \"llvmpipe_ms\": " << (std::isnan(r.gl_ms) ? std::string("null") : std::to_string(r.gl_ms))
          << ", \"reference_ms\": " << (std::isnan(r.ref_ms) ? std::string("null") : std::to_string(r.ref_ms))
          << ", \"stages_ms\": {";
        for (size_t k = 0; k < r.stages.size(); ++k)
            j << (k ? ", " : "") << "\"" << r.stages[k].first << "\": " << r.stages[k].second;
        j << "}, \"peak_mib\": " << r.peak_mib << "}" << (i + 1 < results.size() ? "," : "") << "\n";
    }
    j << "  ]\n}\n";
    std::ofstream(json) << j.str();
    std::printf("llvmpipe: %s\nwrote %s and %s\n", gl_name.c_str(), csv.c_str(), json.c_str());
    return 0;
}
