// output_table.hpp (internal): CLSHADE_OUTPUTS (clshade/outputs.hpp) as the host side
// walks it: each output's index, and where its elements go in a Frame or a caller's
// memory.
#pragma once

#include <cstddef>
#include <vector>

#include "clshade/renderer.hpp"
#include "shared/types.h"

namespace clshade {

enum OutputIndex : int {
#define CLSHADE_OUTPUT_INDEX(name, ...) kOutput_##name,
    CLSHADE_OUTPUTS(CLSHADE_OUTPUT_INDEX)
#undef CLSHADE_OUTPUT_INDEX
        kOutputCount
};

// Elements of an output of a w x h view at `samples` per pixel: per pixel or per sample.
inline size_t output_count(size_t pixels, unsigned samples, bool per_sample) {
    return per_sample ? pixels * samples : pixels;
}

// Where an output of w x h pixels of `channels` (n elements in all) goes: the caller's
// memory if given (the frame's image keeps its size and no pixels), else the frame's.
template <typename T>
T* place(T* target, std::vector<T>& pixels, size_t n) {
    if (target) return target;
    pixels.assign(n, T());
    return pixels.data();
}
template <typename I, typename T>
T* place(T* target, I& image, int w, int h, int channels, size_t n) {
    image.width = w, image.height = h, image.channels = channels;
    return place(target, image.pixels, n);
}
template <typename T>
T* place(T* target, std::vector<T>& ids, int, int, int, size_t n) {
    return place(target, ids, n);
}

// The elements a Frame holds of an output (empty when it was not made or went to a target).
template <typename I>
auto& pixels_of(I& image) {
    return image.pixels;
}
inline Ids& pixels_of(Ids& ids) { return ids; }

// Read into float4 staging and repacked (x, y, z): the outputs whose device element is
// wider than their channels.
template <typename Host, typename Device>
constexpr bool output_staged(int channels) {
    return sizeof(Device) != channels * sizeof(Host);
}

}  // namespace clshade
