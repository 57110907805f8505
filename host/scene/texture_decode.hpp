// texture_decode.hpp (internal): a model's texture images decoded into Textures, in
// child processes of their own (texture_child.cpp: a decoder that crashes, hangs or
// takes all memory costs that texture, never the caller), from bytes in memory and only
// in the formats of read_formats.hpp (texture_decode.cpp).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "clshade/scene.hpp"
#include "scene/scene_internal.hpp"

namespace clshade {

// The most texels a texture file's header may declare: larger images are not decoded
// (one within it but over kMaxTextureTexels is read downscaled).
constexpr uint64_t kMaxDecodedTexels = uint64_t(1) << 28;
// The most values (width x channels) a row of a texture file may have (64 MiB as float).
constexpr uint64_t kMaxDecodedRow = uint64_t(1) << 24;
// The largest texture file read.
constexpr uint64_t kMaxTextureFileBytes = uint64_t(1) << 30;
// The most channels a texture file may have (only the first four are used).
constexpr int kMaxTextureChannels = 64;

// One image to decode: a file inside the model's folder (resolved) or an image embedded
// in the model.
struct TextureSource {
    std::string file;                         // "" for an embedded image
    const EmbeddedImage* embedded = nullptr;  // the ImportedMesh's
    uint64_t bytes = 0;                       // its size, for the deadline
};

struct DecodedTexture {
    std::shared_ptr<Texture> texture;  // null: `why` says why it cannot be used
    std::string why;
    std::string changes;  // what was changed on the way (read downscaled, texels clamped)
};

struct DecodeLimits {
    uint64_t texels;                       // the most the texture may keep (it is read downscaled to fit)
    uint64_t decoded = kMaxDecodedTexels;  // the most its header may declare
};

// The decoding proper, in this process: every failure (whatever the decoder throws, but
// std::bad_alloc) is in `why`.
DecodedTexture decode_texture(const TextureSource& source, const DecodeLimits& limit);

// Every source decoded, in order, in child processes bounded as the mesh importer's
// (CLSHADE_IMPORT_TIMEOUT for all of them together, over their bytes; CLSHADE_IMPORT_
// MEMORY_MB), at most kMaxModelTextureTexels texels in all: a texture beyond what is
// left of that is read downscaled to fit, or not read. A child that fails on a texture
// fails that texture (a crash, running out of memory) and the next child goes on with
// the next one; once the deadline passes, the rest are not decoded.
std::vector<DecodedTexture> decode_textures(const std::vector<TextureSource>& sources);

}  // namespace clshade
