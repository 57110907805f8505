/* targets/cpu.h (kernels only; target.h): CPU devices. One work-item runs CLS_LANES
 * items as explicit vectors. The hardware prefetcher follows the streams (positions,
 * ids) but not the records the stages read scattered by index, nor the lines they are
 * about to write, so the stages ask for those ahead. The distances were each the best
 * of the bench's trials (bench/RESULTS.md says how to rerun them). */
#ifndef CLSHADE_TARGET_CPU_H
#define CLSHADE_TARGET_CPU_H

#define CLS_PREFETCH 1
#define cls_prefetch(p) __builtin_prefetch(p)
#define cls_prefetch_write(p) __builtin_prefetch((p), 1)
#define CLS_CACHE_LINE 64u

/* Every line of the `bytes` bytes at p, to be written. */
CLS_ALWAYS_INLINE void cls_prefetch_lines_write(__global const void* p, uint bytes) {
    for (uint b = 0; b < bytes; b += CLS_CACHE_LINE) cls_prefetch_write((__global const char*)p + b);
}

/* The lines of a record of `bytes` bytes (up to three lines: its first, middle and last
 * byte's), to be read or written. */
CLS_ALWAYS_INLINE void cls_prefetch_record(__global const void* p, uint bytes) {
    __global const char* record = (__global const char*)p;
    cls_prefetch(record);
    cls_prefetch(record + bytes / 2u);
    cls_prefetch(record + bytes - 1u);
}
CLS_ALWAYS_INLINE void cls_prefetch_record_write(__global const void* p, uint bytes) {
    __global const char* record = (__global const char*)p;
    cls_prefetch_write(record);
    cls_prefetch_write(record + bytes / 2u);
    cls_prefetch_write(record + bytes - 1u);
}

/* In blocks of CLS_LANES items: */
#define CLS_VERTEX_AHEAD 4u          /* vertex_items: the records it writes (each store waited for its line) */
#define CLS_SETUP_AHEAD 4u           /* setup_items: the pieces' slots it writes */
#define CLS_SHADE_TRIANGLES_AHEAD 2u /* shade_triangle_items: the vertices and pieces it reads */
#define CLS_SHADE_AHEAD 4u           /* shade_pixel_items: the shading records, scattered by triangle */
/* shade_pixel_items: the ids it reads and the colours it writes. A work-group's 4 KB of
 * ids, the other thread taking the next, is too short a stream for the hardware. */
#define CLS_SHADE_IDS_AHEAD 16u
/* raster_pass, in places of a tile's list: the pieces' records, scattered through memory. */
#define CLS_RASTER_AHEAD 12u

/* Binning's work-items take the chunks interleaved (bin.cl, chunk_of_item): PoCL's CPU
 * device hands one thread the first half of a kernel this small in one go, and so the
 * two threads get chunks from all over the scene rather than its two halves. */
#define CLS_INTERLEAVE_CHUNKS 1

/* 16 lanes and clang's vector shuffles: rows and records transposed in registers. */
#if CLS_LANES == 16 && defined(__clang__)
#define CLS_SHUFFLE16 1
/* The rows of the 16 triangles tris[0..16) as vectors (vertex k's x[k], y[k], z[k],
 * w[k] on every lane), by shuffles of their vertices' float4 in registers: through
 * private memory lane by lane (cls_gather_clip), each row's load waits for the 16
 * narrow stores that built it. */
CLS_ALWAYS_INLINE void cls_gather_rows16(__global const float4* clip_pos, __global const ClsTriangleIn* tris,
                                         float16* x, float16* y, float16* z, float16* w) {
    uint v[3][16];
    for (int l = 0; l < 16; ++l) {
        const ClsTriangleIn t = tris[l];
        v[0][l] = t.v0, v[1][l] = t.v1, v[2][l] = t.v2;
    }
    for (int k = 0; k < 3; ++k) {
        /* q[j]: the float4 of lanes 4j .. 4j + 3 one after another. */
        float16 q[4];
        for (int j = 0; j < 4; ++j)
            q[j] = (float16)(clip_pos[v[k][4 * j]], clip_pos[v[k][4 * j + 1]], clip_pos[v[k][4 * j + 2]],
                             clip_pos[v[k][4 * j + 3]]);
        /* Lanes 0-7's x then y, and z then w; the same of lanes 8-15; then the rows. */
        const float16 xy_lo =
            __builtin_shufflevector(q[0], q[1], 0, 4, 8, 12, 16, 20, 24, 28, 1, 5, 9, 13, 17, 21, 25, 29);
        const float16 zw_lo =
            __builtin_shufflevector(q[0], q[1], 2, 6, 10, 14, 18, 22, 26, 30, 3, 7, 11, 15, 19, 23, 27, 31);
        const float16 xy_hi =
            __builtin_shufflevector(q[2], q[3], 0, 4, 8, 12, 16, 20, 24, 28, 1, 5, 9, 13, 17, 21, 25, 29);
        const float16 zw_hi =
            __builtin_shufflevector(q[2], q[3], 2, 6, 10, 14, 18, 22, 26, 30, 3, 7, 11, 15, 19, 23, 27, 31);
        x[k] = __builtin_shufflevector(xy_lo, xy_hi, 0, 1, 2, 3, 4, 5, 6, 7, 16, 17, 18, 19, 20, 21, 22, 23);
        y[k] = __builtin_shufflevector(xy_lo, xy_hi, 8, 9, 10, 11, 12, 13, 14, 15, 24, 25, 26, 27, 28, 29, 30, 31);
        z[k] = __builtin_shufflevector(zw_lo, zw_hi, 0, 1, 2, 3, 4, 5, 6, 7, 16, 17, 18, 19, 20, 21, 22, 23);
        w[k] = __builtin_shufflevector(zw_lo, zw_hi, 8, 9, 10, 11, 12, 13, 14, 15, 24, 25, 26, 27, 28, 29, 30, 31);
    }
}

/* The other way: lane l's (a[l], b[l], c[l], d[l]) stored at out + l * stride, for the
 * 16 lanes. */
CLS_ALWAYS_INLINE void cls_store_quads16(int16 a, int16 b, int16 c, int16 d, __global int* out, uint stride) {
    const int16 ab_lo = __builtin_shufflevector(a, b, 0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23);
    const int16 ab_hi = __builtin_shufflevector(a, b, 8, 24, 9, 25, 10, 26, 11, 27, 12, 28, 13, 29, 14, 30, 15, 31);
    const int16 cd_lo = __builtin_shufflevector(c, d, 0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23);
    const int16 cd_hi = __builtin_shufflevector(c, d, 8, 24, 9, 25, 10, 26, 11, 27, 12, 28, 13, 29, 14, 30, 15, 31);
    /* q[j]: the quads of lanes 4j .. 4j + 3 one after another. */
    int16 q[4];
    q[0] = __builtin_shufflevector(ab_lo, cd_lo, 0, 1, 16, 17, 2, 3, 18, 19, 4, 5, 20, 21, 6, 7, 22, 23);
    q[1] = __builtin_shufflevector(ab_lo, cd_lo, 8, 9, 24, 25, 10, 11, 26, 27, 12, 13, 28, 29, 14, 15, 30, 31);
    q[2] = __builtin_shufflevector(ab_hi, cd_hi, 0, 1, 16, 17, 2, 3, 18, 19, 4, 5, 20, 21, 6, 7, 22, 23);
    q[3] = __builtin_shufflevector(ab_hi, cd_hi, 8, 9, 24, 25, 10, 11, 26, 27, 12, 13, 28, 29, 14, 15, 30, 31);
    for (int j = 0; j < 4; ++j) {
        vstore4(q[j].s0123, 0, out + (4 * j) * stride);
        vstore4(q[j].s4567, 0, out + (4 * j + 1) * stride);
        vstore4(q[j].s89ab, 0, out + (4 * j + 2) * stride);
        vstore4(q[j].scdef, 0, out + (4 * j + 3) * stride);
    }
}
#else
#define CLS_SHUFFLE16 0
#endif

#endif /* CLSHADE_TARGET_CPU_H */
