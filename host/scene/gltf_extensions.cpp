// gltf_extensions.cpp: what assimp 5.2 does not read of a glTF 2.0 file's materials,
// read from the file's JSON (a .gltf file, or a .glb file's JSON chunk) in the mesh
// importer's child process: KHR_materials_emissive_strength.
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

}  // namespace

std::vector<GltfMaterialExtensions> gltf_material_extensions(const std::string& path) {
    std::vector<GltfMaterialExtensions> out;
    const nlohmann::json doc = nlohmann::json::parse(gltf_json(path), nullptr, false);
    if (!doc.is_object() || !doc.contains("materials") || !doc["materials"].is_array()) return out;
    for (const nlohmann::json& m : doc["materials"]) {
        GltfMaterialExtensions e;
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
