// test_kernel_args.cpp [cl]: the host's typed kernel argument lists (host/cl/kernel.hpp)
// are checked against the program when a renderer builds it (at its first upload): a
// kernel whose signature drifted from the host's (a renamed, retyped or no longer const
// argument) is refused with both spellings, not run with its arguments in the wrong
// places. And renderers on one context share one built program.
#include <unistd.h>

#include <chrono>
#include <cstdio>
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

// What f() writes to the process's stderr (file descriptor 2), which goes on afterwards.
template <typename F>
std::string capture_stderr(F&& f) {
    std::fflush(stderr);
    FILE* file = std::tmpfile();
    REQUIRE(file);
    const int saved = dup(2);
    REQUIRE(dup2(fileno(file), 2) == 2);
    try {
        f();
    } catch (...) {
        dup2(saved, 2);
        close(saved);
        std::fclose(file);
        throw;
    }
    std::fflush(stderr);
    dup2(saved, 2);
    close(saved);
    std::string text;
    std::rewind(file);
    for (int c; (c = std::fgetc(file)) != EOF;) text += char(c);
    std::fclose(file);
    return text;
}

TEST_CASE("the kernels build without a warning", "[cl][kernel-args]") {
    REQUIRE_CL(test::cl_renderer());
    cl::Device device = clshade::select_device("cpu");
    cl::Context context(device);
    const int textures = GENERATE(clshade::kProgramPbr, clshade::kProgramTextures, clshade::kProgramPlain);
    INFO("CLS_TEXTURES " << textures);
    cl::Program built = clshade::build_program(context, device, {true, 16, 16, textures});
    // The same source, with a comment naming this run so that no driver cache has the
    // build, and a #warning of its own: with clshade's options (PoCL's warnings off:
    // program.cpp) the build says no warning, not even that one; with warnings on it says
    // that one (so warnings are on, and are seen, on this device), and any other is a
    // note of PoCL's on a float16 passed without AVX-512. PoCL 3.1 puts the warnings' text
    // in the log and on stderr on some builds and only clang's count ("1 warning
    // generated.") on others: the count must then be the probe's alone.
    const std::string stamp = std::to_string(std::chrono::steady_clock::now().time_since_epoch().count());
    const std::string source = built.getInfo<CL_PROGRAM_SOURCE>();
    // The build log and what the build printed on stderr (PoCL prints the compiler's
    // warnings there, not into the log).
    auto build_log = [&](const std::string& options, const char* run) {
        cl::Program program(context, "/* build " + stamp + run + " */\n#warning clshade test probe\n" + source);
        const std::string printed = capture_stderr([&] { program.build({device}, options.c_str()); });
        return program.getBuildInfo<CL_PROGRAM_BUILD_LOG>(device) + printed;
    };
    std::string options = built.getBuildInfo<CL_PROGRAM_BUILD_OPTIONS>(device);
    const std::string quiet = build_log(options, "quiet");
    INFO(quiet);
    CHECK(quiet.find("warning") == std::string::npos);
    if (size_t at = options.find(" -w"); at != std::string::npos) options.erase(at, 3);
    const std::string loud = build_log(options, "loud");
    INFO(loud);
    std::istringstream log(loud);
    int probes = 0, abi_notes = 0, generated = -1;  // clang's first "N warning(s) generated."
    for (std::string line; std::getline(log, line);) {
        INFO(line);
        const bool count = line.find("warning generated.") != std::string::npos ||
                           line.find("warnings generated.") != std::string::npos;
        if (count && generated < 0) generated = std::atoi(line.c_str() + line.find_first_of("0123456789"));
        if (line.find("warning:") == std::string::npos) continue;
        if (line.find("clshade test probe") != std::string::npos)
            ++probes;
        else if (line.find("changes the ABI") != std::string::npos)
            ++abi_notes;
        else
            FAIL_CHECK("a warning in the kernels");
    }
    // Warnings were seen: the probe's text (every other warning's text then shows too:
    // each must be an ABI note), or, where the driver prints only clang's count (a warm
    // PoCL cache), a count of the probe and the ABI notes alone.
    CHECK(probes + (generated >= 0) > 0);
    if (probes == 0 && generated >= 0) CHECK(generated == 1 + abi_notes);
}

TEST_CASE("renderers on one context share the built program", "[cl][kernel-args]") {
    REQUIRE_CL(test::cl_renderer());
    cl::Context context(CL_DEVICE_TYPE_CPU);
    cl::Device device = context.getInfo<CL_CONTEXT_DEVICES>().front();
    auto a = clshade::shared_program(context, device, {});
    auto b = clshade::shared_program(context, device, {});
    auto other_lanes = clshade::shared_program(context, device, {true, 4, 1});
    CHECK((*a)() == (*b)());
    CHECK((*a)() != (*other_lanes)());
    cl::Context second(CL_DEVICE_TYPE_CPU);
    CHECK((*clshade::shared_program(second, second.getInfo<CL_CONTEXT_DEVICES>().front(), {}))() != (*a)());
    // The target is the program's too (kernels/target.h): the GPU one on this CPU device.
    auto gpu_target = clshade::shared_program(context, device, {false, 1, 1});
    auto cpu_target = clshade::shared_program(context, device, {true, 1, 1});
    CHECK((*gpu_target)() != (*cpu_target)());
    const std::string gpu_options = gpu_target->getBuildInfo<CL_PROGRAM_BUILD_OPTIONS>(device);
    const std::string cpu_options = cpu_target->getBuildInfo<CL_PROGRAM_BUILD_OPTIONS>(device);
    INFO(gpu_options << "\n" << cpu_options);
    CHECK(gpu_options.find("-DCLS_TARGET_CPU=0") != std::string::npos);
    CHECK(cpu_options.find("-DCLS_TARGET_CPU=1") != std::string::npos);
}
