// view_arrays.cpp: what each buffer between the stages holds room for.
#include "stages/view_arrays.hpp"

#include <algorithm>

namespace clshade {

void Capacities::guess_pairs(const ClsView& view) {
    if (pairs != 0) return;
    const size_t tiles = size_t(view.tiles_x) * view.tiles_y;
    pairs = uint32_t(std::max<size_t>(size_t(kPairsPerTriangle) * view.num_triangles + tiles, kMinPairs));
}

bool Capacities::fit(const Capacities& used, uint32_t extra_pieces_needed, uint32_t pairs_needed) {
    auto with_headroom = [](uint32_t n) { return n + n / 4; };
    bool ok = true;
    if (extra_pieces_needed > used.extra_pieces) {
        extra_pieces = std::max(extra_pieces, with_headroom(extra_pieces_needed));
        ok = false;
    }
    if (pairs_needed > used.pairs) {
        pairs = std::max(pairs, with_headroom(pairs_needed));
        ok = false;
    }
    return ok;
}

void ViewArrays::reserve(const cl::Context& c, const ClsView& view, const Capacities& room, const Outputs& want,
                         bool textured_gouraud) {
    const size_t pixels = size_t(view.width) * view.height, tiles = size_t(view.tiles_x) * view.tiles_y;
    const size_t triangles = view.num_triangles;
    vertices.reserve(c, view.num_vertices);
    secondary.reserve(c, textured_gouraud ? size_t(view.num_vertices) * 2 : 0);
    pieces.reserve(c, triangles + room.extra_pieces);
    outcome.reserve(c, triangles);
    stats.reserve(c, 1);
    tile_counts.reserve(c, tiles);
    tile_start.reserve(c, tiles);
    tile_fill.reserve(c, tiles);
    tile_pieces.reserve(c, room.pairs);
    depth.reserve(c, pixels);
    triangle.reserve(c, pixels);
    tile_stats.reserve(c, tiles * 2);
    visible.reserve(c, triangles);
    tri_shade.reserve(c, triangles);
    colour.reserve(c, want.colour ? pixels : 0);
    colour8.reserve(c, want.colour8 ? pixels : 0);
    object.reserve(c, want.object ? pixels : 0);
    eye_distance.reserve(c, want.eye_distance ? pixels : 0);
    normal_eye.reserve(c, want.normal_eye ? pixels : 0);
    normal_world.reserve(c, want.normal_world ? pixels : 0);
    barycentric.reserve(c, want.barycentric ? pixels : 0);
    coverage.reserve(c, want.coverage ? pixels : 0);
    sample_triangle.reserve(c, want.sample_triangle && view.samples > 1 ? pixels * view.samples : 0);
}

}  // namespace clshade
