// scene_internal.hpp: helpers shared by the scene loaders, not part of the public API.
#pragma once

#include <cctype>
#include <filesystem>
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
inline std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = char(std::tolower((unsigned char)c));
    return ext;
}

// The import proper, in the mesh importer's child process (assimp_import.cpp): the file
// -> a flattened Mesh, its files confined to folder `root`. load_mesh runs it isolated.
Mesh import_mesh(const std::string& path, const std::filesystem::path& root, const MeshOptions& options);

// The camera keys of a scene file's "camera" object (eye, target, up, fovy, near, far)
// read from `j` over `camera`; errors name `file` and the JSON path `path`. Ranges are
// checked by validate_camera.
void parse_camera_json(const nlohmann::json& j, const std::string& file, const std::string& path, Camera& camera);

// A mesh's triangles by kind (triangles with an index out of range are in none).
struct MeshCensus {
    size_t drawable = 0, nonfinite = 0, zero_area = 0;
};
MeshCensus mesh_census(const Mesh& mesh);

// "" for a clean mesh, else a sentence counting triangles with NaN/Inf vertices and
// triangles of zero area (they are culled at render time, not fatal).
std::string mesh_warning(const Mesh& mesh);

}  // namespace clshade
