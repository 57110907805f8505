// scene_buffers.hpp (internal): a Scene turned into the buffers the kernels and the reference
// read. SceneBuffers is uploaded once per scene; PreparedView is made per camera (the
// per-object matrices, the lights in eye space and the ClsView parameters).
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "clshade/renderer.hpp"
#include "clshade/scene.hpp"
#include "shared/types.h"

namespace clshade {

// An entry of the texture table: an image, and whether its RGB is read as sRGB-encoded
// (a PBR material's base colour and emissive textures; ClsTexture.srgb). An image used
// both ways has an entry (and a mip chain) for each.
struct TextureEntry {
    const Texture* texture = nullptr;
    bool srgb = false;
    bool operator==(const TextureEntry& o) const { return texture == o.texture && srgb == o.srgb; }
};

struct SceneBuffers {
    std::vector<ClsVertexIn> vertices;
    std::vector<ClsVertexAttr> vertex_attrs;  // per vertex, beside `vertices`
    std::vector<uint32_t> first_vertex;       // per scene object: its first entry of `vertices`
    std::vector<ClsTriangleIn> triangles;     // scene order: object order, then mesh order
    std::vector<ClsMaterial> materials;       // one per entry of the object table
    std::vector<uint32_t> scene_object;       // per entry of the object table: its scene object
    std::vector<uint32_t> colour_material;    // per entry: 1 if its vertex colours replace ambient and diffuse
    std::vector<ClsTexture> textures;         // the materials' textures (ClsMaterial.texture), each once
    std::vector<uint32_t> texels;             // their mip chains, in words (ClsTexture.offset, format)
};

struct PreparedView {
    ClsView params{};
    std::vector<ClsObject> objects;
    std::vector<ClsLight> lights;
    glm::dmat4 clip_from_eye{1.0};   // the projection, for the reference's own math
    glm::dmat3 world_from_eye{1.0};  // the view's rotation, inverted (world-space normals)
    bool gouraud = false;            // some object is drawn gouraud
    bool textured_gouraud = false;   // some object is drawn gouraud with a texture
};

// Is the 8-bit colour of the scene's images sRGB-encoded (ImageSettings::colour_space;
// Auto: some material of the object table is PBR)?
bool srgb_output(const Scene& scene, const std::vector<ClsMaterial>& materials);

// What rendering before upload() throws (an InputError), on every renderer.
constexpr const char* kNothingUploaded = "render: no scene uploaded; call upload(scene) first";

SceneBuffers flatten_scene(const Scene& scene);
// The object table's materials: per scene object its own material, or (file_materials)
// one per part of its mesh; scene_object, if given, receives each entry's scene object,
// and textures the texture table (ClsMaterial's texture indices point into it; -1 also
// for a texture on a mesh without texture coordinates).
std::vector<ClsMaterial> flatten_materials(const Scene& scene, std::vector<uint32_t>* scene_object = nullptr,
                                           std::vector<TextureEntry>* textures = nullptr);
// Does material m read a texture (any of its model's)? Is it PBR?
bool material_textured(const ClsMaterial& m);
inline bool material_pbr(const ClsMaterial& m) { return m.model == CLS_MODEL_PBR; }
// The texture table's mip chains into b.textures and b.texels (replacing theirs).
void flatten_textures(const std::vector<TextureEntry>& table, SceneBuffers& b);
// The device memory a scene's texels may take: the caller's (RenderOptions::
// texture_memory), or the device's largest buffer.
struct TextureBudget {
    uint64_t bytes = 0;
    bool callers = false;
    std::string describe() const;  // "texture_memory's 1 bytes", "the device's 256 MiB"
};
// Fit b's textures into the budget: while they do not fit, the texture with the
// largest image (the first of equals) loses its level 0, its level 1 (the box-filtered
// half) becoming its image. Returns one warning per texture downscaled, naming its
// source in `table`; if even 1 x 1 images do not fit, throws InputError for the
// caller's budget, DeviceError for the device's.
std::vector<std::string> fit_textures(SceneBuffers& b, const std::vector<TextureEntry>& table,
                                      const TextureBudget& budget);
// The same mesh objects in the same order, drawn by the same parts (then only
// materials, lights, transforms and the camera can differ, and the geometry on the
// device can stay).
bool same_meshes(const Scene& a, const Scene& b);
PreparedView prepare_view(const Scene& scene, const Camera& camera, const SceneBuffers& buffers);
// prepare_view for a batch view, with its own object transforms if it has them.
PreparedView prepare_view(const Scene& scene, const SceneBuffers& buffers, const View& view);

}  // namespace clshade
