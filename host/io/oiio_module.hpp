// oiio_module.hpp (internal): what clshade asks of OpenImageIO, across the boundary of
// the module libclshade_oiio.so (host/io/oiio_module.cpp).
//
// OpenImageIO and its ~260 shared libraries take 0.2 s to load, longer than the rest of
// a warm `clshade render`; so the library does not link it. PNG files are written with
// libpng in the core (codec.cpp); every other format, and every read, goes through this
// module, opened with dlopen the first time one is needed. Failures come back as
// messages in `why`: no exception crosses the boundary.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace clshade {

struct OiioReader;  // an open image file, the module's

// Raised whenever the table below changes, so that a stale module is refused.
constexpr int kOiioModuleAbi = 3;

struct OiioModule {
    int abi;
    // Encode width x height pixels (`stride` channels per pixel in memory, the first
    // `channels` written; float or 8-bit) as a file of `format` ("jpg", "exr", ...).
    bool (*encode)(const std::string& format, const std::string& name, int width, int height, int channels, int stride,
                   bool is_float, const void* data, std::vector<unsigned char>& out, std::string& why);
    // Open the `size` bytes of a file (`name`, for messages) in memory, which must outlive
    // the reader, with the reader named `format` (read_formats.hpp) and no other; null
    // and `why` set if it cannot be read.
    OiioReader* (*open)(const std::string& name, const void* bytes, size_t size, const std::string& format,
                        std::string& why);
    // The image's size, channels and depth (1 for a 2D image), and whether its file
    // stores 8 bits a channel.
    void (*spec)(const OiioReader* reader, int& width, int& height, int& channels, int& depth, bool& is_8bit);
    // The first `channels` channels of every pixel, top row first, as 8-bit values
    // (`as_8bit`) or float.
    bool (*read_image)(OiioReader* reader, int channels, bool as_8bit, void* data, std::string& why);
    // Row y, every channel, as 8-bit values or float.
    bool (*read_scanline)(OiioReader* reader, int y, bool as_8bit, void* row, std::string& why);
    void (*close)(OiioReader* reader);
};

// The module's entry point: extern "C" const OiioModule* clshade_oiio_module();
inline constexpr const char* kOiioModuleEntry = "clshade_oiio_module";

// The module, loaded on the first call (thread-safe). Throws Error naming the places
// looked in when it cannot be found or loaded.
const OiioModule& oiio_module();

// An open image file, closed on scope exit. Throws InputError "<name>: cannot read
// image: <why>" when it cannot be opened and `why` is null; else sets *why and leaves
// the reader empty.
class ImageFile {
  public:
    ImageFile(const std::string& name, const void* bytes, size_t size, const std::string& format,
              std::string* why = nullptr);
    ~ImageFile();
    ImageFile(const ImageFile&) = delete;
    ImageFile& operator=(const ImageFile&) = delete;
    explicit operator bool() const { return reader_ != nullptr; }
    int width = 0, height = 0, channels = 0, depth = 0;
    bool is_8bit = false;  // the file stores 8 bits a channel
    bool read_image(int channels, float* data, std::string& why);
    bool read_image(int channels, unsigned char* data, std::string& why);
    bool read_scanline(int y, float* row, std::string& why);
    bool read_scanline(int y, unsigned char* row, std::string& why);

  private:
    static const OiioModule& module_or_why(std::string* why);
    const OiioModule& m_;
    OiioReader* reader_ = nullptr;
};

}  // namespace clshade
