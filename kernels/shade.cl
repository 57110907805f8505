/* shade.cl: stage 5.
 * shade_triangles: per visible triangle, what shading needs (ClsTriShade, types.h).
 * shade_pixels: one work-item per CLS_LANES consecutive pixels (row-major): read
 * the visibility buffer and write the colour of each covered pixel's triangle at the
 * pixel centre (fragment.h: flat, gouraud, phong, textured); uncovered pixels get the
 * background. The colour is written as float RGBA and/or as 8-bit RGBA
 * (round(clamp(c, 0, 1) * 255), halves up; with ClsView.srgb_out the RGB sRGB-encoded
 * first). (With several samples per pixel,
 * raster_samples writes the colour instead.)
 * shade_extras: the optional per-pixel outputs besides colour (one work-item per pixel). */
#include "shared/coverage.h"
#include "fragment.h"
#include "shade_planes.h"

/* Has shade_triangles to do triangle t: with every_drawn (several samples per pixel)
 * every triangle setup drew, else those the raster left owning a pixel. */
CLS_ALWAYS_INLINE int triangle_to_do(uint t, uint every_drawn, __global const uchar* outcome,
                                     __global const uchar* visible) {
    return every_drawn ? (outcome[t] & CLS_OUTCOME_CATEGORY_MASK) == CLS_SETUP_DRAWN : visible[t] != 0;
}

/* Those of the block at `base` as bits, lane l in bit l (lanes past the triangles: none). */
CLS_ALWAYS_INLINE uint triangles_to_do(uint base, uint count, uint every_drawn, __global const uchar* outcome,
                                       __global const uchar* visible) {
    if (CLS_LANES > 1 && base + CLS_LANES <= count) { /* a whole block: its flags in one load */
        const ucharN flags =
            every_drawn ? vloadN(0, outcome + base) & (uchar)CLS_OUTCOME_CATEGORY_MASK : vloadN(0, visible + base);
        return cls_lane_bits(convert_intN(every_drawn ? flags == (uchar)CLS_SETUP_DRAWN : flags != (uchar)0));
    }
    uint bits = 0;
    for (uint l = 0; l < CLS_LANES && base + l < count; ++l)
        bits |= (uint)triangle_to_do(base + l, every_drawn, outcome, visible) << l;
    return bits;
}

/* What shade_triangle_items will read of the triangles of the block at `first` that it
 * has to do, on its way to the cache: a clipped one's piece (its origin), each vertex's
 * clip position and its record (gouraud: its front colour); and for writing, the
 * triangle's record up to its first 112 bytes (every mode's planes but the textured and
 * coloured ones). */
CLS_ALWAYS_INLINE void prefetch_triangles(uint first, ClsView view, __global const ClsTriangleIn* tris,
                                          __global const float4* clip_pos, __global const ClsVertexOut* verts,
                                          __global const float4* vertex_colours, __global const ClsObject* objects,
                                          __global const ClsSetupTri* pieces, __global const uchar* visible,
                                          uint every_drawn, __global const uchar* outcome,
                                          __global const float4* tri_shade) {
    if (first >= view.num_triangles) return;
    for (uint todo = triangles_to_do(first, view.num_triangles, every_drawn, outcome, visible); todo;
         todo &= todo - 1u) {
        const uint t = first + (uint)cls_lowest_lane(todo);
        ClsTriangleIn tri = tris[t];
        cls_prefetch_record_write(cls_record(tri_shade, view.shade_stride, t),
                                  min(view.shade_stride, CLS_RECORD_PHONG) * 16u);
        if (outcome[t] >> CLS_OUTCOME_SPLIT_SHIFT) cls_prefetch(&pieces[t]);
        uint vi[3] = {tri.v0, tri.v1, tri.v2};
        const int gouraud = objects[tri.object].shading == CLS_SHADE_GOURAUD;
        for (int k = 0; k < 3; ++k) {
            cls_prefetch(&clip_pos[vi[k]]);
            if (gouraud)
                cls_prefetch(&vertex_colours[vi[k]]);
            else
                cls_prefetch(&verts[vi[k]]);
        }
    }
}

/* The visible triangles' shading data, CLS_LANES triangles per work-item: flat ones
 * lit once at the eye-space centroid with the geometric normal of the counter-clockwise
 * winding (negated for back faces under two-sided lighting; textured: the lighting's
 * two parts), the others' attribute planes. Triangles the raster left without a pixel
 * are skipped; with every_drawn (several samples per pixel: shading comes before the
 * samples' raster), every triangle setup drew is done. */
CLS_NOINLINE void shade_triangle_items(uint base, ClsView view, __global const ClsTriangleIn* tris,
                                       __global const float4* clip_pos, __global const ClsVertexOut* verts,
                                       __global const float4* vertex_colours, __global const ClsVertexAttr* vattr,
                                       __global const float4* secondary, __global const ClsObject* objects,
                                       __global const ClsMaterial* materials, __global const ClsLight* lights,
                                       __global const ClsSetupTri* pieces, __global const uchar* visible,
                                       uint every_drawn, __global const uchar* outcome, __global float4* tri_shade) {
    if (base >= view.num_triangles) return;
    /* Most blocks of a scene seen at a distance have no triangle to do. */
    const uint todo = triangles_to_do(base, view.num_triangles, every_drawn, outcome, visible);
    if (CLS_PREFETCH)
        prefetch_triangles(base + CLS_SHADE_TRIANGLES_AHEAD * CLS_LANES, view, tris, clip_pos, verts, vertex_colours,
                           objects, pieces, visible, every_drawn, outcome, tri_shade);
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
            ox = pieces[t].x[0], oy = pieces[t].y[0];
        } else {
            float sx, sy, sz;
            cls_project(c[0], view.half_w, view.half_h, &sx, &sy, &sz);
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
        if (view.two_side && back[l]) n = -n;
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
    setup_shading_n(base, clip, todo, back, origin, view, tris, verts, vertex_colours, vattr, secondary, objects,
                    materials, tri_shade);
    if (!any_flat) return;
    ClsMaterialN m = cls_material_n(materials, material);
    float4 colour[CLS_LANES], specular[CLS_LANES];
    cls_light_lanes(light_in, material, m, &colours, materials, lights, view, colour, any_flat_textured ? specular : 0);
    for (int l = 0; l < CLS_LANES; ++l) {
        if (material[l] < 0) continue;
        __global ClsTriShade* s = cls_record_out(tri_shade, view.shade_stride, base + (uint)l);
        if (CLS_TEXTURES && materials[material[l]].texture >= 0) {
            s->a[2] = colour[l];
            s->a[3] = specular[l];
        } else {
            s->a[0] = colour[l];
        }
    }
}

__kernel void shade_triangles(ClsView view, __global const ClsTriangleIn* tris, __global const float4* clip_pos,
                              __global const ClsVertexOut* verts, __global const float4* vertex_colours,
                              __global const ClsVertexAttr* vattr, __global const float4* secondary,
                              __global const ClsObject* objects, __global const ClsMaterial* materials,
                              __global const ClsLight* lights, __global const ClsSetupTri* pieces,
                              __global const uchar* visible, uint every_drawn, __global const uchar* outcome,
                              __global float4* tri_shade) {
    shade_triangle_items(get_global_id(0) * CLS_LANES, view, tris, clip_pos, verts, vertex_colours, vattr, secondary,
                         objects, materials, lights, pieces, visible, every_drawn, outcome, tri_shade);
}

/* The records of the triangles of the block at `first` on their way to the cache, each
 * up to its first 112 bytes (every mode's planes but the textured and coloured ones),
 * which span at most three cache lines. */
CLS_ALWAYS_INLINE void prefetch_records(uint first, uint pixels, __global const uint* triangle,
                                        __global const float4* tri_shade, uint stride) {
    uintN ids = first + CLS_LANES <= pixels ? vloadN(0, triangle + first) : (uintN)(CLS_NO_TRIANGLE);
    uint runs = cls_run_starts(ids);
    if (!runs) return;
    uint id[CLS_LANES];
    vstoreN(ids, 0, id);
    for (; runs; runs &= runs - 1u)
        cls_prefetch_record(cls_record(tri_shade, stride, id[cls_lowest_lane(runs)]),
                            min(stride, CLS_RECORD_PHONG) * 16u);
}

CLS_NOINLINE void shade_pixel_items(uint base, ClsView view, __global const uint* triangle,
                                    __global const ClsMaterial* materials, __global const ClsLight* lights,
                                    __global const float4* tri_shade, __global const ClsTexture* textures,
                                    __global const uint* texels, uint write_float, __global float4* colour,
                                    uint write_8bit, __global uchar4* colour8) {
    uint pixels = view.width * view.height;
    if (base >= pixels) return;
    int whole = base + CLS_LANES <= pixels;

    /* The block's triangle ids, and the pixel centre of every lane (lanes run on along
     * the row and wrap to the next one). */
    uint ids[CLS_LANES];
    float cx[CLS_LANES], cy[CLS_LANES];
    uint x = base % view.width, y = base / view.width;
    if (x + CLS_LANES <= view.width) { /* one row (every block when the width is a multiple of CLS_LANES) */
        vstoreN(vloadN(0, triangle + base), 0, ids);
        vstoreN(convert_floatN((intN)((int)x) + CLS_LANE_IDS) + 0.5f, 0, cx);
        vstoreN((floatN)((float)y + 0.5f), 0, cy);
    } else {
        for (int l = 0; l < CLS_LANES; ++l, ++x) {
            if (x >= view.width) x = 0, ++y;
            ids[l] = base + (uint)l < pixels ? triangle[base + (uint)l] : CLS_NO_TRIANGLE;
            cx[l] = (float)x + 0.5f;
            cy[l] = (float)y + 0.5f;
        }
    }
    /* The records of the block ahead, and further on the ids and the colours it will
     * write there (target.h). */
    if (CLS_PREFETCH) {
        prefetch_records(base + CLS_SHADE_AHEAD * CLS_LANES, pixels, triangle, tri_shade, view.shade_stride);
        const uint ahead = base + CLS_SHADE_IDS_AHEAD * CLS_LANES;
        cls_prefetch(triangle + ahead);
        if (write_8bit) cls_prefetch_write(colour8 + ahead);
    }
    floatN c[4];
    if (cls_any_n(vloadN(0, ids) != (uintN)(CLS_NO_TRIANGLE))) {
        cls_shade_block(ids, cx, cy, view, materials, lights, tri_shade, textures, texels, c);
    } else { /* background only */
        c[0] = (floatN)(view.background.x), c[1] = (floatN)(view.background.y);
        c[2] = (floatN)(view.background.z), c[3] = (floatN)(view.background.w);
    }
    floatN r = c[0], g = c[1], b = c[2], a = c[3];

    /* Write float and/or 8-bit colour (packed RGBA, one vector store when the block is
     * whole). */
    if (write_8bit) {
        uintN packed = cls_pack_8bit_n(r, g, b, a, view.srgb_out);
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

__kernel void shade_pixels(ClsView view, __global const uint* triangle, __global const ClsMaterial* materials,
                           __global const ClsLight* lights, __global const float4* tri_shade,
                           __global const ClsTexture* textures, __global const uint* texels, uint write_float,
                           __global float4* colour, uint write_8bit, __global uchar4* colour8) {
    shade_pixel_items(get_global_id(0) * CLS_LANES, view, triangle, materials, lights, tri_shade, textures, texels,
                      write_float, colour, write_8bit, colour8);
}

/* The optional per-pixel outputs besides colour: object index, eye distance, normal in
 * eye and world space, perspective-correct barycentrics, eye-space position, and at one
 * sample per pixel the
 * coverage (one work-item per pixel;
 * `wanted`: the CLS_EXTRA_* bits of those to write).
 * Barycentrics come from the clip-space vertices (lambda_i ~ (c_j x c_k) . (X, Y, 1)
 * over (x, y, w)), so they hold for clipped triangles too. */
__kernel void shade_extras(ClsView view, __global const uint* triangle, __global const ClsTriangleIn* tris,
                           __global const float4* clip_pos, __global const ClsVertexOut* verts,
                           __global const ClsObject* objects, uint wanted, float4 world_x, float4 world_y,
                           float4 world_z, __global uint* object, __global float* eye_distance,
                           __global float4* normal_eye, __global float4* normal_world, __global float4* bary,
                           __global float4* position_eye, __global float* coverage) {
    uint p = get_global_id(0);
    if (p >= view.width * view.height) return;
    uint id = triangle[p];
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
        float3 q = (float3)(((float)(p % view.width) + 0.5f) / view.half_w - 1.0f,
                            1.0f - ((float)(p / view.width) + 0.5f) / view.half_h, 1.0f);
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
        if (view.two_side && cls_clip_orientation(cv[0], cv[1], cv[2]) < 0.0f) n = -n;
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
