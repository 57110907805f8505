/* setup.cl: stage 2.
 * setup_triangles: one work-item per CLS_LANES original triangles: cull (NaN/Inf, degenerate, facing), clip against near/far and the
 *   guard band where needed (the common unclipped case on vectors, the rest through
 *   the shared scalar code), and write the screen pieces: the first at slot t of the
 *   setup buffer (an empty box when there is none), the rest of a clipped triangle's
 *   appended after the num_triangles slots with an atomic counter (the raster's result
 *   does not depend on the pieces' order). If more are needed than there is room for,
 *   the counter says how many, and the host grows the buffer and runs the frame again.
 *   Also writes what shading needs per drawn triangle (ClsTriShade: perspective-correct
 *   attribute planes, see types.h) and one outcome byte per triangle.
 * setup_stats: adds the outcome bytes up into ClsStats (a global atomic per triangle
 *   would serialize both cores on one cache line).
 * flat_lighting: one work-item per CLS_LANES triangles of flat objects: the lit colour
 *   at the eye-space centroid with the geometric normal of the counter-clockwise
 *   winding (negated for back faces under two-sided lighting). */
#include "shared/coverage.h"
#include "lighting.h"

CLS_ALWAYS_INLINE void load_clip(__global const ClsVertexOut* v, ClsTriangleIn t, ClsClipVert* c) {
    float4 p[3] = {v[t.v0].clip, v[t.v1].clip, v[t.v2].clip};
    for (int k = 0; k < 3; ++k) {
        c[k].x = p[k].x;
        c[k].y = p[k].y;
        c[k].z = p[k].z;
        c[k].w = p[k].w;
    }
}

/* Slot t holds no piece: an empty pixel box. */
CLS_ALWAYS_INLINE void write_empty(__global ClsSetupTri* s) {
    s->min_x = 1;
    s->max_x = 0;
    s->min_y = 1;
    s->max_y = 0;
}

/* The scalar setup of triangle t (classified already): its pieces go to slot t and,
 * past the first, to the extra region. Returns the category; *count the pieces. */
CLS_ALWAYS_INLINE int setup_pieces(uint t, const ClsClipVert* c, int category, int split, const ClsFrame* fp,
                                   uint extra_capacity, __global ClsSetupTri* setup, __global ClsStats* stats,
                                   int* count_out) {
    ClsFrame f = *fp;
    int count = 0;
    if (category == CLS_SETUP_DRAWN && !split) {
        /* The common case: nothing to clip, at most one piece, straight to its slot. */
        ClsSetupTri piece;
        count = cls_setup_fan(c, 3, t, &f, &piece);
        if (count) setup[t] = piece;
        else category = cls_empty_category(c, 3, &f);
    } else if (category == CLS_SETUP_DRAWN) {
        ClsClipVert poly[CLS_CLIP_MAX_VERTS];
        ClsSetupTri pieces[CLS_MAX_SUBTRIS];
        int n;
        count = cls_setup_clipped(c, t, &f, poly, &n, pieces);
        if (count) {
            setup[t] = pieces[0];
            uint at = count > 1 ? atomic_add(&stats->extra_pieces, (uint)(count - 1)) : 0;
            for (int k = 1; k < count; ++k)
                if (at + k - 1 < extra_capacity) setup[f.num_triangles + at + k - 1] = pieces[k];
        } else {
            category = n ? cls_empty_category(poly, n, &f) : CLS_SETUP_OUTSIDE;
        }
    }
    if (count == 0) write_empty(&setup[t]);

    *count_out = count;
    return category;
}

/* What shading needs of drawn triangle t: ClsTriShade's attribute planes (types.h). */
CLS_ALWAYS_INLINE void setup_shading(uint t, const ClsClipVert* c, int back, const ClsFrame* fp,
                                     __global const ClsTriangleIn* tris, __global const ClsVertexOut* verts,
                                     __global const ClsObject* objects, __global const ClsSetupTri* setup,
                                     __global ClsTriShade* shade) {
    ClsFrame f = *fp;
    /* Perspective-correct barycentrics: lambda_i ~ b_i . q with b_i = (c_j x c_k) over
     * (x, y, w), X = sx / half_w - 1 and Y = 1 - sy / half_h folded in. Each attribute
     * plane is sum_i value_i * b_i; their sum over i is w's. */
    ClsTriangleIn tri = tris[t];
    __global const ClsObject* o = &objects[tri.object];
    /* Screen coordinates are taken relative to the first piece's first vertex, so the
     * planes' constant terms stay small near the triangle (precision). */
    float ox = (float)setup[t].x[0] * (1.0f / CLS_SUBPIXEL), oy = (float)setup[t].y[0] * (1.0f / CLS_SUBPIXEL);
    float X0 = ox / f.half_w - 1.0f, Y0 = 1.0f - oy / f.half_h;
    float3 h[3] = {(float3)(c[0].x, c[0].y, c[0].w), (float3)(c[1].x, c[1].y, c[1].w), (float3)(c[2].x, c[2].y, c[2].w)};
    float3 b[3];
    for (int i = 0; i < 3; ++i) {
        float3 r = cross(h[(i + 1) % 3], h[(i + 2) % 3]);
        b[i] = (float3)(r.x / f.half_w, -r.y / f.half_h, r.x * X0 + r.y * Y0 + r.z);
    }
    __global ClsTriShade* s = &shade[t];
    s->w_plane = (float4)(b[0] + b[1] + b[2], as_float(o->material * 4u + o->shading));
    __global const ClsVertexOut* v[3] = {&verts[tri.v0], &verts[tri.v1], &verts[tri.v2]};
    int flip = f.two_side && back;
    if (o->shading == CLS_SHADE_GOURAUD) {
        /* The colours lit for the side that faces the viewer. */
        float4 col[3];
        for (int i = 0; i < 3; ++i) col[i] = flip ? v[i]->colour_back : v[i]->colour_front;
        s->a[0] = (float4)(col[0].x * b[0] + col[1].x * b[1] + col[2].x * b[2], ox);
        s->a[1] = (float4)(col[0].y * b[0] + col[1].y * b[1] + col[2].y * b[2], oy);
        s->a[2] = (float4)(col[0].z * b[0] + col[1].z * b[1] + col[2].z * b[2], 0.0f);
        s->a[3] = (float4)(col[0].w * b[0] + col[1].w * b[1] + col[2].w * b[2], 0.0f);
    } else if (o->shading == CLS_SHADE_PHONG) {
        /* Back faces under two-sided lighting are lit with the negated normal. */
        float sign = flip ? -1.0f : 1.0f;
        float4 p[3] = {v[0]->eye_pos, v[1]->eye_pos, v[2]->eye_pos};
        float4 n[3] = {sign * v[0]->eye_normal, sign * v[1]->eye_normal, sign * v[2]->eye_normal};
        s->a[0] = (float4)(p[0].x * b[0] + p[1].x * b[1] + p[2].x * b[2], ox);
        s->a[1] = (float4)(p[0].y * b[0] + p[1].y * b[1] + p[2].y * b[2], oy);
        s->a[2] = (float4)(p[0].z * b[0] + p[1].z * b[1] + p[2].z * b[2], 0.0f);
        s->a[3] = (float4)(n[0].x * b[0] + n[1].x * b[1] + n[2].x * b[2], 0.0f);
        s->a[4] = (float4)(n[0].y * b[0] + n[1].y * b[1] + n[2].y * b[2], 0.0f);
        s->a[5] = (float4)(n[0].z * b[0] + n[1].z * b[1] + n[2].z * b[2], 0.0f);
    }
}


/* The direct path of cls_setup_classify() + cls_setup_fan() for triangles that need
 * no clipping, on CLS_LANES triangles at once: the same operations in the same order
 * as the shared scalar code (kernel: vectors; reference: the scalar functions; the
 * kernel-vs-reference tests check that the pieces agree bit for bit). Lanes it does
 * not take (clipping, NaN/Inf, culled, degenerate) go through the scalar code. */
typedef struct SetupLanes {
    int direct[CLS_LANES], drawn[CLS_LANES], back[CLS_LANES], empty_category[CLS_LANES];
    int X[3][CLS_LANES], Y[3][CLS_LANES], bias[3][CLS_LANES], box[4][CLS_LANES];
    float z0[CLS_LANES], dzdx[CLS_LANES], dzdy[CLS_LANES];
} SetupLanes;

CLS_ALWAYS_INLINE void setup_direct_n(float V[12][CLS_LANES], ClsFrame f, SetupLanes* out) {
    floatN x[3], y[3], z[3], w[3];
    for (int k = 0; k < 3; ++k) {
        x[k] = vloadN(0, V[4 * k]);
        y[k] = vloadN(0, V[4 * k + 1]);
        z[k] = vloadN(0, V[4 * k + 2]);
        w[k] = vloadN(0, V[4 * k + 3]);
    }
    /* cls_setup_classify: finite, not trivially outside, facing, needs no clipping. */
    intN ok = (intN)(-1);
    intN out_l = ok, out_r = ok, out_b = ok, out_t = ok, out_n = ok, out_f = ok, clip = (intN)(0);
    for (int k = 0; k < 3; ++k) {
        ok &= isfinite(x[k]) & isfinite(y[k]) & isfinite(z[k]) & isfinite(w[k]);
        out_l &= x[k] < -w[k];
        out_r &= x[k] > w[k];
        out_b &= y[k] < -w[k];
        out_t &= y[k] > w[k];
        out_n &= z[k] < -w[k];
        out_f &= z[k] > w[k];
        floatN gxw = f.guard_x * w[k], gyw = f.guard_y * w[k];
        clip |= (z[k] + w[k] < 0.0f) | (w[k] - z[k] < 0.0f) | (gxw - x[k] < 0.0f) | (gxw + x[k] < 0.0f) |
                (gyw - y[k] < 0.0f) | (gyw + y[k] < 0.0f);
    }
    floatN m0 = y[1] * w[2] - y[2] * w[1];
    floatN m1 = y[2] * w[0] - y[0] * w[2];
    floatN m2 = y[0] * w[1] - y[1] * w[0];
    floatN orient = (x[0] * m0 + x[1] * m1) + x[2] * m2;
    intN back = orient < 0.0f;
    intN culled = f.cull == CLS_CULL_BACK ? back : (f.cull == CLS_CULL_FRONT ? (back == 0) : (intN)(0));
    intN direct = ok & ((out_l | out_r | out_b | out_t | out_n | out_f) == 0) & (orient != 0.0f) & (culled == 0) & (clip == 0);
    /* cls_project and cls_snap. */
    intN X[3], Y[3];
    floatN sz[3];
    intN onscreen = (intN)(0);
    for (int k = 0; k < 3; ++k) {
        floatN inv_w = 1.0f / w[k];
        floatN sx = (x[k] * inv_w) * f.half_w + f.half_w;
        floatN sy = f.half_h - (y[k] * inv_w) * f.half_h;
        sz[k] = (z[k] * inv_w) * 0.5f + 0.5f;
        X[k] = convert_intN_sat(rint(sx * (float)CLS_SUBPIXEL));
        Y[k] = convert_intN_sat(rint(sy * (float)CLS_SUBPIXEL));
        onscreen |= (sx >= 0.0f) & (sx <= (float)f.width) & (sy >= 0.0f) & (sy <= (float)f.height);
    }
    /* cls_make_setup_tri: area, orientation, fill bias, box, depth plane. */
    longN area = convert_longN(X[1] - X[0]) * convert_longN(Y[2] - Y[0]) - convert_longN(Y[1] - Y[0]) * convert_longN(X[2] - X[0]);
    intN flip = convert_intN(area < 0);
    area = select(area, -area, area < 0);
    intN X1 = select(X[1], X[2], flip), X2 = select(X[2], X[1], flip);
    intN Y1 = select(Y[1], Y[2], flip), Y2 = select(Y[2], Y[1], flip);
    floatN z1 = select(sz[1], sz[2], flip), z2 = select(sz[2], sz[1], flip);
    X[1] = X1, X[2] = X2, Y[1] = Y1, Y[2] = Y2;
    for (int k = 0; k < 3; ++k) {
        int j = k == 2 ? 0 : k + 1;
        intN dx = X[j] - X[k], dy = Y[j] - Y[k];
        vstoreN(select((intN)(-1), (intN)(0), (dy < 0) | ((dy == 0) & (dx > 0))), 0, out->bias[k]);
        vstoreN(X[k], 0, out->X[k]);
        vstoreN(Y[k], 0, out->Y[k]);
    }
    intN minx = min(min(X[0], X[1]), X[2]), maxx = max(max(X[0], X[1]), X[2]);
    intN miny = min(min(Y[0], Y[1]), Y[2]), maxy = max(max(Y[0], Y[1]), Y[2]);
    const int centre = CLS_SUBPIXEL / 2;
    intN lo_x = select((minx - centre + CLS_SUBPIXEL - 1) >> CLS_SUBPIXEL_LOG2, (intN)(0), minx <= centre);
    intN lo_y = select((miny - centre + CLS_SUBPIXEL - 1) >> CLS_SUBPIXEL_LOG2, (intN)(0), miny <= centre);
    intN hi_x = min(select((maxx - centre) >> CLS_SUBPIXEL_LOG2, (intN)(-1), maxx < centre), (intN)((int)f.width - 1));
    intN hi_y = min(select((maxy - centre) >> CLS_SUBPIXEL_LOG2, (intN)(-1), maxy < centre), (intN)((int)f.height - 1));
    intN drawn = direct & convert_intN(area != 0) & (lo_x <= hi_x) & (lo_y <= hi_y);
    vstoreN(lo_x, 0, out->box[0]);
    vstoreN(lo_y, 0, out->box[1]);
    vstoreN(hi_x, 0, out->box[2]);
    vstoreN(hi_y, 0, out->box[3]);
    floatN dx1 = convert_floatN(X[1] - X[0]), dy1 = convert_floatN(Y[1] - Y[0]);
    floatN dx2 = convert_floatN(X[2] - X[0]), dy2 = convert_floatN(Y[2] - Y[0]);
    floatN inv_area = 1.0f / convert_floatN(area);
    vstoreN(sz[0], 0, out->z0);
    vstoreN(((z1 - sz[0]) * dy2 - (z2 - sz[0]) * dy1) * inv_area, 0, out->dzdx);
    vstoreN(((z2 - sz[0]) * dx1 - (z1 - sz[0]) * dx2) * inv_area, 0, out->dzdy);
    vstoreN(direct, 0, out->direct);
    vstoreN(drawn, 0, out->drawn);
    vstoreN(back, 0, out->back);
    vstoreN(select((intN)(CLS_SETUP_OUTSIDE), (intN)(CLS_SETUP_DEGENERATE), onscreen), 0, out->empty_category);
}

__kernel void setup_triangles(ClsFrame f, __global const ClsTriangleIn* tris, __global const ClsVertexOut* verts,
                              __global const ClsObject* objects, uint extra_capacity, __global ClsSetupTri* setup,
                              __global ClsTriShade* shade, __global uchar* outcome, __global ClsStats* stats) {
    uint base = get_global_id(0) * CLS_LANES;
    if (base >= f.num_triangles) return;
    /* Gather the lanes' clip-space vertices (unused lanes: a harmless degenerate). */
    float V[12][CLS_LANES];
    CLS_FILL_ROWS(V, 12, 1.0f);
    for (int l = 0; l < CLS_LANES && base + (uint)l < f.num_triangles; ++l) {
        ClsClipVert c[3];
        load_clip(verts, tris[base + (uint)l], c);
        for (int k = 0; k < 3; ++k) {
            V[4 * k][l] = c[k].x;
            V[4 * k + 1][l] = c[k].y;
            V[4 * k + 2][l] = c[k].z;
            V[4 * k + 3][l] = c[k].w;
        }
    }
    SetupLanes d;
    setup_direct_n(V, f, &d);

    for (int l = 0; l < CLS_LANES && base + (uint)l < f.num_triangles; ++l) {
        uint t = base + (uint)l;
        ClsClipVert c[3];
        for (int k = 0; k < 3; ++k) {
            c[k].x = V[4 * k][l];
            c[k].y = V[4 * k + 1][l];
            c[k].z = V[4 * k + 2][l];
            c[k].w = V[4 * k + 3][l];
        }
        int back, split = 0, count = 0, category;
        if (d.direct[l]) {
            /* The common case: nothing to clip, at most one piece, straight to its slot. */
            back = d.back[l] != 0;
            if (d.drawn[l]) {
                ClsSetupTri piece;
                for (int k = 0; k < 3; ++k) {
                    piece.x[k] = d.X[k][l];
                    piece.y[k] = d.Y[k][l];
                    piece.bias[k] = d.bias[k][l];
                }
                piece.min_x = d.box[0][l];
                piece.min_y = d.box[1][l];
                piece.max_x = d.box[2][l];
                piece.max_y = d.box[3][l];
                piece.z0 = d.z0[l];
                piece.dzdx = d.dzdx[l];
                piece.dzdy = d.dzdy[l];
                piece.tri = t;
                piece.pad = 0;
                setup[t] = piece;
                count = 1;
                category = CLS_SETUP_DRAWN;
            } else {
                write_empty(&setup[t]);
                category = d.empty_category[l];
            }
        } else {
            category = cls_setup_classify(c, &f, &back, &split);
            category = setup_pieces(t, c, category, split, &f, extra_capacity, setup, stats, &count);
        }
        /* One byte per triangle for the counters: category | pieces << 3 | split << 6. */
        outcome[t] = (uchar)(category | (count << 3) | ((category == CLS_SETUP_DRAWN && split) << 6));
        if (category == CLS_SETUP_DRAWN) setup_shading(t, c, back, &f, tris, verts, objects, setup, shade);
    }
}

/* Add up setup_triangles' outcomes into ClsStats: one work-item per CLS_SCAN_BLOCK
 * triangles, a private histogram, one atomic per counter per block. */
__kernel void setup_stats(ClsFrame f, __global const uchar* outcome, __global ClsStats* stats) {
    uint begin = get_global_id(0) * CLS_SCAN_BLOCK;
    if (begin >= f.num_triangles) return;
    uint end = min(begin + CLS_SCAN_BLOCK, f.num_triangles);
    uint by_category[CLS_SETUP_CATEGORIES] = {0, 0, 0, 0, 0};
    uint pieces = 0, split = 0;
    for (uint t = begin; t < end; ++t) {
        uint o = outcome[t];
        by_category[o & 7u]++;
        pieces += (o >> 3) & 7u;
        split += o >> 6;
    }
    atomic_add(&stats->triangles_in, end - begin);
    atomic_add(&stats->drawn, by_category[CLS_SETUP_DRAWN]);
    atomic_add(&stats->culled_nonfinite, by_category[CLS_SETUP_NONFINITE]);
    atomic_add(&stats->culled_degenerate, by_category[CLS_SETUP_DEGENERATE]);
    atomic_add(&stats->culled_facing, by_category[CLS_SETUP_FACING]);
    atomic_add(&stats->clipped_out, by_category[CLS_SETUP_OUTSIDE]);
    atomic_add(&stats->setup_tris, pieces);
    atomic_add(&stats->clipped_split, split);
}

__kernel void flat_lighting(ClsFrame f, __global const ClsTriangleIn* tris, __global const ClsVertexOut* verts,
                            __global const ClsObject* objects, __global const ClsMaterial* materials,
                            __global const ClsLight* lights, __global ClsTriShade* shade) {
    uint base = get_global_id(0) * CLS_LANES;
    if (base >= f.num_triangles) return;
    float P[6][CLS_LANES];  /* centroid and face normal per lane */
    int material[CLS_LANES];
    int any = 0;
    CLS_FILL_ROWS(P, 6, 0.0f);
    for (int l = 0; l < CLS_LANES; ++l) {
        uint t = base + (uint)l;
        material[l] = -1;
        if (t >= f.num_triangles) continue;
        ClsTriangleIn tri = tris[t];
        __global const ClsObject* o = &objects[tri.object];
        if (o->shading != CLS_SHADE_FLAT) continue;
        float3 p0 = verts[tri.v0].eye_pos.xyz, p1 = verts[tri.v1].eye_pos.xyz, p2 = verts[tri.v2].eye_pos.xyz;
        float3 n = cross(p1 - p0, p2 - p0);
        float len = length(n);
        n = len > 0.0f ? n / len : n;
        /* Facing from the clip-space vertices, as setup decides it. */
        ClsClipVert c[3];
        load_clip(verts, tri, c);
        if (f.two_side && cls_clip_orientation(c[0], c[1], c[2]) < 0.0f) n = -n;
        float3 centroid = (p0 + p1 + p2) / 3.0f;
        P[0][l] = centroid.x, P[1][l] = centroid.y, P[2][l] = centroid.z, P[3][l] = n.x, P[4][l] = n.y, P[5][l] = n.z;
        material[l] = (int)o->material;
        any = 1;
    }
    if (!any) return;
    ClsMaterialN m = cls_material_n(materials, material);
    floatN r, g, b;
    cls_light_n(vloadN(0, P[0]), vloadN(0, P[1]), vloadN(0, P[2]), vloadN(0, P[3]), vloadN(0, P[4]), vloadN(0, P[5]), &m,
                lights, f, &r, &g, &b);
    float R[CLS_LANES], G[CLS_LANES], B[CLS_LANES];
    vstoreN(r, 0, R);
    vstoreN(g, 0, G);
    vstoreN(b, 0, B);
    for (int l = 0; l < CLS_LANES; ++l) {
        if (material[l] < 0) continue;
        float alpha = materials[material[l]].diffuse.w;
        shade[base + (uint)l].a[0] = (float4)(R[l], G[l], B[l], clamp(alpha, 0.0f, 1.0f));
    }
}
