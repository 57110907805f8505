// bin_stage.cpp: stage 3, kernels/bin.cl. Count the pieces per tile in consecutive
// chunks of pieces (a count per chunk and tile: no atomics), turn them into each tile's
// count and each chunk's place in it, scan the tile counts into segment starts, scatter
// the piece indices into the segments. The scan's total is the number of (tile, piece) pairs
// the view needed: past the capacity, pieces are dropped and the view drawn again.
#include <algorithm>

#include "stages/stages.hpp"

namespace clshade {

BinStage::BinStage(const ProgramInfo& p)
    : max_chunks_(std::clamp<size_t>((p.cpu_target ? kChunksPerVectorUnit : kChunksPerComputeUnit) *
                                         p.device.getInfo<CL_DEVICE_MAX_COMPUTE_UNITS>(),
                                     1, kMaxChunks)),
      count_(*p.program, p.device, "bin", "bin_count",
             {"view", "extra_capacity", "stats", "piece_tiles", "chunks", "chunk_counts"}),
      offsets_(*p.program, p.device, "bin", "bin_offsets", {"num_tiles", "chunks", "chunk_counts", "tile_counts"}),
      scan_blocks_(*p.program, p.device, "bin", "scan_blocks", {"n", "in", "block_sums"}),
      scan_block_sums_(*p.program, p.device, "bin", "scan_block_sums", {"num_blocks", "block_sums", "total"}),
      scan_apply_(*p.program, p.device, "bin", "scan_apply", {"n", "in", "block_sums", "out"}),
      scatter_(*p.program, p.device, "bin", "bin_scatter",
               {"view", "extra_capacity", "stats", "piece_tiles", "piece_zmin", "chunks", "tile_start", "chunk_cursor",
                "pair_capacity", "tile_pieces"}) {}

// Exclusive scan of the n tile counts into the tile starts, in blocks; the total lands
// in a.pairs_needed.
void BinStage::scan(Queue& q, ViewArrays& a, cl_uint n) {
    const cl_uint blocks = cl_uint(items(n, CLS_SCAN_BLOCK));
    a.block_sums.reserve(q.context, std::max<cl_uint>(blocks, 1));
    a.pairs_needed.reserve(q.context, 1);
    scan_blocks_(q, blocks, n, a.tile_counts, a.block_sums);
    scan_block_sums_.launch(q, 1, 1, blocks, a.block_sums, a.pairs_needed);
    scan_apply_(q, blocks, n, a.tile_counts, a.block_sums, a.tile_start);
}

void BinStage::run(Queue& q, const ClsView& view, ViewArrays& a, const Capacities& room) {
    const size_t tiles = size_t(view.tiles_x) * view.tiles_y;
    const size_t pieces = size_t(view.num_triangles) + room.extra_pieces;
    // Chunks enough to keep every compute unit busy, of at least kMinChunkPieces
    // pieces, with at most kMaxChunkCells counters in all.
    const size_t chunks =
        std::clamp<size_t>(std::min({max_chunks_, kMaxChunkCells / tiles, pieces / kMinChunkPieces}), 1, max_chunks_);
    a.chunk_counts.reserve(q.context, chunks * tiles);
    count_.launch(q, chunks, 1, view, room.extra_pieces, a.stats, a.piece_tiles, cl_uint(chunks), a.chunk_counts);
    offsets_(q, tiles, cl_uint(tiles), cl_uint(chunks), a.chunk_counts, a.tile_counts);
    scan(q, a, cl_uint(tiles));
    scatter_.launch(q, chunks, 1, view, room.extra_pieces, a.stats, a.piece_tiles, a.piece_zmin, cl_uint(chunks),
                    a.tile_start, a.chunk_counts, room.pairs, a.tile_pieces);
}

}  // namespace clshade
