// view_arrays.hpp (internal): the device buffers the stages hand each other. SceneArrays
// arrive with the scene; ViewArrays are written and read within one view (its objects
// and lights too), reserved in one place, reserve(), from the view's sizes and the two
// capacities that grow when a view needs more. A renderer with two views in flight
// has two sets of ViewArrays (render/view_drawer.hpp).
#pragma once

#include "cl/kernel.hpp"
#include "clshade/renderer.hpp"

namespace clshade {

struct SceneArrays {
    DeviceArray<ClsVertexIn> vertices;
    DeviceArray<ClsVertexAttr> vertex_attrs;  // beside vertices: colour, UV
    DeviceArray<ClsTriangleIn> triangles;
    DeviceArray<ClsMaterial> materials;
    DeviceArray<ClsTexture> textures;  // the materials' textures (ClsMaterial.texture)
    DeviceArray<cl_uint> texels;       // their mip chains, in words (ClsTexture.offset, format)
};

// The room of the two buffers whose need is known only after the view is drawn: the
// pieces clipped triangles add beyond their first (setup), and the (tile, piece)
// pairs (bin). A view that needed more is drawn again once they have grown.
struct Capacities {
    static constexpr uint32_t kInitialExtraPieces = 1024;
    // The first pair guess: a few tiles per triangle, and one pair per tile.
    static constexpr uint32_t kPairsPerTriangle = 4, kMinPairs = 1024;

    uint32_t extra_pieces = kInitialExtraPieces;
    uint32_t pairs = 0;  // 0: guess from the next view's triangles and tiles

    void guess_pairs(const ClsView& view);
    // Did a view enqueued with `used` fit, needing this much? If not, grow to its need
    // with headroom (x 1.25), so that it fits when drawn again.
    bool fit(const Capacities& used, uint32_t extra_pieces_needed, uint32_t pairs_needed);
};

// The device memory a view's arrays take: in all, and the largest one buffer.
struct DeviceMemory {
    uint64_t total = 0, largest = 0;
    std::string largest_name;
};

// What a view needs beyond its size and outputs.
struct ViewNeeds {
    bool textured_gouraud =
        false;              // an object is drawn gouraud with a texture (`secondary`: front and back per vertex)
    bool gathered = false;  // device geometry (set_device_geometry): the vertices copied (`gathered`)
    bool gouraud = false;   // an object is drawn gouraud (`vertex_colours`: per vertex and side)
};

struct ViewArrays {
    // The view's inputs, written before its first kernel (each reserves its own room).
    DeviceArray<ClsObject> objects;          // its matrices
    DeviceArray<ClsLight> lights;            // in its eye space
    DeviceArray<cls_float4> clip_pos;        // vertex -> setup, raster (alpha test), shade: clip-space positions
    DeviceArray<ClsVertexOut> vertices;      // vertex -> shade: eye-space position and normal
    DeviceArray<cls_float4> vertex_colours;  // vertex -> shade_triangles: gouraud vertices' lit colours (types.h)
    DeviceArray<ClsVertexIn> gathered;  // the scene's vertices with the caller's device geometry (set_device_geometry)
    DeviceArray<cls_float4> secondary;  // vertex -> shade_triangles: textured gouraud vertices' specular part
    DeviceArray<ClsSetupTri> pieces;    // setup -> bin, raster, shade: slot t, then the extra region
    DeviceArray<cl_uint2> piece_tiles;  // setup -> bin: each piece's tile range (common.h, cls_pack_tiles)
    DeviceArray<cl_float> piece_zmin;   // setup -> bin: each piece's zmin (of slots with a piece)
    DeviceArray<cl_uchar> outcome;      // setup_triangles -> setup_stats: one byte per triangle
    DeviceArray<ClsStats> stats;        // setup's counters -> bin (the piece count), read back
    DeviceArray<cl_uint> tile_counts;   // bin: pieces per tile
    DeviceArray<cl_uint> tile_start;    // bin: each tile's segment of tile_pieces
    DeviceArray<cl_uint2> tile_pieces;  // bin -> raster: (piece index, its zmin's bits), tile by tile
    // Bin's scratch (BinStage reserves it): chunks x tiles counts, then each chunk's
    // cursor in each tile; the scan's block sums; its total, the pairs the view needed.
    DeviceArray<cl_uint> chunk_counts, block_sums, pairs_needed;
    DeviceArray<cl_uint> tile_stats;    // raster: fragments and covered pixels per tile
    DeviceArray<cl_uchar> visible;      // raster -> shade_triangles: owns a pixel (a byte per triangle)
    DeviceArray<cls_float4> tri_shade;  // shade_triangles -> shade_pixels: view.shade_stride per triangle
    // The outputs (CLSHADE_OUTPUTS), each with room where asked for (else the smallest
    // buffer, DeviceArray::kMinBytes).
    // Two serve the stages too: raster writes the visible triangle per pixel into
    // `triangle` (always) and, where asked for, the window depth into `depth`; at one
    // sample, `triangle` is the per-sample output (`sample_triangle` stays empty).
#define CLSHADE_OUTPUT_ARRAY(name, on, frame_t, host_t, device_t, ...) DeviceArray<device_t> name;
    CLSHADE_OUTPUTS(CLSHADE_OUTPUT_ARRAY)
#undef CLSHADE_OUTPUT_ARRAY
    // Set for one view, where its 8-bit colour goes instead of colour8: the frame's own
    // memory (a CL_MEM_USE_HOST_PTR buffer; render/read_back.hpp, direct_colour8).
    cl::Buffer colour8_host;
    const cl::Buffer& colour8_target() const { return colour8_host() ? colour8_host : colour8.buffer(); }

    void reserve(const cl::Context& context, const ClsView& view, const Capacities& room, const Outputs& want,
                 const ViewNeeds& needs);
    // What reserve() holds room for (decided before anything is allocated).
    static DeviceMemory need(const ClsView& view, const Capacities& room, const Outputs& want, const ViewNeeds& needs);

  private:
    // f(name, array, count) for every array, with the count of elements it needs.
    template <typename F>
    void each(const ClsView& view, const Capacities& room, const Outputs& want, const ViewNeeds& needs, F&& f);
};

}  // namespace clshade
