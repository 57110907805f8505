// test_textures_shading.cpp [cl][ref]: textures in the shading, in closed form on the
// reference and the kernels: alpha-mask holes in colour, depth and ids, and the alpha
// test without a texture; GL_MODULATE with the separate specular colour, with vertex
// colours, and on a two-sided lit back face.
#include <algorithm>
#include <cmath>

#include "textured_quads.hpp"

using namespace clshade;
using namespace test::textures;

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
