/* vertex.cl: stage 1. One work-item per CLS_LANES vertices: object -> clip space (the
 * shared position path), eye-space position and unit normal, and for gouraud objects
 * the lit colour in vertex_colours[i] (and, with two_side, the colour lit with the
 * negated normal in vertex_colours[num_vertices + i]), the lighting running on all
 * lanes at once. A textured gouraud object's vertices get the lighting's primary part
 * as their colour and its secondary in secondary[2 i + side] (side 1: the back). Only
 * scenes with such objects have room in `vertex_colours` and `secondary`.
 * In: ClsVertexIn[], ClsVertexAttr[], ClsObject[], ClsMaterial[], ClsLight[].
 * Out: clip_pos[] (the clip-space positions), ClsVertexOut[], vertex_colours[],
 * secondary[]. */
#include "shared/coverage.h"
#include "lighting.h"

/* The caller's device geometry (clshade/interop.hpp, set_device_geometry): vertices
 * first .. first + count - 1 take positions[i].xyz and, with with_normals,
 * normals[i].xyz (float4 per vertex; w ignored). */
__kernel void vertex_gather(uint first, uint count, __global const float4* positions, __global const float4* normals,
                            uint with_normals, __global ClsVertexIn* vertices) {
    uint i = get_global_id(0);
    if (i >= count) return;
    __global ClsVertexIn* v = &vertices[first + i];
    float4 p = positions[i];
    v->px = p.x;
    v->py = p.y;
    v->pz = p.z;
    if (with_normals) {
        float4 n = normals[i];
        v->nx = n.x;
        v->ny = n.y;
        v->nz = n.z;
    }
}

CLS_NOINLINE void vertex_items(uint base, ClsView view, __global const ClsVertexIn* vin,
                               __global const ClsVertexAttr* vattr, __global const ClsObject* objects,
                               __global const ClsMaterial* materials, __global const ClsLight* lights,
                               __global float4* clip_pos, __global ClsVertexOut* vout, __global float4* vertex_colours,
                               __global float4* secondary) {
    if (base >= view.num_vertices) return;
    /* The records of the block ahead (target.h), to be written. */
    const uint ahead = base + CLS_VERTEX_AHEAD * CLS_LANES;
    cls_prefetch_lines_write(&vout[ahead], CLS_LANES * sizeof(ClsVertexOut));
    cls_prefetch_lines_write(&clip_pos[ahead], CLS_LANES * sizeof(float4));
    float light_in[6][CLS_LANES]; /* eye position and normal per lane */
    int material[CLS_LANES];
    int any_gouraud = 0, any_textured = 0;
    ClsColourLanes colours;
    CLS_FILL_ROWS(light_in, 6, 0.0f);
    cls_colour_lanes_none(&colours);
    for (int l = 0; l < CLS_LANES; ++l) {
        uint i = base + (uint)l;
        material[l] = -1;
        if (i >= view.num_vertices) continue;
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
        clip_pos[i] = (float4)(c.x, c.y, c.z, c.w);
        r->eye_pos = (float4)(p, 1.0f);
        r->eye_normal = (float4)(n, 0.0f);
        if (o->shading == CLS_SHADE_GOURAUD) {
            cls_set_light_in(light_in, l, p, n);
            if (o->colour_material) cls_colour_lanes_set(&colours, l, vattr[i].colour);
            material[l] = (int)o->material;
            any_gouraud = 1;
            any_textured |= CLS_TEXTURES && materials[o->material].texture >= 0;
        }
    }
    /* Gouraud lights every vertex; two-sided lighting needs the back colour too. */
    if (!any_gouraud) return;
    /* And the colours of the block ahead, where this block has gouraud vertices. */
    for (uint side = 0; CLS_PREFETCH && side <= view.two_side; ++side)
        cls_prefetch_lines_write(&vertex_colours[side * view.num_vertices + ahead], CLS_LANES * sizeof(float4));
    ClsMaterialN m = cls_material_n(materials, material);
    for (int side = 0; side <= (int)view.two_side; ++side) {
        /* The back side: the negated normal. */
        if (side)
            for (int k = 3; k < 6; ++k) vstoreN(-vloadN(0, light_in[k]), 0, light_in[k]);
        float4 colour[CLS_LANES], specular[CLS_LANES];
        cls_light_lanes(light_in, material, m, &colours, materials, lights, view, colour, any_textured ? specular : 0);
        for (int l = 0; l < CLS_LANES; ++l) {
            if (material[l] < 0) continue;
            uint i = base + (uint)l;
            vertex_colours[(uint)side * view.num_vertices + i] = colour[l];
            if (any_textured && materials[material[l]].texture >= 0) secondary[2 * i + (uint)side] = specular[l];
        }
    }
}

__kernel void vertex_transform(ClsView view, __global const ClsVertexIn* vin, __global const ClsVertexAttr* vattr,
                               __global const ClsObject* objects, __global const ClsMaterial* materials,
                               __global const ClsLight* lights, __global float4* clip_pos, __global ClsVertexOut* vout,
                               __global float4* vertex_colours, __global float4* secondary) {
    vertex_items(get_global_id(0) * CLS_LANES, view, vin, vattr, objects, materials, lights, clip_pos, vout,
                 vertex_colours, secondary);
}
