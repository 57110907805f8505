// scene_internal.hpp: helpers shared by the scene loaders, not part of the public API.
#pragma once

#include <cctype>
#include <filesystem>
#include <sstream>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "clshade/errors.hpp"
#include "clshade/scene.hpp"

namespace clshade {

// The largest scene or jobs file clshade reads (JSON; meshes are files of their own).
constexpr size_t kMaxJsonFileBytes = size_t(64) << 20;

// The whole of a regular file of at most `limit` bytes; anything else (a folder, a
// device, a FIFO, a larger file) is an InputError naming the file and `what` it is.
std::string read_text_file(const std::string& path, const std::string& what, size_t limit = kMaxJsonFileBytes);

// A value in double quotes for a message, cut after 64 characters (with its length) so
// that a huge value cannot make a huge message.
std::string quote(const std::string& value);
// A path in double quotes for a message: whole up to 160 characters, else cut in the
// middle (with its length), keeping its first 48 and its last 96 characters (its file
// name, where that is shorter).
std::string quote_path(const std::string& path);

// f(), an InputError from it given the prefix `prefix` (a file name, a JSON path) and ": ".
template <typename F>
auto with_prefix(const std::string& prefix, F f) -> decltype(f()) {
    try {
        return f();
    } catch (const InputError& e) {
        throw InputError(prefix + ": " + e.what());
    }
}

// The value that `names` (name and value pairs) gives the name `s`; any other name is an
// InputError: "<s> is not <what>; allowed: <the names>".
template <typename T, size_t N>
T value_named(const std::string& s, const std::pair<const char*, T> (&names)[N], const std::string& what) {
    std::string allowed;
    for (const auto& [name, value] : names) {
        if (s == name) return value;
        allowed += std::string(allowed.empty() ? "" : ", ") + name;
    }
    throw InputError(quote(s) + " is not " + what + "; allowed: " + allowed);
}

// JSON text -> document; a syntax error is an InputError naming `name` and, from
// nlohmann's message, the line and column.
nlohmann::json parse_json(const std::string& text, const std::string& name);

// A path's extension in lower case, with its dot (".ply"; "" for none).
// A number as a message shows it (the shortest of %g's forms).
inline std::string num(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

inline std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = char(std::tolower((unsigned char)c));
    return ext;
}

// TextureRef::embedded for an embedded image over the texture limits (not sent), and for
// a texture the material names without any image (glTF's empty data: URI).
constexpr int32_t kEmbeddedTooLarge = -2;
constexpr int32_t kEmbeddedEmpty = -3;

// The textures a material may have, in this order (Material's texture fields; PBR
// materials use every slot, Blinn-Phong ones the base colour's alone).
enum TextureSlot : int { kSlotBaseColour, kSlotMetallicRoughness, kSlotEmissive, kSlotOcclusion, kTextureSlots };
// What messages call a slot's texture: "texture", "metallic-roughness texture", ...
const char* slot_name(int slot);
// The texture of `slot` of material m.
std::shared_ptr<const Texture>& slot_texture(Material& m, int slot);

// A texture of a part's material as the file names it: the child finds it, the parent
// reads it (texture.cpp).
struct TextureRef {
    std::string path;       // as the file spells it; "" for none
    int32_t embedded = -1;  // an image in ImportedMesh::embedded, -1 a file, kEmbeddedTooLarge, kEmbeddedEmpty
    Wrap wrap_s = Wrap::Repeat, wrap_t = Wrap::Repeat;
    int32_t tex_coord = 0;  // the texture coordinate set the file says it reads (only set 0 is read)
};
// A part's textures, slot by slot, and what their messages need.
struct PartTextures {
    TextureRef slot[kTextureSlots];
    bool blend = false;    // glTF's alpha mode BLEND (rendered opaque)
    bool has_uvs = false;  // the part has texture coordinates
    std::string material;  // the material's name, for messages
};
// An image embedded in the model file (GLB, FBX): a compressed file (height 0, `hint`
// its format) or width x height raw BGRA8 texels, top row first.
struct EmbeddedImage {
    uint32_t width = 0, height = 0;
    std::string hint, bytes;
};
struct ImportedMesh {
    Mesh mesh;
    std::vector<PartTextures> textures;  // per part
    std::vector<EmbeddedImage> embedded;
};

// What assimp 5.2 does not read of a glTF 2.0 material (gltf_extensions.cpp): its
// KHR_materials_emissive_strength (1 where the file gives none).
struct GltfMaterialExtensions {
    float emissive_strength = 1.0f;
    // Per texture slot (TextureSlot order): its KHR_texture_transform and the texture
    // coordinate set it reads (textureInfo's texCoord, or the transform's).
    TextureTransform transforms[kTextureSlots];
    int tex_coord[kTextureSlots] = {0, 0, 0, 0};
};
// Per material of the glTF file `path` (in the file's order, which is assimp's), or
// none for another format or a file that cannot be read.
std::vector<GltfMaterialExtensions> gltf_material_extensions(const std::string& path);

// The import proper, in the mesh importer's child process (assimp_import.cpp): the file
// -> a flattened Mesh, its files confined to folder `root` (canonical; `folder` names
// it in messages: "the model's folder ...", "the asset root ..."). load_mesh runs it
// isolated.
ImportedMesh import_mesh(const std::string& path, const std::filesystem::path& root, const std::string& folder,
                         const MeshOptions& options);

// The folder rule for files a model refers to: does `file` (relative to the working
// directory, or absolute) resolve, symlinks followed, inside folder `root` (canonical)?
// `resolved` receives the resolved path (or `file` if it cannot be resolved).
bool confined(const std::filesystem::path& file, const std::filesystem::path& root, std::string& resolved);

// The textures of an imported mesh read into its parts' materials (texture.cpp); what
// cannot be read, or that lies outside the folder `root` (canonical; `folder` names it),
// is not read and is a warning in mesh.warnings. `model` is the model file.
void attach_textures(ImportedMesh& imported, const std::string& model, const std::filesystem::path& root,
                     const std::string& folder);

// mesh_warning (prefixed with `path`) and Mesh::warnings (which name the file), appended to `out`.
void add_mesh_warnings(const Mesh& mesh, const std::string& path, std::vector<std::string>& out);

// The camera keys of a scene file's "camera" object (eye, target, up, fovy, near, far)
// read from `j` over `camera`; errors name `file` and the JSON path `path`. Ranges are
// checked by validate_camera.
void parse_camera_json(const nlohmann::json& j, const std::string& file, const std::string& path, Camera& camera);

// An InputError at `path` if a finite vertex of the object lies beyond +-kMaxCoordinate
// in world space (its transform applied in double).
void check_world_coordinates(const Object& object, const std::string& path);

// A mesh's triangles by kind (triangles with an index out of range are in none).
struct MeshCensus {
    size_t drawable = 0, nonfinite = 0, zero_area = 0;
};
MeshCensus mesh_census(const Mesh& mesh);

// "" for a clean mesh, else a sentence counting triangles with NaN/Inf vertices and
// triangles of zero area (they are culled at render time, not fatal).
std::string mesh_warning(const Mesh& mesh);

}  // namespace clshade
