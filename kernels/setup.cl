/* setup.cl: stage 2. One work-item per original triangle.
 * setup_triangles: cull (NaN/Inf, degenerate, facing), clip against near/far and the
 *   guard band, count the screen pieces (counts[t], scanned afterwards into offsets),
 *   and write what shading needs per triangle (ClsTriShade: perspective-correct
 *   barycentric planes, facing, the flat colour).
 * setup_emit: redo the same deterministic setup and write the pieces at offsets[t], so
 *   the piece list is in scene order with no capacity to overflow.
 * Counters go to ClsStats with 32-bit atomics. */
#include "shared/coverage.h"
#include "lighting.h"

static inline __attribute__((always_inline)) void load_clip(__global const ClsVertexOut* v, ClsTriangleIn t, ClsClipVert* c) {
    float4 p[3] = {v[t.v0].clip, v[t.v1].clip, v[t.v2].clip};
    for (int k = 0; k < 3; ++k) {
        c[k].x = p[k].x;
        c[k].y = p[k].y;
        c[k].z = p[k].z;
        c[k].w = p[k].w;
    }
}

/* The flat colour: lit once at the eye-space centroid with the geometric normal of the
 * counter-clockwise winding (negated for back faces under two-sided lighting). */
static inline __attribute__((always_inline)) float4 flat_colour(ClsFrame f, float3 p0, float3 p1, float3 p2, int back,
                                                                __global const ClsMaterial* m, __global const ClsLight* lights) {
    float3 n = cross(p1 - p0, p2 - p0);
    float len = length(n);
    n = len > 0.0f ? n / len : n;
    if (back && f.two_side) n = -n;
    return cls_light((p0 + p1 + p2) / 3.0f, n, m, lights, f);
}

__kernel void setup_triangles(ClsFrame f, __global const ClsTriangleIn* tris, __global const ClsVertexOut* verts,
                              __global const ClsObject* objects, __global const ClsMaterial* materials,
                              __global const ClsLight* lights, __global uint* counts,
                              __global ClsTriShade* shade, __global ClsStats* stats) {
    uint t = get_global_id(0);
    if (t >= f.num_triangles) return;
    ClsTriangleIn tri = tris[t];
    ClsClipVert c[3];
    load_clip(verts, tri, c);

    ClsSetupTri pieces[CLS_MAX_SUBTRIS];
    int count, split, back;
    int category = cls_setup_triangle(c, t, &f, pieces, &count, &split, &back);
    counts[t] = (uint)count;
    atomic_inc(&stats->triangles_in);
    switch (category) {
        case CLS_SETUP_DRAWN: atomic_inc(&stats->drawn); atomic_add(&stats->setup_tris, (uint)count); break;
        case CLS_SETUP_NONFINITE: atomic_inc(&stats->culled_nonfinite); break;
        case CLS_SETUP_DEGENERATE: atomic_inc(&stats->culled_degenerate); break;
        case CLS_SETUP_FACING: atomic_inc(&stats->culled_facing); break;
        default: atomic_inc(&stats->clipped_out); break;
    }
    if (split && category == CLS_SETUP_DRAWN) atomic_inc(&stats->clipped_split);
    if (category != CLS_SETUP_DRAWN) return;

    /* Barycentric planes: lambda_i ~ (c_j x c_k) . (X, Y, 1) over (x, y, w), with
     * X = sx / half_w - 1 and Y = 1 - sy / half_h folded in. */
    ClsTriShade s;
    float3 h[3] = {(float3)(c[0].x, c[0].y, c[0].w), (float3)(c[1].x, c[1].y, c[1].w), (float3)(c[2].x, c[2].y, c[2].w)};
    for (int i = 0; i < 3; ++i) {
        float3 r = cross(h[(i + 1) % 3], h[(i + 2) % 3]);
        s.bary[i] = (float4)(r.x / f.half_w, -r.y / f.half_h, r.z - r.x + r.y, 0.0f);
    }
    s.back_facing = (uint)back;
    s.flat_colour = (float4)(0.0f);
    __global const ClsObject* o = &objects[tri.object];
    if (o->shading == CLS_SHADE_FLAT) {
        __global const ClsMaterial* m = &materials[o->material];
        s.flat_colour = flat_colour(f, verts[tri.v0].eye_pos.xyz, verts[tri.v1].eye_pos.xyz,
                                    verts[tri.v2].eye_pos.xyz, back, m, lights);
    }
    s.pad[0] = s.pad[1] = s.pad[2] = 0;
    shade[t] = s;
}

__kernel void setup_emit(ClsFrame f, __global const ClsTriangleIn* tris, __global const ClsVertexOut* verts,
                         __global const uint* counts, __global const uint* offsets, __global ClsSetupTri* out) {
    uint t = get_global_id(0);
    if (t >= f.num_triangles || counts[t] == 0) return;
    ClsClipVert c[3];
    load_clip(verts, tris[t], c);
    ClsSetupTri pieces[CLS_MAX_SUBTRIS];
    int count, split, back;
    cls_setup_triangle(c, t, &f, pieces, &count, &split, &back);
    for (int k = 0; k < count; ++k) out[offsets[t] + k] = pieces[k];
}
