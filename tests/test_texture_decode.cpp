// test_texture_decode.cpp: texture images as hostile as meshes. A texture is read only
// in a format clshade reads, its content and its name agreeing (so no OpenImageIO
// plugin can follow it elsewhere or invent an image from its name); its header is checked
// before it is decoded; whatever its decoder throws, or the memory it runs out of, costs
// that texture (a warning) and not the model; a model's textures share a texel budget.
#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "helpers.hpp"
#include "scene/texture_decode.hpp"

using namespace clshade;
using namespace std::string_literals;
namespace fs = std::filesystem;

namespace {

fs::path dir(const std::string& name) {
    fs::path p = fs::path(CLSHADE_TEST_TMP) / "texture-decode" / name;
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
}

void write(const fs::path& p, const std::string& bytes) { std::ofstream(p, std::ios::binary) << bytes; }

// An OBJ of one quad per texture, material "m<i>" textured by maps[i]: its path.
std::string obj_quads(const fs::path& d, const std::vector<std::string>& maps) {
    std::string mtl, obj = "mtllib quads.mtl\nvt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n";
    for (size_t i = 0; i < maps.size(); ++i) {
        const std::string m = "m" + std::to_string(i), x = std::to_string(i);
        mtl += "newmtl " + m + "\nKd 1 1 1\nmap_Kd " + maps[i] + "\n";
        obj += "v " + x + " 0 0\nv " + x + ".5 0 0\nv " + x + ".5 1 0\nusemtl " + m + "\n";
        const std::string a = std::to_string(3 * i + 1), b = std::to_string(3 * i + 2), c = std::to_string(3 * i + 3);
        obj += "f " + a + "/1/1 " + b + "/2/1 " + c + "/3/1\n";
    }
    write(d / "quads.mtl", mtl);
    write(d / "quads.obj", obj);
    return (d / "quads.obj").string();
}

// The warning of material m<i>, or "" if it has none.
std::string warning_of(const Mesh& m, size_t i) {
    for (const std::string& w : m.warnings)
        if (w.find("material \"m" + std::to_string(i) + "\"") != std::string::npos) return w;
    return "";
}

// A PNG chunk: length, type, data, CRC-32 of type and data.
std::string png_chunk(const std::string& type, const std::string& data) {
    auto be32 = [](uint32_t v) { return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)}; };
    uint32_t crc = 0xFFFFFFFFu;
    for (unsigned char c : type + data) {
        crc ^= c;
        for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return be32(uint32_t(data.size())) + type + data + be32(~crc);
}

// A 2 x 2 RGB image.
Image small_image() {
    Image img(2, 2, 3);
    for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = float(i % 3) * 0.5f;
    return img;
}

}  // namespace

TEST_CASE("a texture is read only in a format clshade reads, its content and name agreeing", "[textures][hostile]") {
    fs::path d = dir("formats");
    write_image((d / "real.png").string(), small_image());
    fs::copy_file(d / "real.png", d / "png.jpg");
    fs::copy_file(d / "real.png", d / "png.xyz");
    write_image((d / "real.ppm").string(), small_image());
    fs::copy_file(d / "real.ppm", d / "ppm.png");
    // An HLS playlist named as a movie: OpenImageIO's ffmpeg reader would open the file it names.
    write(d / "tex.mp4", "#EXTM3U\n#EXT-X-TARGETDURATION:1\n#EXTINF:1,\n/etc/hostname\n#EXT-X-ENDLIST\n");
    // Empty, named for OpenImageIO's "null" reader, which would invent a 100000 x 100000 image.
    write(d / "t.null", "");
    const Mesh m = load_mesh(
        obj_quads(d, {"tex.mp4", "t.null?RES=100000x100000&CHANNELS=4", "png.jpg", "png.xyz", "ppm.png", "real.png"}));
    CHECK_THAT(warning_of(m, 0), Catch::Contains("tex.mp4: not an image format clshade reads (PNG (.png), "));
    CHECK_THAT(warning_of(m, 1), Catch::Contains("no such file"));  // the name is a name, not a query
    CHECK_THAT(warning_of(m, 2), Catch::Contains("its name says JPEG but its content is a PNG file"));
    CHECK_THAT(warning_of(m, 3),
               Catch::Contains("its content is a PNG file but its name does not end in PNG's extension (.png)"));
    CHECK_THAT(warning_of(m, 4), Catch::Contains("its name says PNG but its content is a PNM file"));
    CHECK(warning_of(m, 5).empty());
    for (size_t i = 0; i < 5; ++i) CHECK_FALSE(m.parts[i].material.texture);
    CHECK(m.parts[5].material.texture);
    CHECK(m.warnings.size() == 5);
    // The same rule for read_image.
    CHECK_THROWS_WITH(read_image((d / "png.jpg").string()),
                      Catch::Contains("its name says JPEG but its content is a PNG file"));
    CHECK_THROWS_WITH(read_image((d / "tex.mp4").string()), Catch::Contains("not an image format clshade reads"));
}

TEST_CASE("a render of hostile textures opens no file outside the model's folder", "[cli][textures][hostile]") {
    // Every file any process of the render opens (strace -f), with textures that point
    // elsewhere every way we know: a playlist as a movie (OpenImageIO's ffmpeg reader
    // would follow it), a symlink, a path up and out, the null reader's name.
    if (test::run_command("strace -f -qq -e trace=none true 2>&1").code != 0) {
        WARN("strace cannot trace processes here (ptrace refused); not checked");
        return;
    }
    fs::path d = dir("strace"), model = d / "model";
    fs::create_directories(model);
    const std::string secret = (d / "secret.png").string();
    write_image(secret, small_image());
    const std::string playlist = "#EXTM3U\n#EXTINF:1,\n../secret.png\n#EXTINF:1,\n" + secret + "\n#EXT-X-ENDLIST\n";
    write(model / "tex.mp4", playlist);
    write(model / "tex.m3u8", playlist);
    fs::create_symlink(secret, model / "link.png");
    write_image((model / "ok.png").string(), small_image());
    const std::string obj = obj_quads(
        model, {"tex.mp4", "tex.m3u8", "link.png", "../secret.png", "t.null?RES=100000x100000&CHANNELS=4", "ok.png"});
    const std::string trace = (d / "trace.txt").string();
    // (LeakSanitizer cannot run under ptrace: off for this run in the sanitizer build.)
    const test::CliRun r = test::run_command(
        "ASAN_OPTIONS=\"$ASAN_OPTIONS:detect_leaks=0\" strace -f -qq -e trace=open,openat,openat2 -o \"" + trace +
        "\" \"" + CLSHADE_CLI + "\" render \"" + obj + "\" -o \"" + (d / "out.png").string() +
        "\" --device reference 2>&1");
    INFO(r.output);
    REQUIRE(r.code == 0);
    CHECK_THAT(r.output, Catch::Contains("tex.mp4: not an image format clshade reads"));
    CHECK_THAT(r.output, Catch::Contains("\"link.png\" (" + secret + ") is outside the model's folder"));
    std::ifstream in(trace);
    bool decoded = false;  // the trace is real: the decoder's child opening ok.png is in it
    for (std::string line; std::getline(in, line);) {
        INFO(line);
        CHECK(line.find("secret") == std::string::npos);
        decoded = decoded || line.find("ok.png") != std::string::npos;
    }
    CHECK(decoded);
}

TEST_CASE("every format clshade writes is read back as a texture", "[textures][hostile]") {
    // An EXR written first: OpenEXR's thread pool, were it started here, would be missing
    // in the decoder's child and hang its reads.
    fs::path d = dir("written");
    const std::vector<std::string> names = {"t.exr",  "t.png", "t.jpg", "t.jpeg", "t.tif",
                                            "t.tiff", "t.bmp", "t.tga", "t.ppm",  "t.hdr"};
    for (const std::string& n : names) write_image((d / n).string(), small_image());
    const Mesh m = load_mesh(obj_quads(d, names));
    CHECK(m.warnings.empty());
    for (size_t i = 0; i < names.size(); ++i) {
        INFO(names[i]);
        REQUIRE(m.parts[i].material.texture);
        CHECK(m.parts[i].material.texture->width == 2);
        CHECK(m.parts[i].material.texture->texel(3).g == Approx(0.5f).margin(0.02));  // JPEG's loss within 0.02
    }
}

TEST_CASE("a texture's size is checked from its header before it is decoded", "[textures][hostile]") {
    // 100000 x 100000 one-bit grey: 1.2 GB of bits to decode, of which the file holds a few.
    fs::path d = dir("header");
    const std::string ihdr = "\x00\x01\x86\xa0\x00\x01\x86\xa0\x01\x00\x00\x00\x00"s;
    write(d / "huge.png", "\x89PNG\r\n\x1a\n"s + png_chunk("IHDR", ihdr) + png_chunk("IDAT", "\x78\x9c\x63\x00\x00"s) +
                              png_chunk("IEND", ""));
    // A GIF's screen of 65535 x 65535: OpenImageIO's reader allocates it whole as it opens.
    write(d / "huge.gif", "GIF89a\xff\xff\xff\xff\x80\x00\x00"s + std::string(6, '\0') + ";");
    // A format whose size only its reader finds (PNM's is text): checked once it has.
    write(d / "huge.pgm", "P5\n100000 100000\n255\n" + std::string(64, '\x80'));
    // A JPEG frame of 65535 x 65535 (libjpeg allocates by it).
    write(d / "huge.jpg",
          "\xff\xd8\xff\xc0\x00\x11\x08\xff\xff\xff\xff\x03\x01\x22\x00\x02\x11\x01\x03\x11\x01"
          "\xff\xda\x00\x02\xff\xd9"s);
    // An EXR attribute (found by fuzzing: 122 bytes, for which OpenEXR allocated 2 GB)
    // declaring more bytes than the file has.
    write(d / "huge.exr",
          "\x76\x2f\x31\x01\x02\x00\x00\x00"
          "capDate\0string\0\x00\x00\x00\x7f"s);
    const Mesh m = load_mesh(obj_quads(d, {"huge.png", "huge.gif", "huge.pgm", "huge.jpg", "huge.exr"}));
    CHECK_THAT(warning_of(m, 0), Catch::Contains("huge.png: its header declares 100000 x 100000 texels; at most "
                                                 "268435456 are decoded"));
    CHECK_THAT(warning_of(m, 1), Catch::Contains("huge.gif: its header declares 65535 x 65535 texels"));
    CHECK_THAT(warning_of(m, 2), Catch::Contains("huge.pgm: it is 100000 x 100000 texels of 1 channels; at most "
                                                 "268435456 texels"));
    CHECK_THAT(warning_of(m, 3), Catch::Contains("huge.jpg: its header declares 65535 x 65535 texels"));
    CHECK_THAT(warning_of(m, 4), Catch::Contains("huge.exr: its header's attribute \"capDate\" declares 2130706432 "
                                                 "bytes, more than the file holds"));
    // read_image decodes in a child too, its header checked before its pixels are.
    CHECK_THROWS_WITH(read_image((d / "huge.exr").string()), Catch::Contains("more than the file holds"));
    CHECK_THROWS_WITH(read_image((d / "huge.pgm").string()),
                      Catch::Contains("huge.pgm: cannot read image: 100000 x 100000 x 1 values is more than 2^32"));
    CHECK_FALSE(m.parts[0].material.texture);
}

TEST_CASE("whatever a texture's decoder throws or runs out of costs that texture only", "[textures][hostile]") {
    fs::path d = dir("decoder");
    // 13 bytes (found by fuzzing): a GIF screen of 65535 x 65535 without a colour table.
    // Its header is refused now; past that check, OpenImageIO's reader throws
    // std::length_error as it opens, which is that texture's failure.
    write(d / "short.gif", "GIF89a\xff\xff\xff\xff\x00\x00\x00"s);
    write_image((d / "ok.png").string(), small_image());
    Mesh m = load_mesh(obj_quads(d, {"short.gif", "ok.png"}));
    CHECK_THAT(warning_of(m, 0), Catch::Contains("short.gif: its header declares 65535 x 65535 texels"));
    CHECK_FALSE(m.parts[0].material.texture);
    CHECK(m.parts[1].material.texture);
    const DecodedTexture thrown = decode_texture({(d / "short.gif").string(), nullptr, 0}, {4096, UINT64_MAX});
    CHECK_FALSE(thrown.texture);
    CHECK_THAT(thrown.why, Catch::StartsWith("the image decoder failed: "));
    // An EXR whose line offsets seek before the file's start (found by fuzzing): OpenImageIO
    // 2.4's memory reader copied from before its buffer (AddressSanitizer: heap-buffer-
    // overflow; the sanitizer build decodes it here, in-process). It fails to read now.
    std::ifstream fuzzed(std::string(CLSHADE_SOURCE_DIR) + "/tests/fuzz/regressions/texture/exr-negative-seek-oob-read",
                         std::ios::binary);
    const std::string exr((std::istreambuf_iterator<char>(fuzzed)), {});
    REQUIRE(exr.size() > 1);
    write(d / "seek.exr", exr.substr(1));  // the harness's first byte picks the name
    CHECK_FALSE(decode_texture({(d / "seek.exr").string(), nullptr, 0}, {4096}).texture);
#ifndef __SANITIZE_ADDRESS__  // AddressSanitizer's children have no memory limit
    // 4096 x 4096 RGBA (a 50 KB file) is 64 MiB as 8-bit texels, more than twice that
    // while it is decoded: over a 64 MiB limit.
    Image8 big{4096, 4096, 4, std::vector<unsigned char>(size_t(4096) * 4096 * 4, 200)};
    write_image((d / "big.png").string(), big);
    setenv("CLSHADE_IMPORT_MEMORY_MB", "64", 1);
    m = load_mesh(obj_quads(d, {"big.png", "ok.png"}));
    unsetenv("CLSHADE_IMPORT_MEMORY_MB");
    CHECK_THAT(warning_of(m, 0), Catch::Contains("big.png: the texture decoder ran out of memory "
                                                 "(CLSHADE_IMPORT_MEMORY_MB sets the limit); it renders untextured"));
    CHECK_FALSE(m.parts[0].material.texture);
    CHECK(m.parts[1].material.texture);  // decoded by the next child
    // The textures' time is shared: three copies of big.png (about 0.35 s each to decode
    // here, 8-bit) outlast it, the one being decoded then fails and the rest are not
    // decoded. (The mesh import, tens of milliseconds, keeps to it.)
    fs::copy_file(d / "big.png", d / "big2.png");
    fs::copy_file(d / "big.png", d / "big3.png");
    setenv("CLSHADE_IMPORT_TIMEOUT", "0.6", 1);
    m = load_mesh(obj_quads(d, {"big.png", "big2.png", "big3.png", "ok.png"}));
    unsetenv("CLSHADE_IMPORT_TIMEOUT");
    int timed_out = 0;
    for (size_t i = 0; i < 3; ++i)
        timed_out +=
            warning_of(m, i).find("not decoded within the 0.6 s the model's textures may take") != std::string::npos;
    CHECK(timed_out == 1);
    CHECK_THAT(warning_of(m, 3), Catch::Contains("ok.png: not decoded: the model's textures took the 0.6 s"));
    CHECK_FALSE(m.parts[3].material.texture);
#endif
}

TEST_CASE("a model's textures share a budget of texels", "[textures][hostile]") {
    fs::path d = dir("budget");
    Image img(64, 64, 3);
    write_image((d / "t.png").string(), img);
    const TextureSource source{(d / "t.png").string(), nullptr, 0};
    // What is left of the budget: 1024 texels, so 64 x 64 is read as 32 x 32.
    DecodedTexture t = decode_texture(source, {1024});
    REQUIRE(t.texture);
    CHECK(t.texture->width == 32);
    CHECK_THAT(t.changes, Catch::Contains("over the limits (16384 on a side, 1024 texels (what is left of the "
                                          "model's 134217728)); read downscaled to 32 x 32"));
    t = decode_texture(source, {0});
    CHECK_FALSE(t.texture);
    CHECK_THAT(t.why, Catch::Contains("already have 134217728 texels"));
}

namespace {

// A DDS file of width x height: its 128-byte header (pixel format flags, four-character
// code, bits per texel and R, G, B, A masks) and `data`.
std::string dds(uint32_t width, uint32_t height, uint32_t pf_flags, const std::string& fourcc, uint32_t bits,
                std::array<uint32_t, 4> masks, const std::string& data) {
    auto le32 = [](uint32_t v) { return std::string{char(v), char(v >> 8), char(v >> 16), char(v >> 24)}; };
    std::string h = "DDS " + le32(124) + le32(0x1007) + le32(height) + le32(width) + le32(0) + le32(0) + le32(0) +
                    std::string(44, '\0') + le32(32) + le32(pf_flags) + (fourcc + std::string(4, '\0')).substr(0, 4) +
                    le32(bits);
    for (uint32_t m : masks) h += le32(m);
    return h + le32(0x1000) + std::string(16, '\0') + data;
}

}  // namespace

TEST_CASE("a DDS whose pixel format would hang or crash its reader is refused", "[textures][hostile]") {
    // OpenImageIO 2.4's reader widens each channel by its mask's bits: through an empty
    // mask, for ever (found by fuzzing: an RGB file with alpha, its alpha mask 0). It
    // divides a premultiplied (DXT2, DXT4) texel by its alpha, zero here: SIGFPE.
    fs::path d = dir("dds");
    const std::array<uint32_t, 4> argb = {0xff0000, 0xff00, 0xff, 0xff000000u};
    const std::string texels = "\x10\x20\x30\x40\x50\x60\x70\x80"s;  // two BGRA texels
    write(d / "rgba.dds", dds(2, 1, 0x41, "", 32, argb, texels));
    write(d / "no-alpha-mask.dds", dds(2, 1, 0x41, "", 32, {0xff0000, 0xff00, 0xff, 0}, texels));
    write(d / "no-luminance-mask.dds", dds(8, 1, 0x20000, "", 8, {0, 0, 0, 0}, texels));
    write(d / "dxt2.dds", dds(4, 4, 0x4, "DXT2", 0, {}, std::string(16, '\0')));
    write(d / "dxt1.dds", dds(4, 4, 0x4, "DXT1", 0, {}, "\xff\xff\x00\x00"s + std::string(4, '\0')));
    write(d / "dxt4.dds", dds(4, 4, 0x4, "DXT4", 0, {}, std::string(16, '\0')));
    const Mesh m = load_mesh(
        obj_quads(d, {"rgba.dds", "no-alpha-mask.dds", "no-luminance-mask.dds", "dxt2.dds", "dxt1.dds", "dxt4.dds"}));
    REQUIRE(m.parts[0].material.texture);
    CHECK(m.parts[0].material.texture->texel(1).r == Approx(0x70 / 255.0f));  // BGRA in the file
    CHECK(m.parts[0].material.texture->texel(1).a == Approx(0x80 / 255.0f));
    CHECK_THAT(warning_of(m, 1), Catch::Contains("no-alpha-mask.dds: its pixel format reads a channel from an empty "
                                                 "bit mask (the A mask)"));
    CHECK_THAT(warning_of(m, 2), Catch::Contains("no-luminance-mask.dds: its pixel format reads a channel from an "
                                                 "empty bit mask (the R mask)"));
    CHECK_THAT(warning_of(m, 3), Catch::Contains("dxt2.dds: its pixel format DXT2 (premultiplied alpha) is not read"));
    // A DXT1 decodes (its block's colour 0: white). Its reader asks OpenImageIO's thread
    // pool who is a worker; before the module waited for the pool's first worker to end,
    // half of the decoder children forked just after the module loaded (this process's
    // first) spun on the pool's lock until the deadline.
    REQUIRE(m.parts[4].material.texture);
    CHECK(m.parts[4].material.texture->texel(0).g == 1.0f);
    CHECK_THAT(warning_of(m, 5), Catch::Contains("dxt4.dds: its pixel format DXT4 (premultiplied alpha) is not read"));
    CHECK_THROWS_WITH(read_image((d / "no-alpha-mask.dds").string()), Catch::Contains("empty bit mask"));
}
