// image.hpp: host images and image files, the format chosen by extension: PNG through
// libpng, every other format and every read through OpenImageIO (loaded the first time
// one is needed: a process that writes only PNG never pays its start-up). 8-bit formats
// store round(clamp(c, 0, 1) * 255), EXR stores float; colour is stored straight, as
// given, whatever its alpha, and read back as stored. Files are encoded in memory,
// written to a temporary name, flushed to disk and renamed, so a failure never leaves a
// half-written file under the final name.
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
// computed in float exactly as the shade kernel does (NaN: 0, as there).
unsigned char to_8bit(float c);
// A linear channel clamped to [0, 1] and sRGB-encoded (IEC 61966-2-1): 12.92 c up to
// 0.0031308, else 1.055 c^(1/2.4) - 0.055.
float srgb_encode(float c);
// Every channel to_8bit; with `srgb`, the colour channels (the first three of three or
// four) srgb_encode'd first (the alpha stays linear), as the 8-bit colour output of an
// sRGB image (ImageSettings::colour_space).
Image8 to_8bit(const Image& image, bool srgb = false);

// Image files clshade writes, by extension (upper or lower case): .png .jpg .jpeg .tif
// .tiff .bmp .tga .ppm (8-bit; .jpg and .ppm without alpha) and .exr .hdr (float; .hdr
// without alpha).
bool is_image_path(const std::string& path);
bool is_float_image_path(const std::string& path);
// Throws InputError naming `what` (such as "-o") and the path unless it is an image
// path (with exr_only, an .exr path: the one-channel outputs such as depth).
void check_image_path(const std::string& path, const std::string& what, bool exr_only = false);

// An image file encoded in memory: the bytes of the file `path` names, in the format of
// its extension. Encoding never touches the disk, and the same image always gives the
// same bytes (no time stamps in any format).
struct EncodedImage {
    std::string path;
    std::vector<unsigned char> bytes;
};
EncodedImage encode_image(const std::string& path, const Image& image);
EncodedImage encode_image(const std::string& path, const Image8& image);

// Write several files all or none: each goes to a temporary beside its target, is
// flushed to disk and checked, and only when all are written are they renamed into
// place. A failure (a full disk, a folder as the target) throws and leaves no new file
// under any final name: InputError where the path is at fault, Error otherwise.
void write_images(const std::vector<EncodedImage>& files);
// write_images of one image.
void write_image(const std::string& path, const Image& image);
void write_image(const std::string& path, const Image8& image);
// Read an image file as float channels: a regular file of at most 4 GiB whose content and
// extension name the same format, one of PNG, JPEG, BMP, TIFF, GIF, DDS, PNM, EXR, HDR and
// TGA (every format write_image writes), read by that format's reader only, in a child
// process bounded as the mesh importer's (load_mesh). Throws InputError naming the file
// and the reason.
Image read_image(const std::string& path);

}  // namespace clshade
