// scene.hpp: a scene in OpenGL's fixed-function vocabulary (camera, lights, materials,
// objects with transforms), loaded from the JSON scene format (docs/scene-format.md)
// or built in code. Every field starts at the scene format's default.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace clshade {

enum class Shading { Flat, Gouraud, Phong };
enum class Cull { None, Back, Front };

// The largest image side (the kernels' CLS_MAX_IMAGE_SIZE).
constexpr int kMaxImageSize = 16384;

// How the 8-bit colour output encodes the linear colour (docs/scene-format.md,
// "Colour space"): Auto is sRGB when some material is PBR, else Linear (the value as
// computed, as OpenGL 2.1 writes it). Float outputs are always linear.
enum class ColourSpace { Auto, Linear, Srgb };

struct ImageSettings {
    int width = 640, height = 480;     // 1..kMaxImageSize
    glm::vec4 background{0, 0, 0, 1};  // colour of uncovered pixels (linear)
    int samples = 1;                   // per pixel: 1, 2, 4, 8 or 16 (docs/scene-format.md, "samples")
    ColourSpace colour_space = ColourSpace::Auto;
};

// gluLookAt(eye, target, up) then gluPerspective(fovy, width / height, near, far).
struct Camera {
    glm::vec3 eye{0, 0, 5}, target{0, 0, 0}, up{0, 1, 0};
    float fovy = 45.0f;  // degrees, (0, 180)
    float near = 0.1f;   // > 0
    float far = 100.0f;  // > near
};

struct LightModel {
    glm::vec4 ambient{0.2f, 0.2f, 0.2f, 1.0f};  // global ambient
    bool local_viewer = false;
    bool two_side = false;
};

// World: the light is placed in the scene (and turns with it in a camera orbit). Eye:
// fixed to the viewer, as glLight with an identity modelview (+Z towards the viewer).
enum class LightSpace { World, Eye };

// The fields of a light and of a material that the scene format, the Python module and
// validation all take, each once: X(name, kind, default, what). kind: Colour (RGBA; RGB
// is given alpha 1), Vec3, Vec4 (glm vectors) or Float. docs/scene-format.md has every
// field's meaning and range.
#define CLSHADE_FIELD_TYPE_Colour glm::vec4
#define CLSHADE_FIELD_TYPE_Vec3 glm::vec3
#define CLSHADE_FIELD_TYPE_Vec4 glm::vec4
#define CLSHADE_FIELD_TYPE_Float float
#define CLSHADE_FIELD(name, kind, init, what) CLSHADE_FIELD_TYPE_##kind name = init;
// clang-format off
#define CLSHADE_LIGHT_FIELDS(X)                                                                             \
    X(position,       Vec4,   glm::vec4(1, 1, 1, 0), "(x, y, z, w); w = 0: directional (towards the light).") \
    X(ambient,        Colour, glm::vec4(0, 0, 0, 1), "RGBA.")                                               \
    X(diffuse,        Colour, glm::vec4(1, 1, 1, 1), "RGBA.")                                               \
    X(specular,       Colour, glm::vec4(1, 1, 1, 1), "RGBA.")                                               \
    X(attenuation,    Vec3,   glm::vec3(1, 0, 0),    "Constant, linear, quadratic; >= 0, not all 0.")       \
    X(spot_direction, Vec3,   glm::vec3(0, 0, -1),   "The spot's axis, in the light's space.")             \
    X(spot_cutoff,    Float,  180.0f,                "Degrees, [0, 90] or 180 (no spot).")                  \
    X(spot_exponent,  Float,  0.0f,                  "[0, 128].")
#define CLSHADE_MATERIAL_FIELDS(X)                                                              \
    X(emission,  Colour, glm::vec4(0, 0, 0, 1),          "RGBA.")                               \
    X(ambient,   Colour, glm::vec4(0.2f, 0.2f, 0.2f, 1), "RGBA.")                               \
    X(diffuse,   Colour, glm::vec4(0.8f, 0.8f, 0.8f, 1), "RGBA; its alpha is the output alpha.") \
    X(specular,  Colour, glm::vec4(0, 0, 0, 1),          "RGBA.")                               \
    X(shininess, Float,  0.0f,                           "[0, 128].")
#define CLSHADE_PBR_FIELDS(X)                                                                \
    X(base_colour,        Colour, glm::vec4(1, 1, 1, 1), "RGBA, linear; its alpha is the output alpha.") \
    X(metallic,           Float,  1.0f,                  "[0, 1].")                                 \
    X(roughness,          Float,  1.0f,                  "[0, 1]; alpha = roughness^2.")            \
    X(occlusion_strength, Float,  1.0f,                  "[0, 1].")
// clang-format on

// An OpenGL light, in world or eye space (position and spot_direction are in `space`).
struct Light {
    LightSpace space = LightSpace::World;
    CLSHADE_LIGHT_FIELDS(CLSHADE_FIELD)
};

// Texture wrap modes (OpenGL 2.1 section 3.8.7): GL_REPEAT, GL_CLAMP_TO_EDGE,
// GL_MIRRORED_REPEAT.
enum class Wrap { Repeat, ClampToEdge, MirroredRepeat };

// The largest texture side, and the most texels a texture may have (64 MiB as 8-bit
// RGBA, 256 MiB as float).
constexpr int kMaxTextureSize = 16384;
constexpr uint64_t kMaxTextureTexels = uint64_t(1) << 24;
// The most texels the textures of one model file may have together (512 MiB as 8-bit
// RGBA, 2 GiB as float).
constexpr uint64_t kMaxModelTextureTexels = uint64_t(1) << 27;
// The largest coordinates a scene may have. Float squares lengths, and a length beyond
// about 1.8e19 overflows when squared; so a vertex (in world space, after its object's
// transform) lies within +-kMaxCoordinate and the camera's eye and target and a point
// light within +-kMaxViewCoordinate, and every eye-space length stays under
// sqrt(3) (1e18 + 8e18) = 1.56e19. A finite vertex or a point farther out is an error.
constexpr double kMaxCoordinate = 1e18;
constexpr double kMaxViewCoordinate = 8e18;
// The largest texel value (a channel's magnitude): the largest half float, the most a
// half-float EXR holds. Texture files are read with NaN channels as 0 and larger ones
// clamped to it (with a warning); a scene built in code must keep to it.
constexpr float kMaxTexelValue = 65504.0f;

// An RGBA image as stored in its file (no sRGB decoding, as OpenGL 2.1's fixed
// function), row-major, row 0 the image's bottom row (t = 0, OpenGL's glTexImage2D
// order); greyscale is spread to RGB, a missing alpha is 1. Its texels are held at the
// precision they need, in exactly one of two arrays: `rgba8` for an 8-bit image (a
// channel b reads as b / 255, as OpenGL's GL_RGBA8), 4 bytes a texel on the host and the
// device; `texels` (float) otherwise, 16 bytes a texel.
struct Texture {
    int width = 0, height = 0;       // 1..kMaxTextureSize, at most kMaxTextureTexels texels
    std::vector<glm::vec4> texels;   // width * height, or empty when `rgba8` holds them
    std::vector<glm::u8vec4> rgba8;  // width * height, or empty when `texels` holds them
    Wrap wrap_s = Wrap::Repeat, wrap_t = Wrap::Repeat;
    std::string source;  // file name (or "<model>: embedded texture N"), for messages

    bool is_8bit() const { return !rgba8.empty(); }
    size_t count() const { return is_8bit() ? rgba8.size() : texels.size(); }
    // Texel i (row-major from the bottom row) as float RGBA.
    glm::vec4 texel(size_t i) const { return is_8bit() ? glm::vec4(rgba8[i]) * (1.0f / 255.0f) : texels[i]; }
};

// glTF's KHR_texture_transform of a texture, in glTF's UV space (origin at the image's
// top left, v down): uv' = translate(offset) * rotate(rotation) * scale(scale) * uv.
struct TextureTransform {
    glm::vec2 offset{0.0f, 0.0f}, scale{1.0f, 1.0f};
    float rotation = 0.0f;  // radians, counter-clockwise in UV space
    bool operator==(const TextureTransform& o) const {
        return offset == o.offset && scale == o.scale && rotation == o.rotation;
    }
};

// A material's shading model: OpenGL 2.1's fixed-function Blinn-Phong (the default), or
// glTF 2.0's metallic-roughness BRDF (docs/scene-format.md, "PBR materials").
enum class MaterialModel { BlinnPhong, Pbr };
// Which sides of a file's material are meant to be seen: both (glTF's doubleSided,
// assimp's two-sided flag), the front only (a glTF material without doubleSided), or
// the file does not say. A model file's default scene follows it (model_scene).
enum class Sides { Unspecified, Both, Front };

// A material, front and back: OpenGL's glMaterial, or (model Pbr) glTF's
// metallic-roughness material. Textures are used only on meshes with texture
// coordinates.
struct Material {
    MaterialModel model = MaterialModel::BlinnPhong;
    // Blinn-Phong: every field; PBR: emission (the emissive colour, linear) only.
    CLSHADE_MATERIAL_FIELDS(CLSHADE_FIELD)
    // PBR: the base colour factor (linear RGBA; its alpha is the output alpha), the
    // metallic and roughness factors ([0, 1]) and the occlusion texture's strength.
    CLSHADE_PBR_FIELDS(CLSHADE_FIELD)
    // Blinn-Phong: the diffuse texture, GL_MODULATE with GL_SEPARATE_SPECULAR_COLOR, its
    // texels as stored (docs/scene-format.md, "Textures"). PBR: the base colour texture,
    // sRGB-encoded.
    std::shared_ptr<const Texture> texture;
    // PBR only: metallic in B and roughness in G (linear), the emissive colour (sRGB),
    // ambient occlusion in R (linear).
    std::shared_ptr<const Texture> metallic_roughness_texture, emissive_texture, occlusion_texture;
    // PBR only: each texture's transform, in the order base colour, metallic-roughness,
    // emissive, occlusion (identity: none).
    TextureTransform transforms[4];
    // Alpha test: fragments whose alpha is below it are discarded before the depth test
    // (glTF's MASK); negative: no alpha test.
    float alpha_cutoff = -1.0f;
    Sides sides = Sides::Unspecified;  // the file's (read by model_scene, not by rendering)
};

// A run of a mesh's vertices (and so of the triangles that use them) with a material
// of its own: a sub-mesh of a model file and the file's material for it.
struct MeshPart {
    uint32_t first_vertex = 0, vertex_count = 0;
    Material material;
    // The file gives this part's vertices colours (Mesh::colours): with the file's
    // material they replace its ambient and diffuse colour, as OpenGL's
    // glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE).
    bool vertex_colours = false;
};

// A triangle mesh in object space. Triangles wind counter-clockwise for the front.
struct Mesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;  // one per position (unit length)
    // RGBA per position, or empty; used only by the parts marked vertex_colours (the
    // others' entries are white).
    std::vector<glm::vec4> colours;
    // Texture coordinates (s, t) per position (UV set 0; t = 0 at the image's bottom
    // row), or empty; (0, 0) for the vertices of parts without them.
    std::vector<glm::vec2> uvs;
    std::vector<glm::uvec3> triangles;
    // Model files: the sub-meshes, in vertex order, covering every vertex; a triangle
    // uses the vertices of one part. Empty: one part, no material of the file's.
    std::vector<MeshPart> parts;
    std::string source;  // file name or primitive description, for messages
    // Non-fatal findings of the import (a texture that cannot be read, ...), each naming
    // the file; the scene loaders add them to Scene::warnings.
    std::vector<std::string> warnings;
};

struct Object {
    std::shared_ptr<const Mesh> mesh;
    glm::mat4 world_from_object{1.0f};  // T * R * S, or the scene's "matrix"
    Material material;                  // the object's material, unless file_materials
    // Each part of the mesh keeps the file's material for it ("material": "file"); a
    // mesh without parts still takes `material`.
    bool file_materials = false;
    std::optional<Shading> shading;  // overrides Scene::shading for this object
};

struct Scene {
    ImageSettings image;
    Camera camera;
    Shading shading = Shading::Phong;
    Cull cull = Cull::None;
    LightModel light_model;
    std::vector<Light> lights;
    std::vector<Object> objects;
    std::vector<std::string> warnings;  // non-fatal findings while loading (bad triangles)
};

// Load a scene file (.json; mesh paths are relative to the file), or a model file (any
// other extension): model_scene(path). Throws InputError naming the file and the JSON
// path of anything wrong.
// `asset_root`, if given, is every model's (MeshOptions::asset_root), over the scene
// file's "asset_root".
Scene load_scene(const std::string& path, const std::string& asset_root = "");
// Is `path` a scene file (.json, any case) rather than a model file?
bool is_scene_file(const std::string& path);
// Parse scene JSON text; `name` is used in messages, `base_dir` resolves mesh paths.
Scene parse_scene(const std::string& text, const std::string& name, const std::string& base_dir,
                  const std::string& asset_root = "");
// Check every value against the scene format's ranges (throws InputError). Renderers
// call it before uploading, so scenes built in code are held to the same rules.
void validate_scene(const Scene& scene);
// The camera part of validate_scene; messages start with `path` (such as "camera").
void validate_camera(const Camera& camera, const std::string& path);
// The scene file's transform: T * R * S, rotate = (degrees, axis x, y, z) about the
// object's origin. Throws InputError for a zero axis with a non-zero angle.
glm::mat4 make_transform(const glm::vec3& translate, const glm::vec4& rotate = {0, 0, 1, 0},
                         const glm::vec3& scale = glm::vec3(1.0f));
// The light and material parts of validate_scene, messages likewise under `path`.
void validate_light(const Light& light, const std::string& path);
void validate_material(const Material& material, const std::string& path);

// Which way is up in a mesh file; the importer turns that axis to +Y.
enum class UpAxis { PosX, NegX, PosY, NegY, PosZ, NegZ };
// Where a mesh's normals come from. Auto: the file's where it has them (never STL's
// facet normals, which are recomputed from the winding), else Smooth. Smooth: generated,
// area-weighted, split where faces meet at more than the crease angle. Flat: one normal
// per face (Smooth with a crease angle of 0). File: the file's, Smooth where it has none.
enum class Normals { Auto, File, Smooth, Flat };

struct MeshOptions {
    std::optional<UpAxis> up;  // empty: the file's own, else its format's convention (docs/scene-format.md)
    Normals normals = Normals::Auto;
    float crease_angle = 60.0f;  // degrees, [0, 180], for generated normals
    // The folder the model may read its files (buffers, material libraries, textures)
    // from, which must hold the model: "" for the model's own folder.
    std::string asset_root;
};

// The largest mesh file load_mesh reads.
constexpr uint64_t kMaxMeshFileBytes = uint64_t(4) << 30;
// Mesh import through assimp (OBJ, PLY, STL, glTF/GLB, ...): triangulated, node
// transforms flattened, points and lines dropped; each sub-mesh a MeshPart with the
// file's material in OpenGL's terms, its vertex colours (colour set 0), texture
// coordinates (UV set 0) and base colour texture (one that cannot be read is a warning
// in Mesh::warnings). Normals follow MeshOptions::normals (the file's, else smooth with
// the crease angle). The importer runs in a child process with bounded time
// (CLSHADE_IMPORT_TIMEOUT seconds, default 30 s + 1 s per MiB) and address space
// (CLSHADE_IMPORT_MEMORY_MB beyond the caller's, default the physical memory), so a file
// that crashes or hangs it is an InputError like any other bad file; the textures are
// decoded in children of their own with the same limits (docs/scene-format.md,
// "Textures"). Files the model refers to are read only from inside its own folder tree
// (after symlinks). A node transform that mirrors (negative determinant) reverses its
// triangles' winding, so that front faces stay front faces. Throws InputError.
Mesh load_mesh(const std::string& path, const MeshOptions& options = {});
// The most triangles a built-in primitive may have. A triangle takes about 300 bytes on
// its way through the pipeline (mesh, buffers, setup and shading records), so 2^25 of
// them take about 10 GiB; a whole scene is further bounded by the 32-bit triangle ids.
constexpr uint64_t kMaxPrimitiveTriangles = uint64_t(1) << 25;
// Built-in primitives, tessellated as docs/scene-format.md describes. Throws InputError
// for factors below their minimum or more than kMaxPrimitiveTriangles triangles.
Mesh make_sphere(float radius, int segments, int rings);
Mesh make_torus(float major_radius, float minor_radius, int segments, int rings);
Mesh make_plane(float size_x, float size_z, int divisions_x, int divisions_z);
Mesh make_cube(float size);
// Replace a mesh's normals with area-weighted smooth vertex normals.
void compute_smooth_normals(Mesh& mesh);
// Replace a mesh's normals with area-weighted smooth normals that do not cross creases:
// at each position (vertices at the same place count as one), a corner takes the sum
// of the face normals around it that lie within crease_degrees of its own face's.
// Vertices are split where their corners' normals differ (and unused ones dropped).
void compute_crease_normals(Mesh& mesh, float crease_degrees);

// Names: "+x", "-x", "+y", "-y", "+z", "-z"; "auto", "file", "smooth", "flat".
UpAxis parse_up_axis(const std::string& s);   // throws InputError
Normals parse_normals(const std::string& s);  // throws InputError

// An axis-aligned box (empty, min > max, until a point is added) and the bounding
// sphere about its centre.
struct Bounds {
    glm::vec3 min{1e30f}, max{-1e30f};
    float radius = 0.0f;  // the largest distance of a point from centre()
    bool empty() const { return min.x > max.x; }
    glm::vec3 centre() const { return 0.5f * (min + max); }
};
// The world-space box of every finite vertex that a triangle uses (object transforms
// applied), and the sphere about its centre through the farthest of them.
Bounds scene_bounds(const Scene& scene);

// A camera framed on a scene's bounding sphere (scene_bounds: centre c, radius r): it
// looks at c from
// `azimuth` degrees (about +Y, from +Z towards +X) and `elevation` degrees (above the
// XZ plane), far enough that the sphere fits the narrower of the vertical and the
// horizontal field of view with a 5% margin; near and far hug the sphere
// (distance -+ 1.05 r). `eye` or `target`, if given, replace the computed ones.
struct Framing {
    float azimuth = 35.0f, elevation = 25.0f;  // degrees; elevation in (-90, 90)
    float fovy = 45.0f;                        // degrees, (0, 180)
    std::optional<glm::vec3> eye, target;
};
Camera frame_camera(const Scene& scene, const Framing& framing = {});

// The default scene for a model file: the model (with `options`) as one object with the
// file's materials, framed by frame_camera with the default Framing, lit by the default
// rig (default_lights) and OpenGL's global ambient (0.2); 640 x 480, phong shading.
Scene model_scene(const std::string& path, const MeshOptions& options = {});
// Three eye-space directional lights: a key light (upper left, in front), a fill light
// (right) and a rim light (from behind), docs/scene-format.md lists their values.
std::vector<Light> default_lights();

// Shading modes by name: "flat", "gouraud", "phong".
Shading parse_shading(const std::string& s);  // throws InputError
const char* to_string(Shading s);

}  // namespace clshade
