// vertex_stage.cpp: stage 1, kernels/vertex.cl. CLS_LANES vertices per work-item.
#include "stages/stages.hpp"

namespace clshade {

VertexStage::VertexStage(const ProgramInfo& p)
    : lanes_(size_t(p.lanes)),
      gather_(*p.program, p.device, "vertex", "vertex_gather",
              {"first", "count", "positions", "normals", "with_normals", "vertices"}),
      transform_(
          *p.program, p.device, "vertex", "vertex_transform",
          {"view", "vin", "vattr", "objects", "materials", "lights", "clip_pos", "vout", "vertex_colours", "secondary"},
          p.geometry_local()) {}

void VertexStage::gather(Queue& q, const ClsView& view, const std::vector<DeviceGeometryRange>& geometry,
                         const SceneArrays& scene, ViewArrays& a) {
    q.queue.enqueueCopyBuffer(scene.vertices.buffer(), a.gathered.buffer(), 0, 0,
                              size_t(view.num_vertices) * sizeof(ClsVertexIn));
    for (const DeviceGeometryRange& g : geometry) {
        const cl::Buffer& normals = g.normals ? *g.normals : g.positions;
        gather_(q, g.count, g.first, g.count, Global<const cls_float4>(g.positions), Global<const cls_float4>(normals),
                g.normals ? 1u : 0u, a.gathered);
    }
}

void VertexStage::run(Queue& q, const ClsView& view, const SceneArrays& scene, ViewArrays& a, bool gathered) {
    transform_(q, items(view.num_vertices, lanes_), view, gathered ? a.gathered : scene.vertices, scene.vertex_attrs,
               a.objects, scene.materials, a.lights, a.clip_pos, a.vertices, a.vertex_colours, a.secondary);
}

}  // namespace clshade
