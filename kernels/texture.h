/* texture.h (kernels only): OpenGL 2.1's texture sampling for the fixed function's
 * GL_MODULATE: the wrap modes (section 3.8.7), GL_LINEAR magnification and
 * GL_LINEAR_MIPMAP_LINEAR minification, and the level of detail from the analytic
 * screen-space derivatives of the perspective-correct texture coordinates (section
 * 3.8.8, the max-of-lengths form). Texels are 32-bit words in one array per scene,
 * each texture's levels at ClsTexture.offset[], float RGBA (four words a texel) or 8-bit
 * RGBA (one) as its format says (types.h), the RGB of sRGB ones (ClsTexture.srgb, PBR
 * colour textures) decoded per texel before filtering. shade_pixels samples the colour;
 * raster_tiles the alpha of alpha-tested materials. The C++ reference has its own
 * version (host/reference/texture_ref.cpp). */
#ifndef CLSHADE_TEXTURE_H
#define CLSHADE_TEXTURE_H

#include "colour_space.h"

/* Does the material read a texture (any of its model's)? */
CLS_ALWAYS_INLINE int cls_material_textured(__global const ClsMaterial* m) {
#if CLS_PBR
    if (m->model == CLS_MODEL_PBR &&
        (m->metallic_roughness_texture >= 0 || m->emissive_texture >= 0 || m->occlusion_texture >= 0))
        return 1;
#endif
    return m->texture >= 0;
}

/* Per lane, a texture's wrap mode on one axis (CLS_WRAP_*). Sampling runs on vectors,
 * every lane with its own texture, level and coordinates; only the texel fetches are
 * one lane at a time. */

/* A texture coordinate brought into one period of its wrap mode, which selects the
 * same texels with small numbers (exactly: s - floor(s) is exact in float): repeat
 * [0, 1], mirrored repeat [0, 2], clamp to edge [-1, 2] (beyond it every texel index
 * clamps alike). A coordinate that is not finite samples at 0. */
CLS_ALWAYS_INLINE floatN cls_wrap_coord_n(floatN s, intN mode) {
    s = select((floatN)(0.0f), s, isfinite(s));
    floatN r = s - floor(s);
    r = select(r, s - 2.0f * floor(s * 0.5f), mode == (int)CLS_WRAP_MIRRORED_REPEAT);
    return select(r, clamp(s, -1.0f, 2.0f), mode == (int)CLS_WRAP_CLAMP_TO_EDGE);
}

/* A texel index of a coordinate in one period (cls_wrap_coord_n: i in [-1, size] for
 * repeat, [-1, 2 size] for mirrored repeat) wrapped into [0, size): one step back into
 * the period is all it takes, so no division. */
CLS_ALWAYS_INLINE intN cls_wrap_index_n(intN i, intN size, intN mode) {
    intN repeat = select(select(i, i - size, i >= size), i + size, i < 0);
    intN m = select(select(i, i - 2 * size, i >= 2 * size), i + 2 * size, i < 0);
    intN mirrored = select(2 * size - 1 - m, m, m < size);
    intN r = select(repeat, mirrored, mode == (int)CLS_WRAP_MIRRORED_REPEAT);
    return select(r, clamp(i, (intN)(0), size - 1), mode == (int)CLS_WRAP_CLAMP_TO_EDGE);
}

/* The lanes' textures, as vectors (a lane without one: texture 0's, its result unused). */
typedef struct ClsTexturesN {
    intN width, height, levels, wrap_s, wrap_t, format, srgb;
} ClsTexturesN;

/* GL_LINEAR on level `level` of each lane's texture (offset: the level's first texel):
 * the 2x2 texels about (s * w - 1/2, t * h - 1/2), weighted by the fractions, into
 * out[4] (RGBA). */
CLS_NOINLINE void cls_bilinear_n(const ClsTexturesN* tex, __global const uint* texels, intN level, intN offset,
                                 floatN s, floatN t, floatN* out) {
    intN w = max((intN)(1), tex->width >> level), h = max((intN)(1), tex->height >> level);
    floatN u = cls_wrap_coord_n(s, tex->wrap_s) * convert_floatN(w) - 0.5f;
    floatN v = cls_wrap_coord_n(t, tex->wrap_t) * convert_floatN(h) - 0.5f;
    floatN fi = floor(u), fj = floor(v);
    floatN alpha = u - fi, beta = v - fj;
    intN i0 = cls_wrap_index_n(convert_intN(fi), w, tex->wrap_s),
         i1 = cls_wrap_index_n(convert_intN(fi) + 1, w, tex->wrap_s);
    intN j0 = cls_wrap_index_n(convert_intN(fj), h, tex->wrap_t),
         j1 = cls_wrap_index_n(convert_intN(fj) + 1, h, tex->wrap_t);
    intN rgba8 = tex->format == (int)CLS_TEXELS_RGBA8, stride = select((intN)(4), (intN)(1), rgba8);
    int at[4][CLS_LANES], is8[CLS_LANES], srgb[CLS_LANES]; /* the corners' first words */
    vstoreN(offset + (j0 * w + i0) * stride, 0, at[0]);
    vstoreN(offset + (j0 * w + i1) * stride, 0, at[1]);
    vstoreN(offset + (j1 * w + i0) * stride, 0, at[2]);
    vstoreN(offset + (j1 * w + i1) * stride, 0, at[3]);
    vstoreN(rgba8, 0, is8);
    vstoreN(tex->srgb, 0, srgb);
    float c[4][4][CLS_LANES]; /* corner, channel, lane */
    for (int k = 0; k < 4; ++k)
        for (int l = 0; l < CLS_LANES; ++l) {
            __global const uint* p = texels + (uint)at[k][l];
            if (is8[l]) {
                uint word = p[0];
                for (int ch = 0; ch < 4; ++ch) c[k][ch][l] = (float)((word >> (8 * ch)) & 0xffu) * (1.0f / 255.0f);
                if (CLS_PBR && srgb[l])
                    for (int ch = 0; ch < 3; ++ch) c[k][ch][l] = cls_srgb8_to_linear[(word >> (8 * ch)) & 0xffu];
            } else {
                for (int ch = 0; ch < 4; ++ch) c[k][ch][l] = as_float(p[ch]);
            }
        }
    floatN corner[4][4]; /* corner, channel */
    for (int k = 0; k < 4; ++k)
        for (int ch = 0; ch < 4; ++ch) corner[k][ch] = vloadN(0, c[k][ch]);
    if (CLS_PBR && CLS_ANY((tex->srgb != 0) & !rgba8)) { /* float sRGB texels */
        intN decode = (tex->srgb != 0) & !rgba8;
        for (int k = 0; k < 4; ++k)
            for (int ch = 0; ch < 3; ++ch)
                corner[k][ch] = select(corner[k][ch], cls_srgb_decode_n(corner[k][ch]), decode);
    }
    for (int ch = 0; ch < 4; ++ch) {
        out[ch] = (1.0f - alpha) * (1.0f - beta) * corner[0][ch] + alpha * (1.0f - beta) * corner[1][ch] +
                  (1.0f - alpha) * beta * corner[2][ch] + alpha * beta * corner[3][ch];
    }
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

/* The texture coordinates (s, t) as cls_texcoords_n has them, and their screen-space
 * derivatives per unit of texture size (ds/dx, ds/dy, dt/dx, dt/dy in d[0..3]), from
 * which cls_lod_n gives each texture's level of detail. */
CLS_ALWAYS_INLINE void cls_texcoord_derivatives_n(float4 S, float4 T, float4 W, floatN qx, floatN qy, floatN inv_w,
                                                  floatN* s, floatN* t, floatN* d) {
    *s = (S.x * qx + S.y * qy + S.z) * inv_w;
    *t = (T.x * qx + T.y * qy + T.z) * inv_w;
    d[0] = (S.x - *s * W.x) * inv_w, d[1] = (S.y - *s * W.y) * inv_w;
    d[2] = (T.x - *t * W.x) * inv_w, d[3] = (T.y - *t * W.y) * inv_w;
}

/* cls_texcoords_n's lambda from those derivatives for textures of width x height. */
CLS_ALWAYS_INLINE floatN cls_lod_n(const floatN* d, floatN width, floatN height) {
    floatN sx = d[0] * width, sy = d[1] * width, tx = d[2] * height, ty = d[3] * height;
    floatN rho = fmax(sqrt(sx * sx + tx * tx), sqrt(sy * sy + ty * ty));
    return select((floatN)(0.0f), cls_log2_n(rho), rho > 1e-30f);
}

/* The texels of the lanes with texture[l] >= 0 at their (s, t, lambda), in out[c][l]
 * (c: RGBA; other lanes 0): GL_LINEAR at level 0 for lambda <= 0 (or NaN), else
 * GL_LINEAR_MIPMAP_LINEAR between levels floor(lambda) and the next (the last level
 * from lambda >= its index on). */
CLS_NOINLINE void cls_sample_lanes(__global const ClsTexture* textures, __global const uint* texels, const int* texture,
                                   floatN s, floatN t, floatN lambda, float out[4][CLS_LANES]) {
    int some = 0;
    for (int l = 0; l < CLS_LANES; ++l) some |= texture[l] >= 0;
    if (!some) {
        CLS_FILL_ROWS(out, 4, 0.0f);
        return;
    }
    /* Each lane's texture, and its two levels: d0 = floor(lambda) and d0 + 1 blended
     * by the fraction, or one level (fraction 0) when magnified or at the last. */
    int param[7][CLS_LANES];
    float lam[CLS_LANES];
    vstoreN(lambda, 0, lam);
    int level[2][CLS_LANES], offset[2][CLS_LANES];
    float frac[CLS_LANES];
    for (int l = 0; l < CLS_LANES; ++l) {
        __global const ClsTexture* tx = &textures[texture[l] >= 0 ? texture[l] : 0];
        param[0][l] = (int)tx->width, param[1][l] = (int)tx->height, param[2][l] = (int)tx->levels;
        param[3][l] = (int)tx->wrap_s, param[4][l] = (int)tx->wrap_t, param[5][l] = (int)tx->format;
        param[6][l] = (int)tx->srgb;
        const int last = (int)tx->levels - 1;
        int d0 = 0;
        float frac_l = 0.0f;
        if (!(lam[l] > 0.0f)) {
            d0 = 0;
        } else if (lam[l] >= (float)last) {
            d0 = last;
        } else {
            d0 = (int)floor(lam[l]);
            frac_l = lam[l] - (float)d0;
        }
        level[0][l] = d0, level[1][l] = min(d0 + 1, last), frac[l] = frac_l;
        offset[0][l] = (int)tx->offset[level[0][l]], offset[1][l] = (int)tx->offset[level[1][l]];
    }
    ClsTexturesN tex;
    tex.width = vloadN(0, param[0]), tex.height = vloadN(0, param[1]), tex.levels = vloadN(0, param[2]);
    tex.wrap_s = vloadN(0, param[3]), tex.wrap_t = vloadN(0, param[4]), tex.format = vloadN(0, param[5]);
    tex.srgb = vloadN(0, param[6]);
    floatN a[4], b[4];
    cls_bilinear_n(&tex, texels, vloadN(0, level[0]), vloadN(0, offset[0]), s, t, a);
    floatN fr = vloadN(0, frac);
    intN blend = fr > 0.0f;
    if (CLS_ANY(blend)) cls_bilinear_n(&tex, texels, vloadN(0, level[1]), vloadN(0, offset[1]), s, t, b);
    intN used = vloadN(0, texture) >= 0;
    for (int ch = 0; ch < 4; ++ch) {
        floatN c = CLS_ANY(blend) ? select(a[ch], (1.0f - fr) * a[ch] + fr * b[ch], blend) : a[ch];
        vstoreN(select((floatN)(0.0f), c, used), 0, out[ch]);
    }
}

#endif /* CLSHADE_TEXTURE_H */
