/* bin.cl: stage 3, and the exclusive scan it runs over the tile counts.
 * scan_*: exclusive prefix sum of n uints in three deterministic passes (block sums,
 *   a scan of the block sums, then each block scanned with its offset); the total
 *   lands in total[0]. No atomics, so the result is the same on every run.
 * bin_count: each setup triangle adds 1 to the count of every tile it may touch (the
 *   tile ranges setup wrote beside the pieces: cls_pack_tiles).
 * bin_scatter: each setup triangle writes its index into every such tile's segment
 *   [tile_start, tile_start + count). The segments are sized by the counts; the list
 *   as a whole has pair_capacity places, and a frame that needs more (the scan's total
 *   says so) is drawn again with a longer list, so no pair is ever lost. The order
 *   inside a segment is not fixed (atomics); the raster resolves each pixel by the
 *   smallest (depth, triangle index), which is the same answer as OpenGL's in-order
 *   LESS test for any order, so output is exact. */
#include "common.h"

__kernel void scan_blocks(uint n, __global const uint* in, __global uint* block_sums) {
    uint b = get_global_id(0);
    uint begin = b * CLS_SCAN_BLOCK;
    if (begin >= n) return;
    uint end = min(begin + CLS_SCAN_BLOCK, n), sum = 0;
    for (uint i = begin; i < end; ++i) sum += in[i];
    block_sums[b] = sum;
}

__kernel void scan_block_sums(uint num_blocks, __global uint* block_sums, __global uint* total) {
    if (get_global_id(0) != 0) return;
    uint sum = 0;
    for (uint b = 0; b < num_blocks; ++b) {
        uint v = block_sums[b];
        block_sums[b] = sum;
        sum += v;
    }
    total[0] = sum;
}

__kernel void scan_apply(uint n, __global const uint* in, __global const uint* block_sums, __global uint* out) {
    uint b = get_global_id(0);
    uint begin = b * CLS_SCAN_BLOCK;
    if (begin >= n) return;
    uint end = min(begin + CLS_SCAN_BLOCK, n), sum = block_sums[b];
    for (uint i = begin; i < end; ++i) {
        uint v = in[i];
        out[i] = sum;
        sum += v;
    }
}

/* Setup pieces to bin: one slot per triangle, plus the extra pieces of clipped ones. */
CLS_ALWAYS_INLINE uint num_pieces(ClsView f, __global const ClsStats* stats, uint extra_capacity) {
    return f.num_triangles + min(stats->extra_pieces, extra_capacity);
}

/* Each work-item bins CLS_BIN_RUN consecutive pieces. Consecutive small pieces
 * usually fall in the same tile, so runs of single-tile pieces take one atomic per run
 * instead of one per piece. */
__kernel void bin_count(ClsView f, uint extra_capacity, __global const ClsStats* stats, __global const uint2* tiles,
                        __global uint* tile_counts) {
    uint n = num_pieces(f, stats, extra_capacity);
    uint begin = get_global_id(0) * CLS_BIN_RUN;
    uint end = min(begin + CLS_BIN_RUN, n);
    uint run_tile = 0, run = 0;
    for (uint i = begin; i < end; ++i) {
        int tx0, ty0, tx1, ty1;
        cls_unpack_tiles(tiles[i], &tx0, &ty0, &tx1, &ty1);
        if (tx0 == tx1 && ty0 == ty1) {
            uint tile = (uint)ty0 * f.tiles_x + (uint)tx0;
            if (run && tile != run_tile) atomic_add(&tile_counts[run_tile], run), run = 0;
            run_tile = tile;
            ++run;
            continue;
        }
        for (int ty = ty0; ty <= ty1; ++ty)
            for (int tx = tx0; tx <= tx1; ++tx) atomic_inc(&tile_counts[ty * f.tiles_x + tx]);
    }
    if (run) atomic_add(&tile_counts[run_tile], run);
}

__kernel void bin_scatter(ClsView f, uint extra_capacity, __global const ClsStats* stats, __global const uint2* tiles,
                          __global const uint* tile_start, __global uint* tile_fill, uint pair_capacity,
                          __global uint* tile_tris) {
    uint n = num_pieces(f, stats, extra_capacity);
    uint begin = get_global_id(0) * CLS_BIN_RUN;
    uint end = min(begin + CLS_BIN_RUN, n);
    uint run_tile = 0, run = 0, run_first = 0;
    for (uint i = begin; i <= end; ++i) {
        int tx0 = 0, ty0 = 0, tx1 = -1, ty1 = -1;
        if (i < end) cls_unpack_tiles(tiles[i], &tx0, &ty0, &tx1, &ty1);
        int single = i < end && tx0 == tx1 && ty0 == ty1;
        uint tile = single ? (uint)ty0 * f.tiles_x + (uint)tx0 : 0;
        /* Flush the run when it ends: one atomic reserves its places. */
        if (run && (!single || tile != run_tile)) {
            uint at = tile_start[run_tile] + atomic_add(&tile_fill[run_tile], run);
            for (uint k = 0; k < run && at + k < pair_capacity; ++k) tile_tris[at + k] = run_first + k;
            run = 0;
        }
        if (single) {
            if (!run) run_first = i;
            run_tile = tile;
            ++run;
            continue;
        }
        for (int ty = ty0; ty <= ty1; ++ty) {
            for (int tx = tx0; tx <= tx1; ++tx) {
                uint t = ty * f.tiles_x + tx;
                uint at = tile_start[t] + atomic_inc(&tile_fill[t]);
                if (at < pair_capacity) tile_tris[at] = i;
            }
        }
    }
}
