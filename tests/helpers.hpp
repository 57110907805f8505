// helpers.hpp: what the tests share (the scenes are in scenes.hpp): renderers on one OpenCL
// context and queue per process (a [cl] test fails without an OpenCL device unless
// CLSHADE_TESTS_ALLOW_NO_OPENCL=1 makes it a visible skip), and NaN-aware image
// comparisons that report their numbers when they fail.
#pragma once

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "clshade/clshade.hpp"
#include "clshade/interop.hpp"

namespace test {

// The process's one OpenCL context, CPU device and profiling command queue (some tests
// read stage times), shared by every renderer the tests open: made on first use, on the
// first CPU device of the first platform that has one (as open_renderer("cpu") picks),
// and kept until the process exits. Null when there is no OpenCL CPU device.
struct Device {
    cl_context context = nullptr;
    cl_device_id device = nullptr;
    cl_command_queue queue = nullptr;
};
inline const Device* device() {
    static const Device* shared = []() -> const Device* {
        cl_uint n = 0;
        if (clGetPlatformIDs(0, nullptr, &n) != CL_SUCCESS || n == 0) return nullptr;
        std::vector<cl_platform_id> platforms(n);
        if (clGetPlatformIDs(n, platforms.data(), nullptr) != CL_SUCCESS) return nullptr;
        for (cl_platform_id p : platforms) {
            cl_device_id dev;
            if (clGetDeviceIDs(p, CL_DEVICE_TYPE_CPU, 1, &dev, nullptr) != CL_SUCCESS) continue;
            cl_int err;
            cl_context ctx = clCreateContext(nullptr, 1, &dev, nullptr, nullptr, &err);
            if (err != CL_SUCCESS) throw clshade::DeviceError("clCreateContext failed: " + std::to_string(err));
            cl_command_queue q = clCreateCommandQueue(ctx, dev, CL_QUEUE_PROFILING_ENABLE, &err);
            if (err != CL_SUCCESS) throw clshade::DeviceError("clCreateCommandQueue failed: " + std::to_string(err));
            return new Device{ctx, dev, q};  // never released: renderers retain what they use
        }
        return nullptr;
    }();
    return shared;
}

// A renderer on the shared device (PoCL's CPU device), or null when there is none.
inline std::unique_ptr<clshade::Renderer> cl_renderer(const clshade::RenderOptions& options = {}) {
    const Device* d = device();
    if (!d) return nullptr;
    return clshade::open_renderer(d->context, d->device, d->queue, options);
}

// Without a device a [cl] test FAILS: a kernel test that cannot run has not passed.
// Setting CLSHADE_TESTS_ALLOW_NO_OPENCL=1 turns that into a visible skip instead: a
// warning naming the test, and the test returns (for machines that have no OpenCL at all;
// run the [ref] tests there with `clshade_tests "[ref]"`).
inline bool allow_no_opencl() {
    const char* v = std::getenv("CLSHADE_TESTS_ALLOW_NO_OPENCL");
    return v && std::string(v) == "1";
}
#define REQUIRE_CL(r)                                                                                       \
    do {                                                                                                    \
        if (!(r)) {                                                                                         \
            if (!test::allow_no_opencl()) {                                                                 \
                FAIL(                                                                                       \
                    "no OpenCL CPU device: this [cl] test cannot run (set CLSHADE_TESTS_ALLOW_NO_OPENCL=1 " \
                    "to report it as skipped instead)");                                                    \
            }                                                                                               \
            WARN("SKIPPED (CLSHADE_TESTS_ALLOW_NO_OPENCL=1): no OpenCL CPU device, kernel test not run");   \
            return;                                                                                         \
        }                                                                                                   \
    } while (0)

// The real CLI, with stdout and stderr together.
struct CliRun {
    int code = -1;
    std::string output;
};

// A /bin/sh command line, its output and exit code (-1 if it did not exit).
inline CliRun run_command(const std::string& cmd) {
    CliRun r;
    FILE* p = popen(cmd.c_str(), "r");
    REQUIRE(p);
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
    int status = pclose(p);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

// A bash command line (for limits such as `ulimit -f` before running the CLI).
inline CliRun run_cli_in_shell(const std::string& script) {
    std::string quoted;
    for (char c : script) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return run_command("POCL_DEVICES=pthread bash -c '" + quoted + "' 2>&1");
}

inline CliRun run_cli(const std::string& args) {
    return run_cli_in_shell(std::string("\"") + CLSHADE_CLI + "\" " + args);
}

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

// Kernels against the reference: tolerances, each just above the largest difference
// measured over every comparison scene (test::scenes()) and examples/ (2026-12-15, PoCL
// 3.1 pthread on this project's 2-vCPU machine; test_end_to_end.cpp and test_shade.cpp
// print the measured values when run directly):
// - colour: measured 0.024/255 (test::scenes()) and 0.061/255 (examples/), from the
//   kernels' exp2/log2 pow and float interpolation against the reference's double
//   math; 0.1/255 leaves room for another CPU's rounding, and is 20x below the 2/255
//   this used to be (a single wrong term moves colours by far more);
// - depth and triangle ids: bit-identical (both run the shared depth plane and
//   coverage rule), so compared exactly;
// - extras: eye distance measured 1.3e-5 (relative), normals 6.8e-5, barycentrics 2.6e-4.
inline constexpr float kColourTolerance = 0.1f / 255.0f;
// - textured colour: measured 0.195/255 (examples/textured.json; the milk truck at 640 x
//   480 0.134, the duck 0.043, the textured box 0.014), from the kernels' float texture
//   coordinates, level of detail and bilinear weights against the reference's double.
inline constexpr float kTexturedColourTolerance = 0.22f / 255.0f;
// - PBR colour: measured 0.128/255 (test_pbr.cpp's sphere grid at one sample; textured
//   0.010/255; examples/metal_roughness.json below it), 2026-12-25 on the AMD EPYC:
//   the kernels' float BRDF, exp2/log2 pow and sRGB decoding against the reference's
//   double.
inline constexpr float kPbrColourTolerance = 0.15f / 255.0f;
// - PBR at a silhouette's sliver triangles: measured 2.17/255 on 12 pixels of
//   examples/metal_roughness.json (test_end_to_end.cpp says why).
inline constexpr float kPbrSliverTolerance = 2.4f / 255.0f;
inline constexpr float kDepthTolerance = 0.0f;
inline constexpr double kEyeDistanceTolerance = 2e-5, kNormalTolerance = 1e-4, kBarycentricTolerance = 4e-4;

// How two frames differ, output by output. A NaN on either side is a mismatch (never
// hidden by a max), and coverage is counted both ways: pixels a covers and b does not,
// and pixels b covers and a does not, besides pixels both cover with another triangle.
struct Diff {
    size_t pixels = 0;
    size_t owner_mismatch = 0;                  // every pixel whose triangle id differs (the three below)
    size_t only_a = 0, only_b = 0;              // covered in one frame and not the other
    size_t other_triangle = 0;                  // covered in both, by different triangles
    size_t colour_nan = 0, depth_nan = 0;       // pixels with a NaN in either frame
    size_t colour_over = 0, depth_over = 0;     // pixels over the tolerance (NaN included)
    float max_colour = 0.0f, max_depth = 0.0f;  // over the pixels without NaN
    std::string describe() const {
        std::ostringstream s;
        s << pixels << " pixels: " << owner_mismatch << " with another triangle id (" << only_a
          << " covered only in the first, " << only_b << " only in the second, " << other_triangle
          << " by different triangles), max colour difference " << max_colour * 255.0f << "/255 (" << colour_over
          << " pixels over tolerance, " << colour_nan << " with NaN), max depth difference " << max_depth << " ("
          << depth_over << " over tolerance, " << depth_nan << " with NaN)";
        return s.str();
    }
    // Every output within its tolerance and the same triangle on every pixel.
    bool ok() const { return owner_mismatch == 0 && colour_over == 0 && depth_over == 0; }
};

// Compare colour, depth and triangle ids of a and b (all three must be present in both).
inline Diff compare(const clshade::Frame& a, const clshade::Frame& b, float colour_tolerance,
                    float depth_tolerance = 0.0f) {
    Diff d;
    REQUIRE(a.colour.width == b.colour.width);
    REQUIRE(a.colour.height == b.colour.height);
    d.pixels = size_t(a.colour.width) * a.colour.height;
    REQUIRE(a.colour.pixels.size() == d.pixels * 4);
    REQUIRE(b.colour.pixels.size() == d.pixels * 4);
    REQUIRE(a.depth.pixels.size() == d.pixels);
    REQUIRE(b.depth.pixels.size() == d.pixels);
    REQUIRE(a.triangle.size() == d.pixels);
    REQUIRE(b.triangle.size() == d.pixels);
    const uint32_t none = 0xFFFFFFFFu;
    for (size_t p = 0; p < d.pixels; ++p) {
        uint32_t ta = a.triangle[p], tb = b.triangle[p];
        if (ta != tb) {
            ++d.owner_mismatch;
            if (tb == none)
                ++d.only_a;
            else if (ta == none)
                ++d.only_b;
            else
                ++d.other_triangle;
        }
        bool nan = false;
        float worst = 0.0f;
        for (int c = 0; c < 4; ++c) {
            float x = a.colour.pixels[p * 4 + c], y = b.colour.pixels[p * 4 + c];
            if (std::isnan(x) || std::isnan(y))
                nan = true;
            else
                worst = std::max(worst, std::fabs(x - y));
        }
        d.colour_nan += nan;
        d.colour_over += nan || worst > colour_tolerance;
        d.max_colour = std::max(d.max_colour, worst);
        float za = a.depth.pixels[p], zb = b.depth.pixels[p];
        if (std::isnan(za) || std::isnan(zb)) {
            ++d.depth_nan;
            ++d.depth_over;
        } else {
            float dz = std::fabs(za - zb);
            d.max_depth = std::max(d.max_depth, dz);
            d.depth_over += dz > depth_tolerance;
        }
    }
    return d;
}

inline bool identical(const clshade::Frame& a, const clshade::Frame& b) {
    return a.colour.pixels == b.colour.pixels && a.depth.pixels == b.depth.pixels && a.triangle == b.triangle;
}

}  // namespace test
