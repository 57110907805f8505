// version.cpp: clshade::version(), CMake's project version.
#include "clshade/clshade.hpp"

namespace clshade {

const char* version() { return CLSHADE_VERSION; }

}  // namespace clshade
