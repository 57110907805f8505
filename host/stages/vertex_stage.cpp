// vertex_stage.cpp: stage 1, kernels/vertex.cl. CLS_LANES vertices per work-item.
#include "stages/stages.hpp"

namespace clshade {

VertexStage::VertexStage(const ProgramInfo& p)
    : lanes_(size_t(p.lanes)),
      transform_(*p.program, p.device, "vertex", "vertex_transform",
                 {"f", "vin", "vattr", "objects", "materials", "lights", "vout", "secondary"}) {}

void VertexStage::run(Queue& q, const ClsView& view, const SceneArrays& scene, ViewArrays& a) {
    transform_(q, items(view.num_vertices, lanes_), view, scene.vertices, scene.vertex_attrs, scene.objects,
               scene.materials, scene.lights, a.vertices, a.secondary);
}

}  // namespace clshade
