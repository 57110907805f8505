// program.cpp: building the kernel program. Options come from device queries: the
// lane width, and correctly rounded division where the device offers it (the shared
// position path divides, and must round like the host).
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <tuple>
#include <fstream>
#include <sstream>
#include <regex>

#include "cl/cl.hpp"
#include "cl/program_cache.hpp"

namespace clshade {

extern const char* const kEmbeddedKernelSource;  // generated at build time

namespace {

struct ErrorName {
    cl_int code;
    const char* name;
};

const ErrorName kErrorNames[] = {
    {0, "CL_SUCCESS"},
    {-1, "CL_DEVICE_NOT_FOUND"},
    {-2, "CL_DEVICE_NOT_AVAILABLE"},
    {-3, "CL_COMPILER_NOT_AVAILABLE"},
    {-4, "CL_MEM_OBJECT_ALLOCATION_FAILURE"},
    {-5, "CL_OUT_OF_RESOURCES"},
    {-6, "CL_OUT_OF_HOST_MEMORY"},
    {-7, "CL_PROFILING_INFO_NOT_AVAILABLE"},
    {-11, "CL_BUILD_PROGRAM_FAILURE"},
    {-30, "CL_INVALID_VALUE"},
    {-32, "CL_INVALID_PLATFORM"},
    {-33, "CL_INVALID_DEVICE"},
    {-34, "CL_INVALID_CONTEXT"},
    {-36, "CL_INVALID_COMMAND_QUEUE"},
    {-38, "CL_INVALID_MEM_OBJECT"},
    {-43, "CL_INVALID_BUILD_OPTIONS"},
    {-44, "CL_INVALID_PROGRAM"},
    {-45, "CL_INVALID_PROGRAM_EXECUTABLE"},
    {-46, "CL_INVALID_KERNEL_NAME"},
    {-48, "CL_INVALID_KERNEL"},
    {-49, "CL_INVALID_ARG_INDEX"},
    {-50, "CL_INVALID_ARG_VALUE"},
    {-51, "CL_INVALID_ARG_SIZE"},
    {-52, "CL_INVALID_KERNEL_ARGS"},
    {-53, "CL_INVALID_WORK_DIMENSION"},
    {-54, "CL_INVALID_WORK_GROUP_SIZE"},
    {-55, "CL_INVALID_WORK_ITEM_SIZE"},
    {-56, "CL_INVALID_GLOBAL_OFFSET"},
    {-58, "CL_INVALID_EVENT"},
    {-59, "CL_INVALID_OPERATION"},
    {-61, "CL_INVALID_BUFFER_SIZE"},
    {-63, "CL_INVALID_GLOBAL_WORK_SIZE"},
    {-1001, "CL_PLATFORM_NOT_FOUND_KHR"},
};

}  // namespace

const char* cl_error_name(cl_int err) {
    for (const ErrorName& e : kErrorNames)
        if (e.code == err) return e.name;
    return "unknown OpenCL error";
}

DeviceError cl_failure(const std::string& call, cl_int err) {
    return DeviceError(call + " failed: " + cl_error_name(err) + " (" + std::to_string(err) + ")");
}

namespace {

// The kernel source and build options for a device, and where the source came from.
struct ProgramSource {
    std::string text, options, origin;
    std::string variant;  // the kernel that names the variant (kernels/clshade.cl)
};

bool is_pocl(const cl::Device& device) {
    const std::string platform = cl::Platform(device.getInfo<CL_DEVICE_PLATFORM>()).getInfo<CL_PLATFORM_NAME>();
    return platform.find("Portable Computing Language") != std::string::npos;
}

ProgramSource program_source(const cl::Device& device, const ProgramOptions& o) {
    std::string cver = device.getInfo<CL_DEVICE_OPENCL_C_VERSION>();
    std::smatch m;
    if (!std::regex_search(cver, m, std::regex(R"(OpenCL C (\d+)\.(\d+))")) ||
        std::stoi(m[1]) * 10 + std::stoi(m[2]) < 12) {
        throw DeviceError("device \"" + device.getInfo<CL_DEVICE_NAME>() + "\" offers \"" + cver +
                          "\"; clshade needs OpenCL C 1.2");
    }
    // Argument info: the host checks every kernel's signature against its own (kernel.hpp).
    std::string options = "-cl-std=CL1.2 -cl-kernel-arg-info -DCLS_TARGET_CPU=" + std::to_string(int(o.cpu_target)) +
                          " -DCLS_LANES=" + std::to_string(o.lanes) +
                          " -DCLS_RASTER_ROWS=" + std::to_string(o.raster_rows) +
                          " -DCLS_TEXTURES=" + std::to_string(o.textures);
    if (device.getInfo<CL_DEVICE_SINGLE_FP_CONFIG>() & CL_FP_CORRECTLY_ROUNDED_DIVIDE_SQRT) {
        options += " -cl-fp32-correctly-rounded-divide-sqrt";
    }
    // PoCL's clang notes every call that passes a float16 on a CPU without AVX-512
    // ("changes the ABI": 328 warnings, printed on a cold start), and takes no -Wno-
    // option. Caller and callee are compiled together for the same CPU, so the ABI
    // cannot differ; tests/test_kernel_args.cpp builds without -w and finds no other.
    if (is_pocl(device)) options += " -w";
    std::string source = kEmbeddedKernelSource, origin = "embedded kernels/clshade.cl";
    if (const char* dir = std::getenv("CLSHADE_KERNEL_DIR")) {
        // For debugging kernels without rebuilding: the stage files are read from disk
        // (the path may not contain spaces: build options are split on them).
        origin = std::string(dir) + "/clshade.cl";
        std::ifstream in(origin);
        if (!in) throw DeviceError("CLSHADE_KERNEL_DIR: cannot read " + origin);
        std::stringstream ss;
        ss << in.rdbuf();
        source = ss.str();
        options += " -I " + std::string(dir);
    }
    const std::string variant = "cls_variant_target" + std::to_string(int(o.cpu_target)) + "_lanes" +
                                std::to_string(o.lanes) + "_rows" + std::to_string(o.raster_rows) + "_textures" +
                                std::to_string(o.textures);
    return ProgramSource{source, options, origin, variant};
}

cl::Program build_from_source(const cl::Context& context, const cl::Device& device, const ProgramSource& src) {
    const std::string& options = src.options;
    const std::string& origin = src.origin;
    cl::Program program(context, src.text);
    try {
        program.build(std::vector<cl::Device>{device}, options.c_str());
    } catch (const cl::BuildError& e) {
        std::string log;
        for (const auto& entry : e.getBuildLog()) log += entry.second;
        throw KernelBuildError("building " + origin + " for \"" + device.getInfo<CL_DEVICE_NAME>() + "\" with \"" +
                                   options + "\" failed:\n" + log,
                               options, log);
    } catch (const cl::Error& e) {
        std::string log = program.getBuildInfo<CL_PROGRAM_BUILD_LOG>(device);
        throw KernelBuildError("building " + origin + " failed: " + cl_error_name(e.err()) + "\n" + log, options, log);
    }
    return program;
}

// The program from the cache's binary, if there is one the driver takes.
std::optional<cl::Program> build_from_binary(const cl::Context& context, const cl::Device& device,
                                             const ProgramSource& src, const ProgramCacheEntry& entry) {
    std::optional<std::vector<unsigned char>> binary = load_program_binary(entry);
    if (!binary) return std::nullopt;
    try {
        std::vector<cl_int> status;
        cl::Program program(context, {device}, cl::Program::Binaries{*binary}, &status);
        program.build(std::vector<cl::Device>{device}, src.options.c_str());
        // A binary of another variant (under this one's identity) is not this program.
        const std::string names = ";" + program.getInfo<CL_PROGRAM_KERNEL_NAMES>() + ";";
        if (names.find(";" + src.variant + ";") == std::string::npos) return std::nullopt;
        return program;
    } catch (const cl::Error&) {
        return std::nullopt;  // refused (another driver build, a damaged binary): from source
    }
}

}  // namespace

cl::Program build_program(const cl::Context& context, const cl::Device& device, const ProgramOptions& options) {
    return build_from_source(context, device, program_source(device, options));
}

namespace {

// The programs alive in this process. A program retains its context, so while an
// entry's program is alive its context handle cannot be reused by another context; an
// entry no renderer holds any more is dead, and rebuilt (or loaded) if asked for again.
struct LiveProgram {
    std::weak_ptr<const cl::Program> program;
    ProgramCacheEntry entry;
    bool from_cache = false;  // loaded from the cache's binary
    bool kept = false;        // its binary is in the cache (it came from there, or was stored)
    // Stored after its first frames without being asked. Not on PoCL: serializing its
    // program compiles every kernel once more for any work-group size (measured: a cold
    // first render 5.6 s -> 16.5 s); PoCL keeps its own kernel cache, and `clshade
    // warmup` fills clshade's.
    bool store_unasked = true;
};
using LiveKey = std::tuple<cl_context, cl_device_id, std::string, std::string>;
std::mutex live_lock;
std::map<LiveKey, LiveProgram> live;

}  // namespace

std::shared_ptr<const cl::Program> shared_program(const cl::Context& context, const cl::Device& device,
                                                  const ProgramOptions& options) {
    ProgramSource src = program_source(device, options);
    LiveKey key{context(), device(), src.options, src.text};
    std::lock_guard<std::mutex> hold(live_lock);
    for (auto it = live.begin(); it != live.end();) it = it->second.program.expired() ? live.erase(it) : std::next(it);
    if (auto it = live.find(key); it != live.end()) return it->second.program.lock();
    LiveProgram entry{{}, program_cache_entry(device, src.text, src.options)};
    entry.store_unasked = !is_pocl(device);
    std::shared_ptr<const cl::Program> program;
    if (std::optional<cl::Program> cached = build_from_binary(context, device, src, entry.entry)) {
        program = std::make_shared<const cl::Program>(std::move(*cached));
        entry.kept = entry.from_cache = true;
    } else {
        program = std::make_shared<const cl::Program>(build_from_source(context, device, src));
    }
    entry.program = program;
    live[key] = std::move(entry);
    return program;
}

bool program_from_cache(const std::shared_ptr<const cl::Program>& program) {
    std::lock_guard<std::mutex> hold(live_lock);
    for (auto& [key, entry] : live)
        if (entry.program.lock() == program) return entry.from_cache;
    return false;
}

bool keep_program_binary(const std::shared_ptr<const cl::Program>& program, bool again) {
    std::lock_guard<std::mutex> hold(live_lock);
    for (auto& [key, entry] : live) {
        if (entry.program.lock() != program) continue;
        if (!again && (entry.kept || !entry.store_unasked)) return false;
        entry.kept = store_program_binary(entry.entry, *program) || entry.kept;
        return entry.kept;
    }
    return false;
}

}  // namespace clshade
