// texture.hpp (internal): texture images as the renderers upload them. A texture's mip
// chain is one array, float or 8-bit RGBA as the texture, level after level
// (texture.cpp).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "clshade/scene.hpp"

namespace clshade {

// The levels of a width x height texture (OpenGL 2.1 section 3.8.8): level l is
// max(1, floor(width / 2^l)) by max(1, floor(height / 2^l)), down to 1 x 1.
int mip_levels(int width, int height);
glm::ivec2 mip_size(int width, int height, int level);

struct MipChain {
    std::vector<glm::ivec2> size;  // per level
    std::vector<uint64_t> offset;  // per level: its first texel in `texels` or `rgba8`
    // Level 0 (the texture's texels), then level 1, ...: in `rgba8` for an 8-bit
    // texture, in `texels` otherwise (as the Texture holds them).
    std::vector<glm::vec4> texels;
    std::vector<glm::u8vec4> rgba8;
};
// The box-filtered chain: texel (i, j) of level l + 1 is the mean of level l's texels
// (2i + a, 2j + b), a, b in {0, 1}, each index clamped to the level's last one (so a
// side of 1 averages its one texel twice; an odd side's last row or column is not
// sampled by the next level): as float, ((t00 + t10) + (t01 + t11)) * 0.25; as 8 bits,
// the rounded mean (t00 + t10 + t01 + t11 + 2) / 4 (integer division), as an RGBA8
// texture's glGenerateMipmap.
MipChain build_mip_chain(const Texture& texture);

}  // namespace clshade
