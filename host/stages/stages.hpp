// stages.hpp (internal): the host side of each pipeline stage, in launch order. Each
// class holds its stage's kernels (argument lists checked against the kernel source,
// cl/kernel.hpp) and its launch; the buffers the stages hand each other, and a view's
// scratch (a renderer may have two views in flight), are in view_arrays.hpp. Stage, kernel file and reference
// share a stem: vertex_stage.cpp ~ kernels/vertex.cl ~ reference/vertex_ref.cpp.
#pragma once

#include <optional>

#include <glm/glm.hpp>

#include "stages/view_arrays.hpp"

namespace clshade {

// The built program and what it was built for.
struct ProgramInfo {
    std::shared_ptr<const cl::Program> program;  // shared by the renderers on its context
    cl::Device device;
    bool cpu_target = false;  // CLS_TARGET_CPU (kernels/target.h)
    int lanes = 1;            // CLS_LANES: items (vertices, triangles, pixels) per work-item
    int raster_rows = 1;      // CLS_RASTER_ROWS: tile rows per raster work-item

    // Work-groups of the per-vertex and per-triangle kernels. For the CPU target 16:
    // PoCL's pthread device hands a thread min(64, half of those left) work-groups at a
    // time, so with few, large groups one thread can take half of a kernel whose work
    // is bunched (the visible triangles of shade_triangles) while the other idles.
    size_t geometry_local() const { return cpu_target ? 16 : kDefaultLocalSize; }
};

// The vertices of one scene object that come from the caller's buffers
// (set_device_geometry): positions, and normals if given, float4 per vertex.
struct DeviceGeometryRange {
    size_t object;
    cl_uint first, count;  // its vertices in the scene's vertex array
    cl::Buffer positions;
    std::optional<cl::Buffer> normals;
};

// 1. Vertices to clip and eye space; Gouraud colours lit per vertex.
class VertexStage {
  public:
    explicit VertexStage(const ProgramInfo& p);
    // From the scene's vertices, or (gathered) from a.gathered.
    void run(Queue& q, const ClsView& view, const SceneArrays& scene, ViewArrays& a, bool gathered);
    // The scene's vertices with the caller's device geometry in them, into a.gathered.
    void gather(Queue& q, const ClsView& view, const std::vector<DeviceGeometryRange>& geometry,
                const SceneArrays& scene, ViewArrays& a);

  private:
    size_t lanes_;
    Kernel<cl_uint, cl_uint, Global<const cls_float4>, Global<const cls_float4>, cl_uint, Global<ClsVertexIn>> gather_;
    Kernel<ClsView, Global<const ClsVertexIn>, Global<const ClsVertexAttr>, Global<const ClsObject>,
           Global<const ClsMaterial>, Global<const ClsLight>, Global<cls_float4>, Global<ClsVertexOut>,
           Global<cls_float4>, Global<cls_float4>>
        transform_;
};

// 2. Triangles culled, clipped, projected and snapped into pieces (slot t, clipped
//    triangles' further pieces in the extra region), and the counters.
class SetupStage {
  public:
    explicit SetupStage(const ProgramInfo& p);
    void run(Queue& q, const ClsView& view, const SceneArrays& scene, ViewArrays& a, const Capacities& room);

  private:
    size_t lanes_;
    Kernel<ClsView, Global<const ClsTriangleIn>, Global<const cls_float4>, cl_uint, Global<ClsSetupTri>,
           Global<cl_uint2>, Global<cl_float>, Global<cl_uchar>, Global<ClsStats>>
        triangles_;
    Kernel<ClsView, Global<const cl_uchar>, Global<ClsStats>, Global<cl_uchar>> stats_;
};

// 3. Pieces sorted into per-tile lists, in piece order: count per chunk of pieces and
//    tile, exclusive scan, scatter. Pieces past the pair capacity are dropped;
//    a.pairs_needed says how many there were.
class BinStage {
  public:
    explicit BinStage(const ProgramInfo& p);
    void run(Queue& q, const ClsView& view, ViewArrays& a, const Capacities& room);

  private:
    void scan(Queue& q, ViewArrays& a, cl_uint n);

    // Work-items of bin_count and bin_scatter, one chunk of pieces each: this many per
    // compute unit at most (the CPU target: kChunksPerVectorUnit, which bins the
    // engine and the 8-light scene 15-20% faster than 16: each chunk's run in a tile's
    // list is longer, and bin_scatter writes it with fewer cache misses), and kMaxChunks
    // in all; a chunk has kMinChunkPieces pieces at least, and the (chunk, tile)
    // counters are at most kMaxChunkCells (8 MB).
    static constexpr size_t kChunksPerComputeUnit = 16, kChunksPerVectorUnit = 2, kMaxChunks = 1024,
                            kMinChunkPieces = 256, kMaxChunkCells = size_t(1) << 21;
    size_t max_chunks_;
    Kernel<ClsView, cl_uint, Global<const ClsStats>, Global<const cl_uint2>, cl_uint, Global<cl_uint>> count_;
    Kernel<cl_uint, cl_uint, Global<cl_uint>, Global<cl_uint>> offsets_;
    Kernel<cl_uint, Global<const cl_uint>, Global<cl_uint>> scan_blocks_;
    Kernel<cl_uint, Global<cl_uint>, Global<cl_uint>> scan_block_sums_;
    Kernel<cl_uint, Global<const cl_uint>, Global<const cl_uint>, Global<cl_uint>> scan_apply_;
    Kernel<ClsView, cl_uint, Global<const ClsStats>, Global<const cl_uint2>, Global<const cl_float>, cl_uint,
           Global<const cl_uint>, Global<cl_uint>, cl_uint, Global<cl_uint2>>
        scatter_;
};

// 4. One work-group per tile: coverage, the alpha test, depth test, the visible
//    triangle per pixel (and its depth, where the outputs ask for it).
class RasterStage {
  public:
    explicit RasterStage(const ProgramInfo& p);
    void run(Queue& q, const ClsView& view, const SceneArrays& scene, ViewArrays& a, const Capacities& room,
             const Outputs& want);
    // Several samples per pixel (in place of run, after ShadeStage::triangles): the
    // centres as run has them, the samples, and the resolve into the colour outputs,
    // coverage and sample_triangle.
    void run_samples(Queue& q, const ClsView& view, const SceneArrays& scene, ViewArrays& a, const Capacities& room,
                     const Outputs& want);

  private:
    size_t local_;  // work-items per tile
    Kernel<ClsView, Global<const ClsSetupTri>, cl_uint, Global<const cl_uint2>, Global<const cl_uint>,
           Global<const cl_uint>, Global<const ClsTriangleIn>, Global<const cls_float4>, Global<const ClsVertexAttr>,
           Global<const ClsObject>, Global<const ClsMaterial>, Global<const ClsTexture>, Global<const cl_uint>, cl_uint,
           Global<cl_float>, Global<cl_uint>, Global<cl_uint>, Global<cl_uchar>>
        tiles_;
    Kernel<ClsView, Global<const ClsSetupTri>, cl_uint, Global<const cl_uint2>, Global<const cl_uint>,
           Global<const cl_uint>, Global<const ClsTriangleIn>, Global<const cls_float4>, Global<const ClsVertexAttr>,
           Global<const ClsObject>, Global<const ClsMaterial>, Global<const ClsTexture>, Global<const cl_uint>,
           Global<const ClsLight>, Global<const cls_float4>, cl_uint, Global<cls_float4>, cl_uint, Global<cl_uchar4>,
           cl_uint, Global<cl_float>, cl_uint, Global<cl_uint>, cl_uint, Global<cl_float>, Global<cl_uint>,
           Global<cl_uint>>
        samples_;
};

// 5. The visible triangles' shading records (every drawn one's with several samples
//    per pixel, before RasterStage::run_samples), then colour per pixel (one sample per
//    pixel), then the extra outputs asked for.
class ShadeStage {
  public:
    explicit ShadeStage(const ProgramInfo& p);
    void triangles(Queue& q, const ClsView& view, const SceneArrays& scene, ViewArrays& a);
    void pixels(Queue& q, const ClsView& view, const SceneArrays& scene, ViewArrays& a, const Outputs& want);
    void extras(Queue& q, const ClsView& view, const SceneArrays& scene, ViewArrays& a, const Outputs& want,
                const glm::dmat3& world_from_eye);

  private:
    size_t lanes_;
    Kernel<ClsView, Global<const ClsTriangleIn>, Global<const cls_float4>, Global<const ClsVertexOut>,
           Global<const cls_float4>, Global<const ClsVertexAttr>, Global<const cls_float4>, Global<const ClsObject>,
           Global<const ClsMaterial>, Global<const ClsLight>, Global<const ClsSetupTri>, Global<const cl_uchar>,
           cl_uint, Global<const cl_uchar>, Global<cls_float4>>
        triangles_;
    Kernel<ClsView, Global<const cl_uint>, Global<const ClsMaterial>, Global<const ClsLight>, Global<const cls_float4>,
           Global<const ClsTexture>, Global<const cl_uint>, cl_uint, Global<cls_float4>, cl_uint, Global<cl_uchar4>>
        pixels_;
    Kernel<ClsView, Global<const cl_uint>, Global<const ClsTriangleIn>, Global<const cls_float4>,
           Global<const ClsVertexOut>, Global<const ClsObject>, cl_uint, cls_float4, cls_float4, cls_float4,
           Global<cl_uint>, Global<cl_float>, Global<cls_float4>, Global<cls_float4>, Global<cls_float4>,
           Global<cls_float4>, Global<cl_float>>
        extras_;
};

// ceil(n / per_item) work-items.
inline size_t items(size_t n, size_t per_item) { return (n + per_item - 1) / per_item; }

}  // namespace clshade
