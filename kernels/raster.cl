/* raster.cl: stage 4. One work-group per 16x16 screen tile, CLS_TILE_PIXELS / CLS_LANES
 * work-items, each owning CLS_LANES consecutive pixels of one row and keeping their
 * best depth and triangle in registers (no atomics on pixels, one write per pixel).
 * For every setup triangle binned to the tile: coverage by the shared integer edge
 * functions and fill rule, window depth by the shared plane, and the depth test LESS
 * with ties going to the smaller triangle index (= earlier in the scene), which equals
 * OpenGL's in-order LESS test whatever order the tile's list is in.
 * Out: vis_depth (cleared to 1), vis_tri (CLS_NO_TRIANGLE where uncovered), and the
 * number of covered samples per tile (before the depth test). */
#include "shared/coverage.h"
#include "lanes.h"

__kernel void raster_tiles(ClsFrame f, __global const ClsSetupTri* setup, __global const uint* tile_tris,
                           __global const uint* tile_start, __global const uint* tile_counts, __global float* vis_depth, __global uint* vis_tri,
                           __global uint* tile_fragments) {
    __local uint fragments;
    uint tile = get_group_id(0);
    uint lid = get_local_id(0);
    if (lid == 0) fragments = 0;
    barrier(CLK_LOCAL_MEM_FENCE);

    int tile_x = (int)(tile % f.tiles_x) * CLS_TILE_SIZE;
    int tile_y = (int)(tile / f.tiles_x) * CLS_TILE_SIZE;
    int first = (int)lid * CLS_LANES;
    int py = tile_y + first / CLS_TILE_SIZE;
    intN px = (intN)(tile_x + first % CLS_TILE_SIZE) + CLS_LANE_IDS;
    /* Fixed-point pixel centres of this work-item's pixels. */
    longN cx = convert_longN(px) * CLS_SUBPIXEL + CLS_SUBPIXEL / 2;
    long cy = (long)py * CLS_SUBPIXEL + CLS_SUBPIXEL / 2;

    floatN best_z = (floatN)(1.0f);
    uintN best_tri = (uintN)(CLS_NO_TRIANGLE);
    intN covered = (intN)(0);
    uint begin = tile_start[tile], end = begin + tile_counts[tile];
    for (uint k = begin; k < end; ++k) {
        __global const ClsSetupTri* t = &setup[tile_tris[k]];
        /* Rows outside the triangle's box cannot be covered. */
        if (py < t->min_y || py > t->max_y) continue;
        /* Coverage: the shared cls_edge() + fill bias >= 0, on vectors. */
        intN cov = (intN)(-1);
        for (int e = 0; e < 3; ++e) {
            int j = e == 2 ? 0 : e + 1;
            long ex = (long)(t->x[j] - t->x[e]), ey = (long)(t->y[j] - t->y[e]);
            longN edge = ex * (cy - (long)t->y[e]) - ey * (cx - (long)t->x[e]) + (long)t->bias[e];
            cov &= convert_intN(edge >= 0);
        }
        covered += cov & 1;
        /* Window depth: the shared cls_depth_at(), same order of operations. */
        floatN dx = convert_floatN(convert_intN(cx) - t->x[0]);
        float dy = (float)((int)cy - t->y[0]);
        floatN z = (t->z0 + t->dzdx * dx) + t->dzdy * dy;
        z = select(z, (floatN)(0.0f), z < 0.0f);
        z = select(z, (floatN)(1.0f), z > 1.0f);
        /* Depth test LESS; equal depth goes to the earlier triangle. */
        uint tri = t->tri;
        intN pass = cov & ((z < best_z) | ((z == best_z) & (best_tri > tri) & (best_tri != CLS_NO_TRIANGLE)));
        best_z = select(best_z, z, pass);
        best_tri = select(best_tri, (uintN)(tri), pass);
    }

    /* Write the pixels that lie inside the image, and add up the tile's fragments. */
    float zs[CLS_LANES];
    uint ids[CLS_LANES];
    int counts[CLS_LANES];
    vstoreN(best_z, 0, zs);
    vstoreN(best_tri, 0, ids);
    vstoreN(covered, 0, counts);
    uint sum = 0;
    int x0 = tile_x + first % CLS_TILE_SIZE;
    for (int l = 0; l < CLS_LANES; ++l) {
        sum += (uint)counts[l];
        if (x0 + l < (int)f.width && py < (int)f.height) {
            uint p = (uint)py * f.width + (uint)(x0 + l);
            vis_depth[p] = zs[l];
            vis_tri[p] = ids[l];
        }
    }
    atomic_add(&fragments, sum);
    barrier(CLK_LOCAL_MEM_FENCE);
    if (lid == 0) tile_fragments[tile] = fragments;
}
