// texture.cpp: a model's textures, read in the caller's process after the import child
// has named them (assimp_import.cpp): image files inside the model's folder tree or the
// images embedded in the file, decoded with OpenImageIO (its module, oiio_module.hpp); and the box-filtered mip chain
// the renderers sample. A texture that cannot be used is a warning, and its part renders
// untextured. A reference outside the model's folder tree is not read (a warning too,
// so that a model with one stray path still renders).
#include "scene/texture.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <tuple>

#include "clshade/errors.hpp"
#include "io/oiio_module.hpp"
#include "scene/scene_internal.hpp"

namespace clshade {
namespace fs = std::filesystem;

int mip_levels(int width, int height) {
    int levels = 1;
    while ((std::max(width, height) >> levels) > 0) ++levels;
    return levels;
}

glm::ivec2 mip_size(int width, int height, int level) {
    return glm::ivec2(std::max(1, width >> level), std::max(1, height >> level));
}

MipChain build_mip_chain(const Texture& t) {
    MipChain c;
    const int levels = mip_levels(t.width, t.height);
    c.texels = t.texels;
    c.size.push_back(glm::ivec2(t.width, t.height));
    c.offset.push_back(0);
    for (int l = 1; l < levels; ++l) {
        const glm::ivec2 from = c.size.back(), to = mip_size(t.width, t.height, l);
        const uint64_t src = c.offset.back();
        c.offset.push_back(c.texels.size());
        c.size.push_back(to);
        auto at = [&](int i, int j) {
            return c.texels[src + uint64_t(std::min(j, from.y - 1)) * from.x + std::min(i, from.x - 1)];
        };
        for (int j = 0; j < to.y; ++j) {
            for (int i = 0; i < to.x; ++i) {
                glm::vec4 sum =
                    (at(2 * i, 2 * j) + at(2 * i + 1, 2 * j)) + (at(2 * i, 2 * j + 1) + at(2 * i + 1, 2 * j + 1));
                c.texels.push_back(sum * 0.25f);
            }
        }
    }
    return c;
}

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

// A JPEG (FF D8 FF) cut short: no end-of-image marker (FF D9) after its first scan
// (FF DA). In the entropy-coded data every FF is followed by 00 or a restart marker, so
// FF D9 there is the real end. libjpeg reads such a file with the missing part grey and
// only a warning, which OpenImageIO does not pass on; a cut PNG fails to read.
bool truncated_jpeg(const std::string& b) {
    if (b.compare(0, 3, "\xFF\xD8\xFF") != 0) return false;
    const size_t scan = b.find("\xFF\xDA", 2);
    return scan == std::string::npos || b.find("\xFF\xD9", scan + 2) == std::string::npos;
}

// The same of a file (read whole only if it starts as a JPEG).
bool truncated_jpeg_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::string head(3, '\0');
    if (!in.read(head.data(), 3) || head != "\xFF\xD8\xFF") return false;
    return truncated_jpeg(head + std::string(std::istreambuf_iterator<char>(in), {}));
}

// The file image reader: null and `why` set if the image cannot be used; `changes` says
// what was changed on the way (read smaller, being too large; texels clamped).
std::shared_ptr<Texture> decode(const std::string& name, const std::string* bytes, std::string& why,
                                std::string& changes, const std::string& format = "") {
    if (bytes ? truncated_jpeg(*bytes) : truncated_jpeg_file(name)) {
        why = "the JPEG is cut short (no end-of-image marker after its image data)";
        return nullptr;
    }
    ImageFile in(name, bytes ? bytes->data() : nullptr, bytes ? bytes->size() : 0, format, &why);
    if (!in) return nullptr;
    const int w = in.width, h = in.height, n = in.channels;
    if (w < 1 || h < 1 || n < 1 || in.depth != 1) {
        why = "not a 2D image";
        return nullptr;
    }
    // Over the limits: read downscaled by the least power of two 2^k that fits, each
    // texel the mean of a 2^k x 2^k block (the rows and columns past the last whole
    // block dropped, as the mip chain's odd sides are), one scanline at a time.
    int k = 0;
    auto fits = [](int64_t a, int64_t b) {
        return a <= kMaxTextureSize && b <= kMaxTextureSize && uint64_t(a) * uint64_t(b) <= kMaxTextureTexels;
    };
    while (!fits(int64_t(w) >> k, int64_t(h) >> k)) ++k;
    const int out_w = w >> k, out_h = h >> k;
    if (out_w < 1 || out_h < 1) {
        why = "it is " + std::to_string(w) + " x " + std::to_string(h) +
              " texels, too narrow to downscale to at most " + std::to_string(kMaxTextureSize) + " on a side";
        return nullptr;
    }
    const int channels = std::min(n, 4);
    std::vector<float> data(size_t(out_w) * out_h * channels);  // top row first, as in the file
    if (k == 0) {
        if (!in.read_image(channels, data.data(), why)) return nullptr;
    } else {
        std::vector<float> row(size_t(w) * n);
        const float scale = 1.0f / float(int64_t(1) << (2 * k));
        for (int y = 0; y < (out_h << k); ++y) {
            if (!in.read_scanline(y, row.data(), why)) return nullptr;
            float* to = &data[size_t(y >> k) * out_w * channels];
            for (int x = 0; x < (out_w << k); ++x)
                for (int c = 0; c < channels; ++c) to[size_t(x >> k) * channels + c] += row[size_t(x) * n + c] * scale;
        }
        changes = "it is " + std::to_string(w) + " x " + std::to_string(h) + " texels, over the limits (" +
                  std::to_string(kMaxTextureSize) + " on a side, " + std::to_string(kMaxTextureTexels) +
                  " texels); read downscaled to " + std::to_string(out_w) + " x " + std::to_string(out_h);
    }
    auto t = std::make_shared<Texture>();
    t->width = out_w;
    t->height = out_h;
    t->texels.resize(size_t(out_w) * out_h);
    // Files store the top row first; row 0 of a Texture is the bottom row (t = 0).
    for (int y = 0; y < out_h; ++y) {
        for (int x = 0; x < out_w; ++x) {
            const float* p = &data[(size_t(out_h - 1 - y) * out_w + x) * channels];
            glm::vec4 c = channels >= 3 ? glm::vec4(p[0], p[1], p[2], channels == 4 ? p[3] : 1.0f)
                                        : glm::vec4(p[0], p[0], p[0], channels == 2 ? p[1] : 1.0f);
            t->texels[size_t(y) * out_w + x] = c;
        }
    }
    if (const size_t clamped = clamp_texels(*t)) {
        changes += (changes.empty() ? "" : "; ") + std::to_string(clamped) +
                   " texel channels were NaN (read as 0) or beyond +-65504 (clamped to it)";
    }
    return t;
}

// An embedded image: a compressed file (its format from the hint or its first bytes)
// or raw BGRA8 texels.
std::shared_ptr<Texture> decode_embedded(const EmbeddedImage& e, std::string& why, std::string& changes) {
    if (e.height != 0) {
        if (e.width < 1 || e.width > uint32_t(kMaxTextureSize) || e.height > uint32_t(kMaxTextureSize) ||
            uint64_t(e.width) * e.height > kMaxTextureTexels || e.bytes.size() != size_t(e.width) * e.height * 4) {
            why = "raw texels over the limits or of the wrong size";
            return nullptr;
        }
        auto t = std::make_shared<Texture>();
        t->width = int(e.width);
        t->height = int(e.height);
        t->texels.resize(size_t(e.width) * e.height);
        const auto* p = reinterpret_cast<const unsigned char*>(e.bytes.data());
        for (uint32_t y = 0; y < e.height; ++y)
            for (uint32_t x = 0; x < e.width; ++x) {
                const unsigned char* b = p + (size_t(e.height - 1 - y) * e.width + x) * 4;
                t->texels[size_t(y) * e.width + x] = glm::vec4(b[2], b[1], b[0], b[3]) / 255.0f;
            }
        return t;
    }
    std::string ext = e.hint;
    if (ext.empty() || ext == "jpeg") {
        ext = e.bytes.compare(0, 2, "\xFF\xD8") == 0 ? "jpg" : e.bytes.compare(0, 4, "\x89PNG") == 0 ? "png" : ext;
    }
    for (char& c : ext)
        if (!std::isalnum((unsigned char)c)) c = '_';
    if (ext.empty()) ext = "png";
    return decode("embedded." + ext, &e.bytes, why, changes, ext);
}

// A file the model names in another case than the folder has it (old formats spell
// TEST.PNG for test.png): the one entry of its folder whose name matches it but for
// case, if there is exactly one and it is inside the model's folder; else `file`.
std::string same_name_any_case(const std::string& file, const fs::path& root) {
    auto lower = [](std::string s) {
        for (char& c : s) c = char(std::tolower((unsigned char)c));
        return s;
    };
    const fs::path p(file);
    const std::string want = lower(p.filename().string());
    std::string found;
    std::error_code ec;
    int entries = 0;
    for (fs::directory_iterator it(p.parent_path(), ec), end; !ec && it != end && entries < 100000;
         it.increment(ec), ++entries) {
        if (lower(it->path().filename().string()) != want) continue;
        if (!found.empty()) return file;  // more than one: the file's own name decides
        found = it->path().string();
    }
    std::string resolved;
    return !found.empty() && confined(found, root, resolved) ? resolved : file;
}

}  // namespace

void attach_textures(ImportedMesh& im, const std::string& model, const fs::path& root) {
    Mesh& mesh = im.mesh;
    // One read (and one warning) per image and sampler state.
    std::map<std::tuple<std::string, int32_t, int, int>, std::shared_ptr<const Texture>> cache;
    std::string blend;  // the materials with alpha mode BLEND
    for (size_t k = 0; k < mesh.parts.size() && k < im.textures.size(); ++k) {
        const TextureRef& r = im.textures[k];
        const std::string material = "material " + quote(r.material);
        if (r.blend && blend.find(quote(r.material)) == std::string::npos)
            blend += (blend.empty() ? "" : ", ") + quote(r.material);
        if (r.embedded == kEmbeddedEmpty) {
            mesh.warnings.push_back(model + ": " + material +
                                    ": its texture has no image (an empty data: URI); it renders untextured");
            continue;
        }
        if (r.path.empty()) continue;
        if (!r.has_uvs) {
            mesh.warnings.push_back(model + ": " + material + " has the texture " + quote_path(r.path) +
                                    " but its mesh has no texture coordinates; it renders untextured");
            continue;
        }
        if (r.embedded == kEmbeddedTooLarge) {
            mesh.warnings.push_back(model + ": " + material + ": its embedded texture " + quote_path(r.path) +
                                    " is larger than " + std::to_string(kMaxTextureSize) +
                                    " texels on a side or 256 MiB and is not read; "
                                    "it renders untextured");
            continue;
        }
        std::string file;  // the resolved file; "" for an embedded image
        if (r.embedded < 0) {
            std::string spelt = r.path;
            std::replace(spelt.begin(), spelt.end(), '\\', '/');
            if (spelt.compare(0, 7, "file://") == 0) spelt = spelt.substr(7);
            const bool relative = fs::path(spelt).is_relative();
            if (!confined(relative ? root / spelt : fs::path(spelt), root, file) || !relative) {
                mesh.warnings.push_back(model + ": " + material + ": its texture " + quote_path(r.path) + " (" + file +
                                        ") is outside the model's folder " + root.string() +
                                        " and is not read (a model may only refer to files inside its own folder); "
                                        "it renders untextured");
                continue;
            }
        }
        auto key = std::make_tuple(file, r.embedded, int(r.wrap_s), int(r.wrap_t));
        auto found = cache.find(key);
        if (found == cache.end()) {
            std::string why, changes;
            std::shared_ptr<Texture> t;
            if (r.embedded >= 0) {
                t = decode_embedded(im.embedded[size_t(r.embedded)], why, changes);
            } else {
                std::error_code ec;
                if (!fs::exists(file, ec)) file = same_name_any_case(file, root);
                if (!fs::exists(file, ec))
                    why = "no such file";
                else if (!fs::is_regular_file(file, ec))
                    why = "not a regular file";
                else
                    t = decode(file, nullptr, why, changes);
            }
            if (t) {
                t->wrap_s = r.wrap_s;
                t->wrap_t = r.wrap_t;
                t->source = r.embedded >= 0 ? model + ": embedded texture " + quote_path(r.path) : file;
                if (!changes.empty()) {
                    mesh.warnings.push_back(model + ": " + material + ": its texture " +
                                            (r.embedded >= 0 ? "(embedded) " + quote_path(r.path) : file) + ": " +
                                            changes);
                }
            } else {
                mesh.warnings.push_back(model + ": " + material + ": cannot read its texture " +
                                        (r.embedded >= 0 ? "(embedded) " + quote_path(r.path) : file) + ": " + why +
                                        "; it renders untextured");
            }
            found = cache.emplace(key, std::move(t)).first;
        }
        mesh.parts[k].material.texture = found->second;
    }
    if (!blend.empty()) {
        mesh.warnings.push_back(model + ": alpha mode BLEND (material " + blend + ") renders opaque");
    }
}

}  // namespace clshade
