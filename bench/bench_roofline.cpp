// bench_roofline: each pipeline stage against the floor its work implies on this
// machine. First two probes on the OpenCL device measure what it can do at most: memory
// bandwidth (a STREAM triad on float16, bytes read + written) and vector arithmetic
// (independent float16 FMA chains, lane operations per second). Then the 1080p bench
// scenes render with stage times (OpenCL profiling, medians); each stage's bytes moved
// and lane operations come from the frame's counters and the models below (record
// sizes from kernels/shared/types.h, operations counted in the kernel source), its
// floor is max(bytes / bandwidth, operations / operation rate), and the ratio
// achieved / floor says how far the stage is from it. Last, the shading stage split
// into its fixed cost and its cost per light (the 8-light scene with 1 and with 8
// lights). Prints Markdown tables. Usage: clshade_bench_roofline [--device SPEC] [--frames N]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <clshade/clshade.hpp>

#include "bench_scenes.hpp"
#include "bench_util.hpp"
#include "cl/cl.hpp"

namespace {

using bench::median;

// ---- Probes ---------------------------------------------------------------------------

const char* kProbeSource = R"CLC(
__kernel void triad(__global float16* a, __global const float16* b, __global const float16* c, float s) {
    size_t i = get_global_id(0);
    a[i] = b[i] + s * c[i];
}
/* Eight independent chains per work-item, so that FMA latency does not bound it. */
__kernel void fma_chains(__global float16* out, float m, float k, int n) {
    float16 x0 = (float16)(get_global_id(0) * 1e-6f), x1 = x0 + 0.1f, x2 = x0 + 0.2f, x3 = x0 + 0.3f;
    float16 x4 = x0 + 0.4f, x5 = x0 + 0.5f, x6 = x0 + 0.6f, x7 = x0 + 0.7f;
    for (int i = 0; i < n; ++i) {
        x0 = fma(x0, m, k); x1 = fma(x1, m, k); x2 = fma(x2, m, k); x3 = fma(x3, m, k);
        x4 = fma(x4, m, k); x5 = fma(x5, m, k); x6 = fma(x6, m, k); x7 = fma(x7, m, k);
    }
    out[get_global_id(0)] = ((x0 + x1) + (x2 + x3)) + ((x4 + x5) + (x6 + x7));
}
)CLC";

struct Machine {
    double bytes_per_s = 0;  // triad: bytes read and written per second
    double ops_per_s = 0;    // float lane operations (one FMA = one) per second
};

double event_seconds(const cl::Event& e) {
    return (e.getProfilingInfo<CL_PROFILING_COMMAND_END>() - e.getProfilingInfo<CL_PROFILING_COMMAND_START>()) * 1e-9;
}

Machine probe(const cl::Device& device) {
    cl::Context context(device);
    cl::CommandQueue queue(context, device, CL_QUEUE_PROFILING_ENABLE);
    cl::Program program(context, kProbeSource);
    program.build(std::vector<cl::Device>{device}, "-cl-std=CL1.2");
    Machine m;

    // 64 MiB per array: far beyond the caches.
    const size_t n = size_t(1) << 20, bytes = n * 64;
    cl::Buffer a(context, CL_MEM_READ_WRITE, bytes), b(context, CL_MEM_READ_WRITE, bytes),
        c(context, CL_MEM_READ_WRITE, bytes);
    for (cl::Buffer* buf : {&a, &b, &c}) queue.enqueueFillBuffer(*buf, 1.0f, 0, bytes);
    cl::Kernel triad(program, "triad");
    triad.setArg(0, a), triad.setArg(1, b), triad.setArg(2, c), triad.setArg(3, 0.5f);
    std::vector<double> t;
    for (int i = 0; i < 12; ++i) {
        cl::Event e;
        queue.enqueueNDRangeKernel(triad, cl::NullRange, cl::NDRange(n), cl::NDRange(64), nullptr, &e);
        e.wait();
        if (i) t.push_back(event_seconds(e));  // the first one warms up
    }
    m.bytes_per_s = 3.0 * double(bytes) / median(t);

    const size_t items = 64 * 4 * std::max<size_t>(1, device.getInfo<CL_DEVICE_MAX_COMPUTE_UNITS>());
    const int iterations = 20000;
    cl::Buffer out(context, CL_MEM_WRITE_ONLY, items * 64);
    cl::Kernel fma(program, "fma_chains");
    fma.setArg(0, out), fma.setArg(1, 0.999f), fma.setArg(2, 0.001f), fma.setArg(3, iterations);
    t.clear();
    for (int i = 0; i < 8; ++i) {
        cl::Event e;
        queue.enqueueNDRangeKernel(fma, cl::NullRange, cl::NDRange(items), cl::NDRange(64), nullptr, &e);
        e.wait();
        if (i) t.push_back(event_seconds(e));
    }
    m.ops_per_s = double(items) * 8 * 16 * iterations / median(t);
    return m;
}

// ---- Work models ------------------------------------------------------------------------
// Bytes each stage must move and lane operations it must do at least, for one frame.
// Records (kernels/shared/types.h): ClsVertexIn 32, ClsVertexAttr 32, a clip position 16,
// ClsVertexOut 32 and a gouraud vertex's colour 16 (the bench scenes are one-sided),
// ClsTriangleIn 16, ClsSetupTri 48 bytes, and a shading record of 32 (flat), 80 (gouraud)
// or 112 bytes (phong; 64 where lighting needs no eye position; the bench scenes have
// neither textures nor vertex colours). Operations per item were
// counted in the kernels (a pow as exp2(y log2 x): about 22), and are floors: no work
// on lanes that are then thrown away.

struct Counts {
    double vertices = 0, triangles = 0, pieces = 0, pairs = 0, fragments = 0, pixels = 0, covered = 0;
    double visible = 0;  // triangles that own a pixel
    double lights = 0;
    bool position = true;  // lighting needs the eye position (ClsView.shade_position)
    clshade::Shading shading = clshade::Shading::Phong;
};

struct Work {
    double bytes = 0, ops = 0;
};

constexpr double kOpsPerLight = 60;  // cls_light_n per lane: directional light, with the highlight

Work stage_work(const std::string& stage, const Counts& c) {
    const bool gouraud = c.shading == clshade::Shading::Gouraud, phong = c.shading == clshade::Shading::Phong;
    const bool flat = !gouraud && !phong;
    if (stage == "vertex")  // positions and normals through the object's matrices; gouraud lights them
        return {c.vertices * (32 + 32 + 16 + 32 + (gouraud ? 16 : 0)),
                c.vertices * (40 + (gouraud ? kOpsPerLight * c.lights : 0))};
    if (stage == "setup")  // three clip positions in; one piece, its tile range, zmin and an outcome byte out
        return {c.triangles * (16 + 3 * 16 + 48 + 8 + 4 + 1), c.triangles * 130};
    if (stage == "bin")  // tile ranges read by count and scatter, zmins by scatter; an 8-byte list entry
                         // (piece, zmin) and two counter updates per pair
        return {c.pieces * (8 * 2 + 4) + c.pairs * (8 + 8), c.pieces * 20 + c.pairs * 6};
    if (stage == "raster")  // a list entry and (unless rejected by depth: counted anyway) a piece per pair;
                            // coverage and depth per fragment; the id written per pixel (the depth too
                            // only when it is an output)
        return {c.pairs * (48 + 8) + c.pixels * 4, c.pairs * 30 + c.fragments * 12};
    if (stage == "shade") {
        // shade_triangles: per visible triangle its vertices, piece and record; its
        // planes (and flat: its lighting). shade_pixels: an id in and a colour out per
        // pixel, the planes evaluated, lighting per covered pixel (phong), the 8-bit
        // conversion.
        const double planes = flat ? 0 : (gouraud ? 4 : (c.position ? 6 : 3)), record = 16 * (flat ? 2 : 1 + planes);
        Work w{c.visible * (16 + 3 * (16 + (gouraud ? 16 : 32)) + 48 + record) + c.pixels * (4 + 4),
               c.visible * (30 + 9 * planes + (flat ? kOpsPerLight * c.lights : 0)) + c.pixels * 16};
        if (!flat) w.ops += c.covered * (4 + 3 * planes + (phong ? 8 + kOpsPerLight * c.lights : 0));
        return w;
    }
    return {};
}

// ---- Scenes ------------------------------------------------------------------------------

struct Measured {
    Counts counts;
    std::map<std::string, double> stage_ms;  // medians
    double frame_ms = 0;                     // median of the stages' sum
};

Measured measure(clshade::Renderer& timed, clshade::Renderer& counting, const clshade::Scene& scene, int frames) {
    Measured m;
    Counts& c = m.counts;
    for (const clshade::Object& o : scene.objects) c.vertices += double(o.mesh->positions.size());
    c.lights = double(scene.lights.size());
    c.position = scene.light_model.local_viewer;
    for (const clshade::Light& l : scene.lights) c.position |= l.position.w != 0.0f;
    c.shading = scene.shading;
    c.pixels = double(scene.image.width) * scene.image.height;
    counting.upload(scene);
    clshade::Frame f = counting.render();
    c.triangles = double(f.stats.triangles_in);
    c.pieces = double(f.stats.setup_triangles);
    c.pairs = double(f.stats.tile_pairs);
    c.fragments = double(f.stats.fragments);
    c.covered = double(f.stats.pixels_covered);
    std::set<uint32_t> visible(f.triangle.begin(), f.triangle.end());
    visible.erase(0xFFFFFFFFu);
    c.visible = double(visible.size());

    timed.upload(scene);
    timed.render();  // warm-up
    std::map<std::string, std::vector<double>> ms;
    std::vector<double> sums;
    for (int i = 0; i < frames; ++i) {
        clshade::Frame g = timed.render();
        double sum = 0;
        for (const auto& [stage, t] : g.stats.stage_ms) ms[stage].push_back(t), sum += t;
        sums.push_back(sum);
    }
    for (auto& [stage, v] : ms) m.stage_ms[stage] = median(v);
    m.frame_ms = median(sums);
    return m;
}

}  // namespace

int main(int argc, char** argv) {
    std::string device = "cpu";
    int frames = 7;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        if (a == "--device" && i + 1 < argc) {
            device = argv[++i];
        } else if (a == "--frames" && i + 1 < argc) {
            frames = std::max(1, std::atoi(argv[++i]));
        } else {
            std::fprintf(stderr, "usage: clshade_bench_roofline [--device SPEC] [--frames N]\n");
            return 2;
        }
    }
    try {
        const Machine machine = probe(clshade::select_device(device));
        clshade::RenderOptions timed_options;
        timed_options.outputs = clshade::Outputs::none();
        timed_options.outputs.colour8 = true;
        clshade::RenderOptions counting_options = timed_options;
        counting_options.outputs.triangle = true;
        auto timed = clshade::open_renderer(device, timed_options);
        auto counting = clshade::open_renderer(device, counting_options);
        std::printf("device: %s\n\n", timed->device_name().c_str());
        std::printf("| probe | measured |\n|---|---:|\n");
        std::printf("| memory (float16 triad, bytes read + written) | %.1f GB/s |\n", machine.bytes_per_s * 1e-9);
        std::printf("| vector arithmetic (float16 FMA chains) | %.1f G lane-ops/s (%.0f GFLOP/s) |\n\n",
                    machine.ops_per_s * 1e-9, 2 * machine.ops_per_s * 1e-9);

        const int w = 1920, h = 1080;
        struct Named {
            const char* name;
            clshade::Scene scene;
        };
        std::vector<Named> scenes = {{"engine", bench::engine_scene(w, h)},
                                     {"sphere 1M", bench::sphere_scene(w, h, 1000000)},
                                     {"8 lights", bench::lights_scene(w, h, 8)}};
        std::printf(
            "| scene | mode | stage | achieved ms | MB moved | M lane-ops | memory floor ms | "
            "arithmetic floor ms | ratio |\n|---|---|---|---:|---:|---:|---:|---:|---:|\n");
        const char* stages[] = {"vertex", "setup", "bin", "raster", "shade"};
        for (Named& n : scenes) {
            for (clshade::Shading mode : {clshade::Shading::Flat, clshade::Shading::Gouraud, clshade::Shading::Phong}) {
                n.scene.shading = mode;
                Measured m = measure(*timed, *counting, n.scene, frames);
                double floor_sum = 0;
                for (const char* stage : stages) {
                    Work work = stage_work(stage, m.counts);
                    const double mem = work.bytes / machine.bytes_per_s * 1e3, ops = work.ops / machine.ops_per_s * 1e3;
                    floor_sum += std::max(mem, ops);
                    std::printf("| %s | %s | %s | %.2f | %.1f | %.1f | %.2f | %.2f | %.1fx |\n", n.name,
                                clshade::to_string(mode), stage, m.stage_ms[stage], work.bytes * 1e-6, work.ops * 1e-6,
                                mem, ops, m.stage_ms[stage] / std::max(mem, ops));
                }
                std::printf("| %s | %s | **all** | %.2f | | | | %.2f | %.1fx |\n", n.name, clshade::to_string(mode),
                            m.frame_ms, floor_sum, m.frame_ms / floor_sum);
                if (mode != clshade::Shading::Phong) continue;
                // Raster's cost per fragment and per pair, each as if the other cost nothing.
                const double raster_ns = m.stage_ms["raster"] * 1e6;
                std::printf(
                    "| %s | counts | | %.0fk vertices, %.0fk triangles, %.0fk pairs, %.2fM fragments, "
                    "%.2fM covered, %.0fk visible; raster %.1f ns per fragment or %.0f ns per pair "
                    "| | | | | |\n",
                    n.name, m.counts.vertices * 1e-3, m.counts.triangles * 1e-3, m.counts.pairs * 1e-3,
                    m.counts.fragments * 1e-6, m.counts.covered * 1e-6, m.counts.visible * 1e-3,
                    raster_ns / m.counts.fragments, raster_ns / m.counts.pairs);
            }
        }

        // The shading stage: fixed cost and cost per light (phong, the same geometry).
        clshade::Scene one = bench::lights_scene(w, h, 1), eight = bench::lights_scene(w, h, 8);
        one.shading = eight.shading = clshade::Shading::Phong;
        Measured m1 = measure(*timed, *counting, one, frames), m8 = measure(*timed, *counting, eight, frames);
        const double per_light = (m8.stage_ms["shade"] - m1.stage_ms["shade"]) / 7,
                     fixed = m1.stage_ms["shade"] - per_light;
        Counts none = m1.counts;
        none.lights = 0;
        Work fixed_work = stage_work("shade", none);
        const double fixed_floor =
            std::max(fixed_work.bytes / machine.bytes_per_s, fixed_work.ops / machine.ops_per_s) * 1e3;
        const double light_floor = m1.counts.covered * kOpsPerLight / machine.ops_per_s * 1e3;
        std::printf(
            "\n| shade (phong, 8-light scene's geometry) | achieved ms | floor ms | ratio |\n|---|---:|---:|---:|\n");
        std::printf("| fixed (ids in, records, planes, colour out) | %.2f | %.2f | %.1fx |\n", fixed, fixed_floor,
                    fixed / fixed_floor);
        std::printf("| per light | %.2f | %.2f | %.1fx |\n", per_light, light_floor, per_light / light_floor);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "clshade_bench_roofline: %s\n", e.what());
        return 1;
    }
    return 0;
}
