/* setup.cl: stage 2.
 * setup_triangles: one work-item per CLS_LANES original triangles: cull (NaN/Inf,
 *   degenerate, facing), clip against near/far and the guard band where needed (the
 *   common unclipped case on vectors, the rest through the shared scalar code), and
 *   write the screen pieces: the first at slot t of the setup buffer (an empty box when
 *   there is none) and its tile range and zmin at slot t of `tiles` and `piece_zmin`, the rest of a clipped triangle's
 * appended after the num_triangles slots with an atomic counter (the raster's result does not depend on the pieces'
 * order). If more are needed than there is room for, the counter says how many, and the host grows the buffer and runs
 * the frame again. Also writes one outcome byte per triangle. setup_stats: adds the outcome bytes up into ClsStats (a
 * global atomic per triangle would serialize both cores on one cache line). */
#include "common.h"

/* Slot `slot` holds the piece, `tiles` its tile range (cls_pack_tiles; none if it
 * misses every centre, cls_piece_misses) and `piece_zmin` its least depth (cls_piece_zmin,
 * which binning puts beside the piece in each tile's list). */
CLS_ALWAYS_INLINE void put_piece(__global ClsSetupTri* pieces, __global uint2* piece_tiles, __global float* piece_zmin,
                                 uint slot, const ClsSetupTri* p, int misses) {
    pieces[slot] = *p;
    piece_tiles[slot] = misses ? (uint2)(1u, 1u) : cls_pack_tiles(p);
    piece_zmin[slot] = cls_piece_zmin(p);
}

/* Slot `slot` holds no piece: an empty pixel box (the record's other fields are
 * undefined), no tiles. */
CLS_ALWAYS_INLINE void put_empty(__global ClsSetupTri* pieces, __global uint2* piece_tiles, uint slot) {
    __global ClsSetupTri* s = &pieces[slot];
    s->min_x = 1;
    s->max_x = 0;
    s->min_y = 1;
    s->max_y = 0;
    piece_tiles[slot] = (uint2)(1u, 1u);
}

/* The scalar setup of triangle t (classified already): its pieces go to slot t and,
 * past the first, to the extra region. Returns the category; *count the pieces. */
CLS_NOINLINE int setup_pieces(uint t, const ClsClipVert* c, int category, int split, const ClsView* fp,
                              uint extra_capacity, __global ClsSetupTri* pieces, __global uint2* piece_tiles,
                              __global float* piece_zmin, __global ClsStats* stats, int* count_out) {
    ClsView view = *fp;
    int count = 0;
    if (category == CLS_SETUP_DRAWN && !split) {
        /* The common case: nothing to clip, at most one piece, straight to its slot. */
        ClsSetupTri piece;
        count = cls_setup_fan(c, 3, t, &view, &piece);
        if (count)
            put_piece(pieces, piece_tiles, piece_zmin, t, &piece, cls_piece_misses(piece, (int)view.samples));
        else
            category = cls_empty_category(c, 3, &view);
    } else if (category == CLS_SETUP_DRAWN) {
        ClsClipVert poly[CLS_CLIP_MAX_VERTS];
        ClsSetupTri made[CLS_MAX_SUBTRIS];
        int n;
        count = cls_setup_clipped(c, t, &view, poly, &n, made);
        if (count) {
            put_piece(pieces, piece_tiles, piece_zmin, t, &made[0], cls_piece_misses(made[0], (int)view.samples));
            uint at = count > 1 ? atomic_add(&stats->extra_pieces, (uint)(count - 1)) : 0;
            for (int k = 1; k < count; ++k)
                if (at + k - 1 < extra_capacity)
                    put_piece(pieces, piece_tiles, piece_zmin, view.num_triangles + at + k - 1, &made[k],
                              cls_piece_misses(made[k], (int)view.samples));
        } else {
            category = n ? cls_empty_category(poly, n, &view) : CLS_SETUP_OUTSIDE;
        }
    }
    if (count == 0) put_empty(pieces, piece_tiles, t);

    *count_out = count;
    return category;
}

/* The direct path of cls_setup_classify() + cls_setup_fan() for triangles that need
 * no clipping, on CLS_LANES triangles at once: the same operations in the same order
 * as the shared scalar code (kernel: vectors; reference: the scalar functions;
 * tests/test_setup.cpp checks that every record agrees bit for bit, at 16, 8, 4 and 1
 * lanes), and the category of the lanes cls_setup_classify() drops (`dropped`:
 * non-finite, outside, edge-on, culled by facing). Only lanes that need clipping go
 * through the scalar code.
 * Why the rule is restated here rather than written once over the lane width: the
 * scalar rule (coverage.h) is also C++, compiled into the reference and the host, which
 * have no OpenCL vectors, select() or vector masks (-1, not 1); it returns early where
 * the vectors must mask, and clips, which the vectors leave to it. A form generic over
 * both would need a vector layer in the plain C++ reference that is there to check it. */
typedef struct SetupLanes {
    /* direct: drawn without clipping (if `drawn`); empty_category: why a direct lane
     * that is not drawn, or a dropped one, has no piece */
    int direct[CLS_LANES], drawn[CLS_LANES], dropped[CLS_LANES], empty_category[CLS_LANES];
    int X[3][CLS_LANES], Y[3][CLS_LANES], box[4][CLS_LANES];
    float z0[CLS_LANES], dzdx[CLS_LANES], dzdy[CLS_LANES];
    uint piece_tiles[2][CLS_LANES]; /* put_piece()'s: cls_pack_tiles, or none where it misses */
    float zmin[CLS_LANES];          /* cls_piece_zmin */
} SetupLanes;

/* cls_piece_misses on the lanes setup_direct_n drew: at one sample per pixel, a piece
 * under CLS_SMALL_PIECE across whose box's centres (at most 2 x 2) all lie outside it.
 * Positions relative to the least corner of those lanes' vertices (below 2 pixels
 * there, 0 elsewhere). */
CLS_ALWAYS_INLINE intN setup_misses_n(ClsView view, const SetupLanes* d) {
    const int centre = CLS_SUBPIXEL / 2;
    intN small = vloadN(0, d->drawn) & (intN)(view.samples == 1 ? -1 : 0), misses = (intN)(0);
    intN rx[3], ry[3];
    for (int k = 0; k < 3; ++k)
        rx[k] = select((intN)(0), vloadN(0, d->X[k]), small), ry[k] = select((intN)(0), vloadN(0, d->Y[k]), small);
    intN ox = min(min(rx[0], rx[1]), rx[2]), oy = min(min(ry[0], ry[1]), ry[2]);
    intN wide = max(max(rx[0], rx[1]), rx[2]) - ox, tall = max(max(ry[0], ry[1]), ry[2]) - oy;
    small &= (wide < CLS_SMALL_PIECE) & (tall < CLS_SMALL_PIECE);
    if (cls_any_n(small)) {
        const intN lo_x = vloadN(0, d->box[0]), lo_y = vloadN(0, d->box[1]);
        const intN hi_x = vloadN(0, d->box[2]), hi_y = vloadN(0, d->box[3]);
        for (int k = 0; k < 3; ++k)
            rx[k] = select((intN)(0), rx[k] - ox, small), ry[k] = select((intN)(0), ry[k] - oy, small);
        const intN cx = select((intN)(0), lo_x * CLS_SUBPIXEL + centre - ox, small);
        const intN cy = select((intN)(0), lo_y * CLS_SUBPIXEL + centre - oy, small);
        /* The box's centres (x, y), (x + 1, y), (x, y + 1), (x + 1, y + 1) where it has them. */
        intN in00 = (intN)(-1), in10 = hi_x > lo_x, in01 = hi_y > lo_y, in11 = in10 & in01;
        for (int e = 0; e < 3; ++e) {
            int j = e == 2 ? 0 : e + 1;
            intN ex = rx[j] - rx[e], ey = ry[j] - ry[e];
            intN bias = select((intN)(-1), (intN)(0), (ey < 0) | ((ey == 0) & (ex > 0)));
            intN e00 = ex * (cy - ry[e]) - ey * (cx - rx[e]) + bias;
            intN e01 = e00 + ex * CLS_SUBPIXEL;
            in00 &= e00 >= 0;
            in10 &= e00 - ey * CLS_SUBPIXEL >= 0;
            in01 &= e01 >= 0;
            in11 &= e01 - ey * CLS_SUBPIXEL >= 0;
        }
        misses = small & ((in00 | in10 | in01 | in11) == 0);
    }
    return misses;
}

CLS_ALWAYS_INLINE void setup_direct_n(const floatN* x, const floatN* y, const floatN* z, const floatN* w, ClsView view,
                                      SetupLanes* out) {
    /* cls_setup_classify: finite, not trivially outside, facing, needs no clipping. */
    intN ok = (intN)(-1);
    intN out_l = ok, out_r = ok, out_b = ok, out_t = ok, out_n = ok, out_f = ok, needs_clip = (intN)(0);
    for (int k = 0; k < 3; ++k) {
        ok &= isfinite(x[k]) & isfinite(y[k]) & isfinite(z[k]) & isfinite(w[k]);
        out_l &= x[k] < -w[k];
        out_r &= x[k] > w[k];
        out_b &= y[k] < -w[k];
        out_t &= y[k] > w[k];
        out_n &= z[k] < -w[k];
        out_f &= z[k] > w[k];
        floatN gxw = view.guard_x * w[k], gyw = view.guard_y * w[k];
        needs_clip |= (z[k] + w[k] < 0.0f) | (w[k] - z[k] < 0.0f) | (gxw - x[k] < 0.0f) | (gxw + x[k] < 0.0f) |
                      (gyw - y[k] < 0.0f) | (gyw + y[k] < 0.0f);
    }
    floatN m0 = y[1] * w[2] - y[2] * w[1];
    floatN m1 = y[2] * w[0] - y[0] * w[2];
    floatN m2 = y[0] * w[1] - y[1] * w[0];
    floatN orient = (x[0] * m0 + x[1] * m1) + x[2] * m2;
    intN back = orient < 0.0f;
    intN culled = view.cull == CLS_CULL_BACK ? back : (view.cull == CLS_CULL_FRONT ? (back == 0) : (intN)(0));
    const intN outside = out_l | out_r | out_b | out_t | out_n | out_f;
    /* Lanes cls_setup_classify() drops (in its order) need no scalar code either. */
    const intN dropped = (ok == 0) | outside | (orient == 0.0f) | culled;
    const intN dropped_category =
        select(select(select((intN)(CLS_SETUP_FACING), (intN)(CLS_SETUP_DEGENERATE), orient == 0.0f),
                      (intN)(CLS_SETUP_OUTSIDE), outside),
               (intN)(CLS_SETUP_NONFINITE), ok == 0);
    intN direct = (dropped == 0) & (needs_clip == 0);
    /* cls_project and cls_snap. */
    intN X[3], Y[3];
    floatN sz[3];
    intN onscreen = (intN)(0), snappable = (intN)(-1);
    for (int k = 0; k < 3; ++k) {
        floatN inv_w = 1.0f / w[k];
        floatN sx = (x[k] * inv_w) * view.half_w + view.half_w;
        floatN sy = view.half_h - (y[k] * inv_w) * view.half_h;
        sz[k] = (z[k] * inv_w) * 0.5f + 0.5f;
        X[k] = convert_intN_sat(rint(sx * (float)CLS_SUBPIXEL));
        Y[k] = convert_intN_sat(rint(sy * (float)CLS_SUBPIXEL));
        onscreen |= (sx >= 0.0f) & (sx <= (float)view.width) & (sy >= 0.0f) & (sy <= (float)view.height);
        snappable &= (fabs(sx) <= CLS_SCREEN_LIMIT) & (fabs(sy) <= CLS_SCREEN_LIMIT);
    }
    /* cls_make_setup_tri: area, orientation, box, depth plane. */
    longN area = convert_longN(X[1] - X[0]) * convert_longN(Y[2] - Y[0]) -
                 convert_longN(Y[1] - Y[0]) * convert_longN(X[2] - X[0]);
    intN flip = convert_intN(area < 0);
    area = convert_longN(abs(area));
    intN X1 = select(X[1], X[2], flip), X2 = select(X[2], X[1], flip);
    intN Y1 = select(Y[1], Y[2], flip), Y2 = select(Y[2], Y[1], flip);
    floatN z1 = select(sz[1], sz[2], flip), z2 = select(sz[2], sz[1], flip);
    X[1] = X1, X[2] = X2, Y[1] = Y1, Y[2] = Y2;
    for (int k = 0; k < 3; ++k) {
        vstoreN(X[k], 0, out->X[k]);
        vstoreN(Y[k], 0, out->Y[k]);
    }
    const int margin = cls_box_margin(view.samples);
    intN minx = min(min(X[0], X[1]), X[2]) - margin, maxx = max(max(X[0], X[1]), X[2]) + margin;
    intN miny = min(min(Y[0], Y[1]), Y[2]) - margin, maxy = max(max(Y[0], Y[1]), Y[2]) + margin;
    const int centre = CLS_SUBPIXEL / 2;
    intN lo_x = select((minx - centre + CLS_SUBPIXEL - 1) >> CLS_SUBPIXEL_LOG2, (intN)(0), minx <= centre);
    intN lo_y = select((miny - centre + CLS_SUBPIXEL - 1) >> CLS_SUBPIXEL_LOG2, (intN)(0), miny <= centre);
    intN hi_x =
        min(select((maxx - centre) >> CLS_SUBPIXEL_LOG2, (intN)(-1), maxx < centre), (intN)((int)view.width - 1));
    intN hi_y =
        min(select((maxy - centre) >> CLS_SUBPIXEL_LOG2, (intN)(-1), maxy < centre), (intN)((int)view.height - 1));
    intN drawn = direct & snappable & convert_intN(area != 0) & (lo_x <= hi_x) & (lo_y <= hi_y);
    vstoreN(lo_x, 0, out->box[0]);
    vstoreN(lo_y, 0, out->box[1]);
    vstoreN(hi_x, 0, out->box[2]);
    vstoreN(hi_y, 0, out->box[3]);
    floatN dx1 = convert_floatN(X[1] - X[0]), dy1 = convert_floatN(Y[1] - Y[0]);
    floatN dx2 = convert_floatN(X[2] - X[0]), dy2 = convert_floatN(Y[2] - Y[0]);
    floatN inv_area = 1.0f / convert_floatN(area);
    vstoreN(sz[0], 0, out->z0);
    const floatN dzdx = ((z1 - sz[0]) * dy2 - (z2 - sz[0]) * dy1) * inv_area;
    const floatN dzdy = ((z2 - sz[0]) * dx1 - (z1 - sz[0]) * dx2) * inv_area;
    vstoreN(dzdx, 0, out->dzdx);
    vstoreN(dzdy, 0, out->dzdy);
    vstoreN(direct, 0, out->direct);
    vstoreN(drawn, 0, out->drawn);
    vstoreN(dropped, 0, out->dropped);
    vstoreN(
        select(select((intN)(CLS_SETUP_OUTSIDE), (intN)(CLS_SETUP_DEGENERATE), onscreen), dropped_category, dropped), 0,
        out->empty_category);
    /* put_piece()'s tile range and least depth (cls_pack_tiles, cls_piece_zmin). */
    const intN misses = setup_misses_n(view, out);
    const uintN tx = convert_uintN(lo_x >> CLS_TILE_LOG2) | convert_uintN(hi_x >> CLS_TILE_LOG2) << 16;
    const uintN ty = convert_uintN(lo_y >> CLS_TILE_LOG2) | convert_uintN(hi_y >> CLS_TILE_LOG2) << 16;
    vstoreN(select(tx, (uintN)(1u), misses), 0, out->piece_tiles[0]);
    vstoreN(select(ty, (uintN)(1u), misses), 0, out->piece_tiles[1]);
    floatN zmin = sz[0];
    for (int k = 1; k < 3; ++k) {
        floatN zk = (sz[0] + dzdx * convert_floatN(X[k] - X[0])) + dzdy * convert_floatN(Y[k] - Y[0]);
        zmin = select(zmin, zk, zk < zmin);
    }
    vstoreN(zmin, 0, out->zmin);
}

#if CLS_SHUFFLE16
/* The records, tile ranges, least depths and outcomes of the 16 lanes at `base` as the
 * direct path writes them (a drawn lane's piece; else an empty box, no tiles, and in the
 * record's other fields what the lane computed), each kind in whole vectors; lanes the
 * scalar code takes are written again after. */
CLS_ALWAYS_INLINE void setup_store16(uint base, const SetupLanes* d, __global ClsSetupTri* pieces,
                                     __global uint2* piece_tiles, __global float* piece_zmin, __global uchar* outcome) {
    const int16 drawn = vload16(0, d->drawn);
    const int16 tri = (int16)((int)base) + CLS_LANE_IDS;
    const int16 box_lo = select((int16)(1 | 1 << 16), vload16(0, d->box[0]) | vload16(0, d->box[1]) << 16, drawn);
    const int16 box_hi = select((int16)(0), vload16(0, d->box[2]) | vload16(0, d->box[3]) << 16, drawn);
    __global int* records = (__global int*)&pieces[base];
    const uint stride = sizeof(ClsSetupTri) / sizeof(int);
    cls_store_quads16(vload16(0, d->X[0]), vload16(0, d->X[1]), vload16(0, d->X[2]), vload16(0, d->Y[0]), records,
                      stride);
    cls_store_quads16(vload16(0, d->Y[1]), vload16(0, d->Y[2]), as_int16(vload16(0, d->z0)),
                      as_int16(vload16(0, d->dzdx)), records + 4, stride);
    cls_store_quads16(as_int16(vload16(0, d->dzdy)), tri, box_lo, box_hi, records + 8, stride);
    const uint16 tx = select((uint16)(1u), vload16(0, d->piece_tiles[0]), as_uint16(drawn));
    const uint16 ty = select((uint16)(1u), vload16(0, d->piece_tiles[1]), as_uint16(drawn));
    __global uint* ranges = (__global uint*)&piece_tiles[base];
    vstore16(__builtin_shufflevector(tx, ty, 0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23), 0, ranges);
    vstore16(__builtin_shufflevector(tx, ty, 8, 24, 9, 25, 10, 26, 11, 27, 12, 28, 13, 29, 14, 30, 15, 31), 1, ranges);
    vstore16(vload16(0, d->zmin), 0, piece_zmin + base);
    const int16 drawn_outcome = (int16)(CLS_SETUP_DRAWN | 1 << CLS_OUTCOME_COUNT_SHIFT);
    vstore16(convert_uchar16(select(vload16(0, d->empty_category), drawn_outcome, drawn)), 0, outcome + base);
}
#endif

CLS_NOINLINE void setup_items(uint base, ClsView view, __global const ClsTriangleIn* tris,
                              __global const float4* clip_pos, uint extra_capacity, __global ClsSetupTri* pieces,
                              __global uint2* piece_tiles, __global float* piece_zmin, __global uchar* outcome,
                              __global ClsStats* stats) {
    if (base >= view.num_triangles) return;
    /* The pieces' slots of the block ahead (target.h), to be written: without it the
     * store of each piece waits for its line. The block's clip positions (16 bytes a
     * vertex) need no asking. */
    cls_prefetch_lines_write(&pieces[base + CLS_SETUP_AHEAD * CLS_LANES], CLS_LANES * sizeof(ClsSetupTri));
    /* Gather the lanes' clip-space vertices (unused lanes: a harmless degenerate), as
     * rows, and in clip[] for the lanes the scalar code takes. */
    float clip[12][CLS_LANES];
    floatN x[3], y[3], z[3], w[3];
    /* A full block of 16 in registers where the target has the shuffles (target.h). */
    const int full = CLS_SHUFFLE16 && base + CLS_LANES <= view.num_triangles;
    if (full) {
#if CLS_SHUFFLE16
        cls_gather_rows16(clip_pos, tris + base, x, y, z, w);
#endif
        for (int k = 0; k < 3; ++k) {
            vstoreN(x[k], 0, clip[4 * k]);
            vstoreN(y[k], 0, clip[4 * k + 1]);
            vstoreN(z[k], 0, clip[4 * k + 2]);
            vstoreN(w[k], 0, clip[4 * k + 3]);
        }
    } else {
        CLS_FILL_ROWS(clip, 12, 1.0f);
        for (int l = 0; l < CLS_LANES && base + (uint)l < view.num_triangles; ++l) {
            ClsClipVert c[3];
            cls_gather_clip(clip_pos, tris[base + (uint)l], l, clip, c);
        }
        cls_clip_rows_n(clip, x, y, z, w);
    }
    SetupLanes d;
    setup_direct_n(x, y, z, w, view, &d);
#if CLS_SHUFFLE16
    /* A full block's dropped and direct lanes written at once, transposed in registers. */
    if (full) setup_store16(base, &d, pieces, piece_tiles, piece_zmin, outcome);
#endif

    for (int l = 0; l < CLS_LANES && base + (uint)l < view.num_triangles; ++l) {
        uint t = base + (uint)l;
        int split = 0, count = 0, category;
        if (full && (d.direct[l] | d.dropped[l])) continue;
        if (d.direct[l] | d.dropped[l]) {
            /* The common cases: dropped, or nothing to clip, at most one piece, straight to its slot. */
            if (d.drawn[l]) {
                /* The record in two stores (ClsSetupTri's fields in order; the box in 16
                 * bits): built in private memory and copied, its copy's wide loads
                 * waited for the narrow stores that built it (a sixth of the engine's
                 * setup). */
                __global int* s = (__global int*)&pieces[t];
                vstore8((int8)(d.X[0][l], d.X[1][l], d.X[2][l], d.Y[0][l], d.Y[1][l], d.Y[2][l], as_int(d.z0[l]),
                               as_int(d.dzdx[l])),
                        0, s);
                vstore4(
                    (int4)(as_int(d.dzdy[l]), (int)t, d.box[0][l] | d.box[1][l] << 16, d.box[2][l] | d.box[3][l] << 16),
                    0, s + 8);
                piece_tiles[t] = (uint2)(d.piece_tiles[0][l], d.piece_tiles[1][l]);
                piece_zmin[t] = d.zmin[l];
                count = 1;
                category = CLS_SETUP_DRAWN;
            } else {
                put_empty(pieces, piece_tiles, t);
                category = d.empty_category[l];
            }
        } else {
            ClsClipVert c[3];
            for (int k = 0; k < 3; ++k) {
                c[k].x = clip[4 * k][l];
                c[k].y = clip[4 * k + 1][l];
                c[k].z = clip[4 * k + 2][l];
                c[k].w = clip[4 * k + 3][l];
            }
            int back;
            category = cls_setup_classify(c, &view, &back, &split);
            category = setup_pieces(t, c, category, split, &view, extra_capacity, pieces, piece_tiles, piece_zmin,
                                    stats, &count);
        }
        /* One byte per triangle for the counters (layout: types.h). */
        outcome[t] = (uchar)(category | (count << CLS_OUTCOME_COUNT_SHIFT) |
                             ((category == CLS_SETUP_DRAWN && split) << CLS_OUTCOME_SPLIT_SHIFT));
    }
}

__kernel void setup_triangles(ClsView view, __global const ClsTriangleIn* tris, __global const float4* clip_pos,
                              uint extra_capacity, __global ClsSetupTri* pieces, __global uint2* piece_tiles,
                              __global float* piece_zmin, __global uchar* outcome, __global ClsStats* stats) {
    setup_items(get_global_id(0) * CLS_LANES, view, tris, clip_pos, extra_capacity, pieces, piece_tiles, piece_zmin,
                outcome, stats);
}

/* The sum of a short16's lanes (none negative). */
CLS_ALWAYS_INLINE uint cls_sum16(short16 v) {
    int8 a = convert_int8(v.lo) + convert_int8(v.hi);
    int4 b = a.lo + a.hi;
    int2 c = b.lo + b.hi;
    return (uint)(c.x + c.y);
}

/* Add up setup_triangles' outcomes into ClsStats: one work-item per CLS_SCAN_BLOCK
 * triangles, a private histogram, one atomic per counter per block. It also clears the
 * triangles' visible flags, which the raster then sets (no fill of its own). 16
 * triangles at a time, then the rest one by one (a byte at a time, the 1M sphere's took
 * 1.5 ms). */
__kernel void setup_stats(ClsView view, __global const uchar* outcome, __global ClsStats* stats,
                          __global uchar* visible) {
    uint begin = get_global_id(0) * CLS_SCAN_BLOCK;
    if (begin >= view.num_triangles) return;
    uint end = min(begin + CLS_SCAN_BLOCK, view.num_triangles);
    /* Per lane counts: at most CLS_SCAN_BLOCK / 16 triangles, CLS_MAX_SUBTRIS pieces each. */
    short16 lanes_by_category[CLS_SETUP_CATEGORIES];
    for (int c = 0; c < CLS_SETUP_CATEGORIES; ++c) lanes_by_category[c] = (short16)(0);
    short16 lanes_pieces = (short16)(0), lanes_split = (short16)(0);
    uint t = begin;
    for (; t + 16u <= end; t += 16u) {
        const uchar16 o = vload16(0, outcome + t);
        const uchar16 category = o & (uchar16)(CLS_OUTCOME_CATEGORY_MASK);
        for (int c = 0; c < CLS_SETUP_CATEGORIES; ++c)
            lanes_by_category[c] -= convert_short16(category == (uchar16)((uchar)c)); /* true is -1 */
        lanes_pieces += convert_short16((o >> (uchar16)(CLS_OUTCOME_COUNT_SHIFT)) & (uchar16)(CLS_OUTCOME_COUNT_MASK));
        lanes_split += convert_short16(o >> (uchar16)(CLS_OUTCOME_SPLIT_SHIFT));
        vstore16((uchar16)(0), 0, visible + t);
    }
    uint by_category[CLS_SETUP_CATEGORIES];
    for (int c = 0; c < CLS_SETUP_CATEGORIES; ++c) by_category[c] = cls_sum16(lanes_by_category[c]);
    uint pieces = cls_sum16(lanes_pieces), split = cls_sum16(lanes_split);
    for (; t < end; ++t) {
        uint o = outcome[t];
        by_category[o & CLS_OUTCOME_CATEGORY_MASK]++;
        pieces += (o >> CLS_OUTCOME_COUNT_SHIFT) & CLS_OUTCOME_COUNT_MASK;
        split += o >> CLS_OUTCOME_SPLIT_SHIFT;
        visible[t] = 0;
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
