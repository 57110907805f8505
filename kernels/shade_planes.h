/* shade_planes.h (kernels only): shade_triangles' shading records (ClsTriShade,
 * types.h): the attribute planes of CLS_LANES triangles at once. */
#ifndef CLSHADE_SHADE_PLANES_H
#define CLSHADE_SHADE_PLANES_H

#include "fragment.h"

/* How many of a record's planes a[0..] its mode has (types.h), textured ones besides
 * their (s, t) planes a[10], a[11]; an untextured phong one where lighting needs no
 * position (ClsView.shade_position 0), the normal's three. */
CLS_ALWAYS_INLINE int cls_mode_planes(uint mode, int textured, uint shade_position) {
    if (mode == CLS_SHADE_GOURAUD) return textured ? 7 : 4;
    if (mode == CLS_SHADE_PHONG) return textured || shade_position ? 6 : 3;
    if (mode == CLS_TAG_PHONG_COLOURED) return 10;
    return 0;
}

/* What shading needs of the triangles among CLS_LANES to do (bits): ClsTriShade's attribute
 * planes (types.h), on vectors. Perspective-correct barycentrics are lambda_i ~ b_i . q
 * with b_i = (c_j x c_k) over clip (x, y, w), the viewport folded in and screen
 * coordinates taken relative to an origin on the triangle (the first piece's first
 * vertex) so that the constant terms stay small; an attribute's plane is
 * sum_i value_i * b_i, and w's is sum_i b_i. (cls_bary_basis_n, common.h.) */
CLS_ALWAYS_INLINE void setup_shading_n(uint base, float clip[12][CLS_LANES], uint todo, const int* back,
                                       float origin[2][CLS_LANES], ClsView view, __global const ClsTriangleIn* tris,
                                       __global const ClsVertexOut* verts, __global const float4* vertex_colours,
                                       __global const ClsVertexAttr* vattr, __global const float4* secondary,
                                       __global const ClsObject* objects, __global const ClsMaterial* materials,
                                       __global float4* tri_shade) {
    /* Gather those lanes' vertex values: eye position and normal (phong, normals of
     * the side facing the viewer; with colour_material the vertex colours too) or the
     * facing side's colours (gouraud; textured: the primary part, then the secondary),
     * and the texture coordinates of textured ones: value a of vertex i in row 3 * a + i. */
    float attrs[36][CLS_LANES];
    uint tag[CLS_LANES];
    int num_attrs = 0;
    CLS_FILL_ROWS(attrs, 36, 0.0f);
    for (int l = 0; l < CLS_LANES; ++l) tag[l] = 0;
    for (uint lanes = todo; lanes; lanes &= lanes - 1u) {
        const int l = cls_lowest_lane(lanes);
        ClsTriangleIn tri = tris[base + (uint)l];
        __global const ClsObject* o = &objects[tri.object];
        int textured = CLS_TEXTURES && cls_material_textured(&materials[o->material]);
        const uint mode = o->shading == CLS_SHADE_PHONG && o->colour_material ? CLS_TAG_PHONG_COLOURED : o->shading;
        tag[l] = cls_shade_tag(o->material, mode | (textured ? CLS_TAG_TEXTURED : 0u));
        /* Untextured flat triangles need only their tag (and the colour flat lighting writes). */
        if (mode == CLS_SHADE_FLAT && !textured) {
            cls_put_head(cls_record_out(tri_shade, view.shade_stride, base + (uint)l), 0.0f, 0.0f, 1.0f, tag[l]);
            continue;
        }
        num_attrs = max(num_attrs, textured ? CLS_PLANE_S + 2 : cls_mode_planes(mode, 0, view.shade_position));
        uint vi[3] = {tri.v0, tri.v1, tri.v2};
        int flip = view.two_side && back[l];
        for (int i = 0; i < 3; ++i) {
            if (textured) {
                attrs[3 * CLS_PLANE_S + i][l] = vattr[vi[i]].u;
                attrs[3 * (CLS_PLANE_S + 1) + i][l] = vattr[vi[i]].v;
            }
            if (mode == CLS_SHADE_FLAT) continue;
            float4 p, n;
            if (mode == CLS_SHADE_GOURAUD) {
                p = vertex_colours[(uint)flip * view.num_vertices + vi[i]];
                n = textured ? secondary[2 * vi[i] + (uint)flip] : (float4)(0.0f);
                n = (float4)(p.w, n.x, n.y, n.z);
            } else {
                n = verts[vi[i]].eye_normal;
                if (flip) n = -n;
                /* (Phong without the position: the normal's planes first, and only.) */
                p = mode == CLS_SHADE_PHONG && !textured && !view.shade_position ? n : verts[vi[i]].eye_pos;
            }
            attrs[3 * 0 + i][l] = p.x, attrs[3 * 1 + i][l] = p.y, attrs[3 * 2 + i][l] = p.z;
            attrs[3 * 3 + i][l] = n.x, attrs[3 * 4 + i][l] = n.y, attrs[3 * 5 + i][l] = n.z;
            if (mode == CLS_SHADE_GOURAUD) attrs[3 * 6 + i][l] = n.w;
            if (mode != CLS_TAG_PHONG_COLOURED) continue;
            float4 c = vattr[vi[i]].colour;
            attrs[3 * 6 + i][l] = c.x, attrs[3 * 7 + i][l] = c.y, attrs[3 * 8 + i][l] = c.z, attrs[3 * 9 + i][l] = c.w;
        }
    }
    if (!num_attrs) return;
    floatN cx[3], cy[3], cz[3], cw[3];
    cls_clip_rows_n(clip, cx, cy, cz, cw);
    floatN bx[3], by[3], bz[3];
    cls_bary_basis_n(cx, cy, cw, vloadN(0, origin[0]), vloadN(0, origin[1]), view, bx, by, bz);
    /* The planes' coefficients, three rows per plane: w's, then each attribute's. */
    float planes[3 + 36][CLS_LANES];
    vstoreN(bx[0] + bx[1] + bx[2], 0, planes[0]);
    vstoreN(by[0] + by[1] + by[2], 0, planes[1]);
    vstoreN(bz[0] + bz[1] + bz[2], 0, planes[2]);
    for (int a = 0; a < num_attrs; ++a) {
        floatN v0 = vloadN(0, attrs[3 * a]), v1 = vloadN(0, attrs[3 * a + 1]), v2 = vloadN(0, attrs[3 * a + 2]);
        vstoreN(v0 * bx[0] + v1 * bx[1] + v2 * bx[2], 0, planes[3 + 3 * a]);
        vstoreN(v0 * by[0] + v1 * by[1] + v2 * by[2], 0, planes[4 + 3 * a]);
        vstoreN(v0 * bz[0] + v1 * bz[1] + v2 * bz[2], 0, planes[5 + 3 * a]);
    }
    for (uint lanes = todo; lanes; lanes &= lanes - 1u) {
        const int l = cls_lowest_lane(lanes);
        const uint mode = cls_tag_mode(tag[l]);
        const int textured = (tag[l] & CLS_TAG_TEXTURED) != 0;
        if (mode == CLS_SHADE_FLAT && !textured) continue;
        __global ClsTriShade* s = cls_record_out(tri_shade, view.shade_stride, base + (uint)l);
        cls_put_head(s, planes[0][l], planes[1][l], planes[2][l], tag[l]);
        /* a[0] and a[1] carry the origin (flat textured: only the origin). */
        s->a[0] = (float4)(planes[3][l], planes[4][l], planes[5][l], origin[0][l]);
        s->a[1] = (float4)(planes[6][l], planes[7][l], planes[8][l], origin[1][l]);
        for (int k = 2; k < cls_mode_planes(mode, textured, view.shade_position); ++k)
            s->a[k] = (float4)(planes[3 * k + 3][l], planes[3 * k + 4][l], planes[3 * k + 5][l], 0.0f);
        if (!textured) continue;
        for (int k = CLS_PLANE_S; k < CLS_PLANE_S + 2; ++k)
            s->a[k] = (float4)(planes[3 * k + 3][l], planes[3 * k + 4][l], planes[3 * k + 5][l], 0.0f);
    }
}

#endif /* CLSHADE_SHADE_PLANES_H */
