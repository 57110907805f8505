// reference.hpp (internal): the plain C++ reference renderer, stage by stage, with the
// same stage names as the kernels. It shares the data layouts and the coverage rule
// (kernels/shared/) with them, and nothing else: lighting and interpolation are
// written here again, plainly with GLM, so that comparing the two catches mistakes.
#pragma once

#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "clshade/renderer.hpp"
#include "scene_buffers.hpp"
#include "shared/coverage.h"

namespace clshade {

struct RefVertex {
    ClsClipVert clip;
    glm::vec3 eye_pos, eye_normal;
    glm::vec4 colour;  // the vertex colour
    glm::vec4 colour_front, colour_back;
};

struct RefTriangle {
    int category = CLS_SETUP_OUTSIDE;
    bool back = false, split = false;
    glm::vec4 flat_colour{0.0f};
};

struct RefSetup {
    std::vector<RefTriangle> triangles;  // per original triangle
    std::vector<ClsSetupTri> pieces;     // in scene order
};

struct RefVisibility {
    std::vector<float> depth;     // window depth, 1 where uncovered
    std::vector<uint32_t> tri;    // CLS_NO_TRIANGLE where uncovered
    uint64_t fragments = 0;
};

// OpenGL 2.1's lighting equation at eye-space point p with unit normal n, clamped.
glm::vec4 light_ref(const glm::vec3& p, const glm::vec3& n, const ClsMaterial& m, const std::vector<ClsLight>& lights,
                    const ClsView& f);
// The material object `o` lights with where the vertex colour (interpolated, or the
// mean for flat shading) is `colour`: glColorMaterial(GL_AMBIENT_AND_DIFFUSE) replaces
// its ambient and diffuse when the object has colour_material.
ClsMaterial material_ref(const ClsObject& o, const SceneBuffers& b, const glm::vec4& colour);

std::vector<RefVertex> vertex_ref(const PreparedView& fs, const SceneBuffers& b);
RefSetup setup_ref(const PreparedView& fs, const SceneBuffers& b, const std::vector<RefVertex>& v);
RefVisibility raster_ref(const ClsView& f, const std::vector<ClsSetupTri>& pieces);
Image shade_ref(const PreparedView& fs, const SceneBuffers& b, const std::vector<RefVertex>& v, const RefSetup& s,
                const RefVisibility& vis);
// The optional extras (object, eye distance, normals, barycentrics) that `want` asks for.
void extras_ref(const PreparedView& fs, const SceneBuffers& b, const std::vector<RefVertex>& v, const RefSetup& s,
                const RefVisibility& vis, const Outputs& want, Frame& out);

}  // namespace clshade
