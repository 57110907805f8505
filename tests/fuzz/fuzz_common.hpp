// fuzz_common.hpp: helpers shared by the libFuzzer harnesses in tests/fuzz: a private
// temporary directory per fuzzing process, writing an input into it as a file (the
// loaders read files), and a tiny reference render of a loaded scene, so that what a
// fuzzed file can put into a Scene also goes through validation, upload and the C++
// rasteriser. No OpenCL: the reference renderer is plain C++.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "clshade/errors.hpp"
#include "clshade/renderer.hpp"
#include "clshade/scene.hpp"

namespace fuzz {

// A directory of this process's own (under $TMPDIR or /tmp), made on first use and
// removed at exit.
inline const std::string& temp_dir() {
    static const std::string dir = [] {
        const char* base = std::getenv("TMPDIR");
        std::string tmpl = std::string(base && *base ? base : "/tmp") + "/clshade-fuzz-XXXXXX";
        if (!mkdtemp(tmpl.data())) {
            std::perror("mkdtemp");
            std::abort();
        }
        static std::string removed = tmpl;
        std::atexit([] {
            std::error_code ec;
            std::filesystem::remove_all(removed, ec);
        });
        return tmpl;
    }();
    return dir;
}

// With CLSHADE_FUZZ_VERBOSE set, say on stderr how an input ended: "loaded" or the
// clshade::Error's message (to see what a seed or a regression input reaches).
inline void report(const char* what) {
    static const bool verbose = std::getenv("CLSHADE_FUZZ_VERBOSE") != nullptr;
    if (verbose) std::fprintf(stderr, "clshade-fuzz: %s\n", what);
}

// Write `size` bytes to temp_dir()/name and return the path.
inline std::string write_file(const std::string& name, const uint8_t* data, size_t size) {
    std::string path = temp_dir() + "/" + name;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    out.close();
    if (!out) std::abort();  // the harness itself failed, not the code under test
    return path;
}

inline std::string write_file(const std::string& name, const std::string& text) {
    return write_file(name, reinterpret_cast<const uint8_t*>(text.data()), text.size());
}

// Render the scene with the reference renderer at a few pixels (whatever the scene
// asks for), when its meshes are small enough for that to be quick.
inline void render_tiny(clshade::Scene scene) {
    size_t triangles = 0;
    for (const clshade::Object& o : scene.objects) triangles += o.mesh ? o.mesh->triangles.size() : 0;
    if (triangles > 20000) return;
    scene.image.width = std::min(scene.image.width, 16);
    scene.image.height = std::min(scene.image.height, 12);
    std::unique_ptr<clshade::Renderer> r = clshade::open_reference_renderer();
    r->upload(scene);
    clshade::Frame f = r->render();
    if (f.colour.width != scene.image.width || f.colour.height != scene.image.height) std::abort();
}

}  // namespace fuzz
