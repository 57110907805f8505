// fuzz_scene.cpp: libFuzzer harness for the JSON scene format. The input is a scene
// file's text; it goes through parse_scene() (and so validate_scene()) with mesh paths
// resolved in a private directory holding two tiny mesh files (tri.obj, quad.ply) that
// the seeds refer to, and a scene that loads is rendered by the reference renderer at a
// few pixels. A clshade::Error is the expected answer to bad input; anything else (a
// crash, another exception, a sanitizer report, a hang) is a finding.
#include <cstdint>
#include <string>

#include "fuzz_common.hpp"
#include "json_mutator.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    fuzz::write_file("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    fuzz::write_file("quad.ply",
                     "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                     "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                     "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
    return 0;
}

// JSON-aware mutations (json_mutator.hpp) with the format's words (as in scene.dict).
extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned seed) {
    static const std::vector<std::string> words = {
        "ambient",        "attenuation",   "back",         "background", "camera",       "cull",     "diffuse",
        "emission",       "eye",           "far",          "flat",       "fovy",         "front",    "gouraud",
        "height",         "image",         "light_model",  "lights",     "local_viewer", "material", "matrix",
        "mesh",           "near",          "none",         "objects",    "phong",        "position", "primitive",
        "rotate",         "samples",       "scale",        "shading",    "shininess",    "specular", "spot_cutoff",
        "spot_direction", "spot_exponent", "target",       "transform",  "translate",    "two_side", "up",
        "width",          "sphere",        "torus",        "plane",      "cube",         "radius",   "segments",
        "rings",          "major_radius",  "minor_radius", "size",       "divisions",    "tri.obj",  "quad.ply",
        "true",           "false",         "null"};
    return fuzz::mutate_json(data, size, max_size, seed, words);
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string text(reinterpret_cast<const char*>(data), size);
    try {
        clshade::Scene scene = clshade::parse_scene(text, "fuzz.json", fuzz::temp_dir());
        fuzz::render_tiny(scene);
        fuzz::report("loaded");
    } catch (const clshade::Error& e) {
        fuzz::report(e.what());
    }
    return 0;
}
