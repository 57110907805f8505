/* compat.h: lets one header compile both as OpenCL C 1.2 (kernels) and as C++17 (host,
 * reference, tests). It maps the fixed-width integer names, the small float4 type used
 * in buffer structs, a static_assert shim and the CLS_FUNC marker for functions that
 * really are shared (the position path and the coverage rule). Nothing here does math. */
#ifndef CLSHADE_COMPAT_H
#define CLSHADE_COMPAT_H

#ifdef __OPENCL_VERSION__
/* ---- OpenCL C side ---- */
typedef uint uint32_t;
typedef int int32_t;
typedef ushort uint16_t;
typedef long int64_t;
typedef ulong uint64_t;
typedef float4 cls_float4;
#define CLS_FUNC static inline __attribute__((always_inline))
#define CLS_GLOBAL __global
#define CLS_CONST __constant
#define CLS_TABLE __constant
#define CLS_STATIC_ASSERT(cond, msg)
#define cls_make_float4(x, y, z, w) ((float4)((x), (y), (z), (w)))
#define cls_rint(x) rint(x)
#define cls_isfinite(x) isfinite(x)
#define cls_fabs(x) fabs(x)
#define cls_floor(x) floor(x)
#pragma OPENCL FP_CONTRACT OFF

#else
/* ---- C++ side ---- */
#include <cmath>
#include <cstddef>
#include <cstdint>
struct alignas(16) cls_float4 {
    float x, y, z, w;
};
#define CLS_FUNC static inline
#define CLS_GLOBAL
#define CLS_CONST
#define CLS_TABLE static const
#define CLS_STATIC_ASSERT(cond, msg) static_assert(cond, msg)
static inline cls_float4 cls_make_float4(float x, float y, float z, float w) { return cls_float4{x, y, z, w}; }
#define cls_rint(x) std::rint(x)
#define cls_isfinite(x) std::isfinite(x)
#define cls_fabs(x) std::fabs(x)
#define cls_floor(x) std::floor(x)
#endif

#endif /* CLSHADE_COMPAT_H */
