// fuzz_jobs.cpp: libFuzzer harness for the jobs file of batch rendering
// (docs/batch-format.md). The input is written as jobs.json into a private directory
// beside a small scene, scene.json, that the seeds name, and read with load_batch(); the
// first frames of a plan that loads are rendered by the reference renderer at a few
// pixels, through each frame's own camera. A clshade::Error is the expected answer to bad
// input; anything else (a crash, another exception, a sanitizer report, a hang) is a finding.
#include <cstdint>
#include <string>

#include "clshade/batch.hpp"
#include "fuzz_common.hpp"
#include "json_mutator.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    fuzz::write_file("scene.json", R"({ "image": { "width": 16, "height": 12 }, "lights": [ {} ],)"
                                   R"( "objects": [ { "mesh": { "primitive": "cube" } } ] })");
    return 0;
}

// JSON-aware mutations (json_mutator.hpp) with the format's words (as in jobs.dict).
extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned seed) {
    static const std::vector<std::string> words = {
        "degrees", "depth", "eye",  "fovy", "frames",     "jobs", "orbit", "output",   "scene",
        "target",  "up",    "near", "far",  "scene.json", "%d",   "%04d",  "%%",       "%4d",
        "%s",      "%n",    "%x",   "%*d",  "%-5d",       "%.3d", "../",   "/dev/null"};
    return fuzz::mutate_json(data, size, max_size, seed, words);
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string jobs = fuzz::write_file("jobs.json", data, size);
    try {
        clshade::BatchPlan plan = clshade::load_batch(jobs, fuzz::temp_dir() + "/out");
        for (size_t i = 0; i < plan.frames.size() && i < 4; ++i) {
            const clshade::BatchFrame& f = plan.frames[i];
            if (f.job >= plan.jobs.size() || f.output.empty()) std::abort();
            clshade::Scene scene = plan.jobs[f.job].scene;
            scene.camera = f.camera;
            fuzz::render_tiny(scene);
        }
        fuzz::report("loaded");
    } catch (const clshade::Error& e) {
        fuzz::report(e.what());
    }
    return 0;
}
