/* lighting.h (kernels only): OpenGL 2.1's lighting equation (section 2.14.1), single
 * colour, no separate specular, evaluated in eye space:
 *   c = e + a_m*a_global + sum_i att_i*spot_i*[a_m*a_li + max(n.L,0)*d_m*d_li
 *                                             + f_i*max(n.h,0)^s*s_m*s_li]
 * used per vertex (gouraud), per triangle (flat) and per fragment (phong). The C++
 * reference has its own plain version of this; the tests hold the two together. */
#ifndef CLSHADE_LIGHTING_H
#define CLSHADE_LIGHTING_H

#include "shared/types.h"

/* x^y for x >= 0 with 0^0 = 1, as pow() defines it; exp2(y*log2(x)) is much faster
 * than pow on PoCL and stays well inside the colour tolerance. */
static inline __attribute__((always_inline)) float cls_powr(float x, float y) {
    if (y == 0.0f) return 1.0f;
    if (x <= 0.0f) return 0.0f;
    return exp2(y * log2(x));
}

/* The lit colour at eye-space point p with unit normal n, clamped to [0,1]; alpha is
 * the material's diffuse alpha. */
static inline __attribute__((always_inline)) float4 cls_light(float3 p, float3 n, __global const ClsMaterial* m,
                                                              __global const ClsLight* lights, ClsFrame f) {
    float3 c = m->emission.xyz + m->ambient.xyz * f.global_ambient.xyz;
    float3 V = f.local_viewer ? normalize(-p) : (float3)(0.0f, 0.0f, 1.0f);
    for (uint i = 0; i < f.num_lights; ++i) {
        __global const ClsLight* l = &lights[i];
        float3 L;
        float att = 1.0f;
        if (l->position.w == 0.0f) {
            L = normalize(l->position.xyz);
        } else {
            float3 vp = l->position.xyz / l->position.w - p;
            float d = length(vp);
            L = vp / d;
            att = 1.0f / (l->k0 + l->k1 * d + l->k2 * d * d);
        }
        float spot = 1.0f;
        if (l->is_spot) {
            float cos_a = dot(-L, l->spot_direction.xyz);
            spot = cos_a >= l->spot_cos_cutoff ? cls_powr(fmax(cos_a, 0.0f), l->spot_exponent) : 0.0f;
        }
        float ndotl = dot(n, L);
        float3 term = m->ambient.xyz * l->ambient.xyz + fmax(ndotl, 0.0f) * m->diffuse.xyz * l->diffuse.xyz;
        if (ndotl > 0.0f) {
            float3 h = normalize(L + V);
            term += cls_powr(fmax(dot(n, h), 0.0f), m->shininess) * m->specular.xyz * l->specular.xyz;
        }
        c += (att * spot) * term;
    }
    return (float4)(clamp(c, 0.0f, 1.0f), clamp(m->diffuse.w, 0.0f, 1.0f));
}

#endif /* CLSHADE_LIGHTING_H */
