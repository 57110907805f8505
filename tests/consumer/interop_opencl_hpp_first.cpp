// <CL/opencl.hpp> with its defaults (OpenCL 3.0), then clshade/interop.hpp, in one
// translation unit; interop_opencl_hpp_after.cpp has the other order.
#include <CL/opencl.hpp>
#include <clshade/interop.hpp>

#include <cstdio>

bool interop_compiles_with_opencl_hpp_first() {
    // The C++ wrapper's handles are the interop header's (no device needed: null ones).
    cl::Buffer colour8;
    clshade::DeviceTargets targets;
    targets.colour8 = colour8();
    // The OpenCL library is linked for the user (clGetPlatformIDs through the wrapper).
    std::vector<cl::Platform> platforms;
    cl_int err = cl::Platform::get(&platforms);
    std::printf("consumer: <CL/opencl.hpp> first: %zu OpenCL platform(s) (status %d)\n", platforms.size(), err);
    // And the interop entry points link.
    auto render = &clshade::render_to_device;
    return targets.colour8 == nullptr && render != nullptr;
}
