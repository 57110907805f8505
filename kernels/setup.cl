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
#include "setup_lanes.h"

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
