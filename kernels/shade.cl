/* shade.cl: stage 5. One work-item per CLS_LANES consecutive pixels (row-major): read
 * the visibility buffer, compute the perspective-correct barycentrics of each pixel
 * centre in its triangle, and write the colour: the triangle's flat colour, the
 * interpolated vertex colours (gouraud), or the lighting equation at the interpolated
 * eye-space position with the interpolated, renormalised normal (phong). Uncovered
 * pixels get the background. Per-lane inputs are gathered into private arrays; the
 * lighting itself runs on floatN vectors (one lane per pixel), which PoCL turns into
 * wide SIMD code on CPUs; on GPUs CLS_LANES is 1 and it is ordinary scalar code. */
#include "shared/coverage.h"
#include "lanes.h"
#include "lighting.h"

/* x^y for x >= 0, with 0^0 = 1 (as pow), on vectors. */
static inline __attribute__((always_inline)) floatN cls_powr_n(floatN x, floatN y) {
    floatN r = exp2(y * log2(fmax(x, (floatN)(1e-30f))));
    r = select(r, (floatN)(0.0f), x <= 0.0f);
    return select(r, (floatN)(1.0f), y == 0.0f);
}

/* The lighting equation of lighting.h, one pixel per lane. Material per lane. */
static inline __attribute__((always_inline)) void cls_light_n(
    floatN px, floatN py, floatN pz, floatN nx, floatN ny, floatN nz, floatN er, floatN eg, floatN eb, floatN ar,
    floatN ag, floatN ab, floatN dr, floatN dg, floatN db, floatN sr, floatN sg, floatN sb, floatN shin,
    __global const ClsLight* lights, ClsFrame f, floatN* out_r, floatN* out_g, floatN* out_b) {
    floatN cr = er + ar * f.global_ambient.x, cg = eg + ag * f.global_ambient.y, cb = eb + ab * f.global_ambient.z;
    floatN vx = (floatN)(0.0f), vy = (floatN)(0.0f), vz = (floatN)(1.0f);
    if (f.local_viewer) {
        floatN inv = rsqrt(px * px + py * py + pz * pz);
        vx = -px * inv;
        vy = -py * inv;
        vz = -pz * inv;
    }
    for (uint i = 0; i < f.num_lights; ++i) {
        __global const ClsLight* l = &lights[i];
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
        if (l->is_spot) {
            floatN c = -(lx * l->spot_direction.x + ly * l->spot_direction.y + lz * l->spot_direction.z);
            floatN spot = cls_powr_n(fmax(c, 0.0f), (floatN)(l->spot_exponent));
            att *= select((floatN)(0.0f), spot, c >= l->spot_cos_cutoff);
        }
        floatN ndotl = nx * lx + ny * ly + nz * lz;
        floatN diff = fmax(ndotl, 0.0f);
        floatN hx = lx + vx, hy = ly + vy, hz = lz + vz;
        floatN ndoth = fmax((nx * hx + ny * hy + nz * hz) * rsqrt(hx * hx + hy * hy + hz * hz), 0.0f);
        floatN spec = select((floatN)(0.0f), cls_powr_n(ndoth, shin), ndotl > 0.0f);
        cr += att * (ar * l->ambient.x + diff * dr * l->diffuse.x + spec * sr * l->specular.x);
        cg += att * (ag * l->ambient.y + diff * dg * l->diffuse.y + spec * sg * l->specular.y);
        cb += att * (ab * l->ambient.z + diff * db * l->diffuse.z + spec * sb * l->specular.z);
    }
    *out_r = clamp(cr, 0.0f, 1.0f);
    *out_g = clamp(cg, 0.0f, 1.0f);
    *out_b = clamp(cb, 0.0f, 1.0f);
}

__kernel void shade_pixels(ClsFrame f, __global const uint* vis_tri, __global const ClsTriangleIn* tris,
                           __global const ClsVertexOut* verts, __global const ClsObject* objects,
                           __global const ClsMaterial* materials, __global const ClsLight* lights,
                           __global const ClsTriShade* tri_shade, __global float4* colour) {
    uint pixels = f.width * f.height;
    uint base = get_global_id(0) * CLS_LANES;
    if (base >= pixels) return;

    /* Gather what each lane needs; lanes that need no lighting get harmless inputs. */
    float P[3][CLS_LANES], N[3][CLS_LANES], M[13][CLS_LANES];
    float4 fixed_colour[CLS_LANES];
    int lit[CLS_LANES];
    int any_lit = 0;
    for (int l = 0; l < CLS_LANES; ++l) {
        uint p = base + (uint)l;
        uint id = p < pixels ? vis_tri[p] : CLS_NO_TRIANGLE;
        lit[l] = 0;
        fixed_colour[l] = f.background;
        P[0][l] = P[1][l] = 0.0f;
        P[2][l] = -1.0f;
        N[0][l] = N[1][l] = 0.0f;
        N[2][l] = 1.0f;
        for (int k = 0; k < 13; ++k) M[k][l] = 0.0f;
        /* Nothing covers this pixel => background. */
        if (id == CLS_NO_TRIANGLE) continue;
        __global const ClsTriShade* s = &tri_shade[id];
        ClsTriangleIn t = tris[id];
        __global const ClsObject* o = &objects[t.object];
        if (o->shading == CLS_SHADE_FLAT) {
            fixed_colour[l] = s->flat_colour;
            continue;
        }
        /* Perspective-correct barycentrics at the pixel centre. */
        float3 q = (float3)((float)(p % f.width) + 0.5f, (float)(p / f.width) + 0.5f, 1.0f);
        float l0 = dot(s->bary[0].xyz, q), l1 = dot(s->bary[1].xyz, q), l2 = dot(s->bary[2].xyz, q);
        float inv = 1.0f / (l0 + l1 + l2);
        l0 *= inv;
        l1 *= inv;
        l2 *= inv;
        __global const ClsVertexOut* a = &verts[t.v0];
        __global const ClsVertexOut* b = &verts[t.v1];
        __global const ClsVertexOut* c = &verts[t.v2];
        int flip = f.two_side && s->back_facing;
        if (o->shading == CLS_SHADE_GOURAUD) {
            fixed_colour[l] = flip ? l0 * a->colour_back + l1 * b->colour_back + l2 * c->colour_back
                                   : l0 * a->colour_front + l1 * b->colour_front + l2 * c->colour_front;
            continue;
        }
        float3 pe = l0 * a->eye_pos.xyz + l1 * b->eye_pos.xyz + l2 * c->eye_pos.xyz;
        float3 n = l0 * a->eye_normal.xyz + l1 * b->eye_normal.xyz + l2 * c->eye_normal.xyz;
        float len = length(n);
        n = len > 0.0f ? n / len : n;
        if (flip) n = -n;
        __global const ClsMaterial* m = &materials[o->material];
        P[0][l] = pe.x;
        P[1][l] = pe.y;
        P[2][l] = pe.z;
        N[0][l] = n.x;
        N[1][l] = n.y;
        N[2][l] = n.z;
        M[0][l] = m->emission.x;
        M[1][l] = m->emission.y;
        M[2][l] = m->emission.z;
        M[3][l] = m->ambient.x;
        M[4][l] = m->ambient.y;
        M[5][l] = m->ambient.z;
        M[6][l] = m->diffuse.x;
        M[7][l] = m->diffuse.y;
        M[8][l] = m->diffuse.z;
        M[9][l] = m->specular.x;
        M[10][l] = m->specular.y;
        M[11][l] = m->specular.z;
        M[12][l] = m->shininess;
        fixed_colour[l].w = clamp(m->diffuse.w, 0.0f, 1.0f);
        lit[l] = 1;
        any_lit = 1;
    }

    /* Light the phong lanes together. */
    float R[CLS_LANES], G[CLS_LANES], B[CLS_LANES];
    if (any_lit) {
        floatN r, g, b;
        cls_light_n(vloadN(0, P[0]), vloadN(0, P[1]), vloadN(0, P[2]), vloadN(0, N[0]), vloadN(0, N[1]),
                    vloadN(0, N[2]), vloadN(0, M[0]), vloadN(0, M[1]), vloadN(0, M[2]), vloadN(0, M[3]),
                    vloadN(0, M[4]), vloadN(0, M[5]), vloadN(0, M[6]), vloadN(0, M[7]), vloadN(0, M[8]),
                    vloadN(0, M[9]), vloadN(0, M[10]), vloadN(0, M[11]), vloadN(0, M[12]), lights, f, &r, &g, &b);
        vstoreN(r, 0, R);
        vstoreN(g, 0, G);
        vstoreN(b, 0, B);
    }
    for (int l = 0; l < CLS_LANES; ++l) {
        uint p = base + (uint)l;
        if (p >= pixels) break;
        colour[p] = lit[l] ? (float4)(R[l], G[l], B[l], fixed_colour[l].w) : fixed_colour[l];
    }
}
