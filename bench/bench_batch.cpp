// bench_batch: throughput of many views of one real mesh (the 2CylinderEngine, 64 orbit
// views at 640x480, 8-bit colour): render_batch, render_into (the same batch into the
// caller's 64 images, kept from batch to batch), one render() call per view in the same
// process, and one `clshade render` process per view (scene file, start-up, mesh load,
// render, PNG), in the same run. Usage: clshade_bench_batch [CLSHADE_CLI] [--device SPEC]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <clshade/clshade.hpp>

#include "bench_scenes.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

int main(int argc, char** argv) {
    std::string cli = "build/clshade", device = "cpu";
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        if (a == "--device" && i + 1 < argc)
            device = argv[++i];
        else
            cli = a;
    }
    const size_t n = 64;
    clshade::Scene scene = bench::engine_scene(640, 480);
    std::vector<clshade::Camera> cams = clshade::orbit_cameras(scene.camera, n);
    std::vector<clshade::View> views;
    for (const auto& c : cams) views.push_back(clshade::View{c, {}});

    clshade::RenderOptions o;
    o.outputs = clshade::Outputs::none();
    o.outputs.colour8 = true;
    auto r = clshade::open_renderer(device, o);
    r->upload(scene);
    r->render_batch({views.front()});  // warm-up

    std::vector<std::vector<unsigned char>> images(n, std::vector<unsigned char>(640 * 480 * 4));
    std::vector<clshade::HostTargets> targets(n);
    for (size_t i = 0; i < n; ++i) targets[i].colour8 = images[i].data();

    // Alternate the in-process ways three times; take the best (least disturbed) of each.
    double batch = 1e30, into = 1e30, single = 1e30;
    for (int round = 0; round < 3; ++round) {
        auto t0 = Clock::now();
        std::vector<clshade::Frame> frames = r->render_batch(views);
        batch = std::min(batch, seconds_since(t0));
        t0 = Clock::now();
        r->render_into(views, targets);
        into = std::min(into, seconds_since(t0));
        t0 = Clock::now();
        for (const auto& c : cams) r->render(c);
        single = std::min(single, seconds_since(t0));
    }

    // One process per view: a scene file per view, as a shell loop would do it.
    std::filesystem::path dir = std::filesystem::temp_directory_path() / "clshade_bench_batch";
    std::filesystem::create_directories(dir);
    const size_t processes = 16;  // a quarter of the views is enough to time it
    auto t0 = Clock::now();
    for (size_t i = 0; i < processes; ++i) {
        const clshade::Camera& c = cams[i];
        std::string scene_file = (dir / ("view" + std::to_string(i) + ".json")).string();
        std::ofstream(scene_file) << R"({"image": {"width": 640, "height": 480, "background": [0.9, 0.9, 0.92, 1]},
            "camera": {"eye": [)" << c.eye.x
                                  << "," << c.eye.y << "," << c.eye.z << R"(], "target": [40, 20, 0],
            "fovy": 40, "near": 10, "far": 3000}, "lights": [{"position": [1, 2, 1.5, 0]}, {"position": [-1, 0.5, -1, 0]},
            {"position": [0, -1, 0.3, 0]}], "objects": [{"mesh":
            "/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb"}]})";
        std::string cmd = cli + " render " + scene_file + " -o " +
                          (dir / ("view" + std::to_string(i) + ".png")).string() + " --device " + device +
                          " 2>/dev/null";
        if (std::system(cmd.c_str()) != 0) {
            std::fprintf(stderr, "failed: %s\n", cmd.c_str());
            return 1;
        }
    }
    double per_process = seconds_since(t0) / processes;
    std::filesystem::remove_all(dir);

    std::printf("device: %s\n64 views of the engine at 640x480, 8-bit colour\n", r->device_name().c_str());
    std::printf("render_batch (64 views, one call):   %7.1f frames/s  (%.1f ms per frame)\n", n / batch,
                1e3 * batch / n);
    std::printf("render_into (64 views, one call):    %7.1f frames/s  (%.1f ms per frame)\n", n / into, 1e3 * into / n);
    std::printf("render() per view, same process:     %7.1f frames/s  (%.1f ms per frame)\n", n / single,
                1e3 * single / n);
    std::printf("clshade render, one process per view: %6.1f frames/s  (%.1f ms per frame, %zu processes timed)\n",
                1.0 / per_process, 1e3 * per_process, processes);
    std::printf("batch vs per-view calls: %.2fx; batch vs processes: %.1fx\n", single / batch, per_process * n / batch);
    return 0;
}
