/* bin.cl: stage 3, plus the exclusive scan the setup and binning stages share.
 * scan_*: exclusive prefix sum of n uints in three deterministic passes (block sums,
 *   a scan of the block sums, then each block scanned with its offset); the total
 *   lands in total[0]. No atomics, so the result is the same on every run.
 * bin_count: each setup triangle adds 1 to the count of every tile it may touch.
 * bin_scatter: each setup triangle writes its index into every such tile's segment
 *   [tile_start, tile_start + count). Exact sizes come from the counts, so no tile has
 *   a capacity to overflow. The order inside a segment is not fixed (atomics); the
 *   raster resolves each pixel by the smallest (depth, triangle index), which is the
 *   same answer as OpenGL's in-order LESS test for any order, so output is exact. */
#include "shared/coverage.h"
#include "lighting.h"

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
CLS_ALWAYS_INLINE uint num_pieces(ClsFrame f, __global const ClsStats* stats, uint extra_capacity) {
    return f.num_triangles + min(stats->extra_pieces, extra_capacity);
}

__kernel void bin_count(ClsFrame f, uint extra_capacity, __global const ClsStats* stats,
                        __global const ClsSetupTri* setup, __global uint* tile_counts) {
    uint i = get_global_id(0);
    if (i >= num_pieces(f, stats, extra_capacity)) return;
    int tx0, ty0, tx1, ty1;
    cls_tile_range(&setup[i], &tx0, &ty0, &tx1, &ty1);
    for (int ty = ty0; ty <= ty1; ++ty)
        for (int tx = tx0; tx <= tx1; ++tx) atomic_inc(&tile_counts[ty * f.tiles_x + tx]);
}

__kernel void bin_scatter(ClsFrame f, uint extra_capacity, __global const ClsStats* stats,
                          __global const ClsSetupTri* setup, __global const uint* tile_start,
                          __global uint* tile_fill, __global uint* tile_tris) {
    uint i = get_global_id(0);
    if (i >= num_pieces(f, stats, extra_capacity)) return;
    int tx0, ty0, tx1, ty1;
    cls_tile_range(&setup[i], &tx0, &ty0, &tx1, &ty1);
    for (int ty = ty0; ty <= ty1; ++ty) {
        for (int tx = tx0; tx <= tx1; ++tx) {
            uint tile = ty * f.tiles_x + tx;
            tile_tris[tile_start[tile] + atomic_inc(&tile_fill[tile])] = i;
        }
    }
}
