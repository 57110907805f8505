/* shade.cl: stage 5.
 * shade_triangles: per visible triangle, what shading needs (ClsTriShade, types.h).
 * shade_pixels: one work-item per CLS_LANES consecutive pixels (row-major): read
 * the visibility buffer and write the colour of each covered pixel's triangle at the
 * pixel centre (fragment.h: flat, gouraud, phong, textured); uncovered pixels get the
 * background. The colour is written as float RGBA and/or as 8-bit RGBA
 * (round(clamp(c, 0, 1) * 255), halves up). (With several samples per pixel,
 * raster_samples writes the colour instead.)
 * shade_extras: the optional per-pixel outputs besides colour (one work-item per pixel). */
#include "shared/coverage.h"
#include "fragment.h"
/* On CPU devices shade_pixels asks for the shading records of the block this many
 * blocks ahead: the records are scattered by triangle index, and waiting for each one
 * was a third of the shading pass (1M sphere, gouraud: shade_pixels 15.5 -> 9.1 ms;
 * distance 4 against 2 and 8). Like the raster's, GPUs have their own ways. */
#if CLS_LANES > 1
#define CLS_SHADE_AHEAD 4
#endif
/* And shade_triangles for the vertices and pieces of the triangles 2 blocks ahead (8
 * lights, gouraud: 5.8 -> 4.6 ms; engine 1.65 -> 1.25; distance 2 against 4). */
#if CLS_LANES > 1
#define CLS_SHADE_TRIANGLES_AHEAD 2u
#endif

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
 * sum_i value_i * b_i, and w's is sum_i b_i. (cls_bary_basis is the scalar form.) */
CLS_ALWAYS_INLINE void setup_shading_n(uint base, float clip[12][CLS_LANES], uint todo, const int* back,
                                       float origin[2][CLS_LANES], ClsView f, __global const ClsTriangleIn* tris,
                                       __global const ClsVertexOut* verts, __global const float4* vertex_colours,
                                       __global const ClsVertexAttr* vattr, __global const float4* secondary,
                                       __global const ClsObject* objects, __global const ClsMaterial* materials,
                                       __global float4* shade) {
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
        int textured = CLS_TEXTURES && materials[o->material].texture >= 0;
        const uint mode = o->shading == CLS_SHADE_PHONG && o->colour_material ? CLS_TAG_PHONG_COLOURED : o->shading;
        tag[l] = cls_shade_tag(o->material, mode | (textured ? CLS_TAG_TEXTURED : 0u));
        /* Untextured flat triangles need only their tag (and the colour flat lighting writes). */
        if (mode == CLS_SHADE_FLAT && !textured) {
            cls_record_out(shade, f.shade_stride, base + (uint)l)->w_plane =
                (float4)(0.0f, 0.0f, 1.0f, as_float(tag[l]));
            continue;
        }
        num_attrs = max(num_attrs, textured ? CLS_PLANE_S + 2 : cls_mode_planes(mode, 0, f.shade_position));
        uint vi[3] = {tri.v0, tri.v1, tri.v2};
        int flip = f.two_side && back[l];
        for (int i = 0; i < 3; ++i) {
            if (textured) {
                attrs[3 * CLS_PLANE_S + i][l] = vattr[vi[i]].u;
                attrs[3 * (CLS_PLANE_S + 1) + i][l] = vattr[vi[i]].v;
            }
            if (mode == CLS_SHADE_FLAT) continue;
            float4 p, n;
            if (mode == CLS_SHADE_GOURAUD) {
                p = vertex_colours[(uint)flip * f.num_vertices + vi[i]];
                n = textured ? secondary[2 * vi[i] + (uint)flip] : (float4)(0.0f);
                n = (float4)(p.w, n.x, n.y, n.z);
            } else {
                n = verts[vi[i]].eye_normal;
                if (flip) n = -n;
                /* (Phong without the position: the normal's planes first, and only.) */
                p = mode == CLS_SHADE_PHONG && !textured && !f.shade_position ? n : verts[vi[i]].eye_pos;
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
    floatN ox = vloadN(0, origin[0]), oy = vloadN(0, origin[1]);
    floatN X0 = ox / f.half_w - 1.0f, Y0 = 1.0f - oy / f.half_h;
    floatN bx[3], by[3], bz[3];
    for (int i = 0; i < 3; ++i) {
        int j = i == 2 ? 0 : i + 1, k = j == 2 ? 0 : j + 1;
        /* r = c_j x c_k over (x, y, w). */
        floatN rx = cy[j] * cw[k] - cw[j] * cy[k];
        floatN ry = cw[j] * cx[k] - cx[j] * cw[k];
        floatN rz = cx[j] * cy[k] - cy[j] * cx[k];
        bx[i] = rx / f.half_w;
        by[i] = -ry / f.half_h;
        bz[i] = rx * X0 + ry * Y0 + rz;
    }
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
        __global ClsTriShade* s = cls_record_out(shade, f.shade_stride, base + (uint)l);
        s->w_plane = (float4)(planes[0][l], planes[1][l], planes[2][l], as_float(tag[l]));
        /* a[0] and a[1] carry the origin (flat textured: only the origin). */
        s->a[0] = (float4)(planes[3][l], planes[4][l], planes[5][l], origin[0][l]);
        s->a[1] = (float4)(planes[6][l], planes[7][l], planes[8][l], origin[1][l]);
        for (int k = 2; k < cls_mode_planes(mode, textured, f.shade_position); ++k)
            s->a[k] = (float4)(planes[3 * k + 3][l], planes[3 * k + 4][l], planes[3 * k + 5][l], 0.0f);
        if (!textured) continue;
        for (int k = CLS_PLANE_S; k < CLS_PLANE_S + 2; ++k)
            s->a[k] = (float4)(planes[3 * k + 3][l], planes[3 * k + 4][l], planes[3 * k + 5][l], 0.0f);
    }
}

/* Has shade_triangles to do triangle t: with every_drawn (several samples per pixel)
 * every triangle setup drew, else those the raster left owning a pixel. */
CLS_ALWAYS_INLINE int triangle_to_do(uint t, uint every_drawn, __global const uchar* outcome,
                                     __global const uchar* visible) {
    return every_drawn ? (outcome[t] & CLS_OUTCOME_CATEGORY_MASK) == CLS_SETUP_DRAWN : visible[t] != 0;
}

/* Those of the block at `base` as bits, lane l in bit l (lanes past the triangles: none). */
CLS_ALWAYS_INLINE uint triangles_to_do(uint base, uint count, uint every_drawn, __global const uchar* outcome,
                                       __global const uchar* visible) {
#if CLS_LANES > 1
    if (base + CLS_LANES <= count) {
        const ucharN flags =
            every_drawn ? vloadN(0, outcome + base) & (uchar)CLS_OUTCOME_CATEGORY_MASK : vloadN(0, visible + base);
        return cls_lane_bits(convert_intN(every_drawn ? flags == (uchar)CLS_SETUP_DRAWN : flags != (uchar)0));
    }
#endif
    uint bits = 0;
    for (uint l = 0; l < CLS_LANES && base + l < count; ++l)
        bits |= (uint)triangle_to_do(base + l, every_drawn, outcome, visible) << l;
    return bits;
}

#ifdef CLS_SHADE_TRIANGLES_AHEAD
/* What shade_triangle_items will read of the triangles of the block at `first` that it
 * has to do, on its way to the cache: a clipped one's piece (its origin), each vertex's
 * clip position and its record (gouraud: its front colour); and for writing, the
 * triangle's record up to its first 112 bytes (every mode's planes but the textured and
 * coloured ones). */
CLS_ALWAYS_INLINE void prefetch_triangles(uint first, ClsView f, __global const ClsTriangleIn* tris,
                                          __global const float4* clip_pos, __global const ClsVertexOut* verts,
                                          __global const float4* vertex_colours, __global const ClsObject* objects,
                                          __global const ClsSetupTri* setup, __global const uchar* visible,
                                          uint every_drawn, __global const uchar* outcome,
                                          __global const float4* shade) {
    if (first >= f.num_triangles) return;
    for (uint todo = triangles_to_do(first, f.num_triangles, every_drawn, outcome, visible); todo; todo &= todo - 1u) {
        const uint t = first + (uint)cls_lowest_lane(todo);
        ClsTriangleIn tri = tris[t];
        __global const char* record = (__global const char*)cls_record(shade, f.shade_stride, t);
        const uint span = min(f.shade_stride, CLS_RECORD_PHONG) * 16u;
        __builtin_prefetch(record, 1);
        __builtin_prefetch(record + span / 2u, 1);
        __builtin_prefetch(record + span - 1u, 1);
        if (outcome[t] >> CLS_OUTCOME_SPLIT_SHIFT) __builtin_prefetch(&setup[t]);
        uint vi[3] = {tri.v0, tri.v1, tri.v2};
        const int gouraud = objects[tri.object].shading == CLS_SHADE_GOURAUD;
        for (int k = 0; k < 3; ++k) {
            __builtin_prefetch(&clip_pos[vi[k]]);
            if (gouraud)
                __builtin_prefetch(&vertex_colours[vi[k]]);
            else
                __builtin_prefetch(&verts[vi[k]]);
        }
    }
}
#endif

/* The visible triangles' shading data, CLS_LANES triangles per work-item: flat ones
 * lit once at the eye-space centroid with the geometric normal of the counter-clockwise
 * winding (negated for back faces under two-sided lighting; textured: the lighting's
 * two parts), the others' attribute planes. Triangles the raster left without a pixel
 * are skipped; with every_drawn (several samples per pixel: shading comes before the
 * samples' raster), every triangle setup drew is done. */
CLS_NOINLINE void shade_triangle_items(uint base, ClsView f, __global const ClsTriangleIn* tris,
                                       __global const float4* clip_pos, __global const ClsVertexOut* verts,
                                       __global const float4* vertex_colours, __global const ClsVertexAttr* vattr,
                                       __global const float4* secondary, __global const ClsObject* objects,
                                       __global const ClsMaterial* materials, __global const ClsLight* lights,
                                       __global const ClsSetupTri* setup, __global const uchar* visible,
                                       uint every_drawn, __global const uchar* outcome, __global float4* shade) {
    if (base >= f.num_triangles) return;
    /* Most blocks of a scene seen at a distance have no triangle to do. */
    const uint todo = triangles_to_do(base, f.num_triangles, every_drawn, outcome, visible);
#ifdef CLS_SHADE_TRIANGLES_AHEAD
    prefetch_triangles(base + CLS_SHADE_TRIANGLES_AHEAD * CLS_LANES, f, tris, clip_pos, verts, vertex_colours, objects,
                       setup, visible, every_drawn, outcome, shade);
#endif
    if (!todo) return;
    /* Per lane: clip-space vertices, the planes' origin, and (flat) the lighting's
     * eye-space point and normal. */
    float clip[12][CLS_LANES], origin[2][CLS_LANES], light_in[6][CLS_LANES];
    int back[CLS_LANES], material[CLS_LANES];
    int any_flat = 0, any_flat_textured = 0;
    ClsColourLanes colours;
    CLS_FILL_ROWS(clip, 12, 1.0f);
    CLS_FILL_ROWS(origin, 2, 0.0f);
    CLS_FILL_ROWS(light_in, 6, 0.0f);
    cls_colour_lanes_none(&colours);
    for (int l = 0; l < CLS_LANES; ++l) back[l] = 0, material[l] = -1;
    for (uint lanes = todo; lanes; lanes &= lanes - 1u) {
        const int l = cls_lowest_lane(lanes);
        const uint t = base + (uint)l;
        ClsTriangleIn tri = tris[t];
        ClsClipVert c[3];
        cls_gather_clip(clip_pos, tri, l, clip, c);
        /* Facing as setup decided it; the planes' origin: the first piece's first vertex,
         * which is an unclipped triangle's first vertex, snapped (cls_setup_fan): only a
         * clipped triangle's piece is read. */
        back[l] = cls_clip_orientation(c[0], c[1], c[2]) < 0.0f;
        int ox, oy;
        if (outcome[t] >> CLS_OUTCOME_SPLIT_SHIFT) {
            ox = setup[t].x[0], oy = setup[t].y[0];
        } else {
            float sx, sy, sz;
            cls_project(c[0], f.half_w, f.half_h, &sx, &sy, &sz);
            ox = cls_snap(sx), oy = cls_snap(sy);
        }
        origin[0][l] = (float)ox * (1.0f / CLS_SUBPIXEL);
        origin[1][l] = (float)oy * (1.0f / CLS_SUBPIXEL);
        __global const ClsObject* o = &objects[tri.object];
        if (o->shading != CLS_SHADE_FLAT) continue;
        /* Flat: the centroid and the face normal. */
        float3 p0 = verts[tri.v0].eye_pos.xyz, p1 = verts[tri.v1].eye_pos.xyz, p2 = verts[tri.v2].eye_pos.xyz;
        float3 n = cross(p1 - p0, p2 - p0);
        float len = length(n);
        n = len > 0.0f ? n / len : n;
        if (f.two_side && back[l]) n = -n;
        float3 centroid = (p0 + p1 + p2) / 3.0f;
        cls_set_light_in(light_in, l, centroid, n);
        /* With colour_material: the mean of the vertex colours. */
        if (o->colour_material) {
            cls_colour_lanes_set(&colours, l,
                                 (vattr[tri.v0].colour + vattr[tri.v1].colour + vattr[tri.v2].colour) / 3.0f);
        }
        material[l] = (int)o->material;
        any_flat = 1;
        any_flat_textured |= CLS_TEXTURES && materials[o->material].texture >= 0;
    }
    setup_shading_n(base, clip, todo, back, origin, f, tris, verts, vertex_colours, vattr, secondary, objects,
                    materials, shade);
    if (!any_flat) return;
    ClsMaterialN m = cls_material_n(materials, material);
    float4 colour[CLS_LANES], specular[CLS_LANES];
    cls_light_lanes(light_in, material, m, &colours, materials, lights, f, colour, any_flat_textured ? specular : 0);
    for (int l = 0; l < CLS_LANES; ++l) {
        if (material[l] < 0) continue;
        __global ClsTriShade* s = cls_record_out(shade, f.shade_stride, base + (uint)l);
        if (CLS_TEXTURES && materials[material[l]].texture >= 0) {
            s->a[2] = colour[l];
            s->a[3] = specular[l];
        } else {
            s->a[0] = colour[l];
        }
    }
}

__kernel void shade_triangles(ClsView f, __global const ClsTriangleIn* tris, __global const float4* clip_pos,
                              __global const ClsVertexOut* verts, __global const float4* vertex_colours,
                              __global const ClsVertexAttr* vattr, __global const float4* secondary,
                              __global const ClsObject* objects, __global const ClsMaterial* materials,
                              __global const ClsLight* lights, __global const ClsSetupTri* setup,
                              __global const uchar* visible, uint every_drawn, __global const uchar* outcome,
                              __global float4* shade) {
    shade_triangle_items(get_global_id(0) * CLS_LANES, f, tris, clip_pos, verts, vertex_colours, vattr, secondary,
                         objects, materials, lights, setup, visible, every_drawn, outcome, shade);
}

#ifdef CLS_SHADE_AHEAD
/* The records of the triangles of the block at `first` on their way to the cache, each
 * up to its first 112 bytes (every mode's planes but the textured and coloured ones),
 * which span at most three cache lines. */
CLS_ALWAYS_INLINE void prefetch_records(uint first, uint pixels, __global const uint* vis_tri,
                                        __global const float4* tri_shade, uint stride) {
    uintN ids = first + CLS_LANES <= pixels ? vloadN(0, vis_tri + first) : (uintN)(CLS_NO_TRIANGLE);
    uint runs = cls_run_starts(ids);
    if (!runs) return;
    uint id[CLS_LANES];
    vstoreN(ids, 0, id);
    const uint span = min(stride, CLS_RECORD_PHONG) * 16u;
    for (; runs; runs &= runs - 1u) {
        __global const char* record = (__global const char*)cls_record(tri_shade, stride, id[cls_lowest_lane(runs)]);
        __builtin_prefetch(record);
        __builtin_prefetch(record + span / 2u);
        __builtin_prefetch(record + span - 1u);
    }
}
#endif

CLS_NOINLINE void shade_pixel_items(uint base, ClsView f, __global const uint* vis_tri,
                                    __global const ClsMaterial* materials, __global const ClsLight* lights,
                                    __global const float4* tri_shade, __global const ClsTexture* textures,
                                    __global const float4* texels, uint write_float, __global float4* colour,
                                    uint write_8bit, __global uchar4* colour8) {
    uint pixels = f.width * f.height;
    if (base >= pixels) return;
    int whole = base + CLS_LANES <= pixels;

    /* The block's triangle ids, and the pixel centre of every lane (lanes run on along
     * the row and wrap to the next one). */
    uint ids[CLS_LANES];
    float cx[CLS_LANES], cy[CLS_LANES];
    uint x = base % f.width, y = base / f.width;
    if (x + CLS_LANES <= f.width) { /* one row (every block when the width is a multiple of CLS_LANES) */
        vstoreN(vloadN(0, vis_tri + base), 0, ids);
        vstoreN(convert_floatN((intN)((int)x) + CLS_LANE_IDS) + 0.5f, 0, cx);
        vstoreN((floatN)((float)y + 0.5f), 0, cy);
    } else {
        for (int l = 0; l < CLS_LANES; ++l, ++x) {
            if (x >= f.width) x = 0, ++y;
            ids[l] = base + (uint)l < pixels ? vis_tri[base + (uint)l] : CLS_NO_TRIANGLE;
            cx[l] = (float)x + 0.5f;
            cy[l] = (float)y + 0.5f;
        }
    }
#ifdef CLS_SHADE_AHEAD
    prefetch_records(base + CLS_SHADE_AHEAD * CLS_LANES, pixels, vis_tri, tri_shade, f.shade_stride);
    /* And the ids 16 blocks (1 KB) ahead: a work-group's 4 KB of them, the other thread
     * taking the next, is too short a stream for the hardware's prefetcher (engine
     * gouraud shade_pixels 4.5 -> 3.6 ms; 8 blocks ahead: less). */
    const uint ahead = base + 16u * CLS_LANES;
    __builtin_prefetch(vis_tri + ahead);
    /* And the colour it will write there, for writing. */
    if (write_8bit) __builtin_prefetch(colour8 + ahead, 1);
#endif
    floatN c[4];
    if (cls_any_n(vloadN(0, ids) != (uintN)(CLS_NO_TRIANGLE))) {
        cls_shade_block(ids, cx, cy, f, materials, lights, tri_shade, textures, texels, c);
    } else { /* background only */
        c[0] = (floatN)(f.background.x), c[1] = (floatN)(f.background.y);
        c[2] = (floatN)(f.background.z), c[3] = (floatN)(f.background.w);
    }
    floatN r = c[0], g = c[1], b = c[2], a = c[3];

    /* Write float and/or 8-bit colour (packed RGBA, one vector store when the block is
     * whole). */
    if (write_8bit) {
        uintN packed = cls_to_8bit_n(r) | (cls_to_8bit_n(g) << 8) | (cls_to_8bit_n(b) << 16) | (cls_to_8bit_n(a) << 24);
        __global uint* out8 = (__global uint*)colour8;
        if (whole) {
            vstoreN(packed, 0, out8 + base);
        } else {
            uint words[CLS_LANES];
            vstoreN(packed, 0, words);
            for (int l = 0; base + (uint)l < pixels; ++l) out8[base + (uint)l] = words[l];
        }
    }
    if (write_float) {
        float C[4][CLS_LANES];
        vstoreN(r, 0, C[0]);
        vstoreN(g, 0, C[1]);
        vstoreN(b, 0, C[2]);
        vstoreN(a, 0, C[3]);
        for (int l = 0; l < CLS_LANES && base + (uint)l < pixels; ++l)
            colour[base + (uint)l] = (float4)(C[0][l], C[1][l], C[2][l], C[3][l]);
    }
}

__kernel void shade_pixels(ClsView f, __global const uint* vis_tri, __global const ClsMaterial* materials,
                           __global const ClsLight* lights, __global const float4* tri_shade,
                           __global const ClsTexture* textures, __global const float4* texels, uint write_float,
                           __global float4* colour, uint write_8bit, __global uchar4* colour8) {
    shade_pixel_items(get_global_id(0) * CLS_LANES, f, vis_tri, materials, lights, tri_shade, textures, texels,
                      write_float, colour, write_8bit, colour8);
}

/* The optional per-pixel outputs besides colour: object index, eye distance, normal in
 * eye and world space, perspective-correct barycentrics, eye-space position, and at one
 * sample per pixel the
 * coverage (one work-item per pixel;
 * `wanted`: the CLS_EXTRA_* bits of those to write).
 * Barycentrics come from the clip-space vertices (lambda_i ~ (c_j x c_k) . (X, Y, 1)
 * over (x, y, w)), so they hold for clipped triangles too. */
__kernel void shade_extras(ClsView f, __global const uint* vis_tri, __global const ClsTriangleIn* tris,
                           __global const float4* clip_pos, __global const ClsVertexOut* verts,
                           __global const ClsObject* objects, uint wanted, float4 world_x, float4 world_y,
                           float4 world_z, __global uint* object, __global float* eye_distance,
                           __global float4* normal_eye, __global float4* normal_world, __global float4* bary,
                           __global float4* position_eye, __global float* coverage) {
    uint p = get_global_id(0);
    if (p >= f.width * f.height) return;
    uint id = vis_tri[p];
    uint obj = CLS_NO_TRIANGLE;
    float dist = 0.0f;
    float4 ne = (float4)(0.0f), nw = (float4)(0.0f), b = (float4)(0.0f), pos = (float4)(0.0f);
    if (id != CLS_NO_TRIANGLE) {
        ClsTriangleIn t = tris[id];
        obj = objects[t.object].scene_object;
        __global const ClsVertexOut* v[3] = {&verts[t.v0], &verts[t.v1], &verts[t.v2]};
        ClsClipVert cv[3];
        cls_load_clip(clip_pos, t, cv);
        float3 c[3] = {(float3)(cv[0].x, cv[0].y, cv[0].w), (float3)(cv[1].x, cv[1].y, cv[1].w),
                       (float3)(cv[2].x, cv[2].y, cv[2].w)};
        float3 q = (float3)(((float)(p % f.width) + 0.5f) / f.half_w - 1.0f,
                            1.0f - ((float)(p / f.width) + 0.5f) / f.half_h, 1.0f);
        float l0 = dot(cross(c[1], c[2]), q), l1 = dot(cross(c[2], c[0]), q), l2 = dot(cross(c[0], c[1]), q);
        float inv = 1.0f / (l0 + l1 + l2);
        l0 *= inv;
        l1 *= inv;
        l2 *= inv;
        b = (float4)(l0, l1, l2, 0.0f);
        float3 pe = l0 * v[0]->eye_pos.xyz + l1 * v[1]->eye_pos.xyz + l2 * v[2]->eye_pos.xyz;
        dist = length(pe);
        pos = (float4)(pe, 0.0f);
        float3 n = l0 * v[0]->eye_normal.xyz + l1 * v[1]->eye_normal.xyz + l2 * v[2]->eye_normal.xyz;
        float len = length(n);
        n = len > 0.0f ? n / len : n;
        if (f.two_side && cls_clip_orientation(cv[0], cv[1], cv[2]) < 0.0f) n = -n;
        ne = (float4)(n, 0.0f);
        nw = (float4)(world_x.xyz * n.x + world_y.xyz * n.y + world_z.xyz * n.z, 0.0f);
    }
    if (wanted & CLS_EXTRA_OBJECT) object[p] = obj;
    if (wanted & CLS_EXTRA_DISTANCE) eye_distance[p] = dist;
    if (wanted & CLS_EXTRA_NORMAL_EYE) normal_eye[p] = ne;
    if (wanted & CLS_EXTRA_NORMAL_WORLD) normal_world[p] = nw;
    if (wanted & CLS_EXTRA_BARYCENTRIC) bary[p] = b;
    if (wanted & CLS_EXTRA_POSITION_EYE) position_eye[p] = pos;
    if (wanted & CLS_EXTRA_COVERAGE) coverage[p] = id != CLS_NO_TRIANGLE ? 1.0f : 0.0f;
}
