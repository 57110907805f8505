// kernel.hpp (internal): device buffers of typed elements, and kernels launched with a
// typed argument list. A Kernel<Args...> names its arguments as the kernel source
// does; on construction the program's argument info (built with -cl-kernel-arg-info)
// is checked against the list, argument by argument (name, type and const), so a host
// and a kernel that drift apart fail when the renderer opens, not with a wrong image.
#pragma once

#include <algorithm>
#include <array>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "cl/cl.hpp"
#include "shared/types.h"

namespace clshade {

// A device buffer of T that grows to the largest count asked of it (its contents are
// then undefined). Never empty: OpenCL refuses zero-sized buffers.
template <typename T>
class DeviceArray {
  public:
    using value_type = T;
    // The smallest buffer made: room for one float4, whatever T.
    static constexpr size_t kMinBytes = 16;
    // What reserve(count) allocates.
    static uint64_t bytes_for(uint64_t count) { return std::max<uint64_t>(count * sizeof(T), kMinBytes); }
    DeviceArray& reserve(const cl::Context& context, size_t count) {
        const size_t bytes = size_t(bytes_for(count));
        if (bytes > bytes_) {
            buffer_ = cl::Buffer(context, CL_MEM_READ_WRITE, bytes);
            bytes_ = bytes;
        }
        return *this;
    }
    const cl::Buffer& buffer() const { return buffer_; }

  private:
    cl::Buffer buffer_;
    size_t bytes_ = 0;
};

// An argument `__global T*` (T const for `__global const T*`), made from a DeviceArray.
template <typename T>
struct Global {
    Global(const DeviceArray<std::remove_const_t<T>>& array) : buffer(array.buffer()) {}  // NOLINT: implicit by design
    explicit Global(const cl::Buffer& b) : buffer(b) {}                                   // a buffer of the caller's
    const cl::Buffer& buffer;
};

// The OpenCL C spelling of a host type, as CL_KERNEL_ARG_TYPE_NAME reports it.
template <typename T>
struct ClTypeName;
#define CLSHADE_CL_TYPE_NAME(T, name)              \
    template <>                                    \
    struct ClTypeName<T> {                         \
        static constexpr const char* value = name; \
    }
CLSHADE_CL_TYPE_NAME(cl_uint, "uint");
CLSHADE_CL_TYPE_NAME(cl_uchar, "uchar");
CLSHADE_CL_TYPE_NAME(cl_float, "float");
CLSHADE_CL_TYPE_NAME(cls_float4, "float4");
CLSHADE_CL_TYPE_NAME(cl_uchar4, "uchar4");
CLSHADE_CL_TYPE_NAME(cl_uint2, "uint2");
CLSHADE_CL_TYPE_NAME(ClsView, "ClsView");
CLSHADE_CL_TYPE_NAME(ClsVertexIn, "ClsVertexIn");
CLSHADE_CL_TYPE_NAME(ClsVertexAttr, "ClsVertexAttr");
CLSHADE_CL_TYPE_NAME(ClsTriangleIn, "ClsTriangleIn");
CLSHADE_CL_TYPE_NAME(ClsObject, "ClsObject");
CLSHADE_CL_TYPE_NAME(ClsMaterial, "ClsMaterial");
CLSHADE_CL_TYPE_NAME(ClsTexture, "ClsTexture");
CLSHADE_CL_TYPE_NAME(ClsLight, "ClsLight");
CLSHADE_CL_TYPE_NAME(ClsVertexOut, "ClsVertexOut");
CLSHADE_CL_TYPE_NAME(ClsTriShade, "ClsTriShade");
CLSHADE_CL_TYPE_NAME(ClsSetupTri, "ClsSetupTri");
CLSHADE_CL_TYPE_NAME(ClsStats, "ClsStats");
#undef CLSHADE_CL_TYPE_NAME

// How one host argument type appears in a kernel signature.
template <typename T>
struct ClArg {
    static std::string type() { return ClTypeName<T>::value; }
    static constexpr bool global = false, is_const = false;
    static void set(cl::Kernel& k, cl_uint i, const T& value) { k.setArg(i, value); }
};
template <typename T>
struct ClArg<Global<T>> {
    static std::string type() { return std::string(ClTypeName<std::remove_const_t<T>>::value) + "*"; }
    static constexpr bool global = true, is_const = std::is_const_v<T>;
    static void set(cl::Kernel& k, cl_uint i, const Global<T>& g) { k.setArg(i, g.buffer); }
};

// The launches of one view, each with the stage it belongs to, for the per-stage times.
using StageEvents = std::vector<std::pair<std::string, cl::Event>>;

// Where a stage enqueues its work.
struct Queue {
    cl::Context context;
    cl::Device device;
    cl::CommandQueue queue;
    size_t local_size = 0;          // for 1-D kernels over items, clamped to each kernel; 0: the kernel's own
    StageEvents* events = nullptr;  // the view being enqueued (null: not recorded)
};

// Checks that `kernel`'s argument `index` is `name` of `type` (empty when the program
// has no argument info); throws DeviceError saying how they differ.
void check_kernel_arg(const cl::Kernel& kernel, cl_uint index, const char* name, const std::string& type, bool global,
                      bool is_const);
void check_kernel_arg_count(const cl::Kernel& kernel, cl_uint count);
size_t round_up(size_t n, size_t multiple);

// Zeroes the first `count` elements (rounded up to whole 4-byte words).
template <typename T>
void fill_zero(Queue& q, DeviceArray<T>& array, size_t count) {
    q.queue.enqueueFillBuffer(array.buffer(), cl_uint(0), 0, round_up(count * sizeof(T), 4));
}

// `data` into `to`, grown to hold it. With CL_FALSE, `data` must stay alive until the
// queue has finished.
template <typename T>
void write_array(Queue& q, DeviceArray<T>& to, const std::vector<T>& data, cl_bool blocking) {
    to.reserve(q.context, data.size());
    if (!data.empty()) q.queue.enqueueWriteBuffer(to.buffer(), blocking, 0, data.size() * sizeof(T), data.data());
}

// Work-group size of 1-D kernels over items unless the caller or the kernel names one.
constexpr size_t kDefaultLocalSize = 64;

template <typename... Args>
class Kernel {
  public:
    using Names = std::array<const char*, sizeof...(Args)>;
    // default_local: the work-group size of operator()'s launches where the queue names none.
    Kernel(const cl::Program& program, const cl::Device& device, const char* stage, const char* name,
           const Names& names, size_t default_local = kDefaultLocalSize)
        : kernel_(program, name),
          stage_(stage),
          max_local_(kernel_.getWorkGroupInfo<CL_KERNEL_WORK_GROUP_SIZE>(device)),
          default_local_(default_local) {
        check_kernel_arg_count(kernel_, cl_uint(sizeof...(Args)));
        check(names, std::index_sequence_for<Args...>{});
    }

    // n work-items in work-groups of the queue's local size, or the kernel's default
    // (clamped to the kernel).
    void operator()(Queue& q, size_t n, const Args&... args) { launch(q, n, local_size(q), args...); }

    // n work-items in work-groups of exactly `local`.
    void launch(Queue& q, size_t n, size_t local, const Args&... args) {
        if (n == 0) return;
        cl_uint i = 0;
        (ClArg<Args>::set(kernel_, i++, args), ...);
        cl::Event event;
        q.queue.enqueueNDRangeKernel(kernel_, cl::NullRange, cl::NDRange(round_up(n, local)), cl::NDRange(local),
                                     nullptr, &event);
        if (q.events) q.events->emplace_back(stage_, event);
    }

    size_t max_local_size() const { return max_local_; }

  private:
    template <size_t... I>
    void check(const Names& names, std::index_sequence<I...>) {
        (check_kernel_arg(kernel_, cl_uint(I), names[I], ClArg<Args>::type(), ClArg<Args>::global,
                          ClArg<Args>::is_const),
         ...);
    }
    size_t local_size(const Queue& q) const {
        return std::max<size_t>(1, std::min(q.local_size ? q.local_size : default_local_, max_local_));
    }

    cl::Kernel kernel_;
    const char* stage_;
    size_t max_local_, default_local_;
};

}  // namespace clshade
