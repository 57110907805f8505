// test_kernel_args.cpp [cl]: the host's typed kernel argument lists (host/cl/kernel.hpp)
// are checked against the program when a renderer builds it (at its first upload): a
// kernel whose signature drifted from the host's (a renamed, retyped or no longer const
// argument) is refused with both spellings, not run with its arguments in the wrong
// places. And renderers on one context share one built program.
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cl/cl.hpp"
#include "helpers.hpp"
#include "scenes.hpp"

namespace fs = std::filesystem;

namespace {

// A copy of kernels/ with one exact fragment of shade_pixels' signature in shade.cl
// replaced (and `prelude` put before the file), read through CLSHADE_KERNEL_DIR while
// the object lives.
struct EditedKernels {
    fs::path dir = fs::path(CLSHADE_TEST_TMP) / "edited-kernels";
    EditedKernels(const std::string& from, const std::string& to, const std::string& prelude = "") {
        fs::remove_all(dir);
        fs::create_directories(dir.parent_path());
        fs::copy(fs::path(CLSHADE_SOURCE_DIR) / "kernels", dir, fs::copy_options::recursive);
        std::ifstream in(dir / "shade.cl");
        std::stringstream ss;
        ss << in.rdbuf();
        std::string text = ss.str();
        const size_t begin = text.find("__kernel void shade_pixels("), end = text.find(") {", begin);
        REQUIRE(end != std::string::npos);
        size_t at = text.find(from, begin);
        REQUIRE(at < end);
        REQUIRE(text.find(from, at + 1) > end);
        text.replace(at, from.size(), to);
        std::ofstream(dir / "shade.cl") << prelude << text;
        setenv("CLSHADE_KERNEL_DIR", dir.c_str(), 1);
    }
    ~EditedKernels() { unsetenv("CLSHADE_KERNEL_DIR"); }
};

// The error of a renderer opened and given a scene (which builds its program).
std::string open_error() {
    try {
        clshade::open_renderer("cpu")->upload(test::base_scene());
    } catch (const clshade::DeviceError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("a kernel whose signature drifted from the host's is refused when the program is built",
          "[cl][kernel-args]") {
    REQUIRE_CL(test::cl_renderer());
    SECTION("renamed") {
        EditedKernels k("uint write_float,", "uint write_floats,", "#define write_float write_floats\n");
        CHECK(open_error() ==
              "kernel shade_pixels argument 7 is `uint write_floats`; the host passes `uint write_float`");
    }
    SECTION("retyped") {
        EditedKernels k("uint write_float,", "int write_float,");
        CHECK(open_error() ==
              "kernel shade_pixels argument 7 is `int write_float`; the host passes `uint write_float`");
    }
    SECTION("no longer const") {
        EditedKernels k("__global const float4* tri_shade", "__global float4* tri_shade");
        CHECK(open_error() ==
              "kernel shade_pixels argument 4 is `__global float4* tri_shade`; the host passes "
              "`__global const float4* tri_shade`");
    }
    SECTION("one argument more") {
        EditedKernels k("uint write_float,", "uint write_float, uint unused,");
        CHECK(open_error() == "kernel shade_pixels takes 12 arguments; the host passes 11");
    }
}

TEST_CASE("the kernels build without a warning", "[cl][kernel-args]") {
    REQUIRE_CL(test::cl_renderer());
    cl::Device device = clshade::select_device("cpu");
    cl::Context context(device);
    const bool textures = GENERATE(true, false);  // both program variants
    INFO("CLS_TEXTURES " << textures);
    cl::Program built = clshade::build_program(context, device, 16, 16, textures);
    // The same source, with a comment naming this run so that no driver cache has the
    // build: with clshade's options (PoCL's warnings off: program.cpp) the log is empty
    // of warnings, and with warnings on every one is a note of PoCL's on a float16
    // passed without AVX-512.
    const std::string stamp = std::to_string(std::chrono::steady_clock::now().time_since_epoch().count());
    const std::string source = built.getInfo<CL_PROGRAM_SOURCE>();
    auto build_log = [&](const std::string& options, const char* run) {
        cl::Program program(context, "/* build " + stamp + run + " */\n" + source);
        program.build(std::vector<cl::Device>{device}, options.c_str());
        return program.getBuildInfo<CL_PROGRAM_BUILD_LOG>(device);
    };
    std::string options = built.getBuildInfo<CL_PROGRAM_BUILD_OPTIONS>(device);
    const std::string quiet = build_log(options, "quiet");
    INFO(quiet);
    CHECK(quiet.find("warning") == std::string::npos);
    if (size_t at = options.find(" -w"); at != std::string::npos) options.erase(at, 3);
    std::istringstream log(build_log(options, "loud"));
    int notes = 0;
    for (std::string line; std::getline(log, line);) {
        if (line.find("warning:") == std::string::npos) continue;
        INFO(line);
        CHECK(line.find("changes the ABI") != std::string::npos);
        ++notes;
    }
    INFO(notes << " ABI notes");
    SUCCEED();
}

TEST_CASE("renderers on one context share the built program", "[cl][kernel-args]") {
    REQUIRE_CL(test::cl_renderer());
    cl::Context context(CL_DEVICE_TYPE_CPU);
    cl::Device device = context.getInfo<CL_CONTEXT_DEVICES>().front();
    auto a = clshade::shared_program(context, device, 16, 16);
    auto b = clshade::shared_program(context, device, 16, 16);
    auto other_lanes = clshade::shared_program(context, device, 4, 1);
    CHECK((*a)() == (*b)());
    CHECK((*a)() != (*other_lanes)());
    cl::Context second(CL_DEVICE_TYPE_CPU);
    CHECK((*clshade::shared_program(second, second.getInfo<CL_CONTEXT_DEVICES>().front(), 16, 16))() != (*a)());
}
