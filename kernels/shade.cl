/* shade.cl: stage 5. One work-item per pixel: read the visibility buffer, compute the
 * perspective-correct barycentrics of the pixel centre in its triangle, and write the
 * colour: the triangle's flat colour, the interpolated vertex colours (gouraud), or the
 * lighting equation at the interpolated eye-space position with the interpolated,
 * renormalised normal (phong). Uncovered pixels get the background. */
#include "shared/coverage.h"
#include "lighting.h"

__kernel void shade_pixels(ClsFrame f, __global const uint* vis_tri, __global const ClsTriangleIn* tris,
                           __global const ClsVertexOut* verts, __global const ClsObject* objects,
                           __global const ClsMaterial* materials, __global const ClsLight* lights,
                           __global const ClsTriShade* tri_shade, __global float4* colour) {
    uint p = get_global_id(0);
    if (p >= f.width * f.height) return;
    uint id = vis_tri[p];
    /* Nothing covers this pixel => background. */
    if (id == CLS_NO_TRIANGLE) {
        colour[p] = f.background;
        return;
    }
    __global const ClsTriShade* s = &tri_shade[id];
    ClsTriangleIn t = tris[id];
    __global const ClsObject* o = &objects[t.object];
    if (o->shading == CLS_SHADE_FLAT) {
        colour[p] = s->flat_colour;
        return;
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
        colour[p] = flip ? l0 * a->colour_back + l1 * b->colour_back + l2 * c->colour_back
                         : l0 * a->colour_front + l1 * b->colour_front + l2 * c->colour_front;
        return;
    }
    float3 pe = l0 * a->eye_pos.xyz + l1 * b->eye_pos.xyz + l2 * c->eye_pos.xyz;
    float3 n = l0 * a->eye_normal.xyz + l1 * b->eye_normal.xyz + l2 * c->eye_normal.xyz;
    float len = length(n);
    n = len > 0.0f ? n / len : n;
    if (flip) n = -n;
    colour[p] = cls_light(pe, n, &materials[o->material], lights, f);
}
