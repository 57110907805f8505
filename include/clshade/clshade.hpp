// clshade.hpp: the whole public API.
#pragma once

#include "clshade/errors.hpp"
#include "clshade/image.hpp"
#include "clshade/batch.hpp"
#include "clshade/renderer.hpp"
#include "clshade/scene.hpp"
