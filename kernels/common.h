/* common.h (kernels only): small helpers more than one stage uses. */
#ifndef CLSHADE_COMMON_H
#define CLSHADE_COMMON_H

#include "shared/coverage.h"
#include "lanes.h"

/* CLS_TEXTURES 0: the program for scenes with neither a texture nor the alpha test (the
 * host builds the variant a scene needs); their paths compile out, and with them about
 * a tenth of a cold start's compile time. 1: with them; 2: with them and the PBR
 * materials' path (CLS_PBR), which the other variants compile out. */
#ifndef CLS_TEXTURES
#define CLS_TEXTURES 2
#endif
#define CLS_PBR (CLS_TEXTURES >= 2)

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

#include "target.h"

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

/* Those rows as vectors: vertex k's x[k], y[k], z[k], w[k] on every lane. */
CLS_ALWAYS_INLINE void cls_clip_rows_n(float clip[12][CLS_LANES], floatN* x, floatN* y, floatN* z, floatN* w) {
    for (int k = 0; k < 3; ++k) {
        x[k] = vloadN(0, clip[4 * k]);
        y[k] = vloadN(0, clip[4 * k + 1]);
        z[k] = vloadN(0, clip[4 * k + 2]);
        w[k] = vloadN(0, clip[4 * k + 3]);
    }
}

/* The perspective-correct interpolation basis of a triangle with clip-space vertices
 * (x[i], y[i], w[i]), at screen points q = (sx - ox, sy - oy, 1) (pixels, relative to an
 * origin on the triangle): vertex i's barycentric is b_i . q / (b_0 + b_1 + b_2) . q,
 * with b_i = (bx[i], by[i], bz[i]) = c_j x c_k over clip (x, y, w) and the viewport
 * folded in. Written once for any lane width T (float: one triangle, the alpha test's;
 * floatN: CLS_LANES of them, shade_triangles'), so that both round alike. */
#define CLS_DEFINE_BARY_BASIS(name, T)                                                                               \
    CLS_ALWAYS_INLINE void name(const T* x, const T* y, const T* w, T ox, T oy, ClsView view, T* bx, T* by, T* bz) { \
        const T X0 = ox / view.half_w - 1.0f, Y0 = 1.0f - oy / view.half_h;                                          \
        for (int i = 0; i < 3; ++i) {                                                                                \
            const int j = i == 2 ? 0 : i + 1, k = j == 2 ? 0 : j + 1;                                                \
            const T rx = y[j] * w[k] - w[j] * y[k];                                                                  \
            const T ry = w[j] * x[k] - x[j] * w[k];                                                                  \
            const T rz = x[j] * y[k] - y[j] * x[k];                                                                  \
            bx[i] = rx / view.half_w;                                                                                \
            by[i] = -ry / view.half_h;                                                                               \
            bz[i] = rx * X0 + ry * Y0 + rz;                                                                          \
        }                                                                                                            \
    }
CLS_DEFINE_BARY_BASIS(cls_bary_basis, float)
#if CLS_LANES > 1
CLS_DEFINE_BARY_BASIS(cls_bary_basis_n, floatN)
#else
#define cls_bary_basis_n cls_bary_basis
#endif

#endif /* CLSHADE_COMMON_H */
