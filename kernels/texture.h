/* texture.h (kernels only): OpenGL 2.1's texture sampling for the fixed function's
 * GL_MODULATE: the wrap modes (section 3.8.7), GL_LINEAR magnification and
 * GL_LINEAR_MIPMAP_LINEAR minification, and the level of detail from the analytic
 * screen-space derivatives of the perspective-correct texture coordinates (section
 * 3.8.8, the max-of-lengths form). Texels are float RGBA in one array per scene, each
 * texture's levels at ClsTexture.offset[] (types.h). shade_pixels samples the colour;
 * raster_tiles the alpha of alpha-tested materials. The C++ reference has its own
 * version (host/reference/texture_ref.cpp). */
#ifndef CLSHADE_TEXTURE_H
#define CLSHADE_TEXTURE_H

#include "lighting.h"

/* A texture coordinate brought into one period of its wrap mode, which selects the
 * same texels with small numbers (exactly: s - floor(s) is exact in float): repeat
 * [0, 1], mirrored repeat [0, 2], clamp to edge [-1, 2] (beyond it every texel index
 * clamps alike). A coordinate that is not finite samples at 0. */
CLS_ALWAYS_INLINE float cls_wrap_coord(float s, uint mode) {
    if (!isfinite(s)) return 0.0f;
    if (mode == CLS_WRAP_CLAMP_TO_EDGE) return clamp(s, -1.0f, 2.0f);
    if (mode == CLS_WRAP_MIRRORED_REPEAT) return s - 2.0f * floor(s * 0.5f);
    return s - floor(s);
}

/* A texel index of a coordinate in one period (cls_wrap_coord: i in [-1, size] for
 * repeat, [-1, 2 size] for mirrored repeat) wrapped into [0, size): one step back into
 * the period is all it takes, so no division. */
CLS_ALWAYS_INLINE int cls_wrap_index(int i, int size, uint mode) {
    if (mode == CLS_WRAP_CLAMP_TO_EDGE) return clamp(i, 0, size - 1);
    if (mode == CLS_WRAP_MIRRORED_REPEAT) {
        int m = i < 0 ? i + 2 * size : (i >= 2 * size ? i - 2 * size : i);
        return m < size ? m : 2 * size - 1 - m;
    }
    return i < 0 ? i + size : (i >= size ? i - size : i);
}

/* GL_LINEAR on one level: the 2x2 texels about (s * w - 1/2, t * h - 1/2), weighted by
 * the fractions. */
CLS_ALWAYS_INLINE float4 cls_bilinear(__global const ClsTexture* tex, __global const float4* texels, uint level,
                                      float s, float t) {
    int w = max(1, (int)(tex->width >> level)), h = max(1, (int)(tex->height >> level));
    float u = cls_wrap_coord(s, tex->wrap_s) * (float)w - 0.5f;
    float v = cls_wrap_coord(t, tex->wrap_t) * (float)h - 0.5f;
    float fi = floor(u), fj = floor(v);
    float alpha = u - fi, beta = v - fj;
    int i0 = cls_wrap_index((int)fi, w, tex->wrap_s), i1 = cls_wrap_index((int)fi + 1, w, tex->wrap_s);
    int j0 = cls_wrap_index((int)fj, h, tex->wrap_t), j1 = cls_wrap_index((int)fj + 1, h, tex->wrap_t);
    __global const float4* level_texels = texels + tex->offset[level];
    float4 c00 = level_texels[j0 * w + i0], c10 = level_texels[j0 * w + i1];
    float4 c01 = level_texels[j1 * w + i0], c11 = level_texels[j1 * w + i1];
    return (1.0f - alpha) * (1.0f - beta) * c00 + alpha * (1.0f - beta) * c10 + (1.0f - alpha) * beta * c01 +
           alpha * beta * c11;
}

/* The texel value at (s, t) with level of detail lambda: GL_LINEAR at level 0 for
 * lambda <= 0 (or NaN), else GL_LINEAR_MIPMAP_LINEAR between levels floor(lambda) and
 * the next (the last level from lambda >= its index on). */
CLS_ALWAYS_INLINE float4 cls_sample(__global const ClsTexture* tex, __global const float4* texels, float s, float t,
                                    float lambda) {
    if (!(lambda > 0.0f)) return cls_bilinear(tex, texels, 0, s, t);
    uint last = tex->levels - 1;
    if (lambda >= (float)last) return cls_bilinear(tex, texels, last, s, t);
    uint d1 = (uint)floor(lambda);
    float frac = lambda - (float)d1;
    return (1.0f - frac) * cls_bilinear(tex, texels, d1, s, t) + frac * cls_bilinear(tex, texels, d1 + 1, s, t);
}

/* The texture coordinates (s, t) at screen points q = (qx, qy, 1) from their planes S
 * and T and w's plane W (value = S.q / W.q; inv_w = 1 / W.q), and the level of detail
 * lambda = log2(rho), rho the larger length of (ds/dx, dt/dx) and (ds/dy, dt/dy) in
 * texels of level 0: ds/dx = (S.x - s W.x) / W.q. A rho that is 0, tiny or NaN gives
 * lambda 0 (magnification). */
CLS_ALWAYS_INLINE void cls_texcoords_n(float4 S, float4 T, float4 W, floatN qx, floatN qy, floatN inv_w, float width,
                                       float height, floatN* s, floatN* t, floatN* lambda) {
    *s = (S.x * qx + S.y * qy + S.z) * inv_w;
    *t = (T.x * qx + T.y * qy + T.z) * inv_w;
    floatN sx = (S.x - *s * W.x) * inv_w * width, sy = (S.y - *s * W.y) * inv_w * width;
    floatN tx = (T.x - *t * W.x) * inv_w * height, ty = (T.y - *t * W.y) * inv_w * height;
    floatN rho = fmax(sqrt(sx * sx + tx * tx), sqrt(sy * sy + ty * ty));
    *lambda = select((floatN)(0.0f), cls_log2_n(rho), rho > 1e-30f);
}

/* The texels of the lanes with texture[l] >= 0 at their (s, t, lambda), in out[c][l]
 * (c: RGBA; other lanes 0). */
CLS_ALWAYS_INLINE void cls_sample_lanes(__global const ClsTexture* textures, __global const float4* texels,
                                        const int* texture, floatN s, floatN t, floatN lambda,
                                        float out[4][CLS_LANES]) {
    float S[CLS_LANES], T[CLS_LANES], L[CLS_LANES];
    vstoreN(s, 0, S);
    vstoreN(t, 0, T);
    vstoreN(lambda, 0, L);
    for (int l = 0; l < CLS_LANES; ++l) {
        float4 c = texture[l] >= 0 ? cls_sample(&textures[texture[l]], texels, S[l], T[l], L[l]) : (float4)(0.0f);
        out[0][l] = c.x, out[1][l] = c.y, out[2][l] = c.z, out[3][l] = c.w;
    }
}

#endif /* CLSHADE_TEXTURE_H */
