// test_textures_filtering.cpp [cl][ref]: texturing in closed form, on the reference and
// the kernels: a quad seen head-on whose level of detail is exactly 0, exactly 1 and
// between (values blended by hand); the three wrap modes; the box-filtered mip chain and
// its layout in SceneBuffers. (test_textures_shading.cpp: alpha and lighting with
// textures; test_textures_upload.cpp: textures uploaded again and fitted to the device;
// test_texture_files.cpp: textures from model files.)
#include <algorithm>
#include <cmath>

#include "textured_quads.hpp"

using namespace clshade;
using namespace test::textures;

TEST_CASE("textured quad at level of detail 0: GL_LINEAR between texels", "[cl][ref][textures]") {
    test::ScreenPlane sp;  // 64 x 64
    Scene s = scene_of(sp);
    // 64 texels over 64 pixels, shifted a quarter texel: u - 1/2 = x + 1/4 at pixel x.
    auto t = texture(64, 64, [](int i, int j) { return glm::vec4(float(i % 2), float(j % 3) / 2.0f, 0.25f, 1.0f); });
    const float d = 0.25f / 64.0f;
    s.objects.push_back(test::object(quad(sp, 0, 0, 64, 64, {d, 0.0f}, {1.0f + d, 1.0f}), unlit(t)));
    for (const auto& [device, f] : render_both(s)) {
        INFO(device);
        for (int y = 4; y < 60; y += 7) {
            for (int x = 4; x < 60; x += 5) {
                // s: 3/4 of texel x, 1/4 of texel x + 1; t: texel row 63 - y exactly.
                const float r = 0.75f * float(x % 2) + 0.25f * float((x + 1) % 2);
                const float g = float((63 - y) % 3) / 2.0f;
                INFO("pixel " << x << ", " << y);
                CHECK(close(pixel(f, x, y), glm::vec4(r, g, 0.25f, 1.0f)));
            }
        }
    }
}

TEST_CASE("textured quad at level of detail 1: level 1's box-filtered texels", "[cl][ref][textures]") {
    test::ScreenPlane sp;
    Scene s = scene_of(sp);
    // 128 texels over 64 pixels: lambda = 1. Level 1 texel i: r = mean of (2i % 4, (2i + 1) % 4) / 3:
    // 1/6 for even i, 5/6 for odd; g = mean of j % 2 over two rows = 1/2.
    auto t = texture(128, 128, [](int i, int j) { return glm::vec4(float(i % 4) / 3.0f, float(j % 2), 0.0f, 1.0f); });
    const float d = 0.25f / 64.0f;  // a quarter of a level-1 texel
    s.objects.push_back(test::object(quad(sp, 0, 0, 64, 64, {d, 0.0f}, {1.0f + d, 1.0f}), unlit(t)));
    for (const auto& [device, f] : render_both(s)) {
        INFO(device);
        for (int y = 4; y < 60; y += 9) {
            for (int x = 4; x < 60; x += 3) {
                // 3/4 of level-1 texel x, 1/4 of x + 1: 0.75/6 + 0.25*5/6 = 1/3 (x even), 0.75*5/6 + 0.25/6 = 2/3
                // (odd).
                const float r = x % 2 == 0 ? 1.0f / 3.0f : 2.0f / 3.0f;
                INFO("pixel " << x << ", " << y);
                CHECK(close(pixel(f, x, y), glm::vec4(r, 0.5f, 0.0f, 1.0f)));
            }
        }
    }
}

TEST_CASE("an 8-bit texture beside a float one: each read at its precision", "[cl][ref][textures]") {
    // Left: a float texture texel for pixel (32 x 64 over 32 x 64 pixels, sampled at texel
    // centres). Right: an 8-bit texture of 64 x 128 over 32 x 64 pixels, lambda = 1: level
    // 1, whose texels are the rounded means of 2 x 2 (red 0, 255, 0, 255: 128; green 0,
    // 0, 1, 1: 1), each channel c / 255.
    test::ScreenPlane sp;
    Scene s = scene_of(sp);
    auto f = texture(32, 64, [](int i, int j) { return glm::vec4(float(i) / 31.0f, float(j) / 63.0f, 0.3f, 1.0f); });
    auto e = texture(64, 128, [](int i, int j) { return glm::u8vec4(i % 2 ? 255 : 0, j % 2, 7, 255); });
    s.objects.push_back(test::object(quad(sp, 0, 0, 32, 64, {0, 0}, {1, 1}), unlit(f)));
    s.objects.push_back(test::object(quad(sp, 32, 0, 64, 64, {0, 0}, {1, 1}), unlit(e)));
    for (const auto& [device, frame] : render_both(s)) {
        INFO(device);
        for (int y = 2; y < 64; y += 7) {
            for (int x = 1; x < 32; x += 5) {
                INFO("pixel " << x << ", " << y);
                CHECK(close(pixel(frame, x, y), glm::vec4(float(x) / 31.0f, float(63 - y) / 63.0f, 0.3f, 1.0f)));
                CHECK(close(pixel(frame, 32 + x, y), glm::vec4(128.0f, 1.0f, 7.0f, 255.0f) / 255.0f, 1e-6f));
            }
        }
    }
}

TEST_CASE("textured quad between levels: GL_LINEAR_MIPMAP_LINEAR", "[cl][ref][textures]") {
    test::ScreenPlane sp;
    Scene s = scene_of(sp);
    // 96 texels over 64 pixels: rho = 1.5, lambda = log2(1.5) = 0.5849625007211562.
    // Level 0: r = i % 2; at pixel x, u - 1/2 = 1.5 x + 0.25: texels (0, 1) at 1/4 for
    // x % 4 == 0, (1, 2) at 3/4 for 1, (3, 4) at 1/4 for 2, (4, 5) at 3/4 for 3: r0 =
    // 0.25, 0.25, 0.75, 0.75. Level 1 (48 wide): every texel the mean of 0 and 1, 0.5.
    auto t = texture(96, 96, [](int i, int) { return glm::vec4(float(i % 2), 0.5f, 0.0f, 1.0f); });
    s.objects.push_back(test::object(quad(sp, 0, 0, 64, 64, {0.0f, 0.0f}, {1.0f, 1.0f}), unlit(t)));
    for (const auto& [device, f] : render_both(s)) {
        INFO(device);
        const float lambda = 0.5849625007211562f;
        for (int y = 4; y < 60; y += 11) {
            for (int x = 4; x < 60; ++x) {
                const float r0 = x % 4 < 2 ? 0.25f : 0.75f;
                const float r = (1.0f - lambda) * r0 + lambda * 0.5f;
                INFO("pixel " << x << ", " << y);
                CHECK(close(pixel(f, x, y), glm::vec4(r, 0.5f, 0.0f, 1.0f)));
            }
        }
    }
}

TEST_CASE("wrap modes: repeat, clamp to edge, mirrored repeat over (s, t) in [-1, 2]", "[cl][ref][textures]") {
    test::ScreenPlane sp;
    // A 2x2 texture, one texel per pixel: screen 8..14 carries s -1..2, so pixel
    // x = 8..13 samples texel index i = x - 10 exactly (u - 1/2 = 2 s - 1/2); rows
    // y = 8..13 sample j = 11 - y (t = 2 at the top).
    const glm::vec4 c[2][2] = {{{1, 0, 0, 1}, {0, 0, 1, 1}}, {{0, 1, 0, 1}, {1, 1, 1, 1}}};  // c[i][j]
    struct Case {
        Wrap wrap;
        int index[6];  // the texel for i = -2..3
    };
    const Case cases[] = {{Wrap::Repeat, {0, 1, 0, 1, 0, 1}},
                          {Wrap::ClampToEdge, {0, 0, 0, 1, 1, 1}},
                          {Wrap::MirroredRepeat, {1, 0, 0, 1, 1, 0}}};
    for (const Case& k : cases) {
        Scene s = scene_of(sp);
        auto t = texture(
            2, 2, [&](int i, int j) { return c[i][j]; }, k.wrap);
        s.objects.push_back(test::object(quad(sp, 8, 8, 14, 14, {-1.0f, -1.0f}, {2.0f, 2.0f}), unlit(t)));
        for (const auto& [device, f] : render_both(s)) {
            INFO(device);
            for (int y = 8; y < 14; ++y) {
                for (int x = 8; x < 14; ++x) {
                    INFO("wrap " << int(k.wrap) << ", pixel " << x << ", " << y);
                    CHECK(close(pixel(f, x, y), c[k.index[x - 8]][k.index[13 - y]]));
                }
            }
        }
    }
}

TEST_CASE("mip chain: box-filtered levels down to 1 x 1, laid out in SceneBuffers", "[ref][textures]") {
    // 5 x 1: levels 5 x 1, 2 x 1, 1 x 1; level 1 texel i = mean of texels 2i and 2i + 1
    // (the row index clamped), texel 4 unused; level 2 = mean of level 1's two.
    Texture t = *texture(5, 1, [](int i, int) { return glm::vec4(float(i), 1.0f, 0.0f, 1.0f); });
    CHECK(mip_levels(5, 1) == 3);
    CHECK(mip_levels(1, 1) == 1);
    CHECK(mip_levels(16384, 3) == 15);
    MipChain c = build_mip_chain(t);
    REQUIRE(c.size.size() == 3);
    CHECK(c.size[1] == glm::ivec2(2, 1));
    CHECK(c.size[2] == glm::ivec2(1, 1));
    CHECK(c.offset == std::vector<uint64_t>{0, 5, 7});
    REQUIRE(c.texels.size() == 8);
    CHECK(c.texels[5] == glm::vec4(0.5f, 1, 0, 1));
    CHECK(c.texels[6] == glm::vec4(2.5f, 1, 0, 1));
    CHECK(c.texels[7] == glm::vec4(1.5f, 1, 0, 1));
    // 3 x 2: level 1 is 1 x 1, the mean of texels (0..1, 0..1).
    MipChain d = build_mip_chain(*texture(3, 2, [](int i, int j) { return glm::vec4(float(i + 10 * j)); }));
    REQUIRE(d.texels.size() == 7);
    CHECK(d.texels[6] == glm::vec4((0.0f + 1.0f + 10.0f + 11.0f) / 4.0f));
    // 8 bits: the rounded mean, (sum + 2) / 4; each texel one word (R in its low byte).
    Texture e;
    e.width = 2, e.height = 1;
    e.rgba8 = {glm::u8vec4(0, 1, 2, 255), glm::u8vec4(1, 2, 255, 255)};
    MipChain e_chain = build_mip_chain(e);
    CHECK(e_chain.texels.empty());
    REQUIRE(e_chain.rgba8.size() == 3);
    CHECK(e_chain.rgba8[2] == glm::u8vec4(1, 2, 129, 255));  // (2 + 2) / 4, (6 + 2) / 4, (514 + 2) / 4
    Scene one = scene_of(test::ScreenPlane{});
    one.objects.push_back(
        test::object(quad(test::ScreenPlane{}, 0, 0, 8, 8, {0, 0}, {1, 1}), unlit(std::make_shared<Texture>(e))));
    const SceneBuffers eb = flatten_scene(one);
    CHECK(eb.textures[0].format == CLS_TEXELS_RGBA8);
    CHECK(eb.textures[0].offset[1] == 2);
    CHECK(eb.texels == std::vector<uint32_t>{0xFF020100u, 0xFFFF0201u, 0xFF810201u});

    // Two objects sharing one 4 x 4 texture, one without: one table entry, 16 + 4 + 1 texels.
    test::ScreenPlane sp;
    Scene s = scene_of(sp);
    auto shared = texture(
        4, 4, [](int, int) { return glm::vec4(0.5f); }, Wrap::MirroredRepeat);
    s.objects.push_back(test::object(quad(sp, 0, 0, 8, 8, {0, 0}, {1, 1}), unlit(shared)));
    s.objects.push_back(test::object(quad(sp, 8, 0, 16, 8, {0, 0}, {1, 1}), unlit(shared)));
    s.objects.push_back(test::object(quad(sp, 16, 0, 24, 8, {0, 0}, {1, 1})));
    Mesh no_uvs = quad(sp, 0, 8, 8, 16, {0, 0}, {1, 1});
    no_uvs.uvs.clear();
    s.objects.push_back(test::object(no_uvs, unlit(shared)));  // a texture without coordinates: untextured
    SceneBuffers b = flatten_scene(s);
    REQUIRE(b.textures.size() == 1);
    CHECK(b.materials[0].texture == 0);
    CHECK(b.materials[1].texture == 0);
    CHECK(b.materials[2].texture == -1);
    CHECK(b.materials[3].texture == -1);
    CHECK(b.materials[2].alpha_cutoff < 0.0f);
    CHECK(b.textures[0].width == 4);
    CHECK(b.textures[0].levels == 3);
    CHECK(b.textures[0].offset[0] == 0);
    CHECK(b.textures[0].offset[1] == 16 * 4);
    CHECK(b.textures[0].offset[2] == 20 * 4);
    CHECK(b.textures[0].wrap_s == CLS_WRAP_MIRRORED_REPEAT);
    CHECK(b.textures[0].format == CLS_TEXELS_FLOAT);
    CHECK(b.texels.size() == 21 * 4);  // float RGBA: four words a texel
    CHECK(b.vertex_attrs[2].u == 1.0f);
    CHECK(b.vertex_attrs[2].v == 1.0f);
}
