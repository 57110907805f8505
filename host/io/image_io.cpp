// image_io.cpp: the only file that includes OpenImageIO. The format follows the file
// extension; 8-bit formats get to_8bit(c) = round(clamp(c, 0, 1) * 255), float formats
// (EXR) the floats. Written to "<name>.tmp-<pid><ext>" beside the target, then renamed.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include "clshade/errors.hpp"
#include "clshade/image.hpp"

namespace clshade {
namespace {

std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

}  // namespace

unsigned char to_8bit(float c) {
    float v = c < 0.0f ? 0.0f : (c > 1.0f ? 1.0f : c);
    return (unsigned char)std::floor(v * 255.0f + 0.5f);
}

Image8 to_8bit(const Image& image) {
    Image8 out{image.width, image.height, image.channels, std::vector<unsigned char>(image.pixels.size())};
    for (size_t i = 0; i < image.pixels.size(); ++i) out.pixels[i] = to_8bit(image.pixels[i]);
    return out;
}

namespace {

bool is_float_format(const std::string& ext) { return ext == ".exr" || ext == ".hdr"; }

// Write `data` (width x height x channels of `type`, `stride` channels per pixel in
// memory) to path through a temporary file.
void write_pixels(const std::string& path, int width, int height, int stride, OIIO::TypeDesc type, const void* data) {
    const std::string ext = lower_extension(path);
    const bool known = is_float_format(ext) || ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tif" ||
                       ext == ".tiff" || ext == ".bmp" || ext == ".tga" || ext == ".ppm";
    if (!known) {
        throw InputError(path + ": unknown image extension \"" + ext + "\"; use .png, .jpg, .tif, .exr, .bmp, .tga or .ppm");
    }
    // JPEG, PPM and HDR have no alpha: keep RGB.
    int channels = stride;
    if ((ext == ".jpg" || ext == ".jpeg" || ext == ".ppm" || ext == ".hdr") && channels == 4) channels = 3;
    std::filesystem::path target(path);
    std::filesystem::path tmp = target;
    tmp.replace_filename(target.stem().string() + ".tmp-" + std::to_string(getpid()) + target.extension().string());
    auto out = OIIO::ImageOutput::create(tmp.string());
    if (!out) throw Error(path + ": cannot create an image writer: " + OIIO::geterror());
    OIIO::ImageSpec spec(width, height, channels, is_float_format(ext) ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
    const OIIO::stride_t xstride = OIIO::stride_t(stride) * OIIO::stride_t(type.size());
    bool ok = out->open(tmp.string(), spec) && out->write_image(type, data, xstride);
    ok = out->close() && ok;
    std::error_code ec;
    if (!ok) {
        std::string why = out->geterror();
        std::filesystem::remove(tmp, ec);
        throw Error(path + ": cannot write image: " + why);
    }
    std::filesystem::rename(tmp, target, ec);
    if (ec) {
        std::filesystem::remove(tmp, ec);
        throw Error(path + ": cannot rename the finished image into place: " + ec.message());
    }
}

}  // namespace

void write_image(const std::string& path, const Image& image) {
    if (is_float_format(lower_extension(path))) {
        write_pixels(path, image.width, image.height, image.channels, OIIO::TypeDesc::FLOAT, image.pixels.data());
    } else {
        write_image(path, to_8bit(image));
    }
}

void write_image(const std::string& path, const Image8& image) {
    if (is_float_format(lower_extension(path))) {
        Image f(image.width, image.height, image.channels);
        for (size_t i = 0; i < image.pixels.size(); ++i) f.pixels[i] = image.pixels[i] / 255.0f;
        write_image(path, f);
    } else {
        write_pixels(path, image.width, image.height, image.channels, OIIO::TypeDesc::UINT8, image.pixels.data());
    }
}

Image read_image(const std::string& path) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) throw InputError(path + ": cannot read image: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    Image img(spec.width, spec.height, spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, img.pixels.data())) {
        throw InputError(path + ": cannot read image: " + in->geterror());
    }
    return img;
}

}  // namespace clshade
