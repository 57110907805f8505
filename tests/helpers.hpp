// helpers.hpp: what the tests share: scenes built in code, renderers, and image
// comparisons that report their numbers when they fail.
#pragma once

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "clshade/clshade.hpp"

namespace test {

// A renderer on PoCL's CPU device; the test is skipped (with a message) without one.
inline std::unique_ptr<clshade::Renderer> cl_renderer(const clshade::RenderOptions& options = {}) {
    try {
        return clshade::open_renderer("cpu", options);
    } catch (const clshade::DeviceError& e) {
        if (std::string(e.what()).find("no OpenCL") != std::string::npos) return nullptr;
        throw;
    }
}
#define REQUIRE_CL(r)                                               \
    do {                                                            \
        if (!(r)) {                                                 \
            WARN("no OpenCL CPU device: kernel test skipped");      \
            return;                                                 \
        }                                                           \
    } while (0)

// The real CLI, with stdout and stderr together.
struct CliRun {
    int code = -1;
    std::string output;
};

// A bash command line (for limits such as `ulimit -f` before running the CLI).
inline CliRun run_cli_in_shell(const std::string& script) {
    CliRun r;
    std::string quoted;
    for (char c : script) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    std::string cmd = "POCL_DEVICES=pthread bash -c '" + quoted + "' 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    REQUIRE(p);
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
    int status = pclose(p);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

inline CliRun run_cli(const std::string& args) { return run_cli_in_shell(std::string("\"") + CLSHADE_CLI + "\" " + args); }

// A context and queue of the caller's own on the first CPU device (released on scope exit).
struct CallerOpenCL {
    cl_device_id device = nullptr;
    cl_context context = nullptr;
    cl_command_queue queue = nullptr;
    CallerOpenCL() {
        cl_platform_id platform;
        REQUIRE(clGetPlatformIDs(1, &platform, nullptr) == CL_SUCCESS);
        REQUIRE(clGetDeviceIDs(platform, CL_DEVICE_TYPE_CPU, 1, &device, nullptr) == CL_SUCCESS);
        cl_int err;
        context = clCreateContext(nullptr, 1, &device, nullptr, nullptr, &err);
        REQUIRE(err == CL_SUCCESS);
        queue = clCreateCommandQueue(context, device, 0, &err);  // no profiling
        REQUIRE(err == CL_SUCCESS);
    }
    ~CallerOpenCL() {
        clReleaseCommandQueue(queue);
        clReleaseContext(context);
    }
};

inline std::shared_ptr<clshade::Mesh> mesh(clshade::Mesh m) { return std::make_shared<clshade::Mesh>(std::move(m)); }

// One object with the given mesh and material.
inline clshade::Object object(clshade::Mesh m, const clshade::Material& mat = {}, const glm::mat4& xf = glm::mat4(1.0f)) {
    clshade::Object o;
    o.mesh = mesh(std::move(m));
    o.material = mat;
    o.world_from_object = xf;
    return o;
}

inline clshade::Material shiny(glm::vec3 diffuse, float shininess = 32.0f) {
    clshade::Material m;
    m.diffuse = glm::vec4(diffuse, 1.0f);
    m.specular = glm::vec4(0.7f, 0.7f, 0.7f, 1.0f);
    m.shininess = shininess;
    return m;
}

// How two frames differ.
struct Diff {
    size_t pixels = 0, owner_mismatch = 0, colour_over = 0;
    float max_colour = 0.0f, max_depth = 0.0f;
    std::string describe() const {
        std::ostringstream s;
        s << pixels << " pixels: " << owner_mismatch << " owned by another triangle, max colour difference "
          << max_colour * 255.0f << "/255 (" << colour_over << " pixels over tolerance), max depth difference " << max_depth;
        return s.str();
    }
};

inline Diff compare(const clshade::Frame& a, const clshade::Frame& b, float tolerance) {
    Diff d;
    REQUIRE(a.colour.width == b.colour.width);
    REQUIRE(a.colour.height == b.colour.height);
    d.pixels = a.triangle.size();
    for (size_t p = 0; p < d.pixels; ++p) {
        d.owner_mismatch += a.triangle[p] != b.triangle[p];
        float worst = 0.0f;
        for (int c = 0; c < 4; ++c) worst = std::max(worst, std::fabs(a.colour.pixels[p * 4 + c] - b.colour.pixels[p * 4 + c]));
        d.max_colour = std::max(d.max_colour, worst);
        d.colour_over += worst > tolerance;
        d.max_depth = std::max(d.max_depth, std::fabs(a.depth.pixels[p] - b.depth.pixels[p]));
    }
    return d;
}

inline bool identical(const clshade::Frame& a, const clshade::Frame& b) {
    return a.colour.pixels == b.colour.pixels && a.depth.pixels == b.depth.pixels && a.triangle == b.triangle;
}

}  // namespace test
