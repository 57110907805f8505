// scene_internal.hpp: helpers shared by the scene loaders, not part of the public API.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "clshade/scene.hpp"

namespace clshade {

// JSON text -> document; a syntax error is an InputError naming `name` and, from
// nlohmann's message, the line and column.
nlohmann::json parse_json(const std::string& text, const std::string& name);

// "" for a clean mesh, else a sentence counting triangles with NaN/Inf vertices and
// triangles of zero area (they are culled at render time, not fatal).
std::string mesh_warning(const Mesh& mesh);

}  // namespace clshade
