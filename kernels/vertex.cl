/* vertex.cl: stage 1. One work-item per CLS_LANES vertices: object -> clip space (the
 * shared position path), eye-space position and unit normal, and for gouraud objects
 * the lit colour (and, with two_side, the colour lit with the negated normal), the
 * lighting running on all lanes at once.
 * In: ClsVertexIn[], ClsObject[], ClsMaterial[], ClsLight[]. Out: ClsVertexOut[]. */
#include "shared/coverage.h"
#include "lighting.h"

__kernel void vertex_transform(ClsFrame f, __global const ClsVertexIn* vin, __global const ClsObject* objects,
                               __global const ClsMaterial* materials, __global const ClsLight* lights,
                               __global ClsVertexOut* vout) {
    uint base = get_global_id(0) * CLS_LANES;
    if (base >= f.num_vertices) return;
    ClsLitLanes lit;
    int any_gouraud = 0;
    for (int l = 0; l < CLS_LANES; ++l) {
        uint i = base + (uint)l;
        cls_lit_clear(&lit, l);
        if (i >= f.num_vertices) continue;
        ClsVertexIn v = vin[i];
        __global const ClsObject* o = &objects[v.object];
        /* Clip position through the shared rule, so coverage matches the reference. */
        ClsClipVert c = cls_clip_position(o, v.px, v.py, v.pz);
        float3 p = o->eye_from_object[0].xyz * v.px + o->eye_from_object[1].xyz * v.py +
                   o->eye_from_object[2].xyz * v.pz + o->eye_from_object[3].xyz;
        float3 n = o->normal_from_object[0].xyz * v.nx + o->normal_from_object[1].xyz * v.ny +
                   o->normal_from_object[2].xyz * v.nz;
        float len = length(n);
        n = len > 0.0f ? n / len : n;
        __global ClsVertexOut* r = &vout[i];
        r->clip = (float4)(c.x, c.y, c.z, c.w);
        r->eye_pos = (float4)(p, 1.0f);
        r->eye_normal = (float4)(n, 0.0f);
        if (o->shading == CLS_SHADE_GOURAUD) {
            cls_lit_set(&lit, l, p, n, &materials[o->material]);
            any_gouraud = 1;
        }
    }
    /* Gouraud lights every vertex; two-sided lighting needs the back colour too. */
    if (!any_gouraud) return;
    float R[CLS_LANES], G[CLS_LANES], B[CLS_LANES];
    for (int side = 0; side <= (int)f.two_side; ++side) {
        cls_light_n(&lit, side, lights, f, R, G, B);
        for (int l = 0; l < CLS_LANES; ++l) {
            uint i = base + (uint)l;
            if (i >= f.num_vertices) break;
            __global const ClsObject* o = &objects[vin[i].object];
            if (o->shading != CLS_SHADE_GOURAUD) continue;
            float4 c = (float4)(R[l], G[l], B[l], clamp(materials[o->material].diffuse.w, 0.0f, 1.0f));
            if (side) vout[i].colour_back = c;
            else vout[i].colour_front = c;
        }
    }
}
