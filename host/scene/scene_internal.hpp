// scene_internal.hpp: helpers shared by the scene loaders, not part of the public API.
#pragma once

#include <string>

#include "clshade/scene.hpp"

namespace clshade {

// "" for a clean mesh, else a sentence counting triangles with NaN/Inf vertices and
// triangles of zero area (they are culled at render time, not fatal).
std::string mesh_warning(const Mesh& mesh);

}  // namespace clshade
