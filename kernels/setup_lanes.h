/* setup_lanes.h (kernels only): setup's direct path on vectors, CLS_LANES triangles at
 * once (setup_items, setup.cl, takes the lanes that need clipping through the scalar
 * code). */
#ifndef CLSHADE_SETUP_LANES_H
#define CLSHADE_SETUP_LANES_H

#include "common.h"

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

#endif /* CLSHADE_SETUP_LANES_H */
