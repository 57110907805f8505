// raster_stage.cpp: stage 4, kernels/raster.cl. One work-group per tile, each
// work-item a block of CLS_RASTER_ROWS rows x CLS_LANES pixels; with a full tile row of
// lanes (CPU devices), one work-item rasterizes the whole tile.
#include "stages/stages.hpp"

namespace clshade {

RasterStage::RasterStage(const ProgramInfo& p)
    : local_(CLS_TILE_PIXELS / size_t(p.lanes * p.raster_rows)),
      tiles_(
          *p.program, p.device, "raster", "raster_tiles",
          {"view", "pieces", "pair_capacity", "tile_pieces", "tile_start", "tile_counts", "tris", "clip_pos", "vattr",
           "objects", "materials", "textures", "texels", "write_depth", "depth", "triangle", "tile_stats", "visible"}),
      samples_(
          *p.program, p.device, "raster", "raster_samples",
          {"view",          "pieces",      "pair_capacity", "tile_pieces", "tile_start", "tile_counts",    "tris",
           "clip_pos",      "vattr",       "objects",       "materials",   "textures",   "texels",         "lights",
           "tri_shade",     "write_float", "colour",        "write_8bit",  "colour8",    "write_coverage", "coverage",
           "write_samples", "sample_tri",  "write_depth",   "depth",       "triangle",   "tile_stats"}) {
    if (local_ > tiles_.max_local_size()) {
        throw DeviceError("raster_tiles needs work-groups of " + std::to_string(local_) + " but the device allows " +
                          std::to_string(tiles_.max_local_size()) + "; use more lanes");
    }
}

void RasterStage::run(Queue& q, const ClsView& view, const SceneArrays& scene, ViewArrays& a, const Capacities& room,
                      const Outputs& want) {
    const size_t tiles = size_t(view.tiles_x) * view.tiles_y;
    tiles_.launch(q, tiles * local_, local_, view, a.pieces, room.pairs, a.tile_pieces, a.tile_start, a.tile_counts,
                  scene.triangles, a.clip_pos, scene.vertex_attrs, a.objects, scene.materials, scene.textures,
                  scene.texels, cl_uint(want.depth), a.depth, a.triangle, a.tile_stats, a.visible);
}

void RasterStage::run_samples(Queue& q, const ClsView& view, const SceneArrays& scene, ViewArrays& a,
                              const Capacities& room, const Outputs& want) {
    const size_t tiles = size_t(view.tiles_x) * view.tiles_y;
    samples_.launch(q, tiles * local_, local_, view, a.pieces, room.pairs, a.tile_pieces, a.tile_start, a.tile_counts,
                    scene.triangles, a.clip_pos, scene.vertex_attrs, a.objects, scene.materials, scene.textures,
                    scene.texels, a.lights, a.tri_shade, cl_uint(want.colour), a.colour, cl_uint(want.colour8),
                    Global<cl_uchar4>(a.colour8_target()), cl_uint(want.coverage), a.coverage,
                    cl_uint(want.sample_triangle), a.sample_triangle, cl_uint(want.depth), a.depth, a.triangle,
                    a.tile_stats);
}

}  // namespace clshade
