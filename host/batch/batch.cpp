// batch.cpp: jobs files, frame plans, shards, resume and the multi-device run loop.
#include "clshade/batch.hpp"

#include <signal.h>

#include <algorithm>
#include <cerrno>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "clshade/errors.hpp"
#include "clshade/image.hpp"
#include "scene/scene_internal.hpp"

namespace clshade {
namespace fs = std::filesystem;
using nlohmann::json;

std::string format_frame(const std::string& pattern, size_t frame) {
    std::string out;
    int numbers = 0;
    for (size_t i = 0; i < pattern.size(); ++i) {
        if (pattern[i] != '%') {
            out += pattern[i];
            continue;
        }
        if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
            out += '%';
            ++i;
            continue;
        }
        // %[0][width]d
        size_t j = i + 1;
        bool zero = j < pattern.size() && pattern[j] == '0';
        if (zero) ++j;
        size_t width = 0;
        while (j < pattern.size() && std::isdigit((unsigned char)pattern[j])) width = width * 10 + size_t(pattern[j++] - '0');
        if (j >= pattern.size() || pattern[j] != 'd' || width > 32) {
            throw InputError("output pattern \"" + pattern + "\": only %d, %Nd or %0Nd may follow a '%' (%% for a '%')");
        }
        std::string digits = std::to_string(frame);
        if (digits.size() < width) digits.insert(0, width - digits.size(), zero ? '0' : ' ');
        out += digits;
        ++numbers;
        i = j;
    }
    if (numbers != 1) {
        throw InputError("output pattern \"" + pattern + "\": needs exactly one frame number such as %04d, has " +
                         std::to_string(numbers));
    }
    return out;
}

std::vector<Camera> orbit_cameras(const Camera& camera, size_t n, double degrees) {
    std::vector<Camera> out;
    glm::dvec3 target(camera.target), arm = glm::dvec3(camera.eye) - target, up = glm::normalize(glm::dvec3(camera.up));
    for (size_t i = 0; i < n; ++i) {
        Camera c = camera;
        double angle = glm::radians(degrees * double(i) / double(n));
        glm::dmat4 turn = glm::rotate(glm::dmat4(1.0), angle, up);
        c.eye = glm::vec3(target + glm::dvec3(turn * glm::dvec4(arm, 0.0)));
        out.push_back(c);
    }
    return out;
}

namespace {

[[noreturn]] void bad(const std::string& file, const std::string& path, const std::string& what) {
    throw InputError(file + ": " + path + ": " + what);
}

glm::vec3 vec3_at(const json& j, const std::string& file, const std::string& path) {
    if (!j.is_array() || j.size() != 3) bad(file, path, "expected 3 numbers");
    glm::vec3 v;
    for (int i = 0; i < 3; ++i) {
        if (!j[i].is_number()) bad(file, path, "expected 3 numbers");
        v[i] = j[i].get<float>();
    }
    return v;
}

// A camera of a frames list: keys that are missing keep the scene camera's.
Camera camera_at(const json& j, Camera c, const std::string& file, const std::string& path) {
    if (!j.is_object()) bad(file, path, "expected a camera object");
    for (auto it = j.begin(); it != j.end(); ++it) {
        const std::string& k = it.key();
        std::string p = path + "." + k;
        if (k == "eye") c.eye = vec3_at(*it, file, p);
        else if (k == "target") c.target = vec3_at(*it, file, p);
        else if (k == "up") c.up = vec3_at(*it, file, p);
        else if ((k == "fovy" || k == "near" || k == "far") && it->is_number()) {
            (k == "fovy" ? c.fovy : k == "near" ? c.near : c.far) = it->get<float>();
        } else bad(file, p, "unknown key or wrong type; allowed: eye, target, up (3 numbers), fovy, near, far (numbers)");
    }
    return c;
}

void add_frames(BatchPlan& plan, size_t job) {
    const BatchJob& j = plan.jobs[job];
    for (size_t i = 0; i < j.cameras.size(); ++i) {
        BatchFrame f;
        f.index = plan.frames.size();
        f.job = job;
        f.camera = j.cameras[i];
        f.output = format_frame(j.output, i);
        if (!j.depth.empty()) f.depth = format_frame(j.depth, i);
        plan.frames.push_back(f);
    }
}

void check_output(const std::string& file, const std::string& path, const std::string& pattern, bool depth) {
    std::string ext = fs::path(pattern).extension().string();
    static const std::set<std::string> ok = {".png", ".exr", ".tif", ".tiff", ".jpg", ".jpeg", ".bmp", ".tga", ".ppm"};
    if (depth ? ext != ".exr" : !ok.count(ext)) {
        bad(file, path, "\"" + pattern + "\": " + (depth ? "depth is written as .exr" : "unknown image extension \"" + ext + "\""));
    }
    format_frame(pattern, 0);  // validates the frame number
}

bool exists_all(const BatchFrame& f) {
    return fs::exists(f.output) && (f.depth.empty() || fs::exists(f.depth));
}

// Is process pid still running (a zombie, killed but not yet reaped, is not)?
bool running(pid_t pid) {
    if (kill(pid, 0) != 0 && errno == ESRCH) return false;
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    if (!std::getline(stat, line)) return true;
    size_t close = line.rfind(')');
    return close == std::string::npos || close + 2 >= line.size() || line[close + 2] != 'Z';
}

// Remove "<stem>.tmp-<pid><ext>" files left by writers that no longer run.
void remove_stale_temporaries(const BatchPlan& plan) {
    std::set<fs::path> dirs;
    for (const BatchFrame& f : plan.frames) {
        dirs.insert(fs::path(f.output).parent_path());
        if (!f.depth.empty()) dirs.insert(fs::path(f.depth).parent_path());
    }
    static const std::regex tmp(R"(.*\.tmp-([0-9]+)\.[A-Za-z]+)");
    for (const fs::path& d : dirs) {
        std::error_code ec;
        for (fs::directory_iterator it(d.empty() ? fs::path(".") : d, ec), end; !ec && it != end; it.increment(ec)) {
            std::smatch m;
            std::string name = it->path().filename().string();
            if (!std::regex_match(name, m, tmp)) continue;
            if (!running(pid_t(std::stol(m[1])))) fs::remove(it->path(), ec);
        }
    }
}

}  // namespace

BatchPlan load_batch(const std::string& jobs_path, const std::string& outdir) {
    std::ifstream in(jobs_path);
    if (!in) throw InputError(jobs_path + ": cannot open jobs file");
    std::stringstream text;
    text << in.rdbuf();
    json doc = parse_json(text.str(), jobs_path);
    if (doc.is_object())
        for (auto it = doc.begin(); it != doc.end(); ++it)
            if (it.key() != "jobs") bad(jobs_path, it.key(), "unknown key; allowed: jobs");
    if (!doc.is_object() || !doc.contains("jobs") || !doc["jobs"].is_array()) bad(jobs_path, "jobs", "expected a list of jobs");
    fs::path base = fs::path(jobs_path).parent_path();
    BatchPlan plan;
    for (size_t i = 0; i < doc["jobs"].size(); ++i) {
        const json& j = doc["jobs"][i];
        std::string p = "jobs[" + std::to_string(i) + "]";
        if (!j.is_object()) bad(jobs_path, p, "expected an object");
        for (auto it = j.begin(); it != j.end(); ++it) {
            static const std::set<std::string> keys = {"scene", "output", "depth", "frames", "orbit"};
            if (!keys.count(it.key())) bad(jobs_path, p + "." + it.key(), "unknown key; allowed: scene, output, depth, frames, orbit");
        }
        if (!j.contains("scene") || !j["scene"].is_string()) bad(jobs_path, p + ".scene", "expected a scene file name");
        if (!j.contains("output") || !j["output"].is_string()) bad(jobs_path, p + ".output", "expected an output pattern such as \"views/%04d.png\"");
        if (j.contains("frames") == j.contains("orbit")) bad(jobs_path, p, "give either \"frames\" (a list of cameras) or \"orbit\"");
        BatchJob job;
        fs::path scene = j["scene"].get<std::string>();
        job.scene_path = (scene.is_relative() ? base / scene : scene).string();
        job.scene = load_scene(job.scene_path);
        job.output = (fs::path(outdir) / j["output"].get<std::string>()).string();
        check_output(jobs_path, p + ".output", job.output, false);
        if (j.contains("depth")) {
            if (!j["depth"].is_string()) bad(jobs_path, p + ".depth", "expected a pattern such as \"depth/%04d.exr\"");
            job.depth = (fs::path(outdir) / j["depth"].get<std::string>()).string();
            check_output(jobs_path, p + ".depth", job.depth, true);
        }
        if (j.contains("frames")) {
            const json& fr = j["frames"];
            if (!fr.is_array() || fr.empty()) bad(jobs_path, p + ".frames", "expected a non-empty list of cameras");
            for (size_t k = 0; k < fr.size(); ++k)
                job.cameras.push_back(camera_at(fr[k], job.scene.camera, jobs_path, p + ".frames[" + std::to_string(k) + "]"));
        } else {
            const json& o = j["orbit"];
            if (!o.is_object() || !o.contains("frames") || !o["frames"].is_number_integer() || o["frames"].get<long>() < 1 ||
                o["frames"].get<long>() > 10000000) {
                bad(jobs_path, p + ".orbit.frames", "expected a whole number of frames, 1..10000000");
            }
            for (auto it = o.begin(); it != o.end(); ++it)
                if (it.key() != "frames" && it.key() != "degrees") bad(jobs_path, p + ".orbit." + it.key(), "unknown key; allowed: frames, degrees");
            double degrees = o.contains("degrees") && o["degrees"].is_number() ? o["degrees"].get<double>() : 360.0;
            job.cameras = orbit_cameras(job.scene.camera, size_t(o["frames"].get<long>()), degrees);
        }
        plan.jobs.push_back(std::move(job));
        add_frames(plan, plan.jobs.size() - 1);
    }
    return plan;
}

BatchPlan orbit_batch(const std::string& scene_path, Scene scene, size_t frames, const std::string& output,
                      const std::string& depth) {
    check_output("--orbit", "-o", output, false);
    if (!depth.empty()) check_output("--orbit", "--depth", depth, true);
    BatchPlan plan;
    BatchJob job;
    job.scene_path = scene_path;
    job.cameras = orbit_cameras(scene.camera, frames);
    job.scene = std::move(scene);
    job.output = output;
    job.depth = depth;
    plan.jobs.push_back(std::move(job));
    add_frames(plan, 0);
    return plan;
}

BatchSummary run_batch(const BatchPlan& plan, const BatchOptions& options) {
    if (options.shards == 0 || options.shard >= options.shards) {
        throw InputError("shard " + std::to_string(options.shard) + "/" + std::to_string(options.shards) +
                         ": K must be in 0..N-1");
    }
    auto t0 = std::chrono::steady_clock::now();
    BatchSummary summary;
    summary.total = plan.frames.size();
    // This shard's frames whose outputs are missing (or all of them with force).
    std::vector<const BatchFrame*> todo;
    for (const BatchFrame& f : plan.frames) {
        if (f.index % options.shards != options.shard) continue;
        ++summary.in_shard;
        if (!options.force && exists_all(f)) {
            ++summary.skipped;
            continue;
        }
        todo.push_back(&f);
    }
    remove_stale_temporaries(plan);
    for (const BatchFrame* f : todo) {
        fs::create_directories(fs::path(f->output).parent_path().empty() ? "." : fs::path(f->output).parent_path());
        if (!f->depth.empty()) fs::create_directories(fs::path(f->depth).parent_path().empty() ? "." : fs::path(f->depth).parent_path());
    }

    // Workers (one per device) take chunks of consecutive frames of one job.
    std::atomic<size_t> next{0};
    std::mutex mutex;
    std::exception_ptr failure;
    std::atomic<bool> stop{false};
    // Open the renderers (here, so that a device that fails stops the run before any
    // work), then run one thread each.
    RenderOptions ro;
    ro.outputs = Outputs{false, true, false, false};
    for (const BatchJob& j : plan.jobs) {
        ro.outputs.colour |= fs::path(j.output).extension() == ".exr";
        ro.outputs.depth |= !j.depth.empty();
    }
    std::vector<std::unique_ptr<Renderer>> renderers;
    if (!todo.empty())
        for (const std::string& d : options.devices) renderers.push_back(open_renderer(d, ro));
    auto worker = [&](Renderer* renderer) {
        try {
            auto render_and_write = [&](size_t from, const std::vector<View>& views) {
                std::vector<Frame> frames = renderer->render_batch(views);
                for (size_t k = 0; k < frames.size(); ++k) {
                    const BatchFrame& f = *todo[from + k];
                    if (fs::path(f.output).extension() == ".exr") write_image(f.output, frames[k].colour);
                    else write_image(f.output, frames[k].colour8);
                    if (!f.depth.empty()) write_image(f.depth, frames[k].depth);
                    std::lock_guard<std::mutex> lock(mutex);
                    ++summary.rendered;
                    summary.rendered_frames.push_back(f.index);
                    summary.triangles += frames[k].stats.triangles_in;
                    summary.pixels += uint64_t(plan.jobs[f.job].scene.image.width) * plan.jobs[f.job].scene.image.height;
                    if (options.progress) {
                        double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                        options.progress(BatchProgress{summary.rendered, todo.size(), s});
                    }
                }
            };
            size_t uploaded = SIZE_MAX;
            while (!stop) {
                size_t begin = next.fetch_add(options.views_per_call);
                if (begin >= todo.size()) break;
                size_t end = std::min(todo.size(), begin + options.views_per_call);
                // One render_batch per run of the chunk's frames from one job; one upload
                // per job change.
                for (size_t from = begin; from < end && !stop;) {
                    size_t job = todo[from]->job, to = from;
                    std::vector<View> views;
                    while (to < end && todo[to]->job == job) views.push_back(View{todo[to++]->camera, {}});
                    if (uploaded != job) {
                        renderer->upload(plan.jobs[job].scene);
                        uploaded = job;
                    }
                    render_and_write(from, views);
                    from = to;
                }
            }
        } catch (...) {
            std::lock_guard<std::mutex> lock(mutex);
            if (!failure) failure = std::current_exception();
            stop = true;
        }
    };
    std::vector<std::thread> threads;
    for (auto& r : renderers) threads.emplace_back(worker, r.get());
    for (std::thread& t : threads) t.join();
    if (failure) std::rethrow_exception(failure);
    std::sort(summary.rendered_frames.begin(), summary.rendered_frames.end());
    summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return summary;
}

}  // namespace clshade
