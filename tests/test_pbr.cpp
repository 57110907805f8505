// test_pbr.cpp [ref][cl][pbr]: glTF's metallic-roughness materials. The reference's BRDF
// against values worked out by hand from the specification's formulas (Appendix B),
// then the kernels against the reference: factors, every texture, vertex colours,
// lights of every kind, multisampling, sRGB textures and the sRGB output.
#include <cmath>

#include "helpers.hpp"
#include "reference/reference.hpp"
#include "textured_quads.hpp"

using namespace clshade;
using namespace test::textures;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A white directional light from `dir` (eye space), diffuse d and specular s.
ClsLight eye_light(glm::vec3 dir, float d = 1.0f, float s = 1.0f) {
    ClsLight l{};
    l.position = cls_make_float4(dir.x, dir.y, dir.z, 0.0f);
    l.diffuse = cls_make_float4(d, d, d, 1);
    l.specular = cls_make_float4(s, s, s, 1);
    l.k0 = 1.0f;
    l.spot_cos_cutoff = -1.0f;
    return l;
}

// The BRDF at the point (0, 0, -1) facing the eye (N = V = +z), no ambient.
glm::vec4 head_on(const PbrInputs& in, const std::vector<ClsLight>& lights, float ambient = 0.0f) {
    ClsView view{};
    view.global_ambient = cls_make_float4(ambient, ambient, ambient, 1);
    return pbr_ref(glm::dvec3(0, 0, -1), glm::dvec3(0, 0, 1), in, lights, view);
}

PbrInputs inputs(glm::dvec3 base, double metallic, double roughness) {
    PbrInputs in;
    in.base = glm::dvec4(base, 1.0);
    in.metallic = metallic;
    in.roughness = roughness;
    return in;
}

void check_rgb(const glm::vec4& c, double r, double g, double b, double eps = 1e-6) {
    INFO("got (" << c.r << ", " << c.g << ", " << c.b << ")");
    CHECK(c.r == Approx(r).margin(eps));
    CHECK(c.g == Approx(g).margin(eps));
    CHECK(c.b == Approx(b).margin(eps));
}

}  // namespace

TEST_CASE("PBR reference: a white dielectric lit head-on", "[ref][pbr]") {
    // F = 0.04 at V.H = 1; alpha 1: D = 1/pi, Vis = 1/4. Diffuse (1 - F) x 1 = 0.96, the
    // highlight pi x 0.04 / pi / 4 = 0.01.
    check_rgb(head_on(inputs({1, 1, 1}, 0, 1), {eye_light({0, 0, 1}, 1, 0)}), 0.96, 0.96, 0.96);
    check_rgb(head_on(inputs({1, 1, 1}, 0, 1), {eye_light({0, 0, 1}, 0, 1)}), 0.01, 0.01, 0.01);
    // A Lambertian white surface facing a light of diffuse colour c reflects (1 - F) c.
    check_rgb(head_on(inputs({1, 1, 1}, 0, 1), {eye_light({0, 0, 1}, 0.5f, 0)}), 0.48, 0.48, 0.48);
}

TEST_CASE("PBR reference: a rough metal has no diffuse and F0 = its base colour", "[ref][pbr]") {
    // metallic 1: c_diff 0, F = F0 = base; the highlight 0.25 F0.
    check_rgb(head_on(inputs({1, 0.5, 0.25}, 1, 1), {eye_light({0, 0, 1})}), 0.25, 0.125, 0.0625);
    // Half metallic: c_diff = base / 2, F0 = (0.04 + base) / 2.
    const glm::dvec3 f0 = (glm::dvec3(0.04) + glm::dvec3(1, 0.5, 0.25)) / 2.0;
    const glm::dvec3 c = (1.0 - f0) * glm::dvec3(0.5, 0.25, 0.125) + 0.25 * f0;
    check_rgb(head_on(inputs({1, 0.5, 0.25}, 0.5, 1), {eye_light({0, 0, 1})}), c.r, c.g, c.b);
}

TEST_CASE("PBR reference: a light at 60 degrees, a grazing one and one behind", "[ref][pbr]") {
    // L at 60 degrees from N = V: N.L = 1/2, H halfway (30 degrees), alpha 1: D = 1/pi,
    // Vis = 1 / (2 (1/2 + 1)) = 1/3.
    const double h = std::cos(kPi / 6), F = 0.04 + 0.96 * std::pow(1.0 - h, 5);
    const double expected = 0.5 * (1.0 - F) + kPi * 0.5 * F / kPi / 3.0;
    const glm::vec3 L(float(std::sin(kPi / 3)), 0.0f, 0.5f);
    check_rgb(head_on(inputs({1, 1, 1}, 0, 1), {eye_light(L)}), expected, expected, expected);
    check_rgb(head_on(inputs({1, 1, 1}, 0, 0.5), {eye_light({1, 0, 0})}), 0, 0, 0);  // N.L = 0
    check_rgb(head_on(inputs({1, 1, 1}, 0, 0.5), {eye_light({0, 0.6f, -0.8f})}), 0, 0, 0);
}

TEST_CASE("PBR reference: roughness 1's white metal reflects 1 - ln 2 of a uniform sky head-on", "[ref][pbr]") {
    // The directional albedo with V = N: the integral of f cos over the hemisphere. At
    // alpha 1, D = 1/pi and Vis = 1 / (2 (N.L + 1)), so f = 1 / (2 pi (c + 1)) for a
    // white metal (F = 1), and the integral of c / (c + 1) over c in [0, 1] is 1 - ln 2.
    // pbr_ref returns pi f c per light, and dw = 2 pi dc: the albedo is twice its mean
    // over c.
    const int n = 2000;
    double sum = 0.0;
    for (int k = 0; k < n; ++k) {
        const double c = (k + 0.5) / n, s = std::sqrt(1.0 - c * c);
        sum += head_on(inputs({1, 1, 1}, 1, 1), {eye_light(glm::vec3(float(s), 0.0f, float(c)), 0, 1)}).r;
    }
    CHECK(2.0 * sum / n == Approx(1.0 - std::log(2.0)).margin(1e-4));
}

TEST_CASE("PBR reference: roughness 0 has no punctual highlight, the ambient is occlusion x (c_diff + F0)",
          "[ref][pbr]") {
    check_rgb(head_on(inputs({1, 1, 1}, 1, 0), {eye_light({0, 0, 1})}), 0, 0, 0);
    PbrInputs in = inputs({0.5, 0.5, 0.5}, 0, 1);
    in.occlusion = 0.5;
    in.emissive = glm::dvec3(0.1, 0.2, 0.3);
    // 0.5 x (0.5 + 0.04) x 0.2 + emissive.
    check_rgb(head_on(in, {}, 0.2f), 0.1 + 0.054, 0.2 + 0.054, 0.3 + 0.054);
}

namespace {

void check_kernels_match_reference(const Scene& s, float tolerance = test::kPbrColourTolerance) {
    const auto frames = render_both(s);
    if (frames.size() < 2) return;
    const test::Diff d = test::compare(frames[1].second, frames[0].second, tolerance);
    INFO(d.describe());
    CHECK(d.ok());
    // The 8-bit colour is the float colour sRGB-encoded (Auto: some material is PBR).
    for (const auto& [device, f] : frames) {
        INFO(device);
        const Image8 expected = to_8bit(f.colour, true);
        size_t off = 0;
        for (size_t i = 0; i < expected.pixels.size(); ++i)
            off += std::abs(int(expected.pixels[i]) - int(f.colour8.pixels[i])) > (device == "kernels" ? 1 : 0);
        CHECK(off == 0);
    }
}

// A 5 x 5 grid of spheres, metallic by row and roughness by column, under a directional,
// a point and a spot light with ambient parts.
Scene sphere_grid(int samples) {
    Scene s;
    s.image.width = 160;
    s.image.height = 160;
    s.image.samples = samples;
    s.camera.eye = {0, 0, 9};
    s.camera.fovy = 40;
    s.light_model.ambient = glm::vec4(0.05f, 0.05f, 0.05f, 1);
    Light key, point, spot;
    key.position = {-0.4f, 0.6f, 1, 0};
    key.ambient = glm::vec4(0.02f, 0.02f, 0.02f, 1);
    point.position = {2, -1, 3, 1};
    point.attenuation = {0.5f, 0.1f, 0.05f};
    point.diffuse = glm::vec4(0.6f, 0.5f, 0.4f, 1);
    point.specular = glm::vec4(0.9f, 0.9f, 1.0f, 1);
    spot.position = {0, 3, 4, 1};
    spot.spot_direction = {0, -0.6f, -0.8f};
    spot.spot_cutoff = 25;
    spot.spot_exponent = 4;
    s.lights = {key, point, spot};
    auto sphere = std::make_shared<Mesh>(make_sphere(0.5f, 24, 12));
    for (int row = 0; row < 5; ++row)
        for (int col = 0; col < 5; ++col) {
            Object o;
            o.mesh = sphere;
            o.world_from_object = make_transform({1.2f * (col - 2), 1.2f * (2 - row), 0});
            o.material.model = MaterialModel::Pbr;
            o.material.base_colour = glm::vec4(0.9f, 0.6f, 0.3f, 1);
            o.material.metallic = row / 4.0f;
            o.material.roughness = col / 4.0f;
            s.objects.push_back(o);
        }
    return s;
}

}  // namespace

TEST_CASE("PBR kernels equal the reference: metals and dielectrics under every light kind, 1 and 4 samples",
          "[cl][ref][pbr]") {
    const int samples = GENERATE(1, 4);
    INFO("samples " << samples);
    check_kernels_match_reference(sphere_grid(samples));
}

TEST_CASE("PBR kernels equal the reference: every texture, sRGB and linear, and vertex colours", "[cl][ref][pbr]") {
    test::ScreenPlane sp;
    Scene s = scene_of(sp);
    s.light_model.ambient = glm::vec4(0.1f, 0.1f, 0.1f, 1);
    Light l;
    l.position = {0.3f, 0.4f, 1, 0};
    Light p;
    p.position = {-1, 1, 2, 1};
    p.attenuation = {1, 0, 0.1f};
    s.lights = {l, p};
    auto pattern = [](int i, int j) {
        return glm::u8vec4(uint8_t(40 * i + 20), uint8_t(30 * j + 10), uint8_t(200 - 25 * (i + j)), uint8_t(255));
    };
    Material m;
    m.model = MaterialModel::Pbr;
    m.base_colour = glm::vec4(1, 0.9f, 0.8f, 1);
    m.metallic = 0.8f;
    m.roughness = 0.7f;
    m.emission = glm::vec4(0.3f, 0.2f, 0.1f, 1);
    m.occlusion_strength = 0.6f;
    m.texture = texture(5, 6, pattern);
    m.metallic_roughness_texture = texture(
        4, 4, [](int i, int j) { return glm::vec4(0.0f, 0.2f + 0.2f * float(i), 1.0f - 0.2f * float(j), 1.0f); });
    m.emissive_texture =
        texture(3, 3, [](int i, int j) { return glm::u8vec4(uint8_t(100 * i), uint8_t(120 * j), 60, 255); });
    m.occlusion_texture =
        texture(8, 8, [](int i, int j) { return glm::u8vec4(uint8_t(30 * ((i + j) % 9)), 0, 0, 255); });
    // Minified (a 16-texel quad over 12 pixels of a 4 x 4 repeat) and magnified.
    s.objects.push_back(test::object(quad(sp, 2, 2, 30, 62, {0, 0}, {3, 2}), m));
    s.objects.push_back(test::object(quad(sp, 34, 2, 62, 30, {0.1f, 0.2f}, {0.6f, 0.7f}), m));
    // A float sRGB texture, and vertex colours (COLOR_0) on the base colour.
    Material f = m;
    f.texture =
        texture(2, 2, [](int i, int j) { return glm::vec4(0.2f + 0.6f * float(i), 0.5f, 0.1f + 0.8f * float(j), 1); });
    Mesh coloured = quad(sp, 34, 34, 62, 62, {0, 0}, {1, 1});
    coloured.colours = {{1, 0, 0, 1}, {0, 1, 0, 0.5f}, {0, 0, 1, 1}, {1, 1, 1, 0.8f}};
    MeshPart part;
    part.vertex_count = 4;
    part.material = f;
    part.vertex_colours = true;
    coloured.parts = {part};
    Object o = test::object(coloured);
    o.file_materials = true;
    s.objects.push_back(o);
    check_kernels_match_reference(s);
}

TEST_CASE("PBR: every 8-bit sRGB value decodes as the specification's formula", "[cl][ref][pbr]") {
    // An emissive-only material (black base, no lights) over a 256 x 1 emissive ramp, one
    // pixel a texel: the float colour is the decoded texel (up to the bilinear weight
    // the reference's double texture coordinates give the neighbour, about 1e-7).
    test::ScreenPlane sp;
    sp.width = 256;
    sp.height = 4;
    Scene s = scene_of(sp);
    Material m;
    m.model = MaterialModel::Pbr;
    m.base_colour = glm::vec4(0, 0, 0, 1);
    m.metallic = 0.0f;
    m.emission = glm::vec4(1.0f);
    m.emissive_texture = texture(
        256, 1, [](int i, int) { return glm::u8vec4(uint8_t(i), uint8_t(255 - i), 0, 255); }, Wrap::ClampToEdge);
    s.objects.push_back(test::object(quad(sp, 0, 0, 256, 4, {0, 0}, {1, 1}), m));
    // F0's 0.04 under no light adds nothing; the global ambient is 0.
    for (const auto& [device, f] : render_both(s)) {
        INFO(device);
        for (int i = 0; i < 256; ++i) {
            INFO("texel " << i);
            const double c = i / 255.0, expected = c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
            CHECK(f.colour.at(i, 1, 0) == Approx(expected).margin(1e-6));
        }
    }
}

TEST_CASE("scenes without PBR materials keep linear 8-bit colour and colour_space chooses", "[cl][ref][pbr]") {
    test::ScreenPlane sp;
    Scene s = scene_of(sp);
    s.lights = {head_on_light()};
    Material half;
    half.ambient = glm::vec4(0, 0, 0, 1);
    half.diffuse = glm::vec4(0.5f, 0.5f, 0.5f, 1);
    s.objects.push_back(test::object(quad(sp, 0, 0, 64, 64, {0, 0}, {1, 1}), half));
    for (ColourSpace space : {ColourSpace::Auto, ColourSpace::Linear, ColourSpace::Srgb}) {
        s.image.colour_space = space;
        for (const auto& [device, f] : render_both(s)) {
            INFO(device << ", colour space " << int(space));
            CHECK(f.colour.at(10, 10, 0) == Approx(0.5f));
            // round(0.5 x 255) = 128 linear; sRGB 1.055 x 0.5^(1/2.4) - 0.055 = 0.7354: 188.
            CHECK(int(f.colour8.pixels[(10 * 64 + 10) * 4]) == (space == ColourSpace::Srgb ? 188 : 128));
            CHECK(int(f.colour8.pixels[(10 * 64 + 10) * 4 + 3]) == 255);
        }
    }
}

TEST_CASE("a PBR material built in code is held to its ranges", "[scene][pbr][bad-input]") {
    Scene s = test::textures::scene_of(test::ScreenPlane{});
    s.objects.push_back(test::object(make_cube(1.0f)));
    Material& m = s.objects[0].material;
    m.model = MaterialModel::Pbr;
    m.roughness = 1.5f;
    CHECK_THROWS_WITH(validate_scene(s),
                      Catch::Matchers::StartsWith("objects[0].material.roughness: 1.5 is out of range"));
    m.roughness = 0.5f;
    m.transforms[2].rotation = std::nanf("");
    CHECK_THROWS_WITH(validate_scene(s), "objects[0].material.transforms[2].rotation: is not a finite number");
    m.transforms[2].rotation = 0.0f;
    CHECK_NOTHROW(validate_scene(s));
}

TEST_CASE("PBR: the base colour texture is sRGB-decoded before it lights", "[cl][ref][pbr]") {
    // A white rough dielectric head-on under a light of diffuse 1 (no specular, no
    // ambient), its base colour texture 128/255 everywhere: (1 - 0.04) x decode(128/255).
    test::ScreenPlane sp;
    Scene s = scene_of(sp);
    Light l = head_on_light();
    l.specular = glm::vec4(0, 0, 0, 1);
    s.lights = {l};
    Material m;
    m.model = MaterialModel::Pbr;
    m.metallic = 0.0f;
    m.roughness = 1.0f;
    m.texture = texture(2, 2, [](int, int) { return glm::u8vec4(128, 128, 128, 255); });
    s.objects.push_back(test::object(quad(sp, 0, 0, 64, 64, {0, 0}, {1, 1}), m));
    const double c = 128.0 / 255.0, expected = 0.96 * std::pow((c + 0.055) / 1.055, 2.4);
    for (const auto& [device, f] : render_both(s)) {
        INFO(device);
        CHECK(f.colour.at(32, 32, 0) == Approx(expected).margin(1e-4));
    }
}
