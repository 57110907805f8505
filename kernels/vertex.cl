/* vertex.cl: stage 1. One work-item per vertex: object -> clip space (the shared
 * position path), eye-space position and unit normal, and for gouraud the lit colour
 * (and, with two_side, the colour lit with the negated normal).
 * In: ClsVertexIn[], ClsObject[], ClsMaterial[], ClsLight[]. Out: ClsVertexOut[]. */
#include "shared/coverage.h"
#include "lighting.h"

__kernel void vertex_transform(ClsFrame f, __global const ClsVertexIn* vin, __global const ClsObject* objects,
                               __global const ClsMaterial* materials, __global const ClsLight* lights,
                               __global ClsVertexOut* vout) {
    uint i = get_global_id(0);
    if (i >= f.num_vertices) return;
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

    ClsVertexOut r;
    r.clip = (float4)(c.x, c.y, c.z, c.w);
    r.eye_pos = (float4)(p, 1.0f);
    r.eye_normal = (float4)(n, 0.0f);
    r.colour_front = (float4)(0.0f);
    r.colour_back = (float4)(0.0f);
    /* Gouraud lights every vertex; two-sided lighting needs the back colour too. */
    if (o->shading == CLS_SHADE_GOURAUD) {
        __global const ClsMaterial* m = &materials[o->material];
        r.colour_front = cls_light(p, n, m, lights, f);
        if (f.two_side) r.colour_back = cls_light(p, -n, m, lights, f);
    }
    vout[i] = r;
}
