// read_formats.cpp: the formats clshade reads (read_formats.hpp), by signature and name.
#include "io/read_formats.hpp"

#include <cctype>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

namespace clshade {
namespace {

constexpr ReadFormat kPng{"PNG", "png", ".png"}, kJpeg{"JPEG", "jpeg", ".jpg .jpeg"}, kBmp{"BMP", "bmp", ".bmp"},
    kTiff{"TIFF", "tiff", ".tif .tiff"}, kGif{"GIF", "gif", ".gif"}, kDds{"DDS", "dds", ".dds"},
    kPnm{"PNM", "pnm", ".ppm .pgm .pbm .pnm"}, kExr{"EXR", "openexr", ".exr"}, kHdr{"HDR", "hdr", ".hdr"},
    kTga{"TGA", "targa", ".tga"};
constexpr const ReadFormat* kFormats[] = {&kPng, &kJpeg, &kBmp, &kTiff, &kGif, &kDds, &kPnm, &kExr, &kHdr, &kTga};

// The unsigned little- or big-endian value of the `n` bytes at `at` in `b`.
uint64_t le(std::string_view b, size_t at, int n) {
    uint64_t v = 0;
    for (int k = n - 1; k >= 0; --k) v = v << 8 | (unsigned char)b[at + size_t(k)];
    return v;
}
uint64_t be(std::string_view b, size_t at, int n) {
    uint64_t v = 0;
    for (int k = 0; k < n; ++k) v = v << 8 | (unsigned char)b[at + size_t(k)];
    return v;
}

bool starts(std::string_view b, std::string_view prefix) { return b.substr(0, prefix.size()) == prefix; }

// TGA has no signature: its header's colour map type (0 or 1), image type (colour
// mapped, true colour or grey, raw or run-length: 1-3, 9-11) and bits per pixel.
bool tga_header(std::string_view b) {
    if (b.size() < 18) return false;
    const unsigned map = (unsigned char)b[1], type = (unsigned char)b[2], bits = (unsigned char)b[16];
    return map <= 1 && (type & ~8u) >= 1 && (type & ~8u) <= 3 &&
           (bits == 8 || bits == 15 || bits == 16 || bits == 24 || bits == 32);
}

}  // namespace

const ReadFormat* format_of_content(std::string_view b) {
    using namespace std::string_view_literals;
    if (starts(b, "\x89PNG\r\n\x1a\n"sv)) return &kPng;
    if (starts(b, "\xFF\xD8\xFF"sv)) return &kJpeg;
    if (starts(b, "BM"sv) && b.size() >= 26) return &kBmp;
    if (starts(b, "II*\0"sv) || starts(b, "MM\0*"sv) || starts(b, "II+\0"sv) || starts(b, "MM\0+"sv)) return &kTiff;
    if (starts(b, "GIF87a"sv) || starts(b, "GIF89a"sv)) return &kGif;
    if (starts(b, "DDS "sv)) return &kDds;
    if (b.size() >= 3 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6' && std::isspace((unsigned char)b[2])) return &kPnm;
    if (starts(b, "\x76\x2F\x31\x01"sv)) return &kExr;
    if (starts(b, "#?RADIANCE"sv) || starts(b, "#?RGBE"sv)) return &kHdr;
    if (tga_header(b)) return &kTga;
    return nullptr;
}

const ReadFormat* format_of_name(const std::string& name) {
    std::string ext = std::filesystem::path(name).extension().string();
    for (char& c : ext) c = char(std::tolower((unsigned char)c));
    if (ext.size() < 2) return nullptr;
    for (const ReadFormat* f : kFormats) {
        for (const char* e = std::strstr(f->extensions, ext.c_str()); e; e = std::strstr(e + 1, ext.c_str()))
            if (e[ext.size()] == '\0' || e[ext.size()] == ' ') return f;
    }
    return nullptr;
}

const ReadFormat* readable_format(const std::string& name, std::string_view bytes, bool content_only,
                                  std::string& why) {
    const ReadFormat* content = format_of_content(bytes);
    const ReadFormat* named = content_only ? content : format_of_name(name);
    if (content && content == named) return content;
    if (!content && !named) {
        why = "not an image format clshade reads (" + read_formats() + ")";
    } else if (!content) {
        why = std::string("its name says ") + named->label + " but its content is not a " + named->label + " file";
    } else if (!named) {
        why = std::string("its content is a ") + content->label + " file but its name does not end in " +
              content->label + "'s extension (" + content->extensions + ")";
    } else {
        why = std::string("its name says ") + named->label + " but its content is a " + content->label + " file";
    }
    return nullptr;
}

namespace {

bool exr_header_fits(std::string_view b, std::string& why) {
    if (b.size() < 8) return true;                      // the reader says what is missing
    const bool multipart = (unsigned char)b[6] & 0x10;  // version flags: bit 12
    size_t at = 8;
    // A NUL-terminated string of at most 255 characters at `at` (moved past it).
    auto text = [&](std::string_view& out) {
        const size_t end = b.find('\0', at);
        if (end == std::string_view::npos || end - at > 255) return false;
        out = b.substr(at, end - at);
        at = end + 1;
        return true;
    };
    for (int header = 0;; ++header) {
        std::string_view name, type;
        for (;;) {                         // attributes: name, type, size, value; an empty name ends the header
            if (!text(name)) return true;  // cut short: the reader's to say
            if (name.empty()) break;
            if (!text(type) || b.size() - at < 4) return true;
            const uint64_t size = le(b, at, 4);
            at += 4;
            if (size > b.size() - at) {
                why = "its header's attribute \"" + std::string(name.substr(0, 64)) + "\" declares " +
                      std::to_string(size) + " bytes, more than the file holds";
                return false;
            }
            at += size;
        }
        if (!multipart || at >= b.size() || b[at] == '\0') return true;  // a multi-part file ends its headers so
    }
}

// OpenImageIO 2.4's DDS reader divides each texel of a premultiplied (DXT2, DXT4) file
// by its alpha, zero or not (SIGFPE), and widens each channel of an uncompressed one by
// its mask's bits: a channel it reads whose mask is 0 never ends (bit_range_convert).
bool dds_header_readable(std::string_view b, std::string& why) {
    if (b.size() < 108) return true;  // cut short: the reader's to say
    constexpr uint32_t kAlpha = 0x1, kAlphaOnly = 0x2, kFourCC = 0x4, kLuminance = 0x20000;
    const uint64_t flags = le(b, 80, 4);
    if (flags & kFourCC) {
        const std::string_view code = b.substr(84, 4);
        if (code == "DXT2" || code == "DXT4") {
            why = "its pixel format " + std::string(code) +
                  " (premultiplied alpha) is not read: OpenImageIO's reader divides by a zero alpha";
            return false;
        }
        return true;
    }
    // The masks (R, G, B, A at 92...104) the reader takes its channels from, in order.
    std::vector<int> used = (flags & kLuminance)   ? std::vector<int>{0}
                            : (flags & kAlphaOnly) ? std::vector<int>{3}
                                                   : std::vector<int>{0, 1, 2};
    if (flags & kAlpha) used.push_back((flags & kAlphaOnly) && !(flags & kLuminance) ? 1 : 3);
    for (const int c : used) {
        if (le(b, 92 + 4 * size_t(c), 4) == 0) {
            why = std::string("its pixel format reads a channel from an empty bit mask (the ") + "RGBA"[c] + " mask)";
            return false;
        }
    }
    return true;
}

}  // namespace

bool header_readable(const ReadFormat& f, std::string_view bytes, std::string& why) {
    if (&f == &kExr) return exr_header_fits(bytes, why);
    if (&f == &kDds) return dds_header_readable(bytes, why);
    return true;
}

bool declared_size(const ReadFormat& f, std::string_view b, uint64_t& width, uint64_t& height) {
    auto bmp_height = [&] { return uint64_t(std::llabs(int64_t(int32_t(uint32_t(le(b, 22, 4)))))); };  // < 0: top down
    if (&f == &kPng && b.size() >= 24) {
        width = be(b, 16, 4), height = be(b, 20, 4);
    } else if (&f == &kGif && b.size() >= 10) {
        width = le(b, 6, 2), height = le(b, 8, 2);
    } else if (&f == &kBmp && b.size() >= 26) {
        width = le(b, 18, 4), height = bmp_height();
    } else if (&f == &kTga && b.size() >= 18) {
        width = le(b, 12, 2), height = le(b, 14, 2);
    } else if (&f == &kDds && b.size() >= 20) {
        width = le(b, 16, 4), height = le(b, 12, 4);
    } else if (&f == &kJpeg) {
        // The markers before the first frame header (SOF0-SOF15 but DHT, JPG, DAC: FFC4,
        // FFC8, FFCC), each FF, its type and a big-endian length that counts itself.
        size_t at = 2;
        while (at + 9 <= b.size() && (unsigned char)b[at] == 0xFF) {
            const unsigned type = (unsigned char)b[at + 1];
            if (type >= 0xC0 && type <= 0xCF && type != 0xC4 && type != 0xC8 && type != 0xCC) {
                height = be(b, at + 5, 2), width = be(b, at + 7, 2);
                return true;
            }
            if (type == 0xD8 || type == 0x01 || (type >= 0xD0 && type <= 0xD7)) {
                at += 2;  // no length
                continue;
            }
            at += 2 + be(b, at + 2, 2);
        }
        return false;
    } else {
        return false;
    }
    return true;
}

std::string read_formats() {
    std::string list;
    for (const ReadFormat* f : kFormats)
        list += std::string(list.empty() ? "" : ", ") + f->label + " (" + f->extensions + ")";
    return list;
}

}  // namespace clshade
