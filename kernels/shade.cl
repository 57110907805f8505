/* shade.cl: stage 5. One work-item per CLS_LANES consecutive pixels (row-major): read
 * the visibility buffer, compute the perspective-correct barycentrics of each pixel
 * centre in its triangle, and write the colour: the triangle's flat colour, the
 * interpolated vertex colours (gouraud), or the lighting equation at the interpolated
 * eye-space position with the interpolated, renormalised normal (phong), the phong
 * lanes lit together on vectors. Uncovered pixels get the background. The colour is
 * written as float RGBA and/or as 8-bit RGBA, as the host asks. */
#include "shared/coverage.h"
#include "lighting.h"

__kernel void shade_pixels(ClsFrame f, __global const uint* vis_tri, __global const ClsTriangleIn* tris,
                           __global const ClsVertexOut* verts, __global const ClsObject* objects,
                           __global const ClsMaterial* materials, __global const ClsLight* lights,
                           __global const ClsTriShade* tri_shade, uint write_float, __global float4* colour,
                           uint write_8bit, __global uchar4* colour8) {
    uint pixels = f.width * f.height;
    uint base = get_global_id(0) * CLS_LANES;
    if (base >= pixels) return;

    float4 out[CLS_LANES];
    int phong[CLS_LANES];
    int any_phong = 0;
    ClsLitLanes lit;
    for (int l = 0; l < CLS_LANES; ++l) {
        uint p = base + (uint)l;
        uint id = p < pixels ? vis_tri[p] : CLS_NO_TRIANGLE;
        phong[l] = 0;
        out[l] = f.background;
        /* Nothing covers this pixel => background. */
        if (id == CLS_NO_TRIANGLE) continue;
        __global const ClsTriShade* s = &tri_shade[id];
        ClsTriangleIn t = tris[id];
        __global const ClsObject* o = &objects[t.object];
        if (o->shading == CLS_SHADE_FLAT) {
            out[l] = s->flat_colour;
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
            out[l] = flip ? l0 * a->colour_back + l1 * b->colour_back + l2 * c->colour_back
                          : l0 * a->colour_front + l1 * b->colour_front + l2 * c->colour_front;
            continue;
        }
        /* Phong: gather this lane's position, normal and material. */
        if (!any_phong)
            for (int k = 0; k < CLS_LANES; ++k) cls_lit_clear(&lit, k);
        float3 pe = l0 * a->eye_pos.xyz + l1 * b->eye_pos.xyz + l2 * c->eye_pos.xyz;
        float3 n = l0 * a->eye_normal.xyz + l1 * b->eye_normal.xyz + l2 * c->eye_normal.xyz;
        float len = length(n);
        n = len > 0.0f ? n / len : n;
        __global const ClsMaterial* m = &materials[o->material];
        cls_lit_set(&lit, l, pe, flip ? -n : n, m);
        out[l].w = clamp(m->diffuse.w, 0.0f, 1.0f);
        phong[l] = 1;
        any_phong = 1;
    }
    if (any_phong) {
        float R[CLS_LANES], G[CLS_LANES], B[CLS_LANES];
        cls_light_n(&lit, 0, lights, f, R, G, B);
        for (int l = 0; l < CLS_LANES; ++l)
            if (phong[l]) out[l].xyz = (float3)(R[l], G[l], B[l]);
    }
    /* Float colour and/or 8-bit colour: round(clamp(c, 0, 1) * 255), halves up. */
    for (int l = 0; l < CLS_LANES && base + (uint)l < pixels; ++l) {
        if (write_float) colour[base + (uint)l] = out[l];
        if (write_8bit) colour8[base + (uint)l] = convert_uchar4(floor(clamp(out[l], 0.0f, 1.0f) * 255.0f + 0.5f));
    }
}
