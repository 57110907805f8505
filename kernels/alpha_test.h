/* alpha_test.h (kernels only): the raster's alpha test (ClsMaterial.alpha_cutoff): a
 * fragment whose alpha (texel alpha x the material's or the interpolated vertex colour's,
 * as shade_pixels computes it) is below the cutoff is discarded before the depth test. */
#ifndef CLSHADE_ALPHA_TEST_H
#define CLSHADE_ALPHA_TEST_H

#include "texture.h"

/* An alpha-tested triangle's fragment alpha at screen points q = (sx - ox, sy - oy, 1):
 * fixed, or A.q / W.q (interpolated vertex colour alphas), times the texel alpha at
 * (S.q, T.q) / W.q where it has a texture. */
typedef struct AlphaTest {
    float cutoff, ox, oy, fixed; /* fixed: the alpha where it is not interpolated (else < 0) */
    float4 W, A, S, T;
    int texture; /* -1: none */
    float width, height;
} AlphaTest;

/* Does triangle `tri` have an alpha test? If so, *at gets its planes (origin: the
 * piece's first vertex, fixed-point (x0, y0)). Alphas as shade_pixels has them: the
 * material's diffuse alpha, or with colour_material the vertex colours' (flat: their
 * mean; gouraud: each clamped), clamped. */
CLS_ALWAYS_INLINE int alpha_test_setup(uint tri, int x0, int y0, ClsView view, __global const ClsTriangleIn* tris,
                                       __global const float4* clip_pos, __global const ClsVertexAttr* vattr,
                                       __global const ClsObject* objects, __global const ClsMaterial* materials,
                                       __global const ClsTexture* textures, AlphaTest* at) {
    ClsTriangleIn t = tris[tri];
    __global const ClsObject* o = &objects[t.object];
    __global const ClsMaterial* m = &materials[o->material];
    if (!(m->alpha_cutoff >= 0.0f)) return 0;
    at->cutoff = m->alpha_cutoff;
    at->ox = (float)x0 * (1.0f / CLS_SUBPIXEL);
    at->oy = (float)y0 * (1.0f / CLS_SUBPIXEL);
    ClsClipVert c[3];
    cls_load_clip(clip_pos, t, c);
    const float cx[3] = {c[0].x, c[1].x, c[2].x}, cy[3] = {c[0].y, c[1].y, c[2].y}, cw[3] = {c[0].w, c[1].w, c[2].w};
    float bx[3], by[3], bz[3];
    cls_bary_basis(cx, cy, cw, at->ox, at->oy, view, bx, by, bz);
    const float3 b[3] = {(float3)(bx[0], by[0], bz[0]), (float3)(bx[1], by[1], bz[1]), (float3)(bx[2], by[2], bz[2])};
    at->W = (float4)(b[0] + b[1] + b[2], 0.0f);
    uint vi[3] = {t.v0, t.v1, t.v2};
    at->fixed = clamp(m->diffuse.w, 0.0f, 1.0f);
    if (o->colour_material) {
        float4 c0 = vattr[vi[0]].colour, c1 = vattr[vi[1]].colour, c2 = vattr[vi[2]].colour;
        if (o->shading == CLS_SHADE_FLAT) {
            at->fixed = clamp(((c0 + c1 + c2) / 3.0f).w, 0.0f, 1.0f);
        } else {
            float a0 = c0.w, a1 = c1.w, a2 = c2.w;
            if (o->shading == CLS_SHADE_GOURAUD)
                a0 = clamp(a0, 0.0f, 1.0f), a1 = clamp(a1, 0.0f, 1.0f), a2 = clamp(a2, 0.0f, 1.0f);
            at->A = (float4)(a0 * b[0] + a1 * b[1] + a2 * b[2], 0.0f);
            at->fixed = -1.0f;
        }
    }
    at->texture = m->texture;
    if (m->texture >= 0) {
        at->S = (float4)(vattr[vi[0]].u * b[0] + vattr[vi[1]].u * b[1] + vattr[vi[2]].u * b[2], 0.0f);
        at->T = (float4)(vattr[vi[0]].v * b[0] + vattr[vi[1]].v * b[1] + vattr[vi[2]].v * b[2], 0.0f);
        at->width = (float)textures[m->texture].width;
        at->height = (float)textures[m->texture].height;
    }
    return 1;
}

/* The lanes of `pass` (a row at pixel-centre y, columns at centre_x) whose fragment's
 * alpha is at least the cutoff. */
CLS_NOINLINE intN alpha_test_row(const AlphaTest* at, floatN centre_x, float centre_y, intN pass,
                                 __global const ClsTexture* textures, __global const uint* texels) {
    floatN qx = centre_x - at->ox, qy = (floatN)(centre_y - at->oy);
    floatN inv_w = 1.0f / (at->W.x * qx + at->W.y * qy + at->W.z);
    floatN alpha = (floatN)(at->fixed);
    if (at->fixed < 0.0f) alpha = clamp((at->A.x * qx + at->A.y * qy + at->A.z) * inv_w, 0.0f, 1.0f);
    if (CLS_TEXTURES && at->texture >= 0) {
        floatN s, t, lambda;
        cls_texcoords_n(at->S, at->T, at->W, qx, qy, inv_w, at->width, at->height, &s, &t, &lambda);
        int texture[CLS_LANES], lanes[CLS_LANES];
        vstoreN(pass, 0, lanes);
        for (int l = 0; l < CLS_LANES; ++l) texture[l] = lanes[l] ? at->texture : -1;
        float texel[4][CLS_LANES];
        cls_sample_lanes(textures, texels, texture, s, t, lambda, texel);
        alpha = vloadN(0, texel[3]) * alpha;
    }
    return pass & (alpha >= at->cutoff);
}

#endif /* CLSHADE_ALPHA_TEST_H */
