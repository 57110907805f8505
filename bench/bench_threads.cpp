// bench_threads: one PoCL thread against two (POCL_MAX_PTHREAD_COUNT, read once when
// PoCL starts, so each count needs a process of its own) on the three 1080p bench
// scenes in every mode. For each scene and mode, rounds of a process with 1 thread and
// one with 2, in alternating order (1, 2, then 2, 1, ...), each timing `frames` frames
// of render_into() into one buffer after `warmup` frames (a process's first frames with
// two threads run 10-25% slower for about five frames; with one, not: measured on the
// engine's gouraud frame); the figures are the medians over all the frames of each
// count, and the speed-up is their ratio. Nothing else runs in the processes (no
// llvmpipe), so both counts see the same machine.
// Usage: clshade_bench_threads [--rounds N] [--frames N] [--warmup N] [--only TEXT] [--device SPEC]
//        clshade_bench_threads --child SCENE MODE FRAMES WARMUP DEVICE   (one process's frames)
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <sys/wait.h>
#include <vector>

#include <clshade/clshade.hpp>

#include "bench_scenes.hpp"
#include "bench_util.hpp"

namespace {

const char* const kScenes[] = {"engine", "sphere 1M", "8 lights"};
const char* const kModes[] = {"flat", "gouraud", "phong"};

clshade::Scene scene_named(const std::string& name) {
    if (name == "engine") return bench::engine_scene(1920, 1080);
    if (name == "sphere 1M") return bench::sphere_scene(1920, 1080, 1000000);
    return bench::lights_scene(1920, 1080, 8);
}

clshade::Shading mode_named(const std::string& m) {
    return m == "flat" ? clshade::Shading::Flat : m == "gouraud" ? clshade::Shading::Gouraud : clshade::Shading::Phong;
}

// The child: `frames` frames after `warmup`, one millisecond figure per line on stdout.
int child(const std::string& scene_name, const std::string& mode, int frames, int warmup, const std::string& device) {
    clshade::Scene scene = scene_named(scene_name);
    scene.shading = mode_named(mode);
    clshade::RenderOptions o;
    o.outputs = clshade::Outputs::none();
    o.outputs.colour8 = true;
    auto r = clshade::open_renderer(device, o);
    r->upload(scene);
    std::vector<unsigned char> pixels(size_t(scene.image.width) * scene.image.height * 4);
    clshade::HostTargets t;
    t.colour8 = pixels.data();
    const std::vector<clshade::View> view = {clshade::View{scene.camera, {}}};
    for (int i = 0; i < warmup; ++i) r->render_into(view, {t});
    for (int i = 0; i < frames; ++i) {
        auto t0 = std::chrono::steady_clock::now();
        r->render_into(view, {t});
        std::printf("%.4f\n", std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    return 0;
}

// One child process with `threads` PoCL threads; its frame times.
std::vector<double> run_child(const std::string& scene, const std::string& mode, int frames, int warmup,
                              const std::string& device, int threads) {
    int out[2];
    if (pipe(out) != 0) std::perror("pipe"), std::exit(1);
    const pid_t pid = fork();
    if (pid < 0) std::perror("fork"), std::exit(1);
    if (pid == 0) {
        dup2(out[1], STDOUT_FILENO);
        close(out[0]);
        close(out[1]);
        setenv("POCL_MAX_PTHREAD_COUNT", std::to_string(threads).c_str(), 1);
        const std::string n = std::to_string(frames), w = std::to_string(warmup);
        const char* self = "/proc/self/exe";
        execl(self, self, "--child", scene.c_str(), mode.c_str(), n.c_str(), w.c_str(), device.c_str(), (char*)nullptr);
        std::perror("execl");
        _exit(127);
    }
    close(out[1]);
    std::vector<double> ms;
    FILE* in = fdopen(out[0], "r");
    double v;
    while (std::fscanf(in, "%lf", &v) == 1) ms.push_back(v);
    std::fclose(in);
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || ms.size() != size_t(frames)) {
        std::fprintf(stderr, "the %d-thread process for %s %s failed\n", threads, scene.c_str(), mode.c_str());
        std::exit(1);
    }
    return ms;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc == 7 && std::string(argv[1]) == "--child")
        return child(argv[2], argv[3], std::atoi(argv[4]), std::atoi(argv[5]), argv[6]);
    int rounds = 4, frames = 10, warmup = 5;
    std::string only, device = "cpu";
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--rounds" && i + 1 < argc) {
            rounds = std::atoi(argv[++i]);
        } else if (a == "--frames" && i + 1 < argc) {
            frames = std::atoi(argv[++i]);
        } else if (a == "--warmup" && i + 1 < argc) {
            warmup = std::atoi(argv[++i]);
        } else if (a == "--only" && i + 1 < argc) {
            only = argv[++i];
        } else if (a == "--device" && i + 1 < argc) {
            device = argv[++i];
        } else {
            std::fprintf(stderr, "usage: %s [--rounds N] [--frames N] [--warmup N] [--only TEXT] [--device SPEC]\n",
                         argv[0]);
            return 2;
        }
    }
    if (rounds < 1 || frames < 1 || warmup < 1) {
        std::fprintf(stderr, "--rounds, --frames and --warmup need at least 1\n");
        return 2;
    }
    std::printf(
        "1 thread against 2 (POCL_MAX_PTHREAD_COUNT), 1920x1080, render_into, %d rounds of %d frames after %d "
        "warm-up\n",
        rounds, frames, warmup);
    std::printf("| scene | mode | 1 thread ms | 2 threads ms | speed-up |\n|---|---|---:|---:|---:|\n");
    for (const char* scene : kScenes) {
        for (const char* mode : kModes) {
            const std::string name = std::string(scene) + " " + mode;
            if (!only.empty() && name.find(only) == std::string::npos) continue;
            std::vector<double> one, two;
            for (int r = 0; r < rounds; ++r) {
                for (int k = 0; k < 2; ++k) {
                    const int threads = (r % 2 == 0) == (k == 0) ? 1 : 2;
                    const std::vector<double> ms = run_child(scene, mode, frames, warmup, device, threads);
                    std::vector<double>& to = threads == 1 ? one : two;
                    to.insert(to.end(), ms.begin(), ms.end());
                }
            }
            const double a = bench::median(one), b = bench::median(two);
            std::printf("| %s | %s | %.1f | %.1f | %.2fx |\n", scene, mode, a, b, a / b);
            std::fflush(stdout);
        }
    }
    return 0;
}
