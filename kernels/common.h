/* common.h (kernels only): small helpers more than one stage uses. */
#ifndef CLSHADE_COMMON_H
#define CLSHADE_COMMON_H

#include "shared/coverage.h"
#include "lanes.h"

/* CLS_TEXTURES 0: the program for scenes with neither a texture nor the alpha test (the
 * host builds the variant a scene needs); their paths compile out, and with them about
 * a tenth of a cold start's compile time. */
#ifndef CLS_TEXTURES
#define CLS_TEXTURES 1
#endif

#define CLS_ALWAYS_INLINE static inline __attribute__((always_inline))

/* The large helpers (lighting, texture sampling, the fragment colour, the alpha test,
 * the scalar setup) stay calls. PoCL compiles every kernel on its first launch, and
 * inlined into each of their call sites they took over a third of a cold start's
 * compile time, while a call per CLS_LANES pixels costs nothing measurable. */
#define CLS_NOINLINE static __attribute__((noinline))
/* For the same reason the large kernels' bodies are calls too (vertex_items(),
 * setup_items(), raster_pass(), ...: the kernel passes its work-item's first index):
 * PoCL makes three functions of each kernel (the kernel and its two work-group
 * launchers) and inlines the kernel's code into each, compiling it three times. */

/* The tiles a piece's pixel box touches (cls_tile_range), as setup writes them for the
 * binning kernels beside the piece, so that binning reads 8 bytes a piece rather than
 * its 48-byte record: x = tx0 | tx1 << 16, y = ty0 | ty1 << 16 (a tile coordinate is
 * below CLS_MAX_IMAGE_SIZE >> CLS_TILE_LOG2). A piece's box is never empty (setup makes
 * no such piece); a slot without a piece, or with one that misses every centre
 * (cls_piece_misses), gets tx0 = ty0 = 1, tx1 = ty1 = 0. */
CLS_ALWAYS_INLINE uint2 cls_pack_tiles(const ClsSetupTri* p) {
    return (uint2)((uint)(p->min_x >> CLS_TILE_LOG2) | (uint)(p->max_x >> CLS_TILE_LOG2) << 16,
                   (uint)(p->min_y >> CLS_TILE_LOG2) | (uint)(p->max_y >> CLS_TILE_LOG2) << 16);
}

CLS_ALWAYS_INLINE void cls_unpack_tiles(uint2 p, int* tx0, int* ty0, int* tx1, int* ty1) {
    *tx0 = (int)(p.x & 0xFFFFu);
    *tx1 = (int)(p.x >> 16);
    *ty0 = (int)(p.y & 0xFFFFu);
    *ty1 = (int)(p.y >> 16);
}

/* The clip-space vertices of triangle t (clip_pos: the vertex stage's), as the
 * shared setup rule takes them. */
CLS_ALWAYS_INLINE void cls_load_clip(__global const float4* clip_pos, ClsTriangleIn t, ClsClipVert* c) {
    float4 p[3] = {clip_pos[t.v0], clip_pos[t.v1], clip_pos[t.v2]};
    for (int k = 0; k < 3; ++k) {
        c[k].x = p[k].x;
        c[k].y = p[k].y;
        c[k].z = p[k].z;
        c[k].w = p[k].w;
    }
}

/* The same, also stored in lane l of the rows clip[4 * k .. 4 * k + 3] (vertex k's x,
 * y, z, w) that the vector code of setup and shading reads. */
CLS_ALWAYS_INLINE void cls_gather_clip(__global const float4* clip_pos, ClsTriangleIn t, int l,
                                       float clip[12][CLS_LANES], ClsClipVert* c) {
    cls_load_clip(clip_pos, t, c);
    for (int k = 0; k < 3; ++k) {
        clip[4 * k][l] = c[k].x;
        clip[4 * k + 1][l] = c[k].y;
        clip[4 * k + 2][l] = c[k].z;
        clip[4 * k + 3][l] = c[k].w;
    }
}

/* 16 lanes and clang's vector shuffles (CPU devices): rows and records transposed in
 * registers. */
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
#endif

/* Those rows as vectors: vertex k's x[k], y[k], z[k], w[k] on every lane. */
CLS_ALWAYS_INLINE void cls_clip_rows_n(float clip[12][CLS_LANES], floatN* x, floatN* y, floatN* z, floatN* w) {
    for (int k = 0; k < 3; ++k) {
        x[k] = vloadN(0, clip[4 * k]);
        y[k] = vloadN(0, clip[4 * k + 1]);
        z[k] = vloadN(0, clip[4 * k + 2]);
        w[k] = vloadN(0, clip[4 * k + 3]);
    }
}

/* The perspective-correct interpolation basis of the triangle with clip-space vertices
 * c[0..3), at screen points q = (sx - ox, sy - oy, 1) (pixels, relative to an origin on
 * the triangle): vertex i's barycentric is dot(b[i], q) / dot(b[0] + b[1] + b[2], q),
 * with b_i = c_j x c_k over clip (x, y, w) and the viewport folded in. shade_triangles
 * computes the same on vectors (setup_shading_n). */
CLS_ALWAYS_INLINE void cls_bary_basis(const ClsClipVert* c, float ox, float oy, ClsView f, float3* b) {
    float X0 = ox / f.half_w - 1.0f, Y0 = 1.0f - oy / f.half_h;
    for (int i = 0; i < 3; ++i) {
        int j = i == 2 ? 0 : i + 1, k = j == 2 ? 0 : j + 1;
        float rx = c[j].y * c[k].w - c[j].w * c[k].y;
        float ry = c[j].w * c[k].x - c[j].x * c[k].w;
        float rz = c[j].x * c[k].y - c[j].y * c[k].x;
        b[i] = (float3)(rx / f.half_w, -ry / f.half_h, rx * X0 + ry * Y0 + rz);
    }
}

#endif /* CLSHADE_COMMON_H */
