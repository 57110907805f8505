/* lighting.h (kernels only): OpenGL 2.1's lighting equation (section 2.14.1), single
 * colour, no separate specular, evaluated in eye space:
 *   c = e + a_m*a_global + sum_i att_i*spot_i*[a_m*a_li + max(n.L,0)*d_m*d_li
 *                                             + f_i*max(n.h,0)^s*s_m*s_li]
 * on floatN vectors, one point per lane (per vertex for gouraud, per triangle for
 * flat, per pixel for phong). Callers gather each lane's inputs into ClsLitLanes; the
 * C++ reference has its own plain version, and the tests hold the two together. */
#ifndef CLSHADE_LIGHTING_H
#define CLSHADE_LIGHTING_H

#include "lanes.h"
#include "shared/types.h"

#define CLS_ALWAYS_INLINE static inline __attribute__((always_inline))

/* Per-lane inputs of the lighting equation, gathered lane by lane. */
typedef struct ClsLitLanes {
    float p[3][CLS_LANES];  /* eye-space position */
    float n[3][CLS_LANES];  /* eye-space unit normal */
    float m[13][CLS_LANES]; /* material: emission rgb, ambient rgb, diffuse rgb, specular rgb, shininess */
} ClsLitLanes;

/* Give lane l harmless inputs (its result is not used). */
CLS_ALWAYS_INLINE void cls_lit_clear(ClsLitLanes* in, int l) {
    in->p[0][l] = in->p[1][l] = 0.0f;
    in->p[2][l] = -1.0f;
    in->n[0][l] = in->n[1][l] = 0.0f;
    in->n[2][l] = 1.0f;
    for (int k = 0; k < 13; ++k) in->m[k][l] = 0.0f;
}

CLS_ALWAYS_INLINE void cls_lit_set(ClsLitLanes* in, int l, float3 p, float3 n, __global const ClsMaterial* m) {
    in->p[0][l] = p.x;
    in->p[1][l] = p.y;
    in->p[2][l] = p.z;
    in->n[0][l] = n.x;
    in->n[1][l] = n.y;
    in->n[2][l] = n.z;
    float4 c[4] = {m->emission, m->ambient, m->diffuse, m->specular};
    for (int k = 0; k < 4; ++k) {
        in->m[3 * k + 0][l] = c[k].x;
        in->m[3 * k + 1][l] = c[k].y;
        in->m[3 * k + 2][l] = c[k].z;
    }
    in->m[12][l] = m->shininess;
}

/* x^y for x >= 0, with 0^0 = 1 (as pow); exp2(y*log2(x)) is much faster than pow on
 * PoCL and well inside the colour tolerance. */
CLS_ALWAYS_INLINE floatN cls_powr_n(floatN x, floatN y) {
    floatN r = exp2(y * log2(fmax(x, (floatN)(1e-30f))));
    r = select(r, (floatN)(0.0f), x <= 0.0f);
    return select(r, (floatN)(1.0f), y == 0.0f);
}

/* The lit colour of every lane, clamped to [0,1]; `flip` negates the normals. */
CLS_ALWAYS_INLINE void cls_light_n(const ClsLitLanes* in, int flip, __global const ClsLight* lights, ClsFrame f,
                                   float* out_r, float* out_g, float* out_b) {
    floatN px = vloadN(0, in->p[0]), py = vloadN(0, in->p[1]), pz = vloadN(0, in->p[2]);
    floatN nx = vloadN(0, in->n[0]), ny = vloadN(0, in->n[1]), nz = vloadN(0, in->n[2]);
    if (flip) {
        nx = -nx;
        ny = -ny;
        nz = -nz;
    }
    floatN ar = vloadN(0, in->m[3]), ag = vloadN(0, in->m[4]), ab = vloadN(0, in->m[5]);
    floatN dr = vloadN(0, in->m[6]), dg = vloadN(0, in->m[7]), db = vloadN(0, in->m[8]);
    floatN sr = vloadN(0, in->m[9]), sg = vloadN(0, in->m[10]), sb = vloadN(0, in->m[11]);
    floatN shin = vloadN(0, in->m[12]);
    /* Emission and the global ambient. */
    floatN cr = vloadN(0, in->m[0]) + ar * f.global_ambient.x;
    floatN cg = vloadN(0, in->m[1]) + ag * f.global_ambient.y;
    floatN cb = vloadN(0, in->m[2]) + ab * f.global_ambient.z;
    /* V: towards the eye, or (0,0,1) for an infinite viewer. */
    floatN vx = (floatN)(0.0f), vy = (floatN)(0.0f), vz = (floatN)(1.0f);
    if (f.local_viewer) {
        floatN inv = rsqrt(px * px + py * py + pz * pz);
        vx = -px * inv;
        vy = -py * inv;
        vz = -pz * inv;
    }
    for (uint i = 0; i < f.num_lights; ++i) {
        __global const ClsLight* l = &lights[i];
        /* L: unit vector towards the light; att: distance attenuation. */
        floatN lx, ly, lz, att;
        if (l->position.w == 0.0f) {
            float3 d = normalize(l->position.xyz);
            lx = (floatN)(d.x);
            ly = (floatN)(d.y);
            lz = (floatN)(d.z);
            att = (floatN)(1.0f);
        } else {
            float3 q = l->position.xyz / l->position.w;
            lx = q.x - px;
            ly = q.y - py;
            lz = q.z - pz;
            floatN d2 = lx * lx + ly * ly + lz * lz;
            floatN inv = rsqrt(d2);
            floatN d = d2 * inv;
            lx *= inv;
            ly *= inv;
            lz *= inv;
            att = 1.0f / (l->k0 + l->k1 * d + l->k2 * d2);
        }
        /* Spotlight cone and exponent. */
        if (l->is_spot) {
            floatN c = -(lx * l->spot_direction.x + ly * l->spot_direction.y + lz * l->spot_direction.z);
            floatN spot = cls_powr_n(fmax(c, 0.0f), (floatN)(l->spot_exponent));
            att *= select((floatN)(0.0f), spot, c >= l->spot_cos_cutoff);
        }
        /* Diffuse, and the Blinn-Phong highlight only for light from the front (f_i). */
        floatN ndotl = nx * lx + ny * ly + nz * lz;
        floatN diff = fmax(ndotl, 0.0f);
        floatN hx = lx + vx, hy = ly + vy, hz = lz + vz;
        floatN ndoth = fmax((nx * hx + ny * hy + nz * hz) * rsqrt(hx * hx + hy * hy + hz * hz), 0.0f);
        floatN spec = select((floatN)(0.0f), cls_powr_n(ndoth, shin), ndotl > 0.0f);
        cr += att * (ar * l->ambient.x + diff * dr * l->diffuse.x + spec * sr * l->specular.x);
        cg += att * (ag * l->ambient.y + diff * dg * l->diffuse.y + spec * sg * l->specular.y);
        cb += att * (ab * l->ambient.z + diff * db * l->diffuse.z + spec * sb * l->specular.z);
    }
    vstoreN(clamp(cr, 0.0f, 1.0f), 0, out_r);
    vstoreN(clamp(cg, 0.0f, 1.0f), 0, out_g);
    vstoreN(clamp(cb, 0.0f, 1.0f), 0, out_b);
}

#endif /* CLSHADE_LIGHTING_H */
