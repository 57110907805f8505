// batch.cpp: jobs files, frame plans, shards, resume and the multi-device run loop.
#include "clshade/batch.hpp"

#include <algorithm>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <set>
#include <thread>
#include <unordered_map>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "clshade/errors.hpp"
#include "clshade/image.hpp"
#include "io/atomic_write.hpp"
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
        while (j < pattern.size() && std::isdigit((unsigned char)pattern[j]))
            width = width * 10 + size_t(pattern[j++] - '0');
        if (j >= pattern.size() || pattern[j] != 'd' || width > 32) {
            throw InputError("output pattern \"" + pattern +
                             "\": only %d, %Nd or %0Nd may follow a '%' (%% for a '%')");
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

// An output pattern of a jobs file: relative to OUTDIR, and inside it (no absolute path,
// no ".." component; symbolic links are checked when a frame is written).
std::string output_in(const std::string& outdir, const json& value, const std::string& file, const std::string& path) {
    const fs::path pattern = value.get<std::string>();
    if (pattern.has_root_path()) {
        bad(file, path,
            quote(pattern.string()) + " is an absolute path; outputs are written inside OUTDIR (-o), " +
                "give a path relative to it");
    }
    for (const fs::path& part : pattern)
        if (part == "..") bad(file, path, quote(pattern.string()) + " leaves OUTDIR (-o) through \"..\"");
    return (fs::path(outdir) / pattern).string();
}

// Where `file` lands once the symbolic links of its existing folders are followed must
// be inside `outdir` (when there is one): refused before its folders are made and again
// before it is written.
void check_inside(const std::string& outdir, const std::string& file) {
    if (outdir.empty()) return;
    std::error_code root_ec, lands_ec;
    fs::path root = fs::weakly_canonical(fs::absolute(outdir), root_ec);
    if (root.filename().empty()) root = root.parent_path();  // "out/"
    const fs::path lands = fs::weakly_canonical(fs::absolute(file).parent_path(), lands_ec);
    const auto [r, l] = std::mismatch(root.begin(), root.end(), lands.begin(), lands.end());
    if (root_ec || lands_ec || r != root.end()) {
        throw InputError(quote_path(file) + ": would be written to " + quote_path(lands.string()) +
                         ", outside OUTDIR " + quote_path(root.string()) +
                         " (a symbolic link inside it points out); not written");
    }
}

// A camera of a frames list: keys that are missing keep the scene camera's; held to
// the scene file's rules, with the jobs file's JSON path in messages.
Camera camera_at(const json& j, Camera c, const std::string& file, const std::string& path) {
    parse_camera_json(j, file, path, c);
    try {
        validate_camera(c, path);
    } catch (const InputError& e) {
        throw InputError(file + ": " + e.what());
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
    try {
        check_image_path(pattern, path, depth);
        format_frame(pattern, 0);  // validates the frame number
    } catch (const InputError& e) {
        throw InputError(file + ": " + e.what());
    }
}

// A frame's outputs exist when each is a non-empty regular file: final names appear
// only by renaming a complete, flushed temporary, so such a file is whole.
bool exists_all(const BatchFrame& f) {
    auto whole = [](const std::string& path) {
        std::error_code ec;
        return fs::is_regular_file(path, ec) && fs::file_size(path, ec) > 0 && !ec;
    };
    return whole(f.output) && (f.depth.empty() || whole(f.depth));
}

// No two frames may write the same file (they would overwrite each other).
void check_distinct_outputs(const BatchPlan& plan, const std::string& file) {
    std::unordered_map<std::string, size_t> writer;  // normalized path -> frame index
    auto claim = [&](const std::string& path, const BatchFrame& f, const char* what) {
        auto [it, fresh] = writer.emplace(fs::path(path).lexically_normal().string(), f.index);
        if (fresh) return;
        const BatchFrame& other = plan.frames[it->second];
        throw InputError(file + ": jobs[" + std::to_string(f.job) + "]." + what + ": " + quote_path(path) +
                         " is also written by jobs[" + std::to_string(other.job) + "] (frame " +
                         std::to_string(other.index) + "); every output needs a name of its own");
    };
    for (const BatchFrame& f : plan.frames) {
        claim(f.output, f, "output");
        if (!f.depth.empty()) claim(f.depth, f, "depth");
    }
}

}  // namespace

BatchPlan load_batch(const std::string& jobs_path, const std::string& outdir) {
    json doc = parse_json(read_text_file(jobs_path, "jobs file"), jobs_path);
    if (doc.is_object())
        for (auto it = doc.begin(); it != doc.end(); ++it)
            if (it.key() != "jobs") bad(jobs_path, it.key(), "unknown key; allowed: jobs");
    if (!doc.is_object() || !doc.contains("jobs") || !doc["jobs"].is_array())
        bad(jobs_path, "jobs", "expected a list of jobs");
    fs::path base = fs::path(jobs_path).parent_path();
    BatchPlan plan;
    for (size_t i = 0; i < doc["jobs"].size(); ++i) {
        const json& j = doc["jobs"][i];
        std::string p = "jobs[" + std::to_string(i) + "]";
        if (!j.is_object()) bad(jobs_path, p, "expected an object");
        for (auto it = j.begin(); it != j.end(); ++it) {
            static const std::set<std::string> keys = {"scene", "output", "depth", "frames", "orbit"};
            if (!keys.count(it.key()))
                bad(jobs_path, p + "." + it.key(), "unknown key; allowed: scene, output, depth, frames, orbit");
        }
        if (!j.contains("scene") || !j["scene"].is_string()) bad(jobs_path, p + ".scene", "expected a scene file name");
        if (!j.contains("output") || !j["output"].is_string())
            bad(jobs_path, p + ".output", "expected an output pattern such as \"views/%04d.png\"");
        if (j.contains("frames") == j.contains("orbit"))
            bad(jobs_path, p, "give either \"frames\" (a list of cameras) or \"orbit\"");
        BatchJob job;
        fs::path scene = j["scene"].get<std::string>();
        job.scene_path = (scene.is_relative() ? base / scene : scene).string();
        job.scene = load_scene(job.scene_path);
        job.output = output_in(outdir, j["output"], jobs_path, p + ".output");
        check_output(jobs_path, p + ".output", job.output, false);
        if (j.contains("depth")) {
            if (!j["depth"].is_string()) bad(jobs_path, p + ".depth", "expected a pattern such as \"depth/%04d.exr\"");
            job.depth = output_in(outdir, j["depth"], jobs_path, p + ".depth");
            check_output(jobs_path, p + ".depth", job.depth, true);
        }
        if (j.contains("frames")) {
            const json& fr = j["frames"];
            if (!fr.is_array() || fr.empty()) bad(jobs_path, p + ".frames", "expected a non-empty list of cameras");
            for (size_t k = 0; k < fr.size(); ++k)
                job.cameras.push_back(
                    camera_at(fr[k], job.scene.camera, jobs_path, p + ".frames[" + std::to_string(k) + "]"));
        } else {
            const json& o = j["orbit"];
            if (!o.is_object() || !o.contains("frames") || !o["frames"].is_number_integer() ||
                o["frames"].get<long>() < 1 || o["frames"].get<long>() > 10000000) {
                bad(jobs_path, p + ".orbit.frames", "expected a whole number of frames, 1..10000000");
            }
            for (auto it = o.begin(); it != o.end(); ++it)
                if (it.key() != "frames" && it.key() != "degrees")
                    bad(jobs_path, p + ".orbit." + it.key(), "unknown key; allowed: frames, degrees");
            double degrees = 360.0;
            if (o.contains("degrees")) {
                if (!o["degrees"].is_number() || !std::isfinite(o["degrees"].get<double>())) {
                    bad(jobs_path, p + ".orbit.degrees", "expected a number of degrees");
                }
                degrees = o["degrees"].get<double>();
            }
            job.cameras = orbit_cameras(job.scene.camera, size_t(o["frames"].get<long>()), degrees);
        }
        plan.jobs.push_back(std::move(job));
        add_frames(plan, plan.jobs.size() - 1);
    }
    check_distinct_outputs(plan, jobs_path);
    plan.outdir = outdir;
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
    // Leftovers of writers that died (provably: see remove_stale_temporaries).
    std::set<std::string> dirs;
    for (const BatchFrame& f : plan.frames) {
        dirs.insert(fs::path(f.output).parent_path().string());
        if (!f.depth.empty()) dirs.insert(fs::path(f.depth).parent_path().string());
    }
    for (const std::string& d : dirs) remove_stale_temporaries(d);
    for (const BatchFrame* f : todo) {
        for (const std::string& file : {f->output, f->depth}) {
            if (file.empty()) continue;
            check_inside(plan.outdir, file);
            fs::create_directories(fs::path(file).parent_path().empty() ? "." : fs::path(file).parent_path());
        }
    }

    // Workers (one per device) take chunks of consecutive frames of one job.
    std::atomic<size_t> next{0};
    std::mutex mutex;
    std::exception_ptr failure;
    std::atomic<bool> stop{false};
    // Open the renderers (here, so that a device that fails stops the run before any
    // work), then run one thread each.
    RenderOptions ro;
    ro.outputs = Outputs::none();
    ro.outputs.colour8 = true;
    for (const BatchJob& j : plan.jobs) {
        ro.outputs.colour |= is_float_image_path(j.output);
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
                    const bool blank = frames[k].stats.pixels_covered == 0;
                    if (blank && options.strict) {
                        throw InputError(f.output +
                                         ": the frame covers no pixel (every triangle is culled, clipped or "
                                         "off screen)");
                    }
                    // The frame's outputs all or none.
                    std::vector<EncodedImage> files;
                    files.push_back(is_float_image_path(f.output) ? encode_image(f.output, frames[k].colour)
                                                                  : encode_image(f.output, frames[k].colour8));
                    if (!f.depth.empty()) files.push_back(encode_image(f.depth, frames[k].depth));
                    for (const EncodedImage& file : files) check_inside(plan.outdir, file.path);
                    write_images(files);
                    std::lock_guard<std::mutex> lock(mutex);
                    if (blank) summary.blank_frames.push_back(f.index);
                    ++summary.rendered;
                    summary.rendered_frames.push_back(f.index);
                    summary.triangles += frames[k].stats.triangles_in;
                    summary.pixels +=
                        uint64_t(plan.jobs[f.job].scene.image.width) * plan.jobs[f.job].scene.image.height;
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
                        std::lock_guard<std::mutex> lock(mutex);
                        for (const std::string& w : renderer->upload_warnings()) {
                            if (options.strict) throw InputError(w + " (strict: warnings are errors)");
                            if (std::find(summary.warnings.begin(), summary.warnings.end(), w) ==
                                summary.warnings.end())
                                summary.warnings.push_back(w);
                        }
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
    std::sort(summary.blank_frames.begin(), summary.blank_frames.end());
    summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return summary;
}

}  // namespace clshade
