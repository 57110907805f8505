// image_io.cpp: image files. The format follows the file extension; 8-bit formats get
// to_8bit(c) = round(clamp(c, 0, 1) * 255), float formats (EXR, HDR) the floats. Images
// are encoded into memory (PNG by libpng, the others by the OpenImageIO module), then
// go to disk through write_files_atomically (temporary, fsync, rename).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "clshade/errors.hpp"
#include "clshade/image.hpp"
#include "io/atomic_write.hpp"
#include "io/child_process.hpp"
#include "io/image_codec.hpp"
#include "io/oiio_module.hpp"
#include "io/read_formats.hpp"

namespace clshade {
namespace fs = std::filesystem;
namespace {

// The largest image file read_image reads, and the most values it gives back (16 GiB).
constexpr uint64_t kMaxImageFileBytes = uint64_t(4) << 30;
constexpr uint64_t kMaxImageValues = uint64_t(1) << 32;

// read_image's answer from its child: the image's size (0 x 0 x 0: not read, `why_bytes`
// of reason follow), then its pixels.
struct ImageHeader {
    int32_t width, height, channels;
    uint32_t why_bytes;
};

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

// Encode `data` (width x height pixels, float or 8-bit, `stride` channels per pixel in
// memory) in the format of path's extension.
EncodedImage encode_pixels(const std::string& path, int width, int height, int stride, bool is_float,
                           const void* data) {
    const Format& format = format_of(path);
    const int channels = format.alpha ? stride : std::min(stride, 3);
    EncodedImage out{path, {}};
    if (std::strcmp(format.extension, ".png") == 0) {
        out.bytes = encode_png(width, height, channels, static_cast<const unsigned char*>(data));
        return out;
    }
    std::string why;
    if (!oiio_module().encode(format.extension + 1, path, width, height, channels, stride, is_float, data, out.bytes,
                              why)) {
        throw Error(path + ": cannot encode the image: " + why);
    }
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
    float v = c > 0.0f ? (c < 1.0f ? c : 1.0f) : 0.0f;  // NaN: 0, as OpenCL's clamp() gives
    return (unsigned char)std::floor(v * 255.0f + 0.5f);
}

float srgb_encode(float c) {
    const double v = c > 0.0f ? (c < 1.0f ? c : 1.0) : 0.0;
    return float(v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055);
}

Image8 to_8bit(const Image& image, bool srgb) {
    Image8 out{image.width, image.height, image.channels, std::vector<unsigned char>(image.pixels.size())};
    const bool colour = srgb && (image.channels == 3 || image.channels == 4);
    for (size_t i = 0; i < image.pixels.size(); ++i) {
        const float c = image.pixels[i];
        out.pixels[i] = to_8bit(colour && int(i % size_t(image.channels)) < 3 ? srgb_encode(c) : c);
    }
    return out;
}

EncodedImage encode_image(const std::string& path, const Image& image) {
    if (format_of(path).is_float) {
        return encode_pixels(path, image.width, image.height, image.channels, true, image.pixels.data());
    }
    return encode_image(path, to_8bit(image));
}

EncodedImage encode_image(const std::string& path, const Image8& image) {
    if (format_of(path).is_float) {
        Image f(image.width, image.height, image.channels);
        for (size_t i = 0; i < image.pixels.size(); ++i) f.pixels[i] = image.pixels[i] / 255.0f;
        return encode_image(path, f);
    }
    return encode_pixels(path, image.width, image.height, image.channels, false, image.pixels.data());
}

void write_images(const std::vector<EncodedImage>& files) {
    std::vector<FileBytes> out;
    for (const EncodedImage& f : files) out.push_back(FileBytes{f.path, &f.bytes});
    write_files_atomically(out);
}

void write_image(const std::string& path, const Image& image) { write_images({encode_image(path, image)}); }

void write_image(const std::string& path, const Image8& image) { write_images({encode_image(path, image)}); }

Image read_image(const std::string& path) {
    // A FIFO or a device would be read (or waited on) for ever.
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
        throw InputError(path +
                         ": cannot read image: " + (fs::exists(path, ec) ? "not a regular file" : "no such file"));
    }
    const uint64_t size = fs::file_size(path, ec);
    if (ec || size > kMaxImageFileBytes) {
        throw InputError(path + ": cannot read image: " +
                         (ec ? ec.message() : "a file of more than " + std::to_string(kMaxImageFileBytes) + " bytes"));
    }
    std::string bytes(size_t(size), '\0');
    std::ifstream file(path, std::ios::binary);
    if (!file.read(bytes.data(), std::streamsize(size))) throw InputError(path + ": cannot read image: a read failed");
    std::string why;
    const ReadFormat* format = readable_format(path, bytes, false, why);
    uint64_t declared_w = 0, declared_h = 0;
    if (format && declared_size(*format, bytes, declared_w, declared_h) && declared_w * declared_h > kMaxImageValues) {
        why = "its header declares " + std::to_string(declared_w) + " x " + std::to_string(declared_h) +
              " pixels, more than 2^32";
        format = nullptr;
    }
    if (format && !header_readable(*format, bytes, why)) format = nullptr;
    if (!format) throw InputError(path + ": cannot read image: " + why);
    oiio_module();  // loaded here, before the child starts
    // The decoding: the image's header, its pixels and why not.
    auto decode = [&](ImageHeader& h, std::vector<float>& pixels) {
        h = ImageHeader{};
        ImageFile in(path, bytes.data(), bytes.size(), format->reader, &why);
        if (in && uint64_t(in.width) * uint64_t(in.height) * uint64_t(in.channels) > kMaxImageValues) {
            why = std::to_string(in.width) + " x " + std::to_string(in.height) + " x " + std::to_string(in.channels) +
                  " values is more than 2^32";
        } else if (in && in.width > 0 && in.height > 0 && in.channels > 0) {
            pixels.resize(size_t(in.width) * in.height * in.channels);
            if (in.read_image(in.channels, pixels.data(), why)) h = {in.width, in.height, in.channels, 0};
        } else if (in) {
            why = "an empty image";
        }
        why.resize(std::min<size_t>(why.size(), 4096));
        h.why_bytes = uint32_t(h.width ? 0 : why.size());
    };
    if (!kDecodeInChild) {
        ImageHeader h;
        Image img;
        decode(h, img.pixels);
        if (!h.width) throw InputError(path + ": cannot read image: " + why);
        img.width = h.width, img.height = h.height, img.channels = h.channels;
        return img;
    }
    // Decoded in a child process (a decoder that crashes, hangs or takes all memory fails
    // this call, and its messages and leaks stay there): the header, then the pixels.
    ChildProcess child(path + ": the image decoder", import_memory(), import_seconds(size), [&](int fd) {
        ImageHeader h;
        std::vector<float> pixels;
        decode(h, pixels);
        return write_all(fd, &h, sizeof h) && write_all(fd, why.data(), h.why_bytes) &&
                       write_all(fd, pixels.data(), h.width ? pixels.size() * sizeof(float) : 0)
                   ? 0
                   : 3;
    });
    ImageHeader h{};
    bool complete = child.read(&h, sizeof h) && h.width >= 0 && h.height >= 0 && h.channels >= 0 &&
                    uint64_t(h.width) * uint64_t(h.height) * uint64_t(h.channels) <= kMaxImageValues &&
                    h.why_bytes <= 4096;
    why.assign(complete ? h.why_bytes : 0, '\0');
    complete = complete && child.read(why.data(), why.size());
    Image img(complete ? h.width : 0, complete ? h.height : 0, complete ? h.channels : 0);
    complete = complete && child.read(img.pixels.data(), img.pixels.size() * sizeof(float));
    const int status = child.finish();
    const std::string failure = child.failure(status);
    if (!failure.empty()) throw InputError(path + ": the image decoder " + failure);
    if (!complete) throw InputError(path + ": the image decoder failed on this file");
    if (img.pixels.empty()) throw InputError(path + ": cannot read image: " + why);
    return img;
}

}  // namespace clshade
