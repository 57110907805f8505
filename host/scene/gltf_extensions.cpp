// gltf_extensions.cpp: what assimp 5.2 does not read of a glTF 2.0 file's materials,
// read from the file's JSON (a .gltf file, or a .glb file's JSON chunk) in the mesh
// importer's child process: KHR_materials_emissive_strength, each texture's
// KHR_texture_transform and texCoord.
#include <cmath>
#include <cstring>
#include <fstream>

#include <nlohmann/json.hpp>

#include "scene/scene_internal.hpp"

namespace clshade {
namespace {

// The glTF JSON of `path`, or "" if it is not a glTF file or cannot be read (assimp
// then says why, or the file has no extensions to read).
std::string gltf_json(const std::string& path) {
    const std::string ext = lower_extension(path);
    if (ext != ".gltf" && ext != ".glb") return "";
    std::ifstream in(path, std::ios::binary);
    if (!in) return "";
    if (ext == ".gltf") {
        std::string text;
        text.resize(kMaxJsonFileBytes + 1);
        in.read(&text[0], std::streamsize(text.size()));
        text.resize(size_t(in.gcount()));
        return text.size() > kMaxJsonFileBytes ? "" : text;
    }
    // GLB: a 12-byte header (magic "glTF", version, length), then the JSON chunk (its
    // length, "JSON", the text).
    uint32_t header[5] = {};
    if (!in.read(reinterpret_cast<char*>(header), sizeof header) || std::memcmp(&header[0], "glTF", 4) != 0 ||
        std::memcmp(&header[4], "JSON", 4) != 0 || header[3] > kMaxJsonFileBytes)
        return "";
    std::string text(header[3], '\0');
    return in.read(&text[0], std::streamsize(text.size())) ? text : "";
}

// v as a float if it is a number within +-1e9, else `fallback`; the same of j's `key`.
float finite_or(const nlohmann::json& v, float fallback) {
    if (!v.is_number()) return fallback;
    const double d = v.get<double>();
    return std::isfinite(d) && std::fabs(d) <= 1e9 ? float(d) : fallback;
}
float number(const nlohmann::json& j, const char* key, float fallback) {
    return j.is_object() && j.contains(key) ? finite_or(j[key], fallback) : fallback;
}

// A textureInfo's texCoord and KHR_texture_transform into e's slot k.
void read_texture_info(const nlohmann::json& info, int k, GltfMaterialExtensions& e) {
    if (!info.is_object()) return;
    e.tex_coord[k] = int(number(info, "texCoord", 0.0f));
    if (!info.contains("extensions") || !info["extensions"].is_object()) return;
    const nlohmann::json& x = info["extensions"];
    if (!x.contains("KHR_texture_transform") || !x["KHR_texture_transform"].is_object()) return;
    const nlohmann::json& t = x["KHR_texture_transform"];
    TextureTransform& tt = e.transforms[k];
    auto pair = [&](const char* key, glm::vec2& to) {
        if (!t.contains(key) || !t[key].is_array() || t[key].size() != 2) return;
        for (int c = 0; c < 2; ++c) to[c] = finite_or(t[key][c], to[c]);
    };
    pair("offset", tt.offset);
    pair("scale", tt.scale);
    tt.rotation = number(t, "rotation", 0.0f);
    e.tex_coord[k] = int(number(t, "texCoord", float(e.tex_coord[k])));
}

}  // namespace

std::vector<GltfMaterialExtensions> gltf_material_extensions(const std::string& path) {
    std::vector<GltfMaterialExtensions> out;
    const nlohmann::json doc = nlohmann::json::parse(gltf_json(path), nullptr, false);
    if (!doc.is_object() || !doc.contains("materials") || !doc["materials"].is_array()) return out;
    for (const nlohmann::json& m : doc["materials"]) {
        GltfMaterialExtensions e;
        if (m.is_object()) {
            if (m.contains("pbrMetallicRoughness") && m["pbrMetallicRoughness"].is_object()) {
                const nlohmann::json& pbr = m["pbrMetallicRoughness"];
                if (pbr.contains("baseColorTexture")) read_texture_info(pbr["baseColorTexture"], kSlotBaseColour, e);
                if (pbr.contains("metallicRoughnessTexture"))
                    read_texture_info(pbr["metallicRoughnessTexture"], kSlotMetallicRoughness, e);
            }
            if (m.contains("emissiveTexture")) read_texture_info(m["emissiveTexture"], kSlotEmissive, e);
            if (m.contains("occlusionTexture")) read_texture_info(m["occlusionTexture"], kSlotOcclusion, e);
        }
        if (m.is_object() && m.contains("extensions") && m["extensions"].is_object()) {
            const nlohmann::json& x = m["extensions"];
            if (x.contains("KHR_materials_emissive_strength") && x["KHR_materials_emissive_strength"].is_object()) {
                const nlohmann::json& s = x["KHR_materials_emissive_strength"];
                if (s.contains("emissiveStrength") && s["emissiveStrength"].is_number()) {
                    const double v = s["emissiveStrength"].get<double>();
                    if (v >= 0.0 && v <= 1e6) e.emissive_strength = float(v);
                }
            }
        }
        out.push_back(e);
    }
    return out;
}

}  // namespace clshade
