// setup_stage.cpp: stage 2, kernels/setup.cl. setup_triangles takes CLS_LANES
// triangles per work-item and writes each one's outcome byte; setup_stats adds the
// bytes of CLS_SCAN_BLOCK triangles per work-item into the counters (no per-triangle
// atomics) and clears their visible flags for the raster. The pieces' room: one slot
// per triangle plus the extra region.
#include "stages/stages.hpp"

namespace clshade {

SetupStage::SetupStage(const ProgramInfo& p)
    : lanes_(size_t(p.lanes)),
      triangles_(
          *p.program, p.device, "setup", "setup_triangles",
          {"view", "tris", "clip_pos", "extra_capacity", "pieces", "piece_tiles", "piece_zmin", "outcome", "stats"},
          p.geometry_local()),
      stats_(*p.program, p.device, "setup", "setup_stats", {"view", "outcome", "stats", "visible"}) {}

void SetupStage::run(Queue& q, const ClsView& view, const SceneArrays& scene, ViewArrays& a, const Capacities& room) {
    fill_zero(q, a.stats, 1);
    triangles_(q, items(view.num_triangles, lanes_), view, scene.triangles, a.clip_pos, room.extra_pieces, a.pieces,
               a.piece_tiles, a.piece_zmin, a.outcome, a.stats);
    stats_(q, items(view.num_triangles, CLS_SCAN_BLOCK), view, a.outcome, a.stats, a.visible);
}

}  // namespace clshade
