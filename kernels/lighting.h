/* lighting.h (kernels only): OpenGL 2.1's lighting equation (section 2.14.1), the
 * single colour (and, for textured materials, its primary and secondary parts apart:
 * GL_SEPARATE_SPECULAR_COLOR), evaluated in eye space:
 *   c = e + a_m*a_global + sum_i att_i*spot_i*[a_m*a_li + max(n.L,0)*d_m*d_li
 *                                             + f_i*max(n.h,0)^s*s_m*s_li]
 * on floatN vectors, one point per lane (per vertex for gouraud, per triangle for
 * flat, per pixel for phong). Callers gather each lane's inputs into vectors; the C++
 * reference has its own plain version, and the tests hold the two together. */
#ifndef CLSHADE_LIGHTING_H
#define CLSHADE_LIGHTING_H

#include "common.h"
#include "lanes.h"

/* A material on every lane: usually the same one (broadcast), else gathered. */
typedef struct ClsMaterialN {
    floatN er, eg, eb, ar, ag, ab, dr, dg, db, sr, sg, sb, shininess;
} ClsMaterialN;

/* Lane l uses material index[l]; an unused lane (index < 0) gets the first used lane's
 * (material 0 when no lane is used). */
CLS_ALWAYS_INLINE ClsMaterialN cls_material_n(__global const ClsMaterial* materials, const int* index) {
    int first = -1, same = 1;
    for (int l = 0; l < CLS_LANES; ++l) {
        if (index[l] < 0) continue;
        if (first < 0) first = index[l];
        same &= index[l] == first;
    }
    ClsMaterialN r;
    if (same) {
        __global const ClsMaterial* m = &materials[first < 0 ? 0 : first];
        r.er = (floatN)(m->emission.x), r.eg = (floatN)(m->emission.y), r.eb = (floatN)(m->emission.z);
        r.ar = (floatN)(m->ambient.x), r.ag = (floatN)(m->ambient.y), r.ab = (floatN)(m->ambient.z);
        r.dr = (floatN)(m->diffuse.x), r.dg = (floatN)(m->diffuse.y), r.db = (floatN)(m->diffuse.z);
        r.sr = (floatN)(m->specular.x), r.sg = (floatN)(m->specular.y), r.sb = (floatN)(m->specular.z);
        r.shininess = (floatN)(m->shininess);
        return r;
    }
    float v[13][CLS_LANES];
    for (int l = 0; l < CLS_LANES; ++l) {
        __global const ClsMaterial* m = &materials[index[l] < 0 ? first : index[l]];
        float4 e = m->emission, a = m->ambient, d = m->diffuse, s = m->specular;
        v[0][l] = e.x, v[1][l] = e.y, v[2][l] = e.z, v[3][l] = a.x, v[4][l] = a.y, v[5][l] = a.z;
        v[6][l] = d.x, v[7][l] = d.y, v[8][l] = d.z, v[9][l] = s.x, v[10][l] = s.y, v[11][l] = s.z;
        v[12][l] = m->shininess;
    }
    r.er = vloadN(0, v[0]), r.eg = vloadN(0, v[1]), r.eb = vloadN(0, v[2]);
    r.ar = vloadN(0, v[3]), r.ag = vloadN(0, v[4]), r.ab = vloadN(0, v[5]);
    r.dr = vloadN(0, v[6]), r.dg = vloadN(0, v[7]), r.db = vloadN(0, v[8]);
    r.sr = vloadN(0, v[9]), r.sg = vloadN(0, v[10]), r.sb = vloadN(0, v[11]);
    r.shininess = vloadN(0, v[12]);
    return r;
}

/* Normalise (x, y, z) on every lane; zero stays zero. */
CLS_ALWAYS_INLINE void cls_normalize_n(floatN* x, floatN* y, floatN* z) {
    floatN len2 = *x * *x + *y * *y + *z * *z;
    floatN inv = select(rsqrt(len2), (floatN)(0.0f), len2 == 0.0f);
    *x *= inv;
    *y *= inv;
    *z *= inv;
}

/* Single-precision bit fields: 23 mantissa bits under an 8-bit exponent biased by 127;
 * the bits of 1.0f (exponent 0, mantissa 0). */
#define CLS_F32_MANTISSA_BITS 23
#define CLS_F32_MANTISSA_MASK 0x007fffff
#define CLS_F32_EXPONENT_MASK 0xff
#define CLS_F32_EXPONENT_BIAS 127
#define CLS_F32_ONE 0x3f800000

/* log2(x) for normal x > 0 on vectors: x = 2^e * m with m in [sqrt(1/2), sqrt(2)),
 * log2(m) = 2/ln(2) * atanh((m - 1) / (m + 1)) by its series to t^9 (error < 1e-9).
 * PoCL's own log2 is a scalar call per lane. */
CLS_ALWAYS_INLINE floatN cls_log2_n(floatN x) {
    intN bits = as_intN(x);
    intN e = ((bits >> CLS_F32_MANTISSA_BITS) & CLS_F32_EXPONENT_MASK) - CLS_F32_EXPONENT_BIAS;
    floatN m = as_floatN((bits & CLS_F32_MANTISSA_MASK) | CLS_F32_ONE);
    intN big = m > 1.41421356f;
    m = select(m, m * 0.5f, big);
    e = select(e, e + 1, big);
    floatN t = (m - 1.0f) / (m + 1.0f), t2 = t * t;
    floatN s = t * (1.0f + t2 * (1.0f / 3.0f + t2 * (1.0f / 5.0f + t2 * (1.0f / 7.0f + t2 * (1.0f / 9.0f)))));
    return convert_floatN(e) + s * 2.88539008f;
}

/* 2^x on vectors, x clamped to [-126, 126]: 2^floor(x) from the exponent bits times a
 * degree-6 polynomial for 2^frac (relative error about 2e-7). */
CLS_ALWAYS_INLINE floatN cls_exp2_n(floatN x) {
    x = clamp(x, -126.0f, 126.0f);
    floatN i = floor(x), t = x - i;
    floatN p =
        1.0f + t * (0.693147182f +
                    t * (0.240226507f +
                         t * (0.0555041087f + t * (0.00961812911f + t * (0.00133335581f + t * 0.000154035304f)))));
    return p * as_floatN((convert_intN(i) + CLS_F32_EXPONENT_BIAS) << CLS_F32_MANTISSA_BITS);
}

/* x^y for x >= 0, with 0^0 = 1 (as pow); 2^(y*log2(x)) is much faster than pow on
 * PoCL and well inside the colour tolerance. */
CLS_ALWAYS_INLINE floatN cls_powr_n(floatN x, floatN y) {
    floatN r = cls_exp2_n(y * cls_log2_n(fmax(x, (floatN)(1e-30f))));
    r = select(r, (floatN)(0.0f), x <= 0.0f);
    return select(r, (floatN)(1.0f), y == 0.0f);
}

/* Light l seen from eye-space points p, every lane: the unit vector L towards it and its
 * distance attenuation times its spot factor (OpenGL 2.1 section 2.14.1, as both
 * shading models use them). Returns 0 when the spot's cone leaves every lane out (the
 * light then adds nothing; L and att are not set). */
CLS_ALWAYS_INLINE int cls_light_toward_n(__global const ClsLight* l, floatN px, floatN py, floatN pz, floatN* lx,
                                         floatN* ly, floatN* lz, floatN* att) {
    if (l->position.w == 0.0f) {
        float3 d = normalize(l->position.xyz);
        *lx = (floatN)(d.x);
        *ly = (floatN)(d.y);
        *lz = (floatN)(d.z);
        *att = (floatN)(1.0f);
    } else {
        float3 q = l->position.xyz / l->position.w;
        *lx = q.x - px;
        *ly = q.y - py;
        *lz = q.z - pz;
        floatN d2 = *lx * *lx + *ly * *ly + *lz * *lz;
        floatN inv = rsqrt(d2);
        floatN d = d2 * inv;
        *lx *= inv;
        *ly *= inv;
        *lz *= inv;
        *att = 1.0f / (l->k0 + l->k1 * d + l->k2 * d2);
    }
    /* Spotlight cone and exponent. */
    if (l->is_spot) {
        floatN c = -(*lx * l->spot_direction.x + *ly * l->spot_direction.y + *lz * l->spot_direction.z);
        intN inside = c >= l->spot_cos_cutoff;
        if (!CLS_ANY(inside)) return 0;
        floatN spot = cls_powr_n(fmax(c, 0.0f), (floatN)(l->spot_exponent));
        *att *= select((floatN)(0.0f), spot, inside);
    }
    return 1;
}

/* The lighting's result on every lane: the clamped sum (r, g, b) and, when asked for,
 * its two parts for texturing (GL_SEPARATE_SPECULAR_COLOR): the primary (emission,
 * ambient and diffuse terms) and the secondary (the specular terms), each clamped. The
 * sum is accumulated apart from the parts, so it does not depend on whether they are. */
typedef struct ClsLitN {
    floatN r, g, b, pr, pg, pb, sr, sg, sb;
} ClsLitN;

/* The lit colour at eye-space points p with unit normals n, every lane; with `split`
 * its parts too. */
CLS_NOINLINE void cls_light_n(floatN px, floatN py, floatN pz, floatN nx, floatN ny, floatN nz, const ClsMaterialN* m,
                              __global const ClsLight* lights, ClsView view, int split, ClsLitN* out) {
    split = CLS_TEXTURES && split;
    floatN ar = m->ar, ag = m->ag, ab = m->ab, dr = m->dr, dg = m->dg, db = m->db;
    floatN sr = m->sr, sg = m->sg, sb = m->sb, shin = m->shininess;
    /* Emission and the global ambient. */
    floatN cr = m->er + ar * view.global_ambient.x;
    floatN cg = m->eg + ag * view.global_ambient.y;
    floatN cb = m->eb + ab * view.global_ambient.z;
    floatN qr = cr, qg = cg, qb = cb;                                     /* the primary part */
    floatN tr = (floatN)(0.0f), tg = (floatN)(0.0f), tb = (floatN)(0.0f); /* the secondary */
    /* V: towards the eye, or (0,0,1) for an infinite viewer. */
    floatN vx = (floatN)(0.0f), vy = (floatN)(0.0f), vz = (floatN)(1.0f);
    if (view.local_viewer) {
        floatN inv = rsqrt(px * px + py * py + pz * pz);
        vx = -px * inv;
        vy = -py * inv;
        vz = -pz * inv;
    }
    for (uint i = 0; i < view.num_lights; ++i) {
        __global const ClsLight* l = &lights[i];
        /* L: unit vector towards the light; att: attenuation and spot factor. */
        floatN lx, ly, lz, att;
        if (!cls_light_toward_n(l, px, py, pz, &lx, &ly, &lz, &att)) continue;
        /* Diffuse, and the Blinn-Phong highlight only for light from the front (f_i). */
        floatN ndotl = nx * lx + ny * ly + nz * lz;
        floatN diff = fmax(ndotl, 0.0f);
        intN front = ndotl > 0.0f;
        floatN spec = (floatN)(0.0f);
        if (CLS_ANY(front)) {
            floatN hx = lx + vx, hy = ly + vy, hz = lz + vz;
            floatN ndoth = fmax((nx * hx + ny * hy + nz * hz) * rsqrt(hx * hx + hy * hy + hz * hz), 0.0f);
            spec = select((floatN)(0.0f), cls_powr_n(ndoth, shin), front);
        }
        /* The ambient and diffuse terms, the specular term. */
        floatN kr = ar * l->ambient.x + diff * dr * l->diffuse.x, hr = spec * sr * l->specular.x;
        floatN kg = ag * l->ambient.y + diff * dg * l->diffuse.y, hg = spec * sg * l->specular.y;
        floatN kb = ab * l->ambient.z + diff * db * l->diffuse.z, hb = spec * sb * l->specular.z;
        cr += att * (kr + hr);
        cg += att * (kg + hg);
        cb += att * (kb + hb);
        if (split) {
            qr += att * kr, qg += att * kg, qb += att * kb;
            tr += att * hr, tg += att * hg, tb += att * hb;
        }
    }
    out->r = clamp(cr, 0.0f, 1.0f);
    out->g = clamp(cg, 0.0f, 1.0f);
    out->b = clamp(cb, 0.0f, 1.0f);
    if (!split) return;
    out->pr = clamp(qr, 0.0f, 1.0f), out->pg = clamp(qg, 0.0f, 1.0f), out->pb = clamp(qb, 0.0f, 1.0f);
    out->sr = clamp(tr, 0.0f, 1.0f), out->sg = clamp(tg, 0.0f, 1.0f), out->sb = clamp(tb, 0.0f, 1.0f);
}

/* glColorMaterial(GL_AMBIENT_AND_DIFFUSE) on vectors: where `use`, the colour (r, g, b)
 * replaces the material's ambient and diffuse. */
CLS_ALWAYS_INLINE void cls_colour_material_n(ClsMaterialN* m, floatN r, floatN g, floatN b, intN use) {
    m->ar = select(m->ar, r, use), m->ag = select(m->ag, g, use), m->ab = select(m->ab, b, use);
    m->dr = select(m->dr, r, use), m->dg = select(m->dg, g, use), m->db = select(m->db, b, use);
}

/* Per lane, the colour that replaces the material's ambient and diffuse (and gives the
 * alpha), where use[l]. */
typedef struct ClsColourLanes {
    float rgba[4][CLS_LANES];
    int use[CLS_LANES];
    int any;
} ClsColourLanes;

CLS_ALWAYS_INLINE void cls_colour_lanes_none(ClsColourLanes* c) {
    CLS_FILL_ROWS(c->rgba, 4, 0.0f);
    for (int l = 0; l < CLS_LANES; ++l) c->use[l] = 0;
    c->any = 0;
}

CLS_ALWAYS_INLINE void cls_colour_lanes_set(ClsColourLanes* c, int l, float4 rgba) {
    c->rgba[0][l] = rgba.x, c->rgba[1][l] = rgba.y, c->rgba[2][l] = rgba.z, c->rgba[3][l] = rgba.w;
    c->use[l] = -1;
    c->any = 1;
}

/* Lane l of the lighting's input rows (cls_light_lanes): eye-space point p, unit normal n. */
CLS_ALWAYS_INLINE void cls_set_light_in(float in[6][CLS_LANES], int l, float3 p, float3 n) {
    in[0][l] = p.x, in[1][l] = p.y, in[2][l] = p.z;
    in[3][l] = n.x, in[4][l] = n.y, in[5][l] = n.z;
}

/* cls_light_n on the rows in[] (cls_set_light_in), into colour[l] for every lane l with
 * a material (material[l] >= 0, m gathered from them), with the vertex colours of
 * `colours` where they apply: RGBA, the alpha being the material's diffuse alpha (the
 * colour's where it applies), clamped like the colour. With `secondary`, lanes whose
 * material has a texture get the primary part in colour[l] and the secondary in
 * secondary[l] (w 0). */
CLS_ALWAYS_INLINE void cls_light_lanes(float in[6][CLS_LANES], const int* material, ClsMaterialN m,
                                       const ClsColourLanes* colours, __global const ClsMaterial* materials,
                                       __global const ClsLight* lights, ClsView view, float4* colour,
                                       float4* secondary) {
    if (colours->any) {
        cls_colour_material_n(&m, vloadN(0, colours->rgba[0]), vloadN(0, colours->rgba[1]), vloadN(0, colours->rgba[2]),
                              vloadN(0, colours->use));
    }
    ClsLitN lit;
    cls_light_n(vloadN(0, in[0]), vloadN(0, in[1]), vloadN(0, in[2]), vloadN(0, in[3]), vloadN(0, in[4]),
                vloadN(0, in[5]), &m, lights, view, secondary != 0, &lit);
    float rgb[9][CLS_LANES];
    vstoreN(lit.r, 0, rgb[0]);
    vstoreN(lit.g, 0, rgb[1]);
    vstoreN(lit.b, 0, rgb[2]);
    if (secondary) {
        vstoreN(lit.pr, 0, rgb[3]), vstoreN(lit.pg, 0, rgb[4]), vstoreN(lit.pb, 0, rgb[5]);
        vstoreN(lit.sr, 0, rgb[6]), vstoreN(lit.sg, 0, rgb[7]), vstoreN(lit.sb, 0, rgb[8]);
    }
    for (int l = 0; l < CLS_LANES; ++l) {
        if (material[l] < 0) continue;
        float alpha = clamp(colours->use[l] ? colours->rgba[3][l] : materials[material[l]].diffuse.w, 0.0f, 1.0f);
        if (secondary && materials[material[l]].texture >= 0) {
            colour[l] = (float4)(rgb[3][l], rgb[4][l], rgb[5][l], alpha);
            secondary[l] = (float4)(rgb[6][l], rgb[7][l], rgb[8][l], 0.0f);
        } else {
            colour[l] = (float4)(rgb[0][l], rgb[1][l], rgb[2][l], alpha);
        }
    }
}

#endif /* CLSHADE_LIGHTING_H */
