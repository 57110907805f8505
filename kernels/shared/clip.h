/* clip.h: the first part of the position path that coverage.h shares between the
 * kernels and the C++ reference, bit for bit: object -> clip transform, and clipping
 * against the near and far planes (and only where needed the guard band's side planes).
 * The same float rules hold as there: a fixed order, no contraction into fma. */
#ifndef CLSHADE_CLIP_H
#define CLSHADE_CLIP_H

#include "types.h"

/* A clip-space vertex of a (possibly clipped) triangle. */
typedef struct ClsClipVert {
    float x, y, z, w;
} ClsClipVert;

/* clip = clip_from_object * (x, y, z, 1), column by column. */
CLS_FUNC ClsClipVert cls_clip_position(CLS_GLOBAL const ClsObject* o, float x, float y, float z) {
    ClsClipVert c;
    c.x = ((o->clip_from_object[0].x * x + o->clip_from_object[1].x * y) + o->clip_from_object[2].x * z) +
          o->clip_from_object[3].x;
    c.y = ((o->clip_from_object[0].y * x + o->clip_from_object[1].y * y) + o->clip_from_object[2].y * z) +
          o->clip_from_object[3].y;
    c.z = ((o->clip_from_object[0].z * x + o->clip_from_object[1].z * y) + o->clip_from_object[2].z * z) +
          o->clip_from_object[3].z;
    c.w = ((o->clip_from_object[0].w * x + o->clip_from_object[1].w * y) + o->clip_from_object[2].w * z) +
          o->clip_from_object[3].w;
    return c;
}

/* Signed distance of v to clip plane p (inside when >= 0): 0 near, 1 far, 2..5 guard. */
#define CLS_CLIP_PLANES 6
CLS_FUNC float cls_plane_distance(ClsClipVert v, int p, float gx, float gy) {
    switch (p) {
        case 0:
            return v.z + v.w;
        case 1:
            return v.w - v.z;
        case 2:
            return gx * v.w - v.x;
        case 3:
            return gx * v.w + v.x;
        case 4:
            return gy * v.w - v.y;
        default:
            return gy * v.w + v.y;
    }
}

/* The point where edge (in -> out) crosses a plane. It is always computed from the
 * inside vertex, so two triangles sharing an edge get the same point (no cracks). */
CLS_FUNC ClsClipVert cls_clip_lerp(ClsClipVert a, float da, ClsClipVert b, float db) {
    float t = da / (da - db);
    ClsClipVert r;
    r.x = a.x + t * (b.x - a.x);
    r.y = a.y + t * (b.y - a.y);
    r.z = a.z + t * (b.z - a.z);
    r.w = a.w + t * (b.w - a.w);
    return r;
}

/* Sutherland-Hodgman clip of the polygon poly[0..n) against plane p, into out[].
 * Returns the new vertex count (0 when wholly outside). */
CLS_FUNC int cls_clip_plane(const ClsClipVert* poly, int n, ClsClipVert* out, int p, float gx, float gy) {
    int m = 0;
    for (int i = 0; i < n; ++i) {
        ClsClipVert a = poly[i];
        ClsClipVert b = poly[(i + 1) % n];
        float da = cls_plane_distance(a, p, gx, gy);
        float db = cls_plane_distance(b, p, gx, gy);
        if (da >= 0.0f) out[m++] = a;
        if ((da >= 0.0f) != (db >= 0.0f)) {
            out[m++] = da >= 0.0f ? cls_clip_lerp(a, da, b, db) : cls_clip_lerp(b, db, a, da);
        }
    }
    return m;
}

/* Clip a triangle against near, far and (only where needed) the guard band. The
 * result is a convex polygon of up to CLS_CLIP_MAX_VERTS vertices in poly[]; scratch
 * must hold as many. Returns the vertex count; *split is set when any plane cut. */
CLS_FUNC int cls_clip_triangle(ClsClipVert* poly, ClsClipVert* scratch, float gx, float gy, int* split) {
    int n = 3;
    *split = 0;
    for (int p = 0; p < CLS_CLIP_PLANES && n >= 3; ++p) {
        /* Skip planes that every vertex is inside of. */
        int outside = 0;
        for (int i = 0; i < n; ++i) outside |= cls_plane_distance(poly[i], p, gx, gy) < 0.0f;
        if (!outside) continue;
        *split = 1;
        int m = cls_clip_plane(poly, n, scratch, p, gx, gy);
        for (int i = 0; i < m; ++i) poly[i] = scratch[i];
        n = m;
    }
    return n >= 3 ? n : 0;
}

/* Orientation of the original triangle in window space (y up), independent of
 * clipping: the sign of det[x y w] of its three clip-space vertices. > 0: CCW = front. */
CLS_FUNC float cls_clip_orientation(ClsClipVert a, ClsClipVert b, ClsClipVert c) {
    float m0 = b.y * c.w - c.y * b.w;
    float m1 = c.y * a.w - a.y * c.w;
    float m2 = a.y * b.w - b.y * a.w;
    return (a.x * m0 + b.x * m1) + c.x * m2;
}

#endif /* CLSHADE_CLIP_H */
