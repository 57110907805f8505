// interop_caller.hpp: the caller of the interop tests (test_interop_*.cpp): an OpenCL
// context and queue of its own, a program of its own (a kernel to run after a render and
// one to run before) and buffers it owns.
#pragma once

#include <vector>

#include "helpers.hpp"

namespace test::interop {

// The caller's OpenCL objects, a program of its own and buffers it owns.
struct Caller : test::CallerOpenCL {
    cl_program program = nullptr;
    std::vector<cl_mem> buffers;
    Caller() {
        // The caller's work after a render (inverting an RGBA8 image) and before one
        // (writing vertex positions).
        const char* src =
            "__kernel void invert(__global const uchar4* in, __global uchar4* out) {\n"
            "    size_t i = get_global_id(0);\n"
            "    out[i] = (uchar4)(255) - in[i];\n"
            "}\n"
            "__kernel void copy4(__global const float4* in, __global float4* out) {\n"
            "    out[get_global_id(0)] = in[get_global_id(0)];\n"
            "}\n";
        cl_int err;
        program = clCreateProgramWithSource(context, 1, &src, nullptr, &err);
        REQUIRE(err == CL_SUCCESS);
        REQUIRE(clBuildProgram(program, 1, &device, "", nullptr, nullptr) == CL_SUCCESS);
    }
    ~Caller() {
        for (cl_mem m : buffers) clReleaseMemObject(m);
        clReleaseProgram(program);
    }
    cl_mem buffer(size_t bytes) {
        cl_int err;
        cl_mem m = clCreateBuffer(context, CL_MEM_READ_WRITE, bytes, nullptr, &err);
        REQUIRE(err == CL_SUCCESS);
        std::vector<unsigned char> junk(bytes, 0xA5);  // what a target holds before
        REQUIRE(clEnqueueWriteBuffer(queue, m, CL_TRUE, 0, bytes, junk.data(), 0, nullptr, nullptr) == CL_SUCCESS);
        buffers.push_back(m);
        return m;
    }
    template <typename T>
    std::vector<T> read(cl_mem m, size_t count) {
        std::vector<T> out(count);
        REQUIRE(clEnqueueReadBuffer(queue, m, CL_TRUE, 0, count * sizeof(T), out.data(), 0, nullptr, nullptr) ==
                CL_SUCCESS);
        return out;
    }
    // invert(in) -> out on `q`, after `after`; returns the kernel's event.
    cl_event invert(cl_command_queue q, cl_mem in, cl_mem out, size_t pixels, cl_event after) {
        cl_int err;
        cl_kernel k = clCreateKernel(program, "invert", &err);
        REQUIRE(err == CL_SUCCESS);
        clSetKernelArg(k, 0, sizeof in, &in);
        clSetKernelArg(k, 1, sizeof out, &out);
        cl_event ev = nullptr;
        REQUIRE(clEnqueueNDRangeKernel(q, k, 1, nullptr, &pixels, nullptr, after ? 1 : 0, after ? &after : nullptr,
                                       &ev) == CL_SUCCESS);
        clReleaseKernel(k);
        return ev;
    }
};

}  // namespace test::interop
