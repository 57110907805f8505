// texture_child.cpp: a model's textures decoded in child processes (texture_decode.hpp):
// a child decodes the sources from a given one on, and sends each Texture back through
// its pipe as soon as it has it; when a child dies on a texture, that texture fails and
// a new child goes on with the next.
#include <chrono>
#include <cstring>

#include "clshade/errors.hpp"
#include "io/oiio_module.hpp"
#include "io/child_process.hpp"
#include "scene/texture_decode.hpp"

namespace clshade {
namespace {

// A decoded texture on the pipe: its size (0 x 0: not decoded) and whether it is 8-bit,
// then `why` and `changes`, then width x height RGBA texels (8-bit or float).
struct DecodedRecord {
    uint32_t tag;
    int32_t width, height;
    uint32_t is_8bit;
    uint32_t why_bytes, changes_bytes;
};
constexpr uint32_t kDecodedTag = 0x54455854;  // "TEXT"
constexpr size_t kMaxMessageBytes = 4096;

uint64_t texels_left(uint64_t used) { return kMaxModelTextureTexels - std::min(used, kMaxModelTextureTexels); }

// The child: sources[first...] decoded and sent, `used` texels of the budget already
// taken; the exit status.
int decoder_main(int fd, const std::vector<TextureSource>& sources, size_t first, uint64_t used) {
    for (size_t i = first; i < sources.size(); ++i) {
        DecodedTexture d = decode_texture(sources[i], {texels_left(used)});
        d.why.resize(std::min(d.why.size(), kMaxMessageBytes));
        d.changes.resize(std::min(d.changes.size(), kMaxMessageBytes));
        const Texture* t = d.texture.get();
        const DecodedRecord r{kDecodedTag,       t ? t->width : 0,       t ? t->height : 0,
                              t && t->is_8bit(), uint32_t(d.why.size()), uint32_t(d.changes.size())};
        const bool sent =
            write_all(fd, &r, sizeof r) && write_all(fd, d.why.data(), d.why.size()) &&
            write_all(fd, d.changes.data(), d.changes.size()) &&
            (!t || (t->is_8bit() ? write_all(fd, t->rgba8.data(), t->rgba8.size() * sizeof(glm::u8vec4))
                                 : write_all(fd, t->texels.data(), t->texels.size() * sizeof(glm::vec4))));
        if (!sent) return 3;
        if (t) used += t->count();
    }
    return 0;
}

// The next texture from the child into `d` (`used` counts its texels); false if the
// child ended, broke the protocol or ran out of time first.
bool receive(ChildProcess& child, DecodedTexture& d, uint64_t& used) {
    DecodedRecord r{};
    if (!child.read(&r, sizeof r) || r.tag != kDecodedTag || r.width < 0 || r.height < 0 || r.width > kMaxTextureSize ||
        r.height > kMaxTextureSize || (r.width == 0) != (r.height == 0) ||
        uint64_t(r.width) * uint64_t(r.height) > std::min(texels_left(used), kMaxTextureTexels) || r.is_8bit > 1 ||
        r.why_bytes > kMaxMessageBytes || r.changes_bytes > kMaxMessageBytes) {
        return false;
    }
    d.why.resize(r.why_bytes);
    d.changes.resize(r.changes_bytes);
    if (!child.read(d.why.data(), d.why.size()) || !child.read(d.changes.data(), d.changes.size())) return false;
    if (r.width == 0) {
        if (d.why.empty()) d.why = "the texture decoder failed on this file";
        return true;
    }
    auto t = std::make_shared<Texture>();
    t->width = r.width;
    t->height = r.height;
    const uint64_t count = uint64_t(r.width) * uint64_t(r.height);
    if (!(r.is_8bit ? child.read_vector(t->rgba8, count) : child.read_vector(t->texels, count))) return false;
    used += count;
    d.texture = std::move(t);
    return true;
}

}  // namespace

std::vector<DecodedTexture> decode_textures(const std::vector<TextureSource>& sources) {
    std::vector<DecodedTexture> out(sources.size());
    if (sources.empty()) return out;
    // Loaded here, once, not in each child.
    try {
        oiio_module();
    } catch (const Error& e) {
        for (DecodedTexture& d : out) d.why = e.what();
        return out;
    }
    uint64_t used = 0;
    if (!kDecodeInChild) {
        for (size_t i = 0; i < sources.size(); ++i) {
            try {
                out[i] = decode_texture(sources[i], {texels_left(used)});
            } catch (const std::bad_alloc&) {
                out[i].why = "the texture decoder ran out of memory";
            }
            if (out[i].texture) used += out[i].texture->count();
        }
        return out;
    }
    uint64_t bytes = 0;
    for (const TextureSource& s : sources) bytes += s.bytes;
    const double seconds = import_seconds(bytes);
    using Clock = std::chrono::steady_clock;
    const Clock::time_point end =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
    size_t next = 0;
    while (next < sources.size()) {
        const double left = std::chrono::duration<double>(end - Clock::now()).count();
        if (left <= 0) {
            for (; next < sources.size(); ++next) {
                out[next].why = "not decoded: the model's textures took the " + num(seconds) +
                                " s they may take (CLSHADE_IMPORT_TIMEOUT sets the limit)";
            }
            break;
        }
        ChildProcess child("the texture decoder", import_memory(), left,
                           [&](int fd) { return decoder_main(fd, sources, next, used); });
        while (next < sources.size() && receive(child, out[next], used)) ++next;
        const int status = child.finish();
        if (next < sources.size()) {  // the child failed on this one
            out[next] = DecodedTexture{};
            if (child.timed_out()) {
                out[next].why = "not decoded within the " + num(seconds) +
                                " s the model's textures may take (CLSHADE_IMPORT_TIMEOUT sets the limit)";
            } else {
                const std::string failure = child.failure(status);
                out[next].why = "the texture decoder " + (failure.empty() ? "failed on this file" : failure);
            }
            ++next;
        }
    }
    return out;
}

}  // namespace clshade
