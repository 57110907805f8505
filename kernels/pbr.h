/* pbr.h (kernels only): glTF 2.0's metallic-roughness BRDF (the specification's
 * Appendix B) under OpenGL's lights, per pixel, for the materials of CLS_MODEL_PBR
 * (docs/scene-format.md, "PBR materials"):
 *   c_diff = lerp(base, 0, metallic), F0 = lerp(0.04, base, metallic), a = roughness^2
 *   F = F0 + (1 - F0) (1 - V.H)^5
 *   D = a^2 / (pi ((N.H)^2 (a^2 - 1) + 1)^2)           (0 where a = 0)
 *   Vis = 1 / (2 (N.L sqrt((N.V)^2 (1 - a^2) + a^2) + N.V sqrt((N.L)^2 (1 - a^2) + a^2)))
 *   c = emissive + occlusion (c_diff + F0) (a_global + sum_i att_i spot_i a_li)
 *       + sum_i att_i spot_i pi max(N.L_i, 0) [(1 - F) c_diff / pi d_li + F D Vis s_li]
 * with V = normalize(-p) (the eye's direction, whatever local_viewer says) and the dot
 * products clamped to [0, 1]; so a white Lambertian surface facing a light of diffuse
 * colour d reflects d, as the Blinn-Phong diffuse term does. The C++ reference has its
 * own (host/reference/pbr_ref.cpp). */
#ifndef CLSHADE_PBR_H
#define CLSHADE_PBR_H

#include "texture.h"

#define CLS_PI 3.14159265358979f

/* The PBR lanes of a block as the fragment's planes give them. */
typedef struct ClsPbrLanes {
    floatN px, py, pz, nx, ny, nz; /* eye-space point and normal (unit length, or zero) */
    floatN vr, vg, vb, va;         /* the vertex colour, where `coloured` */
    intN coloured;
    floatN s, t, d[4];       /* texture coordinates and their derivatives (cls_texcoord_derivatives_n) */
    int material[CLS_LANES]; /* -1: not a PBR lane */
} ClsPbrLanes;

/* The texture of slot `slot` (CLS_SLOT_*) of material m, -1 for none. */
CLS_ALWAYS_INLINE int cls_slot_texture(__global const ClsMaterial* m, int slot) {
    return slot == CLS_SLOT_BASE_COLOUR          ? m->texture
           : slot == CLS_SLOT_METALLIC_ROUGHNESS ? m->metallic_roughness_texture
           : slot == CLS_SLOT_EMISSIVE           ? m->emissive_texture
                                                 : m->occlusion_texture;
}

/* The texels of texture slot `slot` of each lane's material, at the coordinates its
 * transform (ClsMaterial.uv_transform) makes, each texture at its own level of detail
 * (the derivatives transformed alike), into T; returns the lanes that have one.
 * `same`: every lane's material is `first` (which then tells at once when none has one,
 * and gives the transform to every lane). */
CLS_ALWAYS_INLINE intN cls_pbr_texels(const ClsPbrLanes* in, __global const ClsMaterial* materials,
                                      __global const ClsTexture* textures, __global const uint* texels, int slot,
                                      int same, int first, floatN* T) {
    if (same && cls_slot_texture(&materials[first], slot) < 0) return (intN)(0);
    int index[CLS_LANES];
    float size[2][CLS_LANES], row[6][CLS_LANES];
    int some = 0;
    for (int l = 0; l < CLS_LANES; ++l) {
        __global const ClsMaterial* m = &materials[in->material[l] < 0 ? first : in->material[l]];
        index[l] = in->material[l] < 0 ? -1 : cls_slot_texture(m, slot);
        __global const ClsTexture* tx = &textures[index[l] >= 0 ? index[l] : 0];
        size[0][l] = index[l] >= 0 ? (float)tx->width : 1.0f, size[1][l] = index[l] >= 0 ? (float)tx->height : 1.0f;
        some |= index[l] >= 0;
        if (same) continue;
        float4 r0 = m->uv_transform[slot][0], r1 = m->uv_transform[slot][1];
        row[0][l] = r0.x, row[1][l] = r0.y, row[2][l] = r0.z, row[3][l] = r1.x, row[4][l] = r1.y, row[5][l] = r1.z;
    }
    if (!some) return (intN)(0);
    floatN a, b, c, d, e, f;
    if (same) {
        float4 r0 = materials[first].uv_transform[slot][0], r1 = materials[first].uv_transform[slot][1];
        a = (floatN)(r0.x), b = (floatN)(r0.y), c = (floatN)(r0.z), d = (floatN)(r1.x), e = (floatN)(r1.y);
        f = (floatN)(r1.z);
    } else {
        a = vloadN(0, row[0]), b = vloadN(0, row[1]), c = vloadN(0, row[2]), d = vloadN(0, row[3]);
        e = vloadN(0, row[4]), f = vloadN(0, row[5]);
    }
    const floatN s = a * in->s + b * in->t + c, t = d * in->s + e * in->t + f;
    floatN deriv[4] = {a * in->d[0] + b * in->d[2], a * in->d[1] + b * in->d[3], d * in->d[0] + e * in->d[2],
                       d * in->d[1] + e * in->d[3]};
    float out[4][CLS_LANES];
    cls_sample_lanes(textures, texels, index, s, t, cls_lod_n(deriv, vloadN(0, size[0]), vloadN(0, size[1])), out);
    for (int ch = 0; ch < 4; ++ch) T[ch] = vloadN(0, out[ch]);
    return vloadN(0, index) >= 0;
}

/* The PBR colour (out[0..3]: RGBA, clamped to [0, 1]) of the lanes with a material. */
CLS_NOINLINE void cls_pbr_n(const ClsPbrLanes* in, __global const ClsMaterial* materials,
                            __global const ClsLight* lights, ClsView view, __global const ClsTexture* textures,
                            __global const uint* texels, floatN* out) {
    /* The factors: one material's on every lane (the usual case), else lane by lane (a
     * lane without a material takes the first one's). */
    int first = -1, same = 1;
    for (int l = 0; l < CLS_LANES; ++l) {
        if (in->material[l] < 0) continue;
        if (first < 0) first = in->material[l];
        same &= in->material[l] == first;
    }
    first = max(first, 0);
    floatN br, bg, bb, ba, metallic, roughness, strength, er, eg, eb, occlusion = (floatN)(1.0f);
    if (same) {
        __global const ClsMaterial* m = &materials[first];
        br = (floatN)(m->diffuse.x), bg = (floatN)(m->diffuse.y), bb = (floatN)(m->diffuse.z);
        ba = (floatN)(m->diffuse.w), metallic = (floatN)(m->metallic), roughness = (floatN)(m->roughness);
        strength = (floatN)(m->occlusion_strength);
        er = (floatN)(m->emission.x), eg = (floatN)(m->emission.y), eb = (floatN)(m->emission.z);
    } else {
        float f[10][CLS_LANES];
        for (int l = 0; l < CLS_LANES; ++l) {
            __global const ClsMaterial* m = &materials[in->material[l] >= 0 ? in->material[l] : first];
            f[0][l] = m->diffuse.x, f[1][l] = m->diffuse.y, f[2][l] = m->diffuse.z, f[3][l] = m->diffuse.w;
            f[4][l] = m->metallic, f[5][l] = m->roughness, f[6][l] = m->occlusion_strength;
            f[7][l] = m->emission.x, f[8][l] = m->emission.y, f[9][l] = m->emission.z;
        }
        br = vloadN(0, f[0]), bg = vloadN(0, f[1]), bb = vloadN(0, f[2]), ba = vloadN(0, f[3]);
        metallic = vloadN(0, f[4]), roughness = vloadN(0, f[5]), strength = vloadN(0, f[6]);
        er = vloadN(0, f[7]), eg = vloadN(0, f[8]), eb = vloadN(0, f[9]);
    }
    /* Base colour x COLOR_0 x texture; metallic (B) and roughness (G); emissive;
     * occlusion 1 + strength (R - 1). */
    br = select(br, br * in->vr, in->coloured), bg = select(bg, bg * in->vg, in->coloured);
    bb = select(bb, bb * in->vb, in->coloured), ba = select(ba, ba * in->va, in->coloured);
    floatN T[4];
    intN has = cls_pbr_texels(in, materials, textures, texels, CLS_SLOT_BASE_COLOUR, same, first, T);
    br = select(br, br * T[0], has), bg = select(bg, bg * T[1], has);
    bb = select(bb, bb * T[2], has), ba = select(ba, ba * T[3], has);
    has = cls_pbr_texels(in, materials, textures, texels, CLS_SLOT_METALLIC_ROUGHNESS, same, first, T);
    metallic = select(metallic, metallic * T[2], has), roughness = select(roughness, roughness * T[1], has);
    has = cls_pbr_texels(in, materials, textures, texels, CLS_SLOT_EMISSIVE, same, first, T);
    er = select(er, er * T[0], has), eg = select(eg, eg * T[1], has), eb = select(eb, eb * T[2], has);
    has = cls_pbr_texels(in, materials, textures, texels, CLS_SLOT_OCCLUSION, same, first, T);
    occlusion = select(occlusion, 1.0f + strength * (T[0] - 1.0f), has);
    metallic = clamp(metallic, 0.0f, 1.0f), roughness = clamp(roughness, 0.0f, 1.0f);

    const floatN dr = br * (1.0f - metallic), dg = bg * (1.0f - metallic), db = bb * (1.0f - metallic);
    const floatN f0r = 0.04f + (br - 0.04f) * metallic, f0g = 0.04f + (bg - 0.04f) * metallic,
                 f0b = 0.04f + (bb - 0.04f) * metallic;
    const floatN a2 = roughness * roughness * roughness * roughness;
    const floatN nx = in->nx, ny = in->ny, nz = in->nz, px = in->px, py = in->py, pz = in->pz;
    const floatN inv = rsqrt(px * px + py * py + pz * pz);
    const floatN vx = -px * inv, vy = -py * inv, vz = -pz * inv;
    const floatN ndotv = clamp(nx * vx + ny * vy + nz * vz, 0.0f, 1.0f);
    const floatN gv = sqrt(ndotv * ndotv * (1.0f - a2) + a2);
    /* The ambient light: the global ambient and each light's, attenuated. */
    floatN ar = (floatN)(view.global_ambient.x), ag = (floatN)(view.global_ambient.y),
           ab = (floatN)(view.global_ambient.z);
    floatN cr = (floatN)(0.0f), cg = (floatN)(0.0f), cb = (floatN)(0.0f);
    for (uint i = 0; i < view.num_lights; ++i) {
        __global const ClsLight* l = &lights[i];
        floatN lx, ly, lz, att;
        if (!cls_light_toward_n(l, px, py, pz, &lx, &ly, &lz, &att)) continue;
        ar += att * l->ambient.x, ag += att * l->ambient.y, ab += att * l->ambient.z;
        const floatN ndotl = clamp(nx * lx + ny * ly + nz * lz, 0.0f, 1.0f);
        if (!CLS_ANY(ndotl > 0.0f)) continue;
        floatN hx = lx + vx, hy = ly + vy, hz = lz + vz;
        const floatN hinv = rsqrt(hx * hx + hy * hy + hz * hz);
        hx *= hinv, hy *= hinv, hz *= hinv;
        const floatN ndoth = clamp(nx * hx + ny * hy + nz * hz, 0.0f, 1.0f);
        const floatN vdoth = clamp(vx * hx + vy * hy + vz * hz, 0.0f, 1.0f);
        const floatN k = 1.0f - vdoth, k2 = k * k, schlick = k2 * k2 * k;
        const floatN fr = f0r + (1.0f - f0r) * schlick, fg = f0g + (1.0f - f0g) * schlick,
                     fb = f0b + (1.0f - f0b) * schlick;
        /* (N.H)^2 (a^2 - 1) + 1 = |N x H|^2 + (N.H)^2 a^2 for unit N and H: the cross
         * product keeps the precision 1 - (N.H)^2 loses in float where N.H is near 1,
         * which is where a smooth surface's D peaks. */
        const floatN cx = ny * hz - nz * hy, cy = nz * hx - nx * hz, cz = nx * hy - ny * hx;
        const floatN q = select((floatN)(1.0f), cx * cx + cy * cy + cz * cz + ndoth * ndoth * a2, ndoth > 0.0f);
        const floatN d = select((floatN)(0.0f), a2 / (CLS_PI * q * q), a2 > 0.0f);
        const floatN den = ndotl * gv + ndotv * sqrt(ndotl * ndotl * (1.0f - a2) + a2);
        const floatN vis = select((floatN)(0.0f), 0.5f / den, den > 0.0f);
        /* pi N.L f: the diffuse lobe's 1/pi cancels. */
        const floatN spec = att * ndotl * CLS_PI * d * vis, diff = att * ndotl;
        cr += diff * (1.0f - fr) * dr * l->diffuse.x + spec * fr * l->specular.x;
        cg += diff * (1.0f - fg) * dg * l->diffuse.y + spec * fg * l->specular.y;
        cb += diff * (1.0f - fb) * db * l->diffuse.z + spec * fb * l->specular.z;
    }
    out[0] = clamp(er + occlusion * (dr + f0r) * ar + cr, 0.0f, 1.0f);
    out[1] = clamp(eg + occlusion * (dg + f0g) * ag + cg, 0.0f, 1.0f);
    out[2] = clamp(eb + occlusion * (db + f0b) * ab + cb, 0.0f, 1.0f);
    out[3] = clamp(ba, 0.0f, 1.0f);
}

#endif /* CLSHADE_PBR_H */
