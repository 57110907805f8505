// image_io.cpp: the only file that includes OpenImageIO. The format follows the file
// extension; 8-bit formats get round(clamp(c, 0, 1) * 255), float formats (EXR) get
// the floats. Written to "<name>.tmp-<pid><ext>" beside the target, then renamed.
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

void write_image(const std::string& path, const Image& image) {
    const std::string ext = lower_extension(path);
    const bool is_float = ext == ".exr" || ext == ".hdr";
    const bool is_8bit = ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tif" || ext == ".tiff" ||
                         ext == ".bmp" || ext == ".tga" || ext == ".ppm";
    if (!is_float && !is_8bit) {
        throw InputError(path + ": unknown image extension \"" + ext + "\"; use .png, .jpg, .tif, .exr, .bmp, .tga or .ppm");
    }
    // JPEG and PPM have no alpha: keep RGB.
    int channels = image.channels;
    if ((ext == ".jpg" || ext == ".jpeg" || ext == ".ppm" || ext == ".hdr") && channels == 4) channels = 3;

    std::filesystem::path target(path);
    std::filesystem::path tmp = target;
    tmp.replace_filename(target.stem().string() + ".tmp-" + std::to_string(getpid()) + target.extension().string());
    auto out = OIIO::ImageOutput::create(tmp.string());
    if (!out) throw Error(path + ": cannot create an image writer: " + OIIO::geterror());
    OIIO::ImageSpec spec(image.width, image.height, channels, is_float ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
    bool ok = out->open(tmp.string(), spec);
    if (ok) {
        if (is_float) {
            std::vector<float> px(size_t(image.width) * image.height * channels);
            for (size_t p = 0; p < size_t(image.width) * image.height; ++p)
                for (int c = 0; c < channels; ++c) px[p * channels + c] = image.pixels[p * image.channels + c];
            ok = out->write_image(OIIO::TypeDesc::FLOAT, px.data());
        } else {
            std::vector<unsigned char> px(size_t(image.width) * image.height * channels);
            for (size_t p = 0; p < size_t(image.width) * image.height; ++p) {
                for (int c = 0; c < channels; ++c) {
                    float v = std::clamp(image.pixels[p * image.channels + c], 0.0f, 1.0f);
                    px[p * channels + c] = (unsigned char)std::lround(v * 255.0f);
                }
            }
            ok = out->write_image(OIIO::TypeDesc::UINT8, px.data());
        }
        ok = out->close() && ok;
    }
    if (!ok) {
        std::string why = out->geterror();
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw Error(path + ": cannot write image: " + why);
    }
    std::error_code ec;
    std::filesystem::rename(tmp, target, ec);
    if (ec) {
        std::filesystem::remove(tmp, ec);
        throw Error(path + ": cannot rename the finished image into place: " + ec.message());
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
