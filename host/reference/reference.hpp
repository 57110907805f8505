// reference.hpp (internal): the plain C++ reference renderer, stage by stage, with the
// same stage names as the kernels. It shares the data layouts and the coverage rule
// (kernels/shared/) with them, and nothing else: lighting and interpolation are
// written here again, plainly with GLM, so that comparing the two catches mistakes.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "clshade/renderer.hpp"
#include "scene_buffers.hpp"
#include "shared/coverage.h"

namespace clshade {

// The lighting equation's result: the clamped sum, and for textured materials
// (GL_SEPARATE_SPECULAR_COLOR) its primary part (emission, ambient and diffuse terms,
// clamped; alpha the material's) and its secondary part (the specular terms, clamped).
struct RefLit {
    glm::vec4 colour{0.0f}, primary{0.0f};
    glm::vec3 secondary{0.0f};
};

struct RefVertex {
    ClsClipVert clip;
    glm::vec3 eye_pos, eye_normal;
    glm::vec4 colour;    // the vertex colour
    glm::vec2 uv;        // texture coordinates
    RefLit front, back;  // gouraud: lit with the normal, and (two_side) with its negation
};

struct RefTriangle {
    int category = CLS_SETUP_OUTSIDE;
    bool back = false, split = false;
    RefLit flat;  // flat: lit at the centroid
};

struct RefSetup {
    std::vector<RefTriangle> triangles;  // per original triangle
    std::vector<ClsSetupTri> pieces;     // in scene order
};

struct RefVisibility {
    std::vector<float> depth;   // window depth, 1 where uncovered
    std::vector<uint32_t> tri;  // CLS_NO_TRIANGLE where uncovered
    uint64_t fragments = 0;
};

// OpenGL 2.1's lighting equation at eye-space point p with unit normal n, clamped.
glm::vec4 light_ref(const glm::vec3& p, const glm::vec3& n, const ClsMaterial& m, const std::vector<ClsLight>& lights,
                    const ClsView& view);
// The same, with its primary and secondary parts (colour is light_ref's, bit for bit).
RefLit light_split_ref(const glm::vec3& p, const glm::vec3& n, const ClsMaterial& m,
                       const std::vector<ClsLight>& lights, const ClsView& view);

// A PBR material's inputs at a point, its textures already applied: base colour
// (linear RGBA), metallic, roughness, occlusion (1: none) and the emissive colour.
struct PbrInputs {
    glm::dvec4 base{1.0};
    double metallic = 1.0, roughness = 1.0, occlusion = 1.0;
    glm::dvec3 emissive{0.0};
};
// glTF 2.0's metallic-roughness BRDF under the view's lights at eye-space point p with
// unit normal n (pbr_ref.cpp), clamped; alpha the base colour's.
glm::vec4 pbr_ref(const glm::dvec3& p, const glm::dvec3& n, const PbrInputs& in, const std::vector<ClsLight>& lights,
                  const ClsView& view);

// Texturing (texture_ref.cpp). The level of detail lambda = log2(rho) of OpenGL 2.1
// section 3.8.8 at pixel centre (sx, sy) for triangle (a, b, c) (eye space) with texture
// coordinates uv[3] over a width x height texture: rho is the larger length of the
// screen-space derivatives (d/dx, d/dy) of the perspective-correct (u, v) in texels.
double lod_ref(const glm::dmat4& clip_from_eye, const ClsView& view, double sx, double sy, const glm::dvec3 (&eye)[3],
               const glm::dvec2 (&uv)[3], double width, double height);
// The texel value at (s, t) with level of detail lambda: GL_LINEAR at level 0 for
// lambda <= 0, else GL_LINEAR_MIPMAP_LINEAR; the texture's wrap modes; an sRGB
// texture's RGB decoded per texel before filtering.
glm::vec4 sample_ref(const SceneBuffers& b, const ClsTexture& t, glm::dvec2 st, double lambda);
// The material object `o` lights with where the vertex colour (interpolated, or the
// mean for flat shading) is `colour`: glColorMaterial(GL_AMBIENT_AND_DIFFUSE) replaces
// its ambient and diffuse when the object has colour_material.
ClsMaterial material_ref(const ClsObject& o, const SceneBuffers& b, const glm::vec4& colour);

std::vector<RefVertex> vertex_ref(const PreparedView& prepared, const SceneBuffers& b);
RefSetup setup_ref(const PreparedView& prepared, const SceneBuffers& b, const std::vector<RefVertex>& v);
// `discard(tri, x, y)`, if given, is the alpha test: the fragment of triangle `tri` at
// pixel (x, y) is dropped before the depth test. (dx, dy): where in the pixel to sample,
// in fixed-point units from its centre (cls_sample_dx, cls_sample_dy).
RefVisibility raster_ref(const ClsView& view, const std::vector<ClsSetupTri>& pieces,
                         const std::function<bool(uint32_t, int, int)>& discard = nullptr, int32_t dx = 0,
                         int32_t dy = 0);
// The colour of triangle `id`'s fragment at pixel (x, y): lit, textured (GL_MODULATE,
// separate specular) where its material has a texture; a PBR material's by pbr_ref.
glm::vec4 fragment_ref(const PreparedView& prepared, const SceneBuffers& b, const std::vector<RefVertex>& v,
                       const RefSetup& s, uint32_t id, int x, int y);
// Does the alpha test drop that fragment (its material's alpha_cutoff >= 0 and the
// fragment's alpha below it)?
bool alpha_discard_ref(const PreparedView& prepared, const SceneBuffers& b, const std::vector<RefVertex>& v,
                       const RefSetup& s, uint32_t id, int x, int y);
Image shade_ref(const PreparedView& prepared, const SceneBuffers& b, const std::vector<RefVertex>& v, const RefSetup& s,
                const RefVisibility& vis);
// Several samples per pixel: the colour as the mean of the samples' colours (each
// owning triangle's fragment at the pixel centre; the background where none), with
// samples[s] each sample's visibility.
Image resolve_ref(const PreparedView& prepared, const SceneBuffers& b, const std::vector<RefVertex>& v,
                  const RefSetup& s, const std::vector<RefVisibility>& samples);
// The optional extras (object, eye distance, normals, barycentrics) that `want` asks for.
void extras_ref(const PreparedView& prepared, const SceneBuffers& b, const std::vector<RefVertex>& v, const RefSetup& s,
                const RefVisibility& vis, const Outputs& want, Frame& out);

}  // namespace clshade
