// image_codec.cpp: the image codecs of the core library: PNG encoding with libpng, and
// the OpenImageIO module (oiio_module.hpp) loaded on first use.
#include <dlfcn.h>
#include <png.h>

#include <csetjmp>
#include <filesystem>
#include <mutex>

#include "clshade/errors.hpp"
#include "io/image_codec.hpp"
#include "io/oiio_module.hpp"

namespace clshade {
namespace {

namespace fs = std::filesystem;

// Where the module may be: beside the binary that holds this code (the shared library,
// or an executable or Python module it is linked into), where `make install` puts it,
// and the build tree.
std::vector<std::string> module_places() {
    std::vector<std::string> places;
    Dl_info info{};
    std::error_code ec;
    if (dladdr(reinterpret_cast<void*>(&module_places), &info) && info.dli_fname) {
        fs::path self = info.dli_fname;
        if (!self.is_absolute()) self = fs::read_symlink("/proc/self/exe", ec);
        if (!ec) places.push_back((fs::weakly_canonical(self, ec).parent_path() / kOiioModuleFile).string());
    }
    places.push_back(std::string(CLSHADE_MODULE_INSTALL_DIR) + "/" + kOiioModuleFile);
    places.push_back(std::string(CLSHADE_MODULE_BUILD_DIR) + "/" + kOiioModuleFile);
    return places;
}

const OiioModule* load_module(std::string& why) {
    for (const std::string& place : module_places()) {
        std::error_code ec;
        if (!fs::exists(place, ec)) {
            why += "\n  " + place + ": not there";
            continue;
        }
        void* handle = dlopen(place.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            why += "\n  " + place + ": " + dlerror();
            continue;
        }
        auto entry = reinterpret_cast<const OiioModule* (*)()>(dlsym(handle, kOiioModuleEntry));
        const OiioModule* m = entry ? entry() : nullptr;
        if (m && m->abi == kOiioModuleAbi) return m;  // kept loaded for the process
        why += "\n  " + place + ": not a module of this clshade build";
        dlclose(handle);
    }
    return nullptr;
}

struct PngOut {
    std::vector<unsigned char>* bytes;
    std::string error;
};

void png_append(png_structp png, png_bytep data, png_size_t n) {
    auto* out = static_cast<PngOut*>(png_get_io_ptr(png));
    try {
        out->bytes->insert(out->bytes->end(), data, data + n);
    } catch (const std::bad_alloc&) {
        png_error(png, "out of memory");  // no C++ exception through libpng's frames
    }
}

void png_fail(png_structp png, png_const_charp message) {
    static_cast<PngOut*>(png_get_error_ptr(png))->error = message;
    png_longjmp(png, 1);
}

void png_ignore(png_structp, png_const_charp) {}

}  // namespace

namespace {

// The module, or null with the reason.
const OiioModule* find_module(std::string& reason) {
    static std::once_flag once;
    static const OiioModule* module = nullptr;
    static std::string why;
    std::call_once(once, [] { module = load_module(why); });
    if (!module) {
        reason = std::string(
                     "reading images, and writing them in formats other than PNG, needs clshade's "
                     "OpenImageIO module ") +
                 kOiioModuleFile + ", which could not be loaded:" + why;
    }
    return module;
}

// A table that fails every call, for an ImageFile whose caller takes the reason.
const OiioModule kNoModule{kOiioModuleAbi, nullptr, nullptr, nullptr, nullptr, nullptr, [](OiioReader*) {}};

}  // namespace

const OiioModule& oiio_module() {
    std::string why;
    if (const OiioModule* m = find_module(why)) return *m;
    throw Error(why);
}

const OiioModule& ImageFile::module_or_why(std::string* why) {
    std::string reason;
    if (const OiioModule* m = find_module(reason)) return *m;
    if (!why) throw Error(reason);
    *why = reason;
    return kNoModule;
}

ImageFile::ImageFile(const std::string& name, const void* bytes, size_t size, const std::string& format,
                     std::string* why)
    : m_(module_or_why(why)) {
    if (&m_ == &kNoModule) return;  // no module: *why says so
    std::string error;
    reader_ = m_.open(name, bytes, size, format, error);
    if (!reader_) {
        if (!why) throw InputError(name + ": cannot read image: " + error);
        *why = error;
        return;
    }
    m_.spec(reader_, width, height, channels, depth, is_8bit);
}

ImageFile::~ImageFile() {
    if (reader_) m_.close(reader_);
}

bool ImageFile::read_image(int n, float* data, std::string& why) { return m_.read_image(reader_, n, false, data, why); }

bool ImageFile::read_image(int n, unsigned char* data, std::string& why) {
    return m_.read_image(reader_, n, true, data, why);
}

bool ImageFile::read_scanline(int y, float* row, std::string& why) {
    return m_.read_scanline(reader_, y, false, row, why);
}

bool ImageFile::read_scanline(int y, unsigned char* row, std::string& why) {
    return m_.read_scanline(reader_, y, true, row, why);
}

std::vector<unsigned char> encode_png(int width, int height, int channels, const unsigned char* data) {
    static const int kColourTypes[5] = {0, PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                                        PNG_COLOR_TYPE_RGB_ALPHA};
    if (channels < 1 || channels > 4) throw Error("PNG holds 1 to 4 channels, not " + std::to_string(channels));
    std::vector<unsigned char> bytes;
    PngOut out{&bytes, {}};
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &out, png_fail, png_ignore);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!info) {
        png_destroy_write_struct(&png, nullptr);
        throw Error("PNG: out of memory");
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        throw Error("PNG: " + out.error);
    }
    png_set_write_fn(png, &out, png_append, nullptr);
    png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), 8, kColourTypes[channels], PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < height; ++y) png_write_row(png, data + size_t(y) * width * channels);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return bytes;
}

}  // namespace clshade
