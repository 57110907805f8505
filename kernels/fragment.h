/* fragment.h (kernels only): the colour of CLS_LANES pixels from their triangles'
 * shading records (ClsTriShade, types.h), each lane shaded at the point given: the flat
 * colour, the interpolated Gouraud colour, or the lighting equation at the interpolated
 * eye-space position with the interpolated, renormalised normal (phong); where the
 * material has a texture, the texel (texture.h) times the primary part plus the
 * secondary (GL_MODULATE, GL_SEPARATE_SPECULAR_COLOR); PBR materials' lanes (always
 * phong records) by pbr.h. shade_pixels runs it once per
 * block of pixels (their centres' triangles), raster_samples once per CLS_LANES of a
 * row's (pixel, triangle) pairs. */
#ifndef CLSHADE_FRAGMENT_H
#define CLSHADE_FRAGMENT_H

#include "pbr.h"

/* The shading tag (types.h, ClsTriShade.tag): material index, shading mode and the
 * textured bit in one uint. */
CLS_ALWAYS_INLINE uint cls_shade_tag(uint material, uint mode) { return material << CLS_TAG_MATERIAL_SHIFT | mode; }
CLS_ALWAYS_INLINE uint cls_tag_mode(uint tag) { return tag & CLS_TAG_MODE_MASK; }
CLS_ALWAYS_INLINE uint cls_tag_material(uint tag) { return tag >> CLS_TAG_MATERIAL_SHIFT; }

/* The (s, t) planes of a textured record: a[CLS_PLANE_S], a[CLS_PLANE_S + 1]. */
#define CLS_PLANE_S 10

/* Triangle t's shading record: the first `stride` float4 of a ClsTriShade, the records
 * `stride` (ClsView.shade_stride) apart (types.h). */
CLS_ALWAYS_INLINE __global const ClsTriShade* cls_record(__global const float4* records, uint stride, uint t) {
    return (__global const ClsTriShade*)(records + (size_t)t * stride);
}
CLS_ALWAYS_INLINE __global ClsTriShade* cls_record_out(__global float4* records, uint stride, uint t) {
    return (__global ClsTriShade*)(records + (size_t)t * stride);
}
/* A record's w plane and tag. */
CLS_ALWAYS_INLINE void cls_put_head(__global ClsTriShade* s, float wx, float wy, float wz, uint tag) {
    s->w_plane[0] = wx;
    s->w_plane[1] = wy;
    s->w_plane[2] = wz;
    s->tag = tag;
}

/* Where mask `mine` is set, (x, y, z) take the values (vx, vy, vz). */
CLS_ALWAYS_INLINE void select3_n(floatN* x, floatN* y, floatN* z, floatN vx, floatN vy, floatN vz, intN mine) {
    *x = select(*x, vx, mine);
    *y = select(*y, vy, mine);
    *z = select(*z, vz, mine);
}

/* The lanes that start a run of equal triangle ids (a triangle, unlike the lane before),
 * as bits, lane l in bit l: each run's triangle once. Walk them in lane order with
 * `for (; runs; runs &= runs - 1u)` and cls_lowest_lane(runs). */
CLS_ALWAYS_INLINE uint cls_run_starts(uintN ids) {
#if CLS_LANES == 1
    return ids != CLS_NO_TRIANGLE;
#else
    const uintN before = shuffle(ids, convert_uintN(max(CLS_LANE_IDS - 1, (intN)(0))));
    return cls_lane_bits((ids != (uintN)(CLS_NO_TRIANGLE)) & ((ids != before) | (CLS_LANE_IDS == 0)));
#endif
}
CLS_ALWAYS_INLINE int cls_lowest_lane(uint bits) { return 31 - (int)clz(bits & (0u - bits)); }

CLS_ALWAYS_INLINE uintN cls_to_8bit_n(floatN c) { return convert_uintN(floor(clamp(c, 0.0f, 1.0f) * 255.0f + 0.5f)); }
/* RGBA as packed 8-bit words (R in the low byte), the RGB sRGB-encoded where `srgb`
 * (ClsView.srgb_out; the alpha is linear). */
CLS_ALWAYS_INLINE uintN cls_pack_8bit_n(floatN r, floatN g, floatN b, floatN a, uint srgb) {
    if (srgb) r = cls_srgb_encode_n(r), g = cls_srgb_encode_n(g), b = cls_srgb_encode_n(b);
    return cls_to_8bit_n(r) | (cls_to_8bit_n(g) << 8) | (cls_to_8bit_n(b) << 16) | (cls_to_8bit_n(a) << 24);
}

/* The colour (out[0..3]: RGBA) of lanes l whose triangle is ids[l] (CLS_NO_TRIANGLE:
 * the background) at screen points (cx[l], cy[l]) (pixels). Each run of equal ids reads
 * its record once and evaluates its planes on every lane, kept where the lane belongs
 * to it; lighting and texturing then run on all lanes at once. */
CLS_NOINLINE void cls_shade_block(const uint* ids, const float* cx, const float* cy, ClsView view,
                                  __global const ClsMaterial* materials, __global const ClsLight* lights,
                                  __global const float4* tri_shade, __global const ClsTexture* textures,
                                  __global const uint* texels, floatN* out) {
    uintN idv = vloadN(0, ids);
    floatN qx0 = vloadN(0, cx), qy0 = vloadN(0, cy);

    /* One pass per run of equal ids (a triangle usually covers several neighbouring
     * pixels): its record is read once and its planes evaluated on every lane, kept
     * where the lane belongs to it. Textured lanes keep the primary colour in (r, g, b,
     * a) and the secondary in (sr, sg, sb) until the texel modulates them. An untextured
     * run keeps its planes' numerators, and its lanes' w in `den`, divided once for the
     * block after the runs (a division per run was a third of this function; the same
     * quotients, num * (1 / den)): (r, g, b), the alpha where it is interpolated (in an,
     * on lanes a_num), the position, normal and vertex colour; den = 1 leaves the other
     * lanes as they are. */
    floatN den = (floatN)(1.0f), an = (floatN)(0.0f);
    intN a_num = (intN)(0);
    floatN r = (floatN)(view.background.x), g = (floatN)(view.background.y), b = (floatN)(view.background.z);
    floatN a = (floatN)(view.background.w);
    floatN px = (floatN)(0.0f), py = (floatN)(0.0f), pz = (floatN)(-1.0f);
    floatN nx = (floatN)(0.0f), ny = (floatN)(0.0f), nz = (floatN)(1.0f);
    floatN vr = (floatN)(0.0f), vg = (floatN)(0.0f), vb = (floatN)(0.0f);  /* vertex colours (coloured phong) */
    floatN sr = (floatN)(0.0f), sg = (floatN)(0.0f), sb = (floatN)(0.0f);  /* secondary (textured) */
    floatN ts = (floatN)(0.0f), tt = (floatN)(0.0f), lod = (floatN)(0.0f); /* texture coordinates, LOD */
    intN phong = (intN)(0), coloured = (intN)(0), textured = (intN)(0), material = (intN)(-1);
    int texture[CLS_LANES];
    int any_phong = 0, any_coloured = 0, any_textured = 0, any_textured_phong = 0;
    for (int l = 0; l < CLS_LANES; ++l) texture[l] = -1;
#if CLS_PBR
    ClsPbrLanes pbr;
    pbr.vr = pbr.vg = pbr.vb = pbr.va = pbr.s = pbr.t = (floatN)(0.0f);
    for (int k = 0; k < 4; ++k) pbr.d[k] = (floatN)(0.0f);
    pbr.coloured = (intN)(0);
    for (int l = 0; l < CLS_LANES; ++l) pbr.material[l] = -1;
    intN pbr_lanes = (intN)(0);
#endif
    for (uint runs = cls_run_starts(idv); runs; runs &= runs - 1u) {
        const int l = cls_lowest_lane(runs);
        const uint id = ids[l];
        intN mine = idv == id;
        __global const ClsTriShade* s = cls_record(tri_shade, view.shade_stride, id);
        const float4 wp = (float4)(s->w_plane[0], s->w_plane[1], s->w_plane[2], 0.0f);
        uint tag = s->tag, mode = cls_tag_mode(tag), m = cls_tag_material(tag);
        int tex = (CLS_TEXTURES && (tag & CLS_TAG_TEXTURED)) ? materials[m].texture : -1;
        if (mode == CLS_SHADE_FLAT && tex < 0) {
            float4 c = s->a[0];
            select3_n(&r, &g, &b, (floatN)(c.x), (floatN)(c.y), (floatN)(c.z), mine);
            a = select(a, (floatN)(c.w), mine);
            continue;
        }
        /* Perspective-correct interpolation: value = plane . q / (w plane . q), q relative
         * to the planes' origin. */
        float4 a0 = s->a[0], a1 = s->a[1];
        floatN qx = qx0 - a0.w, qy = qy0 - a1.w;
        floatN w = wp.x * qx + wp.y * qy + wp.z, inv_w = (floatN)(1.0f);
#if CLS_PBR
        if (materials[m].model == CLS_MODEL_PBR) { /* a phong record with the position */
            inv_w = 1.0f / w;
            floatN v[10];
            for (int k = 0; k < (mode == CLS_TAG_PHONG_COLOURED ? 10 : 6); ++k) {
                float4 ak = s->a[k];
                v[k] = (ak.x * qx + ak.y * qy + ak.z) * inv_w;
            }
            select3_n(&px, &py, &pz, v[0], v[1], v[2], mine);
            select3_n(&nx, &ny, &nz, v[3], v[4], v[5], mine);
            if (mode == CLS_TAG_PHONG_COLOURED) {
                select3_n(&pbr.vr, &pbr.vg, &pbr.vb, v[6], v[7], v[8], mine);
                pbr.va = select(pbr.va, v[9], mine);
                pbr.coloured |= mine;
            }
            if (tag & CLS_TAG_TEXTURED) {
                floatN s_, t_, d[4];
                cls_texcoord_derivatives_n(s->a[CLS_PLANE_S], s->a[CLS_PLANE_S + 1], wp, qx, qy, inv_w, &s_, &t_, d);
                pbr.s = select(pbr.s, s_, mine), pbr.t = select(pbr.t, t_, mine);
                for (int k = 0; k < 4; ++k) pbr.d[k] = select(pbr.d[k], d[k], mine);
            }
            for (int k = l; k < CLS_LANES; ++k)
                if (ids[k] == id) pbr.material[k] = (int)m;
            pbr_lanes |= mine;
            continue;
        }
#endif
        if (tex >= 0) {
            inv_w = 1.0f / w;
            floatN s_, t_, lambda;
            cls_texcoords_n(s->a[CLS_PLANE_S], s->a[CLS_PLANE_S + 1], wp, qx, qy, inv_w, (float)textures[tex].width,
                            (float)textures[tex].height, &s_, &t_, &lambda);
            ts = select(ts, s_, mine), tt = select(tt, t_, mine), lod = select(lod, lambda, mine);
            textured |= mine;
            any_textured = 1;
            for (int k = l; k < CLS_LANES; ++k)
                if (ids[k] == id) texture[k] = tex;
        }
        if (mode == CLS_SHADE_FLAT) {
            float4 c = s->a[2], c2 = s->a[3];
            select3_n(&r, &g, &b, (floatN)(c.x), (floatN)(c.y), (floatN)(c.z), mine);
            a = select(a, (floatN)(c.w), mine);
            select3_n(&sr, &sg, &sb, (floatN)(c2.x), (floatN)(c2.y), (floatN)(c2.z), mine);
            continue;
        }
        float4 a2 = s->a[2];
        floatN v0 = (a0.x * qx + a0.y * qy + a0.z) * inv_w;
        floatN v1 = (a1.x * qx + a1.y * qy + a1.z) * inv_w;
        floatN v2 = (a2.x * qx + a2.y * qy + a2.z) * inv_w;
        if (tex < 0) den = select(den, w, mine);
        /* Phong where lighting needs no position: the record has the normal only (the
         * position stays as it is, unused). */
        const int normal_only = mode == CLS_SHADE_PHONG && tex < 0 && !view.shade_position;
        floatN v3 = (floatN)(0.0f);
        if (!normal_only) {
            float4 a3 = s->a[3];
            v3 = (a3.x * qx + a3.y * qy + a3.z) * inv_w;
        }
        if (mode == CLS_SHADE_GOURAUD) {
            select3_n(&r, &g, &b, v0, v1, v2, mine);
            if (tex < 0) {
                an = select(an, v3, mine);
                a_num |= mine;
                continue;
            }
            a = select(a, v3, mine);
            floatN c[3];
            for (int k = 0; k < 3; ++k) {
                float4 ak = s->a[4 + k];
                c[k] = (ak.x * qx + ak.y * qy + ak.z) * inv_w;
            }
            select3_n(&sr, &sg, &sb, c[0], c[1], c[2], mine);
            continue;
        }
        if (normal_only) {
            select3_n(&nx, &ny, &nz, v0, v1, v2, mine);
        } else {
            float4 a4 = s->a[4], a5 = s->a[5];
            floatN v4 = (a4.x * qx + a4.y * qy + a4.z) * inv_w;
            floatN v5 = (a5.x * qx + a5.y * qy + a5.z) * inv_w;
            select3_n(&px, &py, &pz, v0, v1, v2, mine);
            select3_n(&nx, &ny, &nz, v3, v4, v5, mine);
        }
        floatN alpha = (floatN)(clamp(materials[m].diffuse.w, 0.0f, 1.0f));
        if (mode == CLS_TAG_PHONG_COLOURED) {
            floatN c[4];
            for (int k = 0; k < 4; ++k) {
                float4 ak = s->a[6 + k];
                c[k] = (ak.x * qx + ak.y * qy + ak.z) * inv_w;
            }
            select3_n(&vr, &vg, &vb, c[0], c[1], c[2], mine);
            if (tex < 0) {
                an = select(an, c[3], mine);
                a_num |= mine;
            } else {
                alpha = clamp(c[3], 0.0f, 1.0f);
            }
            coloured |= mine;
            any_coloured = 1;
        }
        a = select(a, alpha, mine);
        material = select(material, (intN)((int)m), mine);
        phong |= mine;
        any_phong = 1;
        any_textured_phong |= tex >= 0;
    }
    /* The untextured runs' quotients. */
    const floatN inv_den = 1.0f / den;
    r *= inv_den, g *= inv_den, b *= inv_den;
    px *= inv_den, py *= inv_den, pz *= inv_den;
    nx *= inv_den, ny *= inv_den, nz *= inv_den;
    vr *= inv_den, vg *= inv_den, vb *= inv_den;
    an *= inv_den;
    a = select(a, select(an, clamp(an, 0.0f, 1.0f), coloured), a_num);
#if CLS_PBR
    if (CLS_ANY(pbr_lanes)) {
        pbr.px = px, pbr.py = py, pbr.pz = pz, pbr.nx = nx, pbr.ny = ny, pbr.nz = nz;
        cls_normalize_n(&pbr.nx, &pbr.ny, &pbr.nz);
        floatN c[4];
        cls_pbr_n(&pbr, materials, lights, view, textures, texels, c);
        select3_n(&r, &g, &b, c[0], c[1], c[2], pbr_lanes);
        a = select(a, c[3], pbr_lanes);
    }
#endif
    /* Phong lanes: light the interpolated position with the renormalised normal
     * (textured ones: the lighting's two parts). */
    if (any_phong) {
        cls_normalize_n(&nx, &ny, &nz);
        int mat[CLS_LANES];
        vstoreN(material, 0, mat);
        ClsMaterialN m = cls_material_n(materials, mat);
        if (any_coloured) cls_colour_material_n(&m, vr, vg, vb, coloured);
        ClsLitN lit;
        cls_light_n(px, py, pz, nx, ny, nz, &m, lights, view, any_textured_phong, &lit);
        r = select(r, lit.r, phong);
        g = select(g, lit.g, phong);
        b = select(b, lit.b, phong);
        if (any_textured_phong) {
            intN split = phong & textured;
            select3_n(&r, &g, &b, lit.pr, lit.pg, lit.pb, split);
            select3_n(&sr, &sg, &sb, lit.sr, lit.sg, lit.sb, split);
        }
    }
    /* GL_MODULATE with the separate specular colour: texel x primary + secondary, alpha
     * texel alpha x primary alpha. */
    if (any_textured) {
        float T[4][CLS_LANES];
        cls_sample_lanes(textures, texels, texture, ts, tt, lod, T);
        floatN tr = clamp(vloadN(0, T[0]) * r + sr, 0.0f, 1.0f);
        floatN tg = clamp(vloadN(0, T[1]) * g + sg, 0.0f, 1.0f);
        floatN tb = clamp(vloadN(0, T[2]) * b + sb, 0.0f, 1.0f);
        select3_n(&r, &g, &b, tr, tg, tb, textured);
        a = select(a, vloadN(0, T[3]) * a, textured);
    }

    out[0] = r, out[1] = g, out[2] = b, out[3] = a;
}

#endif /* CLSHADE_FRAGMENT_H */
