// cl.hpp (internal): the one place that configures the OpenCL C++ bindings, plus the
// device and program helpers. OpenCL failures become clshade::DeviceError naming the
// call and the error; build failures become KernelBuildError with the build log.
#pragma once

#define CL_HPP_ENABLE_EXCEPTIONS
#define CL_HPP_TARGET_OPENCL_VERSION 120
#define CL_HPP_MINIMUM_OPENCL_VERSION 120
#include <CL/opencl.hpp>

#include <memory>
#include <string>

#include "clshade/errors.hpp"
#include "clshade/renderer.hpp"

namespace clshade {

// "CL_OUT_OF_RESOURCES" for -5, etc.
const char* cl_error_name(cl_int err);
// A DeviceError for a failed OpenCL call.
DeviceError cl_failure(const std::string& call, cl_int err);

// The device spec asked for, or CLSHADE_DEVICE when it is empty ("" if that is unset).
std::string device_spec(const std::string& requested);
// The device a spec ("cpu", "gpu", "P:D", "" for the default; device_spec applied)
// names. Throws InputError for a malformed spec and DeviceError when there is no such
// device.
cl::Device select_device(const std::string& spec);
DeviceInfo describe_device(const cl::Device& device, int platform, int index);

// What clshade's program is built for: the kernels' target (CLS_TARGET_CPU,
// kernels/target.h), CLS_LANES, CLS_RASTER_ROWS and CLS_TEXTURES (kernels/common.h: 0
// a program without the texture and alpha-test paths, for scenes with neither; 1 with
// them; 2 with them and PBR materials).
constexpr int kProgramPlain = 0, kProgramTextures = 1, kProgramPbr = 2;
struct ProgramOptions {
    bool cpu_target = true;
    int lanes = 16, raster_rows = 16;
    int textures = kProgramTextures;
};
// Build clshade's program for `device`. The source is the copy embedded at build time,
// or kernels/clshade.cl under $CLSHADE_KERNEL_DIR if set.
cl::Program build_program(const cl::Context& context, const cl::Device& device, const ProgramOptions& options);
// build_program, once per context, device, options and source: renderers opened on one
// context share the program while any of them holds it. A program built before (by this
// or another process) is loaded from the program cache (cl/program_cache.hpp).
std::shared_ptr<const cl::Program> shared_program(const cl::Context& context, const cl::Device& device,
                                                  const ProgramOptions& options);
// Put a shared_program()'s binary in the program cache, once its kernels have run (PoCL
// compiles each kernel for its work-group size at its first launch, and the binary
// holds what was compiled by then). Only a program built from source is stored, once,
// and not on PoCL (program.cpp says why); `again` stores it whatever came before
// (clshade warmup, after every variant ran). Returns whether it was written now.
bool keep_program_binary(const std::shared_ptr<const cl::Program>& program, bool again = false);
// Was a shared_program() loaded from the program cache (for tests)?
bool program_from_cache(const std::shared_ptr<const cl::Program>& program);

// Run f, turning OpenCL C++ exceptions into DeviceError naming the call.
template <typename F>
void cl_guard(F&& f) {
    try {
        f();
    } catch (const cl::Error& e) {
        throw cl_failure(e.what(), e.err());
    }
}

}  // namespace clshade
