// image.hpp: host images and image files. Files go through OpenImageIO, the format
// chosen by extension; 8-bit formats store round(clamp(c, 0, 1) * 255), EXR stores
// float. Files are written to a temporary name and renamed, so a failure never leaves
// a half-written file.
#pragma once

#include <string>
#include <vector>

namespace clshade {

// Row-major, row 0 at the top, `channels` floats per pixel.
struct Image {
    int width = 0, height = 0, channels = 0;
    std::vector<float> pixels;

    Image() = default;
    Image(int w, int h, int c) : width(w), height(h), channels(c), pixels(size_t(w) * h * c, 0.0f) {}
    float& at(int x, int y, int c) { return pixels[(size_t(y) * width + x) * channels + c]; }
    float at(int x, int y, int c) const { return pixels[(size_t(y) * width + x) * channels + c]; }
};

// Row-major 8-bit image, row 0 at the top.
struct Image8 {
    int width = 0, height = 0, channels = 0;
    std::vector<unsigned char> pixels;
};

// The 8-bit value of a colour channel: round(clamp(c, 0, 1) * 255), halves rounding up,
// computed in float exactly as the shade kernel does.
unsigned char to_8bit(float c);
Image8 to_8bit(const Image& image);

// Write an image (png, jpg, tif, exr, ... by extension). Throws InputError for an
// unknown extension, Error when the file cannot be written.
void write_image(const std::string& path, const Image& image);
void write_image(const std::string& path, const Image8& image);
// Read an image file as float channels.
Image read_image(const std::string& path);

}  // namespace clshade
