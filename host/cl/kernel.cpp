// kernel.cpp: checking a typed kernel's argument list against the program's.
#include "cl/kernel.hpp"

namespace clshade {
namespace {

std::string spell(const std::string& name, const std::string& type, bool global, bool is_const) {
    return std::string(global ? "__global " : "") + (is_const ? "const " : "") + type + " " + name;
}

}  // namespace

size_t round_up(size_t n, size_t multiple) { return (n + multiple - 1) / multiple * multiple; }

void check_kernel_arg_count(const cl::Kernel& kernel, cl_uint count) {
    cl_uint n = kernel.getInfo<CL_KERNEL_NUM_ARGS>();
    if (n != count) {
        throw DeviceError("kernel " + kernel.getInfo<CL_KERNEL_FUNCTION_NAME>() + " takes " + std::to_string(n) +
                          " arguments; the host passes " + std::to_string(count));
    }
}

void check_kernel_arg(const cl::Kernel& kernel, cl_uint index, const char* name, const std::string& type, bool global,
                      bool is_const) {
    cl_kernel_arg_address_qualifier address = 0;
    cl_kernel_arg_type_qualifier qualifiers = 0;
    std::string arg_name, arg_type;
    if (clGetKernelArgInfo(kernel(), index, CL_KERNEL_ARG_ADDRESS_QUALIFIER, sizeof address, &address, nullptr) !=
        CL_SUCCESS) {
        return;  // CL_KERNEL_ARG_INFO_NOT_AVAILABLE: the count is all there is to check
    }
    arg_name = kernel.getArgInfo<CL_KERNEL_ARG_NAME>(index);
    arg_type = kernel.getArgInfo<CL_KERNEL_ARG_TYPE_NAME>(index);
    qualifiers = kernel.getArgInfo<CL_KERNEL_ARG_TYPE_QUALIFIER>(index);
    const bool arg_global = address == CL_KERNEL_ARG_ADDRESS_GLOBAL;
    const bool arg_const = arg_global && (qualifiers & CL_KERNEL_ARG_TYPE_CONST);
    if (arg_name != name || arg_type != type || arg_global != global || arg_const != is_const) {
        throw DeviceError("kernel " + kernel.getInfo<CL_KERNEL_FUNCTION_NAME>() + " argument " + std::to_string(index) +
                          " is `" + spell(arg_name, arg_type, arg_global, arg_const) + "`; the host passes `" +
                          spell(name, type, global, is_const) + "`");
    }
}

}  // namespace clshade
