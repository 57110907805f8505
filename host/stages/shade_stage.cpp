// shade_stage.cpp: stage 5, kernels/shade.cl. shade_triangles: CLS_LANES triangles per
// work-item; shade_pixels (one sample per pixel): CLS_LANES pixels per work-item, float
// and/or 8-bit colour; shade_extras (only when an extra output is asked for): one pixel
// per work-item.
#include "stages/stages.hpp"

namespace clshade {

ShadeStage::ShadeStage(const ProgramInfo& p)
    : lanes_(size_t(p.lanes)),
      triangles_(*p.program, p.device, "shade", "shade_triangles",
                 {"view", "tris", "clip_pos", "verts", "vertex_colours", "vattr", "secondary", "objects", "materials",
                  "lights", "pieces", "visible", "every_drawn", "outcome", "tri_shade"},
                 p.geometry_local()),
      pixels_(*p.program, p.device, "shade", "shade_pixels",
              {"view", "triangle", "materials", "lights", "tri_shade", "textures", "texels", "write_float", "colour",
               "write_8bit", "colour8"}),
      extras_(*p.program, p.device, "shade", "shade_extras",
              {"view", "triangle", "tris", "clip_pos", "verts", "objects", "wanted", "world_x", "world_y", "world_z",
               "object", "eye_distance", "normal_eye", "normal_world", "bary", "position_eye", "coverage"}) {}

void ShadeStage::triangles(Queue& q, const ClsView& view, const SceneArrays& scene, ViewArrays& a) {
    // With several samples, a triangle may own samples and no pixel centre: every drawn
    // triangle gets its record.
    triangles_(q, items(view.num_triangles, lanes_), view, scene.triangles, a.clip_pos, a.vertices, a.vertex_colours,
               scene.vertex_attrs, a.secondary, a.objects, scene.materials, a.lights, a.pieces, a.visible,
               cl_uint(view.samples > 1), a.outcome, a.tri_shade);
}

void ShadeStage::pixels(Queue& q, const ClsView& view, const SceneArrays& scene, ViewArrays& a, const Outputs& want) {
    pixels_(q, items(size_t(view.width) * view.height, lanes_), view, a.triangle, scene.materials, a.lights,
            a.tri_shade, scene.textures, scene.texels, cl_uint(want.colour), a.colour, cl_uint(want.colour8),
            Global<cl_uchar4>(a.colour8_target()));
}

void ShadeStage::extras(Queue& q, const ClsView& view, const SceneArrays& scene, ViewArrays& a, const Outputs& want,
                        const glm::dmat3& world_from_eye) {
    const cl_uint extras =
        (want.object ? CLS_EXTRA_OBJECT : 0u) | (want.eye_distance ? CLS_EXTRA_DISTANCE : 0u) |
        (want.normal_eye ? CLS_EXTRA_NORMAL_EYE : 0u) | (want.normal_world ? CLS_EXTRA_NORMAL_WORLD : 0u) |
        (want.barycentric ? CLS_EXTRA_BARYCENTRIC : 0u) | (want.position_eye ? CLS_EXTRA_POSITION_EYE : 0u) |
        (want.coverage && view.samples == 1 ? CLS_EXTRA_COVERAGE : 0u);
    if (!extras) return;
    // The columns of the view's inverse rotation: eye-space normals to world space.
    cls_float4 world[3];
    for (int c = 0; c < 3; ++c) {
        const glm::dvec3& col = world_from_eye[c];
        world[c] = cls_make_float4(float(col.x), float(col.y), float(col.z), 0.0f);
    }
    extras_(q, size_t(view.width) * view.height, view, a.triangle, scene.triangles, a.clip_pos, a.vertices, a.objects,
            extras, world[0], world[1], world[2], a.object, a.eye_distance, a.normal_eye, a.normal_world, a.barycentric,
            a.position_eye, a.coverage);
}

}  // namespace clshade
