// view_arrays.cpp: what each buffer between the stages holds room for.
#include "stages/view_arrays.hpp"

#include "render/output_table.hpp"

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

template <typename F>
void ViewArrays::each(const ClsView& view, const Capacities& room, const Outputs& want, const ViewNeeds& needs, F&& f) {
    const size_t pixels = size_t(view.width) * view.height, tiles = size_t(view.tiles_x) * view.tiles_y;
    const size_t triangles = view.num_triangles;
    f("clip_pos", clip_pos, view.num_vertices);
    f("vertices", vertices, view.num_vertices);
    f("gathered", gathered, needs.gathered ? view.num_vertices : 0);
    f("vertex_colours", vertex_colours, needs.gouraud ? size_t(view.num_vertices) * (view.two_side ? 2 : 1) : 0);
    f("secondary", secondary, needs.textured_gouraud ? size_t(view.num_vertices) * 2 : 0);
    f("pieces", pieces, triangles + room.extra_pieces);
    f("piece_tiles", piece_tiles, triangles + room.extra_pieces);
    f("piece_zmin", piece_zmin, triangles + room.extra_pieces);
    f("outcome", outcome, triangles);
    f("stats", stats, 1);
    f("tile_counts", tile_counts, tiles);
    f("tile_start", tile_start, tiles);
    f("tile_pieces", tile_pieces, room.pairs);
    f("tile_stats", tile_stats, tiles * 2);
    f("visible", visible, triangles);
    f("tri_shade", tri_shade, triangles * view.shade_stride);
    auto outputs = [&](const char* name, auto& array, bool wanted, bool per_sample) {
        if (static_cast<const void*>(&array) == &triangle) wanted = true;  // the raster's
        if (per_sample && view.samples == 1) wanted = false;               // `triangle` serves
        f(name, array, wanted ? output_count(pixels, view.samples, per_sample) : 0);
    };
#define CLSHADE_OUTPUT_ROOM(name, on, frame_t, host_t, device_t, channels, per_sample) \
    outputs(#name, name, want.name, per_sample);
    CLSHADE_OUTPUTS(CLSHADE_OUTPUT_ROOM)
#undef CLSHADE_OUTPUT_ROOM
}

void ViewArrays::reserve(const cl::Context& c, const ClsView& view, const Capacities& room, const Outputs& want,
                         const ViewNeeds& needs) {
    each(view, room, want, needs, [&](const char*, auto& array, size_t count) { array.reserve(c, count); });
}

DeviceMemory ViewArrays::need(const ClsView& view, const Capacities& room, const Outputs& want,
                              const ViewNeeds& needs) {
    DeviceMemory m;
    ViewArrays none;  // (nothing allocated)
    none.each(view, room, want, needs, [&](const char* name, auto& array, size_t count) {
        const uint64_t bytes = std::decay_t<decltype(array)>::bytes_for(count);
        m.total += bytes;
        if (bytes > m.largest) m.largest = bytes, m.largest_name = name;
    });
    return m;
}

}  // namespace clshade
