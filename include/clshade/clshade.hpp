// clshade.hpp: the whole public API.
#pragma once

#include "clshade/errors.hpp"
#include "clshade/image.hpp"
#include "clshade/batch.hpp"
#include "clshade/renderer.hpp"
#include "clshade/scene.hpp"

namespace clshade {

// The library's version, "MAJOR.MINOR.PATCH" (CMake's project version).
const char* version();

}  // namespace clshade
