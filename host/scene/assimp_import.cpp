// assimp_import.cpp: the import proper, which runs in the mesh importer's child process
// (mesh_import.cpp): assimp reads the file and its node hierarchy is flattened with each
// node's accumulated transform (normals by its inverse transpose; mirroring nodes reverse
// their winding), turned so that the file's up axis is +Y; polygons are triangulated,
// points and lines dropped; each of the file's meshes becomes a MeshPart with the file's
// material in OpenGL's terms; normals come from the file or are generated with a crease
// angle (MeshOptions); UV set 0 and each material's base colour texture reference (the
// image itself is read by the parent, texture.cpp). Files the model refers to (glTF buffers, OBJ material libraries)
// are opened only inside the model's own folder tree, after symlinks (ConfinedIOSystem).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include <assimp/DefaultIOSystem.h>
#include <assimp/GltfMaterial.h>
#include <assimp/material.h>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "clshade/errors.hpp"
#include "clshade/scene.hpp"
#include "scene/scene_internal.hpp"

namespace clshade {
namespace fs = std::filesystem;
namespace {

glm::mat4 to_glm(const aiMatrix4x4& m) {
    // assimp is row-major (a1..a4 is the first row); glm is column-major.
    return glm::mat4(m.a1, m.b1, m.c1, m.d1, m.a2, m.b2, m.c2, m.d2, m.a3, m.b3, m.c3, m.d3, m.a4, m.b4, m.c4, m.d4);
}

// The rotation that turns `up` to +Y (a right-handed turn of 90 or 180 degrees).
glm::mat4 up_to_y(UpAxis up) {
    switch (up) {
        case UpAxis::PosX:
            return glm::mat4(0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1);  // (x,y,z) -> (-y, x, z)
        case UpAxis::NegX:
            return glm::mat4(0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1);  // (x,y,z) -> (y, -x, z)
        case UpAxis::NegY:
            return glm::mat4(1, 0, 0, 0, 0, -1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1);  // (x,y,z) -> (x, -y, -z)
        case UpAxis::PosZ:
            return glm::mat4(1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1);  // (x,y,z) -> (x, z, -y)
        case UpAxis::NegZ:
            return glm::mat4(1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1);  // (x,y,z) -> (x, -z, y)
        default:
            return glm::mat4(1.0f);
    }
}

// The file's own up axis: what the importer reports (FBX's UpAxis; assimp's Collada
// reader turns Z_UP files itself), else its format's convention: +Z for Blender,
// Source's SMD, trueSpace's COB, 3D GameStudio's HMP terrains and Quick3D's Q3D (the
// tools those formats come from are Z-up), else +Y.
UpAxis file_up_axis(const aiScene* scene, const std::string& path) {
    int axis = -1, sign = 1;
    if (scene->mMetaData && scene->mMetaData->Get("UpAxis", axis)) {
        scene->mMetaData->Get("UpAxisSign", sign);
        const UpAxis pos[3] = {UpAxis::PosX, UpAxis::PosY, UpAxis::PosZ},
                     neg[3] = {UpAxis::NegX, UpAxis::NegY, UpAxis::NegZ};
        if (axis >= 0 && axis < 3) return sign < 0 ? neg[axis] : pos[axis];
    }
    const std::string ext = lower_extension(path);
    for (const char* z_up : {".blend", ".smd", ".cob", ".hmp", ".q3o", ".q3s"})
        if (ext == z_up) return UpAxis::PosZ;
    return UpAxis::PosY;
}

// The file's material in OpenGL's terms (docs/scene-format.md, "Materials from the
// file"); OpenGL's default material where the file has none.
Material file_material(const aiScene* scene, unsigned index, bool ply,
                       const std::vector<GltfMaterialExtensions>& gltf) {
    Material m;
    if (index >= scene->mNumMaterials) return m;
    const aiMaterial* a = scene->mMaterials[index];
    // A file without materials: assimp's stand-in is called DefaultMaterial (STL, OBJ
    // without MTL), or is the unnamed white one its PLY reader makes.
    aiString name;
    const bool named = a->Get(AI_MATKEY_NAME, name) == AI_SUCCESS && name.length > 0;
    if ((named && std::string(name.C_Str()) == AI_DEFAULT_MATERIAL_NAME) || (ply && !named)) return m;
    auto rgb = [&](const char* key, unsigned type, unsigned idx, glm::vec4& out) {
        aiColor4D c;
        if (a->Get(key, type, idx, c) != AI_SUCCESS) return false;
        out = glm::vec4(c.r, c.g, c.b, out.a);
        return true;
    };
    // A factor the file gives, clamped to [lo, hi]; `fallback` where it gives none or NaN.
    auto factor = [&](const char* key, unsigned type, unsigned idx, float fallback, float lo, float hi) {
        float v = fallback;
        if (a->Get(key, type, idx, v) != AI_SUCCESS || !std::isfinite(v)) return fallback;
        return glm::clamp(v, lo, hi);
    };
    int two_sided = 0;
    if (a->Get(AI_MATKEY_TWOSIDED, two_sided) == AI_SUCCESS && two_sided) m.sides = Sides::Both;
    float metallic = 0.0f;
    if (a->Get(AI_MATKEY_METALLIC_FACTOR, metallic) == AI_SUCCESS) {
        // Metallic-roughness (glTF 2.0): a PBR material, factors as the file gives them
        // (glTF's defaults where it does not), the emissive factor times
        // KHR_materials_emissive_strength.
        m.model = MaterialModel::Pbr;
        if (m.sides != Sides::Both) m.sides = Sides::Front;  // glTF: single-sided unless doubleSided
        aiColor4D base(1, 1, 1, 1);
        a->Get(AI_MATKEY_BASE_COLOR, base);
        m.base_colour = glm::vec4(base.r, base.g, base.b, base.a);
        for (int c = 0; c < 4; ++c)
            if (!std::isfinite(m.base_colour[c])) m.base_colour[c] = 1.0f;
        m.metallic = factor(AI_MATKEY_METALLIC_FACTOR, 1.0f, 0.0f, 1.0f);
        m.roughness = factor(AI_MATKEY_ROUGHNESS_FACTOR, 1.0f, 0.0f, 1.0f);
        m.occlusion_strength = factor(AI_MATKEY_GLTF_TEXTURE_STRENGTH(aiTextureType_LIGHTMAP, 0), 1.0f, 0.0f, 1.0f);
        m.emission = glm::vec4(0, 0, 0, 1);
        rgb(AI_MATKEY_COLOR_EMISSIVE, m.emission);
        const float strength = factor(AI_MATKEY_EMISSIVE_INTENSITY,
                                      index < gltf.size() ? gltf[index].emissive_strength : 1.0f, 0.0f, 1e6f);
        m.emission = glm::vec4(glm::vec3(m.emission) * strength, 1.0f);
        for (int k = 0; k < kTextureSlots && index < gltf.size(); ++k) m.transforms[k] = gltf[index].transforms[k];
        for (int c = 0; c < 3; ++c)
            if (!std::isfinite(m.emission[c])) m.emission[c] = 0.0f;
        aiString mode;
        float cutoff = 0.5f;
        if (a->Get(AI_MATKEY_GLTF_ALPHAMODE, mode) == AI_SUCCESS && std::string(mode.C_Str()) == "MASK") {
            a->Get(AI_MATKEY_GLTF_ALPHACUTOFF, cutoff);
            m.alpha_cutoff = std::isfinite(cutoff) ? glm::clamp(cutoff, 0.0f, 1.0f) : 0.5f;
        }
        return m;
    }
    // Classic colours (OBJ/MTL, 3DS, FBX, Collada, ...): Ka, Kd, Ks, Ke, Ns, d; the
    // specular colour times the shininess strength.
    rgb(AI_MATKEY_COLOR_AMBIENT, m.ambient);
    rgb(AI_MATKEY_COLOR_DIFFUSE, m.diffuse);
    rgb(AI_MATKEY_COLOR_SPECULAR, m.specular);
    rgb(AI_MATKEY_COLOR_EMISSIVE, m.emission);
    const float strength = factor(AI_MATKEY_SHININESS_STRENGTH, 1.0f, 0.0f, 1e6f);
    m.specular = glm::vec4(glm::vec3(m.specular) * strength, m.specular.a);
    float shininess = 0.0f, opacity = 1.0f;
    if (a->Get(AI_MATKEY_SHININESS, shininess) == AI_SUCCESS && std::isfinite(shininess)) {
        m.shininess = glm::clamp(shininess, 0.0f, 128.0f);
    }
    // No exponent above 0 (none given, as for LightWave's surface without glossiness):
    // no highlight, as the formats' tools show it, rather than OpenGL's exponent 0, a
    // highlight over the whole lit side.
    if (!(m.shininess > 0.0f)) m.specular = glm::vec4(0, 0, 0, m.specular.a);
    if (a->Get(AI_MATKEY_OPACITY, opacity) == AI_SUCCESS && std::isfinite(opacity)) {
        m.diffuse.a = glm::clamp(opacity, 0.0f, 1.0f);
    }
    return m;
}

Wrap wrap_of(int mode) {
    // assimp's decal (transparent outside [0, 1]) is clamped to the edge.
    return mode == aiTextureMapMode_Wrap     ? Wrap::Repeat
           : mode == aiTextureMapMode_Mirror ? Wrap::MirroredRepeat
                                             : Wrap::ClampToEdge;
}

// The first of `types` that material a has a texture of, as the file names it; an
// embedded image's bytes are copied into `embedded` once.
TextureRef texture_ref(const aiScene* scene, const aiMaterial* a, std::initializer_list<aiTextureType> types,
                       std::vector<EmbeddedImage>& embedded, std::vector<const aiTexture*>& seen) {
    TextureRef r;
    const aiTextureType* found =
        std::find_if(types.begin(), types.end(), [&](aiTextureType t) { return a->GetTextureCount(t) > 0; });
    if (found == types.end()) return r;
    const aiTextureType type = *found;
    aiString path;
    if (a->GetTexture(type, 0, &path) != AI_SUCCESS) return r;
    if (path.length == 0) {  // named, but no image came with it (an empty data: URI)
        r.embedded = kEmbeddedEmpty;
        return r;
    }
    r.path = std::string(path.C_Str(), std::min<size_t>(path.length, 4096));
    // assimp's MD2 reader names this placeholder where the file has no skin.
    if (r.path == "$texture_dummy.bmp") return TextureRef{};
    int u = aiTextureMapMode_Wrap, v = aiTextureMapMode_Wrap;
    a->Get(AI_MATKEY_MAPPINGMODE_U(type, 0), u);
    a->Get(AI_MATKEY_MAPPINGMODE_V(type, 0), v);
    r.wrap_s = wrap_of(u);
    r.wrap_t = wrap_of(v);
    if (const aiTexture* t = scene->GetEmbeddedTexture(path.C_Str())) {
        auto at = std::find(seen.begin(), seen.end(), t);
        r.embedded = int32_t(at - seen.begin());
        if (at != seen.end()) return r;
        // Compressed (mHeight 0: mWidth bytes) or raw BGRA texels, within the texture limits.
        const uint64_t bytes = t->mHeight == 0 ? uint64_t(t->mWidth) : uint64_t(t->mWidth) * t->mHeight * 4;
        if (bytes > kMaxTextureTexels * 16 ||
            (t->mHeight && (t->mWidth > kMaxTextureSize || t->mHeight > kMaxTextureSize))) {
            r.embedded = kEmbeddedTooLarge;  // not sent; the parent warns
            return r;
        }
        EmbeddedImage e;
        e.width = t->mWidth;
        e.height = t->mHeight;
        e.hint = std::string(t->achFormatHint, strnlen(t->achFormatHint, sizeof t->achFormatHint));
        e.bytes.assign(reinterpret_cast<const char*>(t->pcData), size_t(bytes));
        seen.push_back(t);
        embedded.push_back(std::move(e));
    }
    return r;
}

// The textures of material `index` (`pbr`: its file material is PBR): the base colour
// (glTF) or diffuse texture; for PBR also the metallic-roughness (glTF's, else
// assimp's metalness or roughness slot), emissive and occlusion (glTF's, assimp's
// light map) textures.
PartTextures part_textures(const aiScene* scene, unsigned index, bool pbr, std::vector<EmbeddedImage>& embedded,
                           std::vector<const aiTexture*>& seen) {
    PartTextures r;
    if (index >= scene->mNumMaterials) return r;
    const aiMaterial* a = scene->mMaterials[index];
    aiString name;
    if (a->Get(AI_MATKEY_NAME, name) == AI_SUCCESS) r.material = std::string(name.C_Str()).substr(0, 256);
    aiString mode;
    r.blend = a->Get(AI_MATKEY_GLTF_ALPHAMODE, mode) == AI_SUCCESS && std::string(mode.C_Str()) == "BLEND";
    r.slot[kSlotBaseColour] = texture_ref(scene, a, {aiTextureType_BASE_COLOR, aiTextureType_DIFFUSE}, embedded, seen);
    if (!pbr) return r;
    r.slot[kSlotMetallicRoughness] = texture_ref(
        scene, a, {aiTextureType_UNKNOWN, aiTextureType_METALNESS, aiTextureType_DIFFUSE_ROUGHNESS}, embedded, seen);
    r.slot[kSlotEmissive] = texture_ref(scene, a, {aiTextureType_EMISSIVE}, embedded, seen);
    r.slot[kSlotOcclusion] =
        texture_ref(scene, a, {aiTextureType_LIGHTMAP, aiTextureType_AMBIENT_OCCLUSION}, embedded, seen);
    return r;
}

struct Flattener {
    const aiScene* scene;
    MeshOptions options;
    bool file_normals_usable;                  // false for STL: its facet normals are recomputed
    bool ply;                                  // a PLY file (whose reader makes up an unnamed material)
    std::vector<GltfMaterialExtensions> gltf;  // a glTF file's materials' extensions assimp does not read
    ImportedMesh out;
    bool any_colours = false;            // some part so far had vertex colours
    bool any_uvs = false;                // some part so far had texture coordinates
    std::vector<const aiTexture*> seen;  // the embedded images in out.embedded

    void append_node(const aiNode* node, const glm::mat4& parent, int depth) {
        if (depth > 1024) throw InputError("the node hierarchy is deeper than 1024 levels");
        glm::mat4 world = parent * to_glm(node->mTransformation);
        glm::mat3 normal_matrix = glm::transpose(glm::inverse(glm::mat3(world)));
        // A mirroring transform turns counter-clockwise triangles clockwise: reverse them.
        const bool mirrored = glm::determinant(glm::mat3(world)) < 0.0f;
        for (unsigned k = 0; k < node->mNumMeshes; ++k) {
            if (node->mMeshes[k] >= scene->mNumMeshes) throw InputError("a node refers to a mesh that does not exist");
            append_part(scene->mMeshes[node->mMeshes[k]], world, normal_matrix, mirrored);
        }
        for (unsigned c = 0; c < node->mNumChildren; ++c) append_node(node->mChildren[c], world, depth + 1);
    }

    void append_part(const aiMesh* am, const glm::mat4& world, const glm::mat3& normal_matrix, bool mirrored) {
        const bool own_normals = am->HasNormals() && options.normals != Normals::Smooth &&
                                 options.normals != Normals::Flat &&
                                 (file_normals_usable || options.normals == Normals::File);
        Mesh part;
        const bool colours = am->HasVertexColors(0), uvs = am->HasTextureCoords(0);
        for (unsigned i = 0; i < am->mNumVertices; ++i) {
            const aiVector3D& p = am->mVertices[i];
            part.positions.emplace_back(world * glm::vec4(p.x, p.y, p.z, 1.0f));
            if (uvs) part.uvs.emplace_back(am->mTextureCoords[0][i].x, am->mTextureCoords[0][i].y);
            if (colours) {
                const aiColor4D& c = am->mColors[0][i];
                part.colours.emplace_back(c.r, c.g, c.b, c.a);
            }
            if (own_normals) {
                const aiVector3D& n = am->mNormals[i];
                glm::vec3 tn = normal_matrix * glm::vec3(n.x, n.y, n.z);
                float len = glm::length(tn);
                part.normals.push_back(len > 0.0f ? tn / len : glm::vec3(0, 0, 1));
            }
        }
        for (unsigned f = 0; f < am->mNumFaces; ++f) {
            const aiFace& face = am->mFaces[f];
            // Points and lines are dropped; triangulation left only triangles otherwise.
            if (face.mNumIndices != 3) continue;
            for (int i = 0; i < 3; ++i) {
                if (face.mIndices[i] >= am->mNumVertices) {
                    throw InputError(std::string("mesh \"") + am->mName.C_Str() + "\": face " + std::to_string(f) +
                                     " uses vertex " + std::to_string(face.mIndices[i]) + " but there are only " +
                                     std::to_string(am->mNumVertices));
                }
            }
            if (mirrored)
                part.triangles.emplace_back(face.mIndices[0], face.mIndices[2], face.mIndices[1]);
            else
                part.triangles.emplace_back(face.mIndices[0], face.mIndices[1], face.mIndices[2]);
        }
        if (!own_normals) compute_crease_normals(part, options.normals == Normals::Flat ? 0.0f : options.crease_angle);
        Mesh& m = out.mesh;
        if (m.positions.size() + part.positions.size() >= 0xFFFFFFFFull)
            throw InputError("more than 2^32 - 2 vertices");
        uint32_t base = uint32_t(m.positions.size());
        m.parts.push_back(MeshPart{base, uint32_t(part.positions.size()),
                                   file_material(scene, am->mMaterialIndex, ply, gltf), colours});
        const bool pbr = m.parts.back().material.model == MaterialModel::Pbr;
        out.textures.push_back(part_textures(scene, am->mMaterialIndex, pbr, out.embedded, seen));
        for (int k = 0; k < kTextureSlots && am->mMaterialIndex < gltf.size(); ++k)
            out.textures.back().slot[k].tex_coord = gltf[am->mMaterialIndex].tex_coord[k];
        out.textures.back().has_uvs = uvs;
        m.positions.insert(m.positions.end(), part.positions.begin(), part.positions.end());
        m.normals.insert(m.normals.end(), part.normals.begin(), part.normals.end());
        // Colours for every vertex once any part has them (white where a part has none),
        // texture coordinates likewise ((0, 0)).
        any_colours |= colours;
        if (any_colours) {
            m.colours.resize(base, glm::vec4(1.0f));
            if (colours) m.colours.insert(m.colours.end(), part.colours.begin(), part.colours.end());
            m.colours.resize(m.positions.size(), glm::vec4(1.0f));
        }
        any_uvs |= uvs;
        if (any_uvs) {
            m.uvs.resize(base, glm::vec2(0.0f));
            if (uvs) m.uvs.insert(m.uvs.end(), part.uvs.begin(), part.uvs.end());
            m.uvs.resize(m.positions.size(), glm::vec2(0.0f));
        }
        for (const glm::uvec3& t : part.triangles) m.triangles.push_back(t + glm::uvec3(base));
    }
};

// assimp's file access, confined to the model's folder tree: a file that resolves
// elsewhere (an absolute path, ".." past the folder, a symlink out) is not opened, and
// the first such refusal is kept for the error message.
class ConfinedIOSystem : public Assimp::DefaultIOSystem {
  public:
    explicit ConfinedIOSystem(fs::path root) : root_(std::move(root)) {}

    bool Exists(const char* file) const override { return allowed(file) && DefaultIOSystem::Exists(file); }

    Assimp::IOStream* Open(const char* file, const char* mode) override {
        return allowed(file) ? DefaultIOSystem::Open(file, mode) : nullptr;
    }

    const std::string& refused() const { return refused_; }

  private:
    bool allowed(const char* file) const {
        std::string resolved;
        if (confined(file, root_, resolved)) return true;
        if (refused_.empty()) refused_ = resolved;
        return false;
    }
    fs::path root_;
    mutable std::string refused_;
};

}  // namespace

bool confined(const fs::path& file, const fs::path& root, std::string& resolved) {
    std::error_code ec;
    fs::path p = fs::weakly_canonical(fs::absolute(file, ec), ec);
    resolved = ec ? file.string() : p.string();
    if (ec) return false;
    // Inside: root's components are p's first ones.
    auto r = root.begin(), q = p.begin();
    for (; r != root.end(); ++r, ++q)
        if (q == p.end() || *q != *r) return false;
    return true;
}

// The import proper (in the child): the file -> a flattened Mesh.
ImportedMesh import_mesh(const std::string& path, const fs::path& root, const std::string& folder,
                         const MeshOptions& options) {
    Assimp::Importer importer;
    auto* io = new ConfinedIOSystem(root);  // the importer owns it
    importer.SetIOHandler(io);
    // Keep degenerate and NaN triangles as they are: they are culled and counted.
    const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_ValidateDataStructure);
    if (!io->refused().empty()) {
        throw InputError("refers to " + io->refused() + ", which is outside " + folder +
                         "; a model may only refer to files inside its own folder, or inside the asset root it is "
                         "given");
    }
    // A file of lights and cameras only: assimp marks it incomplete and says nothing.
    if (scene && (scene->mNumMeshes == 0 || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) &&
        std::string(importer.GetErrorString()).empty()) {
        throw InputError("has no geometry to render (" + std::to_string(scene->mNumLights) + " light(s), " +
                         std::to_string(scene->mNumCameras) + " camera(s) and no complete mesh)");
    }
    if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
        std::string why = importer.GetErrorString();
        throw InputError("cannot read mesh" + (why.empty() ? std::string() : ": " + why));
    }
    Flattener flat{scene,
                   options,
                   lower_extension(path) != ".stl",
                   lower_extension(path) == ".ply",
                   gltf_material_extensions(path),
                   {},
                   false,
                   false,
                   {}};
    flat.append_node(scene->mRootNode, up_to_y(options.up.value_or(file_up_axis(scene, path))), 0);
    return std::move(flat.out);
}

}  // namespace clshade
