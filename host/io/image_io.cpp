// image_io.cpp: the only file that includes OpenImageIO. The format follows the file
// extension; 8-bit formats get to_8bit(c) = round(clamp(c, 0, 1) * 255), float formats
// (EXR, HDR) the floats. Images are encoded into memory (OpenImageIO's IOProxy), so an
// encoder never meets a disk error (libjpeg would end the process on one); the bytes
// then go to disk through write_files_atomically (temporary, fsync, rename).
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "clshade/errors.hpp"
#include "clshade/image.hpp"
#include "io/atomic_write.hpp"

namespace clshade {
namespace {

std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

struct Format {
    const char* extension;
    bool is_float, alpha;
};
// Every format clshade writes; the one list of them.
constexpr Format kFormats[] = {{".png", false, true}, {".jpg", false, false}, {".jpeg", false, false},
                               {".tif", false, true}, {".tiff", false, true}, {".bmp", false, true},
                               {".tga", false, true}, {".ppm", false, false}, {".exr", true, true},
                               {".hdr", true, false}};

const Format* find_format(const std::string& path) {
    const std::string ext = lower_extension(path);
    for (const Format& f : kFormats)
        if (ext == f.extension) return &f;
    return nullptr;
}

const Format& format_of(const std::string& path) {
    check_image_path(path, "image");
    return *find_format(path);
}

// Encode `data` (width x height pixels of `type`, `stride` channels per pixel in
// memory) in the format of path's extension.
EncodedImage encode_pixels(const std::string& path, int width, int height, int stride, OIIO::TypeDesc type,
                           const void* data) {
    const Format& format = format_of(path);
    const int channels = format.alpha ? stride : std::min(stride, 3);
    EncodedImage out{path, {}};
    auto writer = OIIO::ImageOutput::create(format.extension + 1);
    if (!writer) throw Error(path + ": cannot create an image writer: " + OIIO::geterror());
    OIIO::Filesystem::IOVecOutput memory(out.bytes);
    writer->set_ioproxy(&memory);
    OIIO::ImageSpec spec(width, height, channels, format.is_float ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8);
    // An empty DateTime: OpenImageIO stamps TIFF and EXR files with the time of writing
    // otherwise, and the same image must give the same bytes.
    spec.attribute("DateTime", "");
    const OIIO::stride_t xstride = OIIO::stride_t(stride) * OIIO::stride_t(type.size());
    bool ok = writer->open(path, spec) && writer->write_image(type, data, xstride);
    ok = writer->close() && ok;
    if (!ok || out.bytes.empty()) throw Error(path + ": cannot encode the image: " + writer->geterror());
    return out;
}

}  // namespace

bool is_image_path(const std::string& path) { return find_format(path) != nullptr; }

bool is_float_image_path(const std::string& path) {
    const Format* f = find_format(path);
    return f && f->is_float;
}

void check_image_path(const std::string& path, const std::string& what, bool exr_only) {
    if (exr_only ? lower_extension(path) == ".exr" : is_image_path(path)) return;
    if (exr_only) throw InputError(what + " \"" + path + "\": this output is a one-channel float EXR; use .exr");
    std::string list;
    for (const Format& f : kFormats) list += std::string(list.empty() ? "" : ", ") + f.extension;
    throw InputError(what + " \"" + path + "\": unknown image extension \"" + lower_extension(path) + "\"; use " +
                     list);
}

unsigned char to_8bit(float c) {
    float v = c < 0.0f ? 0.0f : (c > 1.0f ? 1.0f : c);
    return (unsigned char)std::floor(v * 255.0f + 0.5f);
}

Image8 to_8bit(const Image& image) {
    Image8 out{image.width, image.height, image.channels, std::vector<unsigned char>(image.pixels.size())};
    for (size_t i = 0; i < image.pixels.size(); ++i) out.pixels[i] = to_8bit(image.pixels[i]);
    return out;
}

EncodedImage encode_image(const std::string& path, const Image& image) {
    if (format_of(path).is_float) {
        return encode_pixels(path, image.width, image.height, image.channels, OIIO::TypeDesc::FLOAT,
                             image.pixels.data());
    }
    return encode_image(path, to_8bit(image));
}

EncodedImage encode_image(const std::string& path, const Image8& image) {
    if (format_of(path).is_float) {
        Image f(image.width, image.height, image.channels);
        for (size_t i = 0; i < image.pixels.size(); ++i) f.pixels[i] = image.pixels[i] / 255.0f;
        return encode_image(path, f);
    }
    return encode_pixels(path, image.width, image.height, image.channels, OIIO::TypeDesc::UINT8, image.pixels.data());
}

void write_images(const std::vector<EncodedImage>& files) {
    std::vector<FileBytes> out;
    for (const EncodedImage& f : files) out.push_back(FileBytes{f.path, &f.bytes});
    write_files_atomically(out);
}

void write_image(const std::string& path, const Image& image) { write_images({encode_image(path, image)}); }

void write_image(const std::string& path, const Image8& image) { write_images({encode_image(path, image)}); }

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
