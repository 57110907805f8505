// device.cpp: OpenCL platforms and devices: listing, describing, and choosing one by
// the --device spec.
#include <cstdlib>
#include <regex>

#include "cl/cl.hpp"

namespace clshade {
namespace {

// All platforms' devices, in platform order; an ICD loader with no platforms is "none".
std::vector<std::vector<cl::Device>> all_devices() {
    std::vector<cl::Platform> platforms;
    cl_uint n = 0;
    cl_int err = clGetPlatformIDs(0, nullptr, &n);
    if (err == -1001 /* CL_PLATFORM_NOT_FOUND_KHR */ || n == 0) return {};
    if (err != CL_SUCCESS) throw cl_failure("clGetPlatformIDs", err);
    cl::Platform::get(&platforms);
    std::vector<std::vector<cl::Device>> out;
    for (cl::Platform& p : platforms) {
        std::vector<cl::Device> devices;
        try {
            p.getDevices(CL_DEVICE_TYPE_ALL, &devices);
        } catch (const cl::Error& e) {
            if (e.err() != CL_DEVICE_NOT_FOUND) throw;
        }
        out.push_back(devices);
    }
    return out;
}

bool is_type(const cl::Device& d, cl_device_type t) { return (d.getInfo<CL_DEVICE_TYPE>() & t) != 0; }

}  // namespace

DeviceInfo describe_device(const cl::Device& d, int platform, int index) {
    DeviceInfo info;
    info.platform = platform;
    info.device = index;
    info.platform_name = cl::Platform(d.getInfo<CL_DEVICE_PLATFORM>()).getInfo<CL_PLATFORM_NAME>();
    info.name = d.getInfo<CL_DEVICE_NAME>();
    cl_device_type t = d.getInfo<CL_DEVICE_TYPE>();
    info.type = (t & CL_DEVICE_TYPE_GPU)           ? "GPU"
                : (t & CL_DEVICE_TYPE_CPU)         ? "CPU"
                : (t & CL_DEVICE_TYPE_ACCELERATOR) ? "accelerator"
                                                   : "other";
    info.version = d.getInfo<CL_DEVICE_VERSION>();
    info.opencl_c_version = d.getInfo<CL_DEVICE_OPENCL_C_VERSION>();
    info.driver = d.getInfo<CL_DRIVER_VERSION>();
    info.compute_units = d.getInfo<CL_DEVICE_MAX_COMPUTE_UNITS>();
    info.global_memory = d.getInfo<CL_DEVICE_GLOBAL_MEM_SIZE>();
    info.local_memory = d.getInfo<CL_DEVICE_LOCAL_MEM_SIZE>();
    info.max_work_group_size = d.getInfo<CL_DEVICE_MAX_WORK_GROUP_SIZE>();
    std::string ext = d.getInfo<CL_DEVICE_EXTENSIONS>();
    info.int64_atomics = ext.find("cl_khr_int64_base_atomics") != std::string::npos;
    return info;
}

std::vector<DeviceInfo> list_devices() {
    try {
        std::vector<DeviceInfo> out;
        auto platforms = all_devices();
        for (size_t p = 0; p < platforms.size(); ++p) {
            for (size_t d = 0; d < platforms[p].size(); ++d)
                out.push_back(describe_device(platforms[p][d], int(p), int(d)));
        }
        return out;
    } catch (const cl::Error& e) {
        throw cl_failure(e.what(), e.err());
    }
}

std::string device_spec(const std::string& requested) {
    if (!requested.empty()) return requested;
    const char* env = std::getenv("CLSHADE_DEVICE");
    return env ? env : "";
}

cl::Device select_device(const std::string& requested) {
    const std::string spec = device_spec(requested);
    try {
        auto platforms = all_devices();
        auto first_of = [&](cl_device_type t) -> const cl::Device* {
            for (auto& p : platforms)
                for (auto& d : p)
                    if (is_type(d, t)) return &d;
            return nullptr;
        };
        std::smatch m;
        if (spec.empty()) {
            // Default: a GPU if there is one, else a CPU device, else anything.
            for (cl_device_type t : {cl_device_type(CL_DEVICE_TYPE_GPU), cl_device_type(CL_DEVICE_TYPE_CPU),
                                     cl_device_type(CL_DEVICE_TYPE_ALL)}) {
                if (const cl::Device* d = first_of(t)) return *d;
            }
            throw DeviceError("no OpenCL device found (is an OpenCL driver such as pocl-opencl-icd installed?)");
        }
        if (spec == "cpu" || spec == "gpu") {
            if (const cl::Device* d = first_of(spec == "cpu" ? CL_DEVICE_TYPE_CPU : CL_DEVICE_TYPE_GPU)) return *d;
            throw DeviceError("no OpenCL " + std::string(spec == "cpu" ? "CPU" : "GPU") +
                              " device found (see `clshade devices`)");
        }
        if (std::regex_match(spec, m, std::regex(R"((\d+):(\d+))"))) {
            size_t p = std::stoul(m[1]), d = std::stoul(m[2]);
            if (p >= platforms.size() || d >= platforms[p].size()) {
                throw DeviceError("no OpenCL device " + spec + " (see `clshade devices`)");
            }
            return platforms[p][d];
        }
    } catch (const cl::Error& e) {
        throw cl_failure(e.what(), e.err());
    }
    throw InputError("device \"" + spec +
                     "\" is not one of cpu, gpu, reference, or P:D (platform:device, see `clshade devices`)");
}

}  // namespace clshade
