// texture.cpp: a model's textures, found after the import child has named them
// (assimp_import.cpp): image files inside the model's folder tree or the images
// embedded in the file, decoded in children of their own (texture_decode.hpp); and the
// box-filtered mip chain the renderers sample. A texture that cannot be used is a
// warning, and its part renders untextured. A reference outside the model's folder tree
// is not read (a warning too, so that a model with one stray path still renders).
#include "scene/texture.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <tuple>

#include "clshade/errors.hpp"
#include "scene/scene_internal.hpp"
#include "scene/texture_decode.hpp"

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

namespace {

glm::vec4 mean4(const glm::vec4& a, const glm::vec4& b, const glm::vec4& c, const glm::vec4& d) {
    return ((a + b) + (c + d)) * 0.25f;
}
glm::u8vec4 mean4(const glm::u8vec4& a, const glm::u8vec4& b, const glm::u8vec4& c, const glm::u8vec4& d) {
    return glm::u8vec4((glm::uvec4(a) + glm::uvec4(b) + glm::uvec4(c) + glm::uvec4(d) + 2u) / 4u);
}

// Levels 1... of `texels` (level 0, width x height, already there) appended to it.
template <typename T>
void add_levels(MipChain& c, std::vector<T>& texels, int width, int height) {
    const int levels = mip_levels(width, height);
    for (int l = 1; l < levels; ++l) {
        const glm::ivec2 from = c.size.back(), to = mip_size(width, height, l);
        const uint64_t src = c.offset.back();
        c.offset.push_back(texels.size());
        c.size.push_back(to);
        auto at = [&](int i, int j) {
            return texels[src + uint64_t(std::min(j, from.y - 1)) * from.x + std::min(i, from.x - 1)];
        };
        for (int j = 0; j < to.y; ++j)
            for (int i = 0; i < to.x; ++i)
                texels.push_back(
                    mean4(at(2 * i, 2 * j), at(2 * i + 1, 2 * j), at(2 * i, 2 * j + 1), at(2 * i + 1, 2 * j + 1)));
    }
}

}  // namespace

MipChain build_mip_chain(const Texture& t) {
    MipChain c;
    c.size.push_back(glm::ivec2(t.width, t.height));
    c.offset.push_back(0);
    if (t.is_8bit()) {
        c.rgba8 = t.rgba8;
        add_levels(c, c.rgba8, t.width, t.height);
    } else {
        c.texels = t.texels;
        add_levels(c, c.texels, t.width, t.height);
    }
    return c;
}

namespace {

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

const char* slot_name(int slot) {
    const char* names[kTextureSlots] = {"texture", "metallic-roughness texture", "emissive texture",
                                        "occlusion texture"};
    return slot >= 0 && slot < kTextureSlots ? names[slot] : "texture";
}

std::shared_ptr<const Texture>& slot_texture(Material& m, int slot) {
    switch (slot) {
        case kSlotMetallicRoughness:
            return m.metallic_roughness_texture;
        case kSlotEmissive:
            return m.emissive_texture;
        case kSlotOcclusion:
            return m.occlusion_texture;
        default:
            return m.texture;
    }
}

void attach_textures(ImportedMesh& im, const std::string& model, const fs::path& root, const std::string& folder) {
    Mesh& mesh = im.mesh;
    const size_t parts = std::min(mesh.parts.size(), im.textures.size()), uses = parts * kTextureSlots;
    std::error_code ec;
    const fs::path model_dir = fs::weakly_canonical(fs::absolute(model, ec), ec).parent_path();
    // Each use (a part's slot, k = part * kTextureSlots + slot): an image to decode (one
    // per file or embedded image), or a warning why there is none; then the images
    // decoded together.
    std::vector<TextureSource> sources;
    std::map<std::pair<std::string, int32_t>, size_t> source_of;
    std::vector<std::string> found(uses);  // per use: "" or a warning
    std::vector<size_t> image(uses, SIZE_MAX);
    std::vector<std::string> shown(uses);  // per use: its image's name in messages
    std::string blend;                     // the materials with alpha mode BLEND
    // Each warning once, however many parts share the material.
    std::set<std::string> said;
    auto warn = [&](const std::string& w) {
        if (said.insert(w).second) mesh.warnings.push_back(w);
    };
    for (size_t k = 0; k < uses; ++k) {
        const PartTextures& part = im.textures[k / kTextureSlots];
        const TextureRef& r = part.slot[k % kTextureSlots];
        const std::string material = "material " + quote(part.material), its = slot_name(int(k % kTextureSlots));
        const std::string without = k % kTextureSlots == kSlotBaseColour ? "untextured" : "without it";
        if (k % kTextureSlots == 0 && part.blend && blend.find(quote(part.material)) == std::string::npos)
            blend += (blend.empty() ? "" : ", ") + quote(part.material);
        if (r.embedded == kEmbeddedEmpty) {
            found[k] =
                model + ": " + material + ": its " + its + " has no image (an empty data: URI); it renders " + without;
            continue;
        }
        if (r.path.empty()) continue;
        if (r.tex_coord != 0) {
            warn(model + ": " + material + ": its " + its + " reads texture coordinate set " +
                 std::to_string(r.tex_coord) + ", which clshade does not read yet; set 0 is used");
        }
        if (!part.has_uvs) {
            found[k] = model + ": " + material + " has the " + its + " " + quote_path(r.path) +
                       " but its mesh has no texture coordinates; it renders " + without;
            continue;
        }
        if (r.embedded == kEmbeddedTooLarge) {
            found[k] = model + ": " + material + ": its embedded " + its + " " + quote_path(r.path) +
                       " is larger than " + std::to_string(kMaxTextureSize) +
                       " texels on a side or 256 MiB and is not read; it renders " + without;
            continue;
        }
        std::string file;  // the resolved file; "" for an embedded image
        if (r.embedded < 0) {
            std::string spelt = r.path;
            std::replace(spelt.begin(), spelt.end(), '\\', '/');
            if (spelt.compare(0, 7, "file://") == 0) spelt = spelt.substr(7);
            // Blender's "//": relative to the .blend file.
            if (lower_extension(model) == ".blend" && spelt.compare(0, 2, "//") == 0) spelt = spelt.substr(2);
            // A Windows absolute path (a drive letter) is another machine's: its file
            // name is looked for in the model's folder.
            if (spelt.size() > 2 && std::isalpha((unsigned char)spelt[0]) && spelt[1] == ':' && spelt[2] == '/') {
                const std::string name = fs::path(spelt).filename().string();
                warn(model + ": " + material + ": its " + its + " " + quote_path(r.path) +
                     " is a Windows absolute path; looked for as " + quote_path(name) + " in the model's folder");
                spelt = name;
            }
            // Relative to the model's folder; an absolute path only inside an asset root.
            const bool relative = fs::path(spelt).is_relative();
            if (!confined(relative ? model_dir / spelt : fs::path(spelt), root, file) ||
                (!relative && root == model_dir)) {
                found[k] = model + ": " + material + ": its " + its + " " + quote_path(r.path) + " (" + file +
                           ") is outside " + folder +
                           " and is not read (a model may only refer to files inside its own folder, or inside "
                           "the asset root it is given); it renders " +
                           without;
                continue;
            }
            std::error_code ec;
            if (!fs::exists(file, ec)) file = same_name_any_case(file, root);
            const char* why = !fs::exists(file, ec)            ? "no such file"
                              : !fs::is_regular_file(file, ec) ? "not a regular file"
                                                               : nullptr;
            if (why) {
                found[k] = model + ": " + material + ": cannot read its " + its + " " + file + ": " + why +
                           "; it renders " + without;
                continue;
            }
        }
        shown[k] = r.embedded >= 0 ? "(embedded) " + quote_path(r.path) : file;
        auto [at, added] = source_of.emplace(std::make_pair(file, r.embedded), sources.size());
        if (added) {
            TextureSource s{file, r.embedded >= 0 ? &im.embedded[size_t(r.embedded)] : nullptr, 0};
            std::error_code ec;
            const uint64_t size = s.embedded ? s.embedded->bytes.size() : fs::file_size(file, ec);
            s.bytes = ec ? 0 : size;  // the deadline's share; the child finds the error
            sources.push_back(std::move(s));
        }
        image[k] = at->second;
    }
    std::vector<DecodedTexture> decoded = decode_textures(sources);

    // One texture (and one warning) per image and sampler state, in the parts' order.
    std::map<std::tuple<size_t, int, int>, std::shared_ptr<const Texture>> textures;
    std::vector<bool> told(sources.size()), claimed(sources.size());
    for (size_t k = 0; k < uses; ++k) {
        if (!found[k].empty()) warn(found[k]);
        if (image[k] == SIZE_MAX) continue;
        const PartTextures& part = im.textures[k / kTextureSlots];
        const TextureRef& r = part.slot[k % kTextureSlots];
        DecodedTexture& d = decoded[image[k]];
        const std::string material = "material " + quote(part.material), its = slot_name(int(k % kTextureSlots));
        const std::string without = k % kTextureSlots == kSlotBaseColour ? "untextured" : "without it";
        if (!told[image[k]]) {
            told[image[k]] = true;
            if (!d.texture) {
                warn(model + ": " + material + ": cannot read its " + its + " " + shown[k] + ": " + d.why +
                     "; it renders " + without);
            } else if (!d.changes.empty()) {
                warn(model + ": " + material + ": its " + its + " " + shown[k] + ": " + d.changes);
            }
        }
        if (!d.texture) continue;
        auto& t = textures[std::make_tuple(image[k], int(r.wrap_s), int(r.wrap_t))];
        if (!t) {
            // The decoded image itself for its first sampler state, a copy for the others.
            auto sampled = claimed[image[k]] ? std::make_shared<Texture>(*d.texture) : d.texture;
            claimed[image[k]] = true;
            sampled->wrap_s = r.wrap_s;
            sampled->wrap_t = r.wrap_t;
            sampled->source =
                r.embedded >= 0 ? model + ": embedded texture " + quote_path(r.path) : sources[image[k]].file;
            t = std::move(sampled);
        }
        slot_texture(mesh.parts[k / kTextureSlots].material, int(k % kTextureSlots)) = t;
    }
    if (!blend.empty()) warn(model + ": alpha mode BLEND (material " + blend + ") renders opaque");
}

}  // namespace clshade
