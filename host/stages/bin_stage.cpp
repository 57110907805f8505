// bin_stage.cpp: stage 3, kernels/bin.cl. Count the pieces per tile (CLS_BIN_RUN
// pieces per work-item), scan the counts into segment starts, scatter the piece
// indices into the segments. The scan's total is the number of (tile, piece) pairs
// the view needed: past the capacity, pieces are dropped and the view drawn again.
#include "stages/stages.hpp"

namespace clshade {

BinStage::BinStage(const ProgramInfo& p)
    : count_(*p.program, p.device, "bin", "bin_count", {"f", "extra_capacity", "stats", "tiles", "tile_counts"}),
      scan_blocks_(*p.program, p.device, "bin", "scan_blocks", {"n", "in", "block_sums"}),
      scan_block_sums_(*p.program, p.device, "bin", "scan_block_sums", {"num_blocks", "block_sums", "total"}),
      scan_apply_(*p.program, p.device, "bin", "scan_apply", {"n", "in", "block_sums", "out"}),
      scatter_(*p.program, p.device, "bin", "bin_scatter",
               {"f", "extra_capacity", "stats", "tiles", "tile_start", "tile_fill", "pair_capacity", "tile_tris"}) {}

// Exclusive scan of n uints from `in` into `out`, in blocks; the total lands in total_.
void BinStage::scan(Queue& q, const DeviceArray<cl_uint>& in, DeviceArray<cl_uint>& out, cl_uint n) {
    const cl_uint blocks = cl_uint(items(n, CLS_SCAN_BLOCK));
    block_sums_.reserve(q.context, std::max<cl_uint>(blocks, 1));
    total_.reserve(q.context, 1);
    scan_blocks_(q, blocks, n, in, block_sums_);
    scan_block_sums_.launch(q, 1, 1, blocks, block_sums_, total_);
    scan_apply_(q, blocks, n, in, block_sums_, out);
}

void BinStage::run(Queue& q, const ClsView& view, ViewArrays& a, const Capacities& room) {
    const size_t tiles = size_t(view.tiles_x) * view.tiles_y;
    const size_t work = items(size_t(view.num_triangles) + room.extra_pieces, CLS_BIN_RUN);
    fill_zero(q, a.tile_counts, tiles);
    count_(q, work, view, room.extra_pieces, a.stats, a.piece_tiles, a.tile_counts);
    scan(q, a.tile_counts, a.tile_start, cl_uint(tiles));
    fill_zero(q, a.tile_fill, tiles);
    scatter_(q, work, view, room.extra_pieces, a.stats, a.piece_tiles, a.tile_start, a.tile_fill, room.pairs,
             a.tile_pieces);
}

}  // namespace clshade
