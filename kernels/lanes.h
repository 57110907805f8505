/* lanes.h (kernels only): the lane width of the hot kernels, chosen per device at build
 * time with -DCLS_LANES=N (16 on CPU devices, where one work-item runs 16 pixels as
 * explicit vectors; 1 on GPUs, one pixel per work-item). The kernels are written once on
 * these typedefs. Comparisons yield masks usable by select() and & for every width. */
#ifndef CLSHADE_LANES_H
#define CLSHADE_LANES_H

#ifndef CLS_LANES
#define CLS_LANES 1
#endif

#if CLS_LANES == 1
typedef int intN;
typedef uint uintN;
typedef long longN;
typedef float floatN;
typedef uchar ucharN;
#define CLS_LANE_IDS 0
#define convert_intN convert_int
#define convert_intN_sat convert_int_sat
#define convert_uintN convert_uint
#define convert_floatN convert_float
#define convert_longN convert_long
#define vloadN(i, p) ((p)[i])
#define vstoreN(v, i, p) ((p)[i] = (v))
#define as_intN as_int
#define as_floatN as_float
#elif CLS_LANES == 4
typedef int4 intN;
typedef uint4 uintN;
typedef long4 longN;
typedef float4 floatN;
typedef uchar4 ucharN;
#define CLS_LANE_IDS ((int4)(0, 1, 2, 3))
#define convert_intN convert_int4
#define convert_intN_sat convert_int4_sat
#define convert_uintN convert_uint4
#define convert_floatN convert_float4
#define convert_longN convert_long4
#define vloadN vload4
#define vstoreN vstore4
#define as_intN as_int4
#define as_floatN as_float4
#elif CLS_LANES == 8
typedef int8 intN;
typedef uint8 uintN;
typedef long8 longN;
typedef float8 floatN;
typedef uchar8 ucharN;
#define CLS_LANE_IDS ((int8)(0, 1, 2, 3, 4, 5, 6, 7))
#define convert_intN convert_int8
#define convert_intN_sat convert_int8_sat
#define convert_uintN convert_uint8
#define convert_floatN convert_float8
#define convert_longN convert_long8
#define vloadN vload8
#define vstoreN vstore8
#define as_intN as_int8
#define as_floatN as_float8
#elif CLS_LANES == 16
typedef int16 intN;
typedef uint16 uintN;
typedef long16 longN;
typedef float16 floatN;
typedef uchar16 ucharN;
#define CLS_LANE_IDS ((int16)(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15))
#define convert_intN convert_int16
#define convert_intN_sat convert_int16_sat
#define convert_uintN convert_uint16
#define convert_floatN convert_float16
#define convert_longN convert_long16
#define vloadN vload16
#define vstoreN vstore16
#define as_intN as_int16
#define as_floatN as_float16
#else
#error "CLS_LANES must be 1, 4, 8 or 16"
#endif

/* The lanes of a comparison mask (0 or -1 each) OR-ed together, by halves. */
static inline __attribute__((always_inline)) int cls_or_lanes(intN m) {
#if CLS_LANES == 1
    return m;
#else
#if CLS_LANES == 16
    int8 m8 = m.lo | m.hi;
    int4 m4 = m8.lo | m8.hi;
#elif CLS_LANES == 8
    int4 m4 = m.lo | m.hi;
#elif CLS_LANES == 4
    int4 m4 = m;
#endif
    int2 m2 = m4.lo | m4.hi;
    return m2.x | m2.y;
#endif
}

/* Whether any lane of a comparison mask is set (as any() for masks): PoCL's any() on a
 * vector tests its halves one after another with a branch each, 8 branches and 30
 * instructions for 16 lanes in raster's innermost loop. */
static inline __attribute__((always_inline)) int cls_any_n(intN m) { return cls_or_lanes(m) != 0; }

/* A comparison mask as bits, lane l in bit l. */
static inline __attribute__((always_inline)) uint cls_lane_bits(intN m) {
    return (uint)cls_or_lanes(((intN)(1) << CLS_LANE_IDS) & m);
}
#define CLS_ANY(mask) cls_any_n(mask)

/* The largest lane of v (no NaNs), by halving. */
static inline __attribute__((always_inline)) float cls_hmax_n(floatN v) {
#if CLS_LANES == 16
    float8 v8 = max(v.lo, v.hi);
    float4 v4 = max(v8.lo, v8.hi);
#elif CLS_LANES == 8
    float4 v4 = max(v.lo, v.hi);
#elif CLS_LANES == 4
    float4 v4 = v;
#endif
#if CLS_LANES == 1
    return v;
#else
    float2 v2 = max(v4.lo, v4.hi);
    return max(v2.x, v2.y);
#endif
}

/* Per-lane values live in arrays a[k][CLS_LANES], one row per quantity: fill a row
 * with one vector store. (Filling them lane by lane in a loop over k lets LLVM emit a
 * scatter, which is microcoded and very slow on AMD CPUs.) */
#define CLS_FILL_ROWS(a, rows, value)                                                     \
    do {                                                                                  \
        for (int row_ = 0; row_ < (rows); ++row_) vstoreN((floatN)(value), 0, (a)[row_]); \
    } while (0)

#endif /* CLSHADE_LANES_H */
