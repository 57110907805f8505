// texture_decode.cpp: one texture image -> a Texture (texture_decode.hpp), in the
// decoder's child process. The format is the one the bytes and the name agree on
// (read_formats.hpp); the header's size is checked before anything is decoded.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <type_traits>

#include "clshade/errors.hpp"
#include "io/oiio_module.hpp"
#include "io/read_formats.hpp"
#include "scene/texture_decode.hpp"

namespace clshade {
namespace {

// Texels the renderers can take (float files may hold anything): a NaN channel becomes
// 0, one beyond +-kMaxTexelValue (infinities too) is clamped to it. How many changed.
size_t clamp_texels(Texture& t) {
    size_t changed = 0;
    for (glm::vec4& texel : t.texels)
        for (int c = 0; c < 4; ++c) {
            const float v = texel[c];
            const float kept = std::isnan(v) ? 0.0f : std::clamp(v, -kMaxTexelValue, kMaxTexelValue);
            changed += kept != v || std::isnan(v);
            texel[c] = kept;
        }
    return changed;
}

// A JPEG cut short: no end-of-image marker (FF D9) after its first scan (FF DA). In the
// entropy-coded data every FF is followed by 00 or a restart marker, so FF D9 there is
// the real end. libjpeg reads such a file with the missing part grey and only a
// warning, which OpenImageIO does not pass on; a cut PNG fails to read.
bool truncated_jpeg(const std::string& b) {
    const size_t scan = b.find("\xFF\xDA", 2);
    return scan == std::string::npos || b.find("\xFF\xD9", scan + 2) == std::string::npos;
}

// Files store the top row first; row 0 of a Texture is the bottom row (t = 0). `data`:
// w x h pixels of `channels` (1 to 4) floats or 8-bit values (into `rgba8`).
template <typename T>
std::shared_ptr<Texture> texture_of(const std::vector<T>& data, int w, int h, int channels) {
    using Texel = std::conditional_t<std::is_same_v<T, float>, glm::vec4, glm::u8vec4>;
    const T one = std::is_same_v<T, float> ? T(1) : T(255);
    std::vector<Texel> texels(size_t(w) * h);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const T* p = &data[(size_t(h - 1 - y) * w + x) * channels];
            texels[size_t(y) * w + x] = channels >= 3 ? Texel(p[0], p[1], p[2], channels == 4 ? p[3] : one)
                                                      : Texel(p[0], p[0], p[0], channels == 2 ? p[1] : one);
        }
    }
    auto t = std::make_shared<Texture>();
    t->width = w;
    t->height = h;
    if constexpr (std::is_same_v<T, float>)
        t->texels = std::move(texels);
    else
        t->rgba8 = std::move(texels);
    return t;
}

// The image `in` read into `data` (out_w x out_h pixels of its first `channels`, top
// row first): whole (k == 0), or downscaled by 2^k, each pixel the mean of a 2^k x 2^k
// block (float: summed in order, each value scaled by 4^-k; 8-bit: the rounded mean),
// one scanline at a time.
template <typename T>
bool read_pixels(ImageFile& in, int k, int out_w, int out_h, int channels, std::vector<T>& data, std::string& why) {
    data.assign(size_t(out_w) * out_h * channels, T(0));
    if (k == 0) return in.read_image(channels, data.data(), why);
    using Sum = std::conditional_t<std::is_same_v<T, float>, float, uint64_t>;
    const int n = in.channels;
    std::vector<T> row(size_t(in.width) * n);
    std::vector<Sum> sum(size_t(out_w) * channels);
    const float scale = 1.0f / float(int64_t(1) << (2 * k));
    for (int y = 0; y < (out_h << k); ++y) {
        if (!in.read_scanline(y, row.data(), why)) return false;
        for (int x = 0; x < (out_w << k); ++x)
            for (int c = 0; c < channels; ++c) {
                if constexpr (std::is_same_v<T, float>)
                    sum[size_t(x >> k) * channels + c] += row[size_t(x) * n + c] * scale;
                else
                    sum[size_t(x >> k) * channels + c] += row[size_t(x) * n + c];
            }
        if (((y + 1) >> k) << k != y + 1) continue;  // not the block's last row
        T* to = &data[size_t(y >> k) * out_w * channels];
        for (size_t i = 0; i < sum.size(); ++i) {
            if constexpr (std::is_same_v<T, float>)
                to[i] = sum[i];
            else
                to[i] = T((sum[i] + (uint64_t(1) << (2 * k - 1))) >> (2 * k));
            sum[i] = 0;
        }
    }
    return true;
}

// An image file's bytes -> its texels, within `max_texels`. `content_only`: an embedded
// image (its format from its bytes alone).
std::shared_ptr<Texture> decode_bytes(const std::string& name, const std::string& bytes, bool content_only,
                                      const DecodeLimits& limit, std::string& why, std::string& changes) {
    const uint64_t max_texels = limit.texels;
    const ReadFormat* format = readable_format(name, bytes, content_only, why);
    if (!format) return nullptr;
    if (std::string(format->reader) == "jpeg" && truncated_jpeg(bytes)) {
        why = "the JPEG is cut short (no end-of-image marker after its image data)";
        return nullptr;
    }
    if (!header_readable(*format, bytes, why)) return nullptr;
    uint64_t declared_w = 0, declared_h = 0;
    if (declared_size(*format, bytes, declared_w, declared_h) && declared_w * declared_h > limit.decoded) {
        why = "its header declares " + std::to_string(declared_w) + " x " + std::to_string(declared_h) +
              " texels; at most " + std::to_string(limit.decoded) + " are decoded";
        return nullptr;
    }
    ImageFile in(name, bytes.data(), bytes.size(), format->reader, &why);
    if (!in) return nullptr;
    const int w = in.width, h = in.height, n = in.channels;
    if (w < 1 || h < 1 || n < 1 || in.depth != 1) {
        why = "not a 2D image";
        return nullptr;
    }
    if (uint64_t(w) * uint64_t(h) > limit.decoded || n > kMaxTextureChannels ||
        uint64_t(w) * uint64_t(n) > kMaxDecodedRow) {
        why = "it is " + std::to_string(w) + " x " + std::to_string(h) + " texels of " + std::to_string(n) +
              " channels; at most " + std::to_string(limit.decoded) + " texels of at most " +
              std::to_string(kMaxTextureChannels) + " channels, " + std::to_string(kMaxDecodedRow) +
              " values a row, are decoded";
        return nullptr;
    }
    // Over the limits: read downscaled by the least power of two 2^k that fits, each
    // texel the mean of a 2^k x 2^k block (the rows and columns past the last whole
    // block dropped, as the mip chain's odd sides are), one scanline at a time.
    int k = 0;
    auto fits = [&](int64_t a, int64_t b) {
        return a <= kMaxTextureSize && b <= kMaxTextureSize && uint64_t(a) * uint64_t(b) <= max_texels;
    };
    while ((int64_t(w) >> k) > 0 && !fits(int64_t(w) >> k, int64_t(h) >> k)) ++k;
    const int out_w = w >> k, out_h = h >> k;
    const std::string limits = std::to_string(kMaxTextureSize) + " on a side, " +
                               std::to_string(std::min(max_texels, kMaxTextureTexels)) + " texels" +
                               (max_texels < kMaxTextureTexels
                                    ? " (what is left of the model's " + std::to_string(kMaxModelTextureTexels) + ")"
                                    : "");
    if (out_w < 1 || out_h < 1) {
        why = "it is " + std::to_string(w) + " x " + std::to_string(h) +
              " texels, too narrow to downscale to at most " + limits;
        return nullptr;
    }
    const int channels = std::min(n, 4);
    std::shared_ptr<Texture> t;
    if (in.is_8bit) {
        std::vector<unsigned char> data;
        if (!read_pixels(in, k, out_w, out_h, channels, data, why)) return nullptr;
        t = texture_of(data, out_w, out_h, channels);
    } else {
        std::vector<float> data;
        if (!read_pixels(in, k, out_w, out_h, channels, data, why)) return nullptr;
        t = texture_of(data, out_w, out_h, channels);
    }
    if (k > 0) {
        changes = "it is " + std::to_string(w) + " x " + std::to_string(h) + " texels, over the limits (" + limits +
                  "); read downscaled to " + std::to_string(out_w) + " x " + std::to_string(out_h);
    }
    if (const size_t clamped = clamp_texels(*t)) {
        changes += (changes.empty() ? "" : "; ") + std::to_string(clamped) +
                   " texel channels were NaN (read as 0) or beyond +-65504 (clamped to it)";
    }
    return t;
}

// Raw BGRA8 texels embedded in the model, top row first.
std::shared_ptr<Texture> decode_raw(const EmbeddedImage& e, uint64_t max_texels, std::string& why) {
    if (e.width < 1 || e.width > uint32_t(kMaxTextureSize) || e.height > uint32_t(kMaxTextureSize) ||
        uint64_t(e.width) * e.height > std::min(max_texels, kMaxTextureTexels) ||
        e.bytes.size() != size_t(e.width) * e.height * 4) {
        why = "raw texels over the limits or of the wrong size";
        return nullptr;
    }
    std::vector<unsigned char> rgba(size_t(e.width) * e.height * 4);
    for (size_t i = 0; i < rgba.size(); i += 4) {
        for (int c = 0; c < 4; ++c) rgba[i + c] = (unsigned char)e.bytes[i + (c < 3 ? 2 - c : 3)];
    }
    return texture_of(rgba, int(e.width), int(e.height), 4);
}

// The whole of a texture file (a regular file of at most kMaxTextureFileBytes).
bool read_file(const std::string& path, std::string& bytes, std::string& why) {
    std::error_code ec;
    const uint64_t size = std::filesystem::file_size(path, ec);
    if (ec || !std::filesystem::is_regular_file(path, ec)) {
        why = "not a regular file";
        return false;
    }
    if (size > kMaxTextureFileBytes) {
        why = "a file of " + std::to_string(size) + " bytes; at most " + std::to_string(kMaxTextureFileBytes) +
              " are read";
        return false;
    }
    bytes.resize(size_t(size));
    std::ifstream in(path, std::ios::binary);
    if (!in.read(bytes.data(), std::streamsize(size))) {
        why = "a read failed";
        return false;
    }
    return true;
}

}  // namespace

DecodedTexture decode_texture(const TextureSource& source, const DecodeLimits& limit) {
    DecodedTexture d;
    const uint64_t max_texels = limit.texels;
    if (max_texels == 0) {
        d.why = "the model's textures already have " + std::to_string(kMaxModelTextureTexels) +
                " texels, the most one model's may have";
        return d;
    }
    try {
        if (source.embedded && source.embedded->height != 0) {
            d.texture = decode_raw(*source.embedded, max_texels, d.why);
        } else if (source.embedded) {
            d.texture = decode_bytes("embedded image", source.embedded->bytes, true, limit, d.why, d.changes);
        } else {
            std::string bytes;
            if (read_file(source.file, bytes, d.why))
                d.texture = decode_bytes(source.file, bytes, false, limit, d.why, d.changes);
        }
    } catch (const std::bad_alloc&) {
        throw;
    } catch (const std::exception& e) {
        d = DecodedTexture{};
        d.why = std::string("the image decoder failed: ") + e.what();
    }
    return d;
}

}  // namespace clshade
