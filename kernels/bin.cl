/* bin.cl: stage 3, and the exclusive scan it runs over the tile counts.
 * scan_*: exclusive prefix sum of n uints in three deterministic passes (block sums,
 *   a scan of the block sums, then each block scanned with its offset); the total
 *   lands in total[0]. No atomics, so the result is the same on every run.
 * Binning splits the pieces into `chunks` consecutive runs, one work-item each, and
 * keeps a count per (chunk, tile), so that no two work-items ever write one place:
 * bin_count: each chunk counts its pieces in every tile they may touch (the tile
 *   ranges setup wrote beside the pieces: cls_pack_tiles).
 * bin_offsets: per tile, the chunks' counts become starts within the tile's segment,
 *   chunk after chunk, and their sum the tile's count, which the scan turns into the
 *   segments [tile_start, tile_start + count).
 * bin_scatter: each chunk writes its piece indices into those places, in order: a
 *   tile's list is in piece order on every run. The list as a whole has pair_capacity
 *   places, and a frame that needs more (the scan's total says so) is drawn again with
 *   a longer list, so no pair is ever lost. */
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
CLS_ALWAYS_INLINE uint num_pieces(ClsView view, __global const ClsStats* stats, uint extra_capacity) {
    return view.num_triangles + min(stats->extra_pieces, extra_capacity);
}

/* Chunk c: its pieces begin .. end - 1 (the piece count split into `chunks`
 * consecutive runs), and its row of the chunks x tiles counters. */
CLS_ALWAYS_INLINE __global uint* chunk_of(ClsView view, __global const ClsStats* stats, uint extra_capacity,
                                          uint chunks, uint c, __global uint* counters, uint* begin, uint* end) {
    uint n = num_pieces(view, stats, extra_capacity);
    uint span = (n + chunks - 1u) / chunks;
    *begin = min(c * span, n);
    *end = min(*begin + span, n);
    return counters + (size_t)c * view.tiles_x * view.tiles_y;
}

/* The chunk of work-item g: chunk g, or where the target interleaves them
 * (CLS_INTERLEAVE_CHUNKS, target.h) the first half of the work-items take the even
 * chunks and the second half the odd ones. Each tile's list stays in chunk order. */
CLS_ALWAYS_INLINE uint chunk_of_item(uint g, uint chunks) {
    if (!CLS_INTERLEAVE_CHUNKS) return g;
    uint first_half = (chunks + 1u) / 2u;
    return g < first_half ? 2u * g : 2u * (g - first_half) + 1u;
}

/* Work-item g counts its chunk's pieces per tile in the chunk's row of chunk_counts
 * (chunks x tiles), which it first clears: plain increments, no other work-item
 * writes there. */
__kernel void bin_count(ClsView view, uint extra_capacity, __global const ClsStats* stats,
                        __global const uint2* piece_tiles, uint chunks, __global uint* chunk_counts) {
    if (get_global_id(0) >= chunks) return;
    uint c = chunk_of_item(get_global_id(0), chunks);
    uint begin, end;
    __global uint* counts = chunk_of(view, stats, extra_capacity, chunks, c, chunk_counts, &begin, &end);
    for (uint t = 0; t < view.tiles_x * view.tiles_y; ++t) counts[t] = 0u;
    for (uint i = begin; i < end; ++i) {
        int tx0, ty0, tx1, ty1;
        cls_unpack_tiles(piece_tiles[i], &tx0, &ty0, &tx1, &ty1);
        for (int ty = ty0; ty <= ty1; ++ty)
            for (int tx = tx0; tx <= tx1; ++tx) ++counts[ty * view.tiles_x + tx];
    }
}

/* Per tile: its chunks' counts become each chunk's start within the tile's segment
 * (in chunk order), and their sum the tile's count. */
__kernel void bin_offsets(uint num_tiles, uint chunks, __global uint* chunk_counts, __global uint* tile_counts) {
    uint t = get_global_id(0);
    if (t >= num_tiles) return;
    uint sum = 0;
    for (uint c = 0; c < chunks; ++c) {
        uint v = chunk_counts[(size_t)c * num_tiles + t];
        chunk_counts[(size_t)c * num_tiles + t] = sum;
        sum += v;
    }
    tile_counts[t] = sum;
}

/* Work-item g writes its chunk's pieces, in order, from its start in each tile's
 * segment on: each tile's list comes out in piece order on every run. An entry is the
 * piece's index and its zmin (as bits), so that the raster's depth rejection needs no
 * look at a rejected piece's record. */
__kernel void bin_scatter(ClsView view, uint extra_capacity, __global const ClsStats* stats,
                          __global const uint2* piece_tiles, __global const float* piece_zmin, uint chunks,
                          __global const uint* tile_start, __global uint* chunk_cursor, uint pair_capacity,
                          __global uint2* tile_pieces) {
    if (get_global_id(0) >= chunks) return;
    uint c = chunk_of_item(get_global_id(0), chunks);
    uint begin, end;
    __global uint* cursor = chunk_of(view, stats, extra_capacity, chunks, c, chunk_cursor, &begin, &end);
    for (uint i = begin; i < end; ++i) {
        int tx0, ty0, tx1, ty1;
        cls_unpack_tiles(piece_tiles[i], &tx0, &ty0, &tx1, &ty1);
        if (tx1 < tx0 || ty1 < ty0) continue; /* no piece (its zmin was never written) */
        const uint2 entry = (uint2)(i, as_uint(piece_zmin[i]));
        for (int ty = ty0; ty <= ty1; ++ty) {
            for (int tx = tx0; tx <= tx1; ++tx) {
                uint t = ty * view.tiles_x + tx;
                uint at = tile_start[t] + cursor[t]++;
                if (at < pair_capacity) tile_pieces[at] = entry;
            }
        }
    }
}
