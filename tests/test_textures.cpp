// test_textures.cpp: texturing in closed form, on the reference and the kernels: a quad seen head-on
// whose level of detail is exactly 0, exactly 1 and between (values blended by hand);
// the three wrap modes; alpha-mask holes in colour, depth and ids; GL_MODULATE with the
// separate specular colour; the box-filtered mip chain and its layout in SceneBuffers.
// (test_texture_files.cpp: textures from model files.)
#include <cmath>

#include "helpers.hpp"
#include "scenes.hpp"
#include "scene/texture.hpp"
#include "scene_buffers.hpp"

using namespace clshade;

namespace {

// A texture of width x height texels, texel (i, j) = f(i, j), row j = 0 the bottom.
template <typename F>
std::shared_ptr<Texture> texture(int width, int height, F f, Wrap wrap = Wrap::Repeat) {
    auto t = std::make_shared<Texture>();
    t->width = width;
    t->height = height;
    for (int j = 0; j < height; ++j)
        for (int i = 0; i < width; ++i) t->texels.push_back(f(i, j));
    t->wrap_s = t->wrap_t = wrap;
    t->source = "test texture";
    return t;
}

// A quad on the plane z (ScreenPlane) covering screen x0..x1, y0..y1 (pixels, y down),
// with texture coordinates s0..s1 across and t0 (bottom, y1) .. t1 (top, y0).
Mesh quad(const test::ScreenPlane& sp, double x0, double y0, double x1, double y1, glm::vec2 st0, glm::vec2 st1,
          double z = 0.0) {
    Mesh m;
    m.positions = {sp.at(x0, y1, z), sp.at(x1, y1, z), sp.at(x1, y0, z), sp.at(x0, y0, z)};
    m.normals.assign(4, glm::vec3(0, 0, 1));
    m.uvs = {{st0.x, st0.y}, {st1.x, st0.y}, {st1.x, st1.y}, {st0.x, st1.y}};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    m.source = "quad";
    return m;
}

// Emission 1 and nothing else: the lit colour is white, so the pixel is the texel.
Material unlit(std::shared_ptr<const Texture> t) {
    Material m;
    m.emission = glm::vec4(1.0f);
    m.ambient = m.diffuse = glm::vec4(0, 0, 0, 1);
    m.texture = std::move(t);
    return m;
}

// A white directional light along the view: n.L = n.h = 1 on a quad facing the camera.
Light head_on_light() {
    Light l;
    l.position = glm::vec4(0, 0, 1, 0);
    l.diffuse = l.specular = glm::vec4(1.0f);
    return l;
}

Scene scene_of(const test::ScreenPlane& sp) {
    Scene s;
    s.image.width = sp.width;
    s.image.height = sp.height;
    s.camera = sp.camera();
    s.light_model.ambient = glm::vec4(0, 0, 0, 1);
    return s;
}

// The scene rendered by the reference and by the kernels (every output), each to be
// held to the closed form.
std::vector<std::pair<std::string, Frame>> render_both(const Scene& s) {
    std::vector<std::pair<std::string, Frame>> frames;
    auto ref = open_reference_renderer(Outputs::all());
    ref->upload(s);
    frames.emplace_back("reference", ref->render());
    RenderOptions options;
    options.outputs = Outputs::all();
    auto cl = test::cl_renderer(options);
    if (!cl) {
        if (!test::allow_no_opencl()) FAIL("no OpenCL CPU device: the kernels' half of this test cannot run");
        WARN("SKIPPED (CLSHADE_TESTS_ALLOW_NO_OPENCL=1): the kernels' half of this test");
        return frames;
    }
    cl->upload(s);
    frames.emplace_back("kernels", cl->render());
    return frames;
}

glm::vec4 pixel(const Frame& f, int x, int y) {
    return glm::vec4(f.colour.at(x, y, 0), f.colour.at(x, y, 1), f.colour.at(x, y, 2), f.colour.at(x, y, 3));
}

bool close(glm::vec4 a, glm::vec4 b, float eps = 2e-4f) {
    return glm::all(glm::lessThanEqual(glm::abs(a - b), glm::vec4(eps)));
}

}  // namespace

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

TEST_CASE("alpha mask: holes in colour, depth and ids, what is behind shows through", "[cl][ref][textures]") {
    test::ScreenPlane sp;
    for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
        Scene s = scene_of(sp);
        s.shading = shading;
        // Front quad (z = 0.5) over the whole image, alpha 0 then 1 across (2 x 1 texels,
        // clamped): alpha = 2 s - 1/2 between s = 1/4 and 3/4, below 0.5 left of x = 32.
        auto t = texture(
            2, 1, [](int i, int) { return glm::vec4(1.0f, 0.0f, 0.0f, float(i)); }, Wrap::ClampToEdge);
        Material front = unlit(t);
        front.alpha_cutoff = 0.5f;
        s.objects.push_back(test::object(quad(sp, -8, -8, 72, 72, {-0.1f, 0.0f}, {1.1f, 1.0f}, 0.5), front));
        // Behind it (z = 0), the lower half only: green.
        Material back;
        back.emission = glm::vec4(0, 1, 0, 1);
        back.ambient = back.diffuse = glm::vec4(0, 0, 0, 1);
        s.objects.push_back(test::object(quad(sp, 0, 32, 64, 64, {0, 0}, {1, 1}), back));
        for (const auto& [device, f] : render_both(s)) {
            INFO(device << ", shading " << to_string(shading));
            for (int y = 2; y < 64; y += 6) {
                for (int x = 0; x < 64; x += 3) {
                    // x_s of the front quad: s = -0.1 + 1.2 (x + 1/2 + 8) / 80; alpha = 2 s - 1/2, clamped.
                    const double st = -0.1 + 1.2 * (x + 0.5 + 8.0) / 80.0;
                    const double alpha = std::clamp(2.0 * st - 0.5, 0.0, 1.0);
                    if (std::abs(alpha - 0.5) < 0.02) continue;
                    INFO("pixel " << x << ", " << y << ", alpha " << alpha);
                    const size_t i = size_t(y) * 64 + x;
                    if (alpha >= 0.5) {
                        CHECK(close(pixel(f, x, y), glm::vec4(1, 0, 0, float(alpha)), 1e-3f));
                        CHECK(f.object[i] == 0);
                        CHECK(f.depth.pixels[i] < 1.0f);
                    } else if (y >= 32) {
                        CHECK(close(pixel(f, x, y), glm::vec4(0, 1, 0, 1)));
                        CHECK(f.object[i] == 1);
                        CHECK(f.triangle[i] >= 2);  // the back quad's triangles
                    } else {
                        CHECK(close(pixel(f, x, y), glm::vec4(0, 0, 0, 1)));  // the background
                        CHECK(f.depth.pixels[i] == 1.0f);
                        CHECK(f.triangle[i] == CLS_NO_TRIANGLE);
                        CHECK(f.object[i] == CLS_NO_TRIANGLE);
                    }
                }
            }
        }
    }
}

TEST_CASE("alpha test without a texture: an alpha equal to the cutoff stays, one below is a hole",
          "[cl][ref][textures]") {
    test::ScreenPlane sp;
    for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
        Scene s = scene_of(sp);
        s.shading = shading;
        // Left: alpha exactly the cutoff (kept, as glTF's MASK and GL_GEQUAL keep it);
        // right: one step of 8-bit alpha below it (discarded).
        Material kept;
        kept.emission = glm::vec4(1.0f);
        kept.ambient = glm::vec4(0, 0, 0, 1);
        kept.diffuse = glm::vec4(0, 0, 0, 0.5f);
        kept.alpha_cutoff = 0.5f;
        Material dropped = kept;
        dropped.diffuse.a = 0.5f - 1.0f / 255.0f;
        s.objects.push_back(test::object(quad(sp, 0, 0, 32, 64, {0, 0}, {1, 1}), kept));
        s.objects.push_back(test::object(quad(sp, 32, 0, 64, 64, {0, 0}, {1, 1}), dropped));
        for (const auto& [device, f] : render_both(s)) {
            INFO(device << ", shading " << to_string(shading));
            size_t left = 0, right = 0;
            for (int y = 0; y < 64; ++y) {
                for (int x = 0; x < 64; ++x)
                    (x < 32 ? left : right) += f.triangle[size_t(y) * 64 + x] != CLS_NO_TRIANGLE;
            }
            CHECK(left == 32 * 64);
            CHECK(right == 0);
            CHECK(close(pixel(f, 10, 10), glm::vec4(1, 1, 1, 0.5f)));
        }
    }
}

TEST_CASE("GL_MODULATE with the separate specular colour: texel x primary + secondary", "[cl][ref][textures]") {
    test::ScreenPlane sp;
    for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
        Scene s = scene_of(sp);
        s.shading = shading;
        s.lights = {head_on_light()};
        Material m;
        m.ambient = glm::vec4(0, 0, 0, 1);
        m.diffuse = glm::vec4(0.5f, 0.5f, 0.5f, 0.8f);
        m.specular = glm::vec4(0.6f, 0.6f, 0.6f, 1.0f);
        m.shininess = 10.0f;
        m.texture = texture(2, 2, [](int, int) { return glm::vec4(0.2f, 0.2f, 0.2f, 0.5f); });
        s.objects.push_back(test::object(quad(sp, 0, 0, 64, 64, {0, 0}, {1, 1}), m));
        // Untextured, the same material: clamp(0.5 + 0.6) = 1.
        Material plain = m;
        plain.texture = nullptr;
        s.objects.push_back(test::object(quad(sp, 0, 0, 64, 32, {0, 0}, {1, 1}, 0.5), plain));
        for (const auto& [device, f] : render_both(s)) {
            INFO(device);
            INFO("shading " << to_string(shading));
            // primary 0.5, secondary 0.6: 0.2 x 0.5 + 0.6 = 0.7; alpha 0.5 x 0.8 = 0.4.
            CHECK(close(pixel(f, 20, 50), glm::vec4(0.7f, 0.7f, 0.7f, 0.4f)));
            CHECK(close(pixel(f, 20, 10), glm::vec4(1.0f, 1.0f, 1.0f, 0.8f)));
        }
    }
}

TEST_CASE("vertex colours on a textured quad: GL_MODULATE takes their colour and alpha in every mode",
          "[cl][ref][textures]") {
    // A file's part with vertex colours and a texture: the colour replaces the material's
    // ambient and diffuse (glColorMaterial), its alpha is the lit alpha, and the texel
    // modulates both. One colour at every corner, so flat's mean, Gouraud's and Phong's
    // interpolation all give it; its blue (1) is not its alpha (0.4).
    test::ScreenPlane sp;
    for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
        Scene s = scene_of(sp);
        s.shading = shading;
        s.lights = {head_on_light()};
        Mesh m = quad(sp, 0, 0, 64, 64, {0, 0}, {1, 1});
        m.colours.assign(4, glm::vec4(0.5f, 0.25f, 1.0f, 0.4f));
        MeshPart part;
        part.vertex_count = 4;
        part.vertex_colours = true;
        part.material.ambient = glm::vec4(0, 0, 0, 1);
        part.material.texture = texture(2, 2, [](int, int) { return glm::vec4(0.8f, 0.8f, 0.8f, 0.5f); });
        m.parts = {part};
        Object o = test::object(std::move(m));
        o.file_materials = true;
        s.objects.push_back(o);
        for (const auto& [device, f] : render_both(s)) {
            INFO(device);
            INFO("shading " << to_string(shading));
            // Lit (n.L = 1, no ambient, no specular): the colour; times the texel:
            // (0.4, 0.2, 0.8), alpha 0.4 x 0.5.
            CHECK(close(pixel(f, 20, 20), glm::vec4(0.4f, 0.2f, 0.8f, 0.2f)));
            CHECK(close(pixel(f, 45, 40), glm::vec4(0.4f, 0.2f, 0.8f, 0.2f)));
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
    CHECK(b.textures[0].offset[1] == 16);
    CHECK(b.textures[0].offset[2] == 20);
    CHECK(b.textures[0].wrap_s == CLS_WRAP_MIRRORED_REPEAT);
    CHECK(b.texels.size() == 21);
    CHECK(b.vertex_attrs[2].u == 1.0f);
    CHECK(b.vertex_attrs[2].v == 1.0f);
}

TEST_CASE("the same meshes uploaded again with another texture render the new one", "[cl][ref][textures]") {
    test::ScreenPlane sp;
    Scene s = scene_of(sp);
    auto red = texture(2, 2, [](int, int) { return glm::vec4(1, 0, 0, 1); });
    auto blue = texture(2, 2, [](int, int) { return glm::vec4(0, 0, 1, 1); });
    s.objects.push_back(test::object(quad(sp, 0, 0, 64, 64, {0, 0}, {1, 1}), unlit(red)));
    RenderOptions options;
    options.outputs = Outputs::all();
    auto cl = test::cl_renderer(options);
    REQUIRE_CL(cl);
    cl->upload(s);
    CHECK(close(pixel(cl->render(), 20, 20), glm::vec4(1, 0, 0, 1)));
    s.objects[0].material.texture = blue;  // the same mesh: only materials and textures go again
    cl->upload(s);
    CHECK(close(pixel(cl->render(), 20, 20), glm::vec4(0, 0, 1, 1)));
    // Neither a texture nor the alpha test: the program without them (as a new
    // renderer's), then back to the one with them.
    s.objects[0].material.texture = nullptr;
    cl->upload(s);
    const Frame plain = cl->render();
    CHECK(close(pixel(plain, 20, 20), glm::vec4(1, 1, 1, 1)));
    auto fresh = test::cl_renderer(options);
    fresh->upload(s);
    CHECK(test::identical(plain, fresh->render()));
    s.objects[0].material.texture = red;
    cl->upload(s);
    CHECK(close(pixel(cl->render(), 20, 20), glm::vec4(1, 0, 0, 1)));
}

TEST_CASE("textures over the device's texture memory are downscaled a level at a time, with a warning",
          "[cl][textures]") {
    test::ScreenPlane sp;
    Scene s = scene_of(sp);
    // A 64 x 64 checker (5461 texels with its chain) and a 16 x 16 one (341): room for
    // 1706 texels keeps the small one and halves the large one, to its level 1.
    auto checker = [](int n) {
        return texture(n, n,
                       [](int i, int j) { return glm::vec4(float((i + j) % 2), float(i % 3) / 2.0f, 0.5f, 1.0f); });
    };
    auto large = checker(64), small = checker(16);
    s.objects.push_back(test::object(quad(sp, 0, 0, 64, 32, {0, 0}, {1, 1}), unlit(large)));
    s.objects.push_back(test::object(quad(sp, 0, 32, 64, 64, {0, 0}, {1, 1}), unlit(small)));
    RenderOptions options;
    options.outputs = Outputs::all();
    options.texture_memory = (1365 + 341) * sizeof(cls_float4);
    auto cl = test::cl_renderer(options);
    REQUIRE_CL(cl);
    cl->upload(s);
    const std::vector<std::string> warnings = cl->upload_warnings();
    REQUIRE(warnings.size() == 1);
    CHECK(warnings[0].find("test texture: texture downscaled from 64 x 64 to 32 x 32") == 0);
    const Frame fitted = cl->render();
    // The same as the scene whose large texture is its own level 1 from the start.
    const MipChain chain = build_mip_chain(*large);
    auto half = std::make_shared<Texture>(*large);
    half->width = half->height = 32;
    half->texels.assign(chain.texels.begin() + long(chain.offset[1]), chain.texels.begin() + long(chain.offset[2]));
    s.objects[0].material.texture = half;
    options.texture_memory = 0;
    auto plain = test::cl_renderer(options);
    plain->upload(s);
    CHECK(plain->upload_warnings().empty());
    CHECK(test::identical(fitted, plain->render()));
    // Not even 1 x 1 images fit: a DeviceError naming the room.
    options.texture_memory = sizeof(cls_float4);
    auto none = test::cl_renderer(options);
    CHECK_THROWS_WITH(none->upload(s), Catch::Contains("textures do not fit the device's 16 bytes"));
}

TEST_CASE("two-sided lighting on a textured back face: each side's own two parts", "[cl][ref][textures]") {
    // A back-facing quad whose stored normal faces away: lit with the negated normal,
    // head-on, so its secondary (specular) part is the back side's, not the front's 0.
    test::ScreenPlane sp;
    Scene s = scene_of(sp);
    s.light_model.two_side = true;
    s.lights = {head_on_light()};
    Material m;
    m.ambient = glm::vec4(0, 0, 0, 1);
    m.diffuse = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
    m.specular = glm::vec4(0.4f, 0.4f, 0.4f, 1.0f);
    m.shininess = 8.0f;
    m.texture = texture(4, 4, [](int i, int j) { return glm::vec4(0.25f * float(i), 0.25f * float(j), 0.5f, 1.0f); });
    Mesh back = quad(sp, 4, 4, 60, 60, {0, 0}, {1, 1});
    back.triangles = {{0, 2, 1}, {0, 3, 2}};  // clockwise on screen: back faces
    back.normals.assign(4, glm::vec3(0, 0, -1));
    s.objects.push_back(test::object(back, m));
    RenderOptions options;
    options.outputs = Outputs::all();
    auto cl = test::cl_renderer(options);
    REQUIRE_CL(cl);
    auto ref = open_reference_renderer(options.outputs);
    for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
        INFO("shading " << to_string(shading));
        s.shading = shading;
        cl->upload(s);
        ref->upload(s);
        const Frame a = cl->render(), b = ref->render();
        test::Diff d = test::compare(a, b, test::kTexturedColourTolerance);
        INFO(d.describe());
        CHECK(d.ok());
        // primary 0.5 (head-on diffuse), secondary 0.4: texel x 0.5 + 0.4 at the quad's centre.
        const glm::vec4 c = pixel(a, 32, 32);
        CHECK(c.b == Approx(0.5f * 0.5f + 0.4f).margin(1e-3));
    }
}
