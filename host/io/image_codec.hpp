// image_codec.hpp (internal): the PNG encoder of the core library (libpng); every other
// format goes through the OpenImageIO module (oiio_module.hpp).
#pragma once

#include <string>
#include <vector>

namespace clshade {

// The file name of the OpenImageIO module.
inline constexpr const char* kOiioModuleFile = "libclshade_oiio.so";

// A PNG file of width x height 8-bit pixels with `channels` (1 to 4: grey, grey and
// alpha, RGB, RGBA) channels, rows top first. Throws Error.
std::vector<unsigned char> encode_png(int width, int height, int channels, const unsigned char* data);

}  // namespace clshade
