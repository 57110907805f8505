// fuzz_texture.cpp: libFuzzer harness for texture images (decode_texture, the decoding
// that runs in the texture decoder's child process, here in-process so that the
// sanitizers see it). The first input byte picks the name: (byte - '0') % 11 indexes
// .png .jpg .bmp .tif .gif .dds .ppm .exr .hdr .tga and an embedded image (its format
// from its bytes alone); the rest is the file. A texture that decodes must keep to the
// limits it was given, with finite texels within +-65504; decode_texture never throws
// (but std::bad_alloc). Anything else (a crash, an exception, a sanitizer report, a
// hang) is a finding.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz_common.hpp"
#include "scene/texture_decode.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const char* const names[] = {"png", "jpg", "bmp", "tif", "gif", "dds", "ppm", "exr", "hdr", "tga", ""};
    if (size < 1) return 0;
    const char* ext = names[uint8_t(data[0] - '0') % 11];
    clshade::EmbeddedImage embedded;
    clshade::TextureSource source;
    if (*ext) {
        source.file = fuzz::write_file(std::string("in.") + ext, data + 1, size - 1);
    } else {
        embedded.bytes.assign(reinterpret_cast<const char*>(data + 1), size - 1);
        source.embedded = &embedded;
    }
    // Small limits, so that no header's size costs the fuzzer more than microseconds: at
    // most 2^14 texels decoded, 2^12 kept (larger images are read downscaled).
    const clshade::DecodeLimits limit{uint64_t(1) << 12, uint64_t(1) << 14};
    const clshade::DecodedTexture d = clshade::decode_texture(source, limit);
    if (!d.texture) {
        if (d.why.empty()) std::abort();
        fuzz::report(d.why.c_str());
        return 0;
    }
    const clshade::Texture& t = *d.texture;
    if (t.width < 1 || t.height < 1 || uint64_t(t.width) * uint64_t(t.height) > limit.texels ||
        t.count() != size_t(t.width) * size_t(t.height) || (!t.texels.empty() && !t.rgba8.empty())) {
        std::abort();
    }
    for (const auto& texel : t.texels)
        for (int c = 0; c < 4; ++c)
            if (!(std::fabs(texel[c]) <= clshade::kMaxTexelValue)) std::abort();
    fuzz::report("decoded");
    return 0;
}
