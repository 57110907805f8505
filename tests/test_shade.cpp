// test_shade.cpp [ref][cl]: the shade stage. The reference's lighting equation against
// values worked out by hand, one term at a time; then the kernels' outputs: 8-bit colour
// from the float colour, outputs on request, and object ids, eye distance, normals and
// barycentrics against the reference.
#include <cmath>
#include <cstdio>

#include "helpers.hpp"
#include "reference/reference.hpp"
#include "scenes.hpp"

using namespace clshade;

namespace {

cls_float4 c4(float r, float g, float b, float a = 1.0f) { return cls_make_float4(r, g, b, a); }

ClsMaterial material(cls_float4 e, cls_float4 a, cls_float4 d, cls_float4 s, float shininess) {
    ClsMaterial m{};
    m.emission = e;
    m.ambient = a;
    m.diffuse = d;
    m.specular = s;
    m.shininess = shininess;
    return m;
}

// A white light with no ambient, unattenuated, no spot.
ClsLight light(cls_float4 position) {
    ClsLight l{};
    l.position = position;
    l.ambient = c4(0, 0, 0);
    l.diffuse = c4(1, 1, 1);
    l.specular = c4(1, 1, 1);
    l.spot_direction = c4(0, 0, -1, 0);
    l.k0 = 1.0f;
    l.spot_cos_cutoff = -1.0f;
    return l;
}

// The view parameters lighting reads: the global ambient and the local viewer.
ClsView lighting_view(float global_ambient = 0.0f, bool local_viewer = false) {
    ClsView view{};
    view.global_ambient = c4(global_ambient, global_ambient, global_ambient);
    view.local_viewer = local_viewer;
    return view;
}

const cls_float4 kBlack = c4(0, 0, 0);
const cls_float4 kWhite = c4(1, 1, 1);
const glm::vec3 kUp(0, 0, 1);  // the normal used throughout
constexpr double kDeg = 3.14159265358979323846 / 180.0;

glm::vec4 lit(const ClsMaterial& m, const std::vector<ClsLight>& lights, const ClsView& view,
              glm::vec3 p = glm::vec3(0.0f), glm::vec3 n = kUp) {
    return light_ref(p, n, m, lights, view);
}

void check_rgb(const glm::vec4& c, double r, double g, double b) {
    INFO("got (" << c.r << ", " << c.g << ", " << c.b << ")");
    CHECK(c.r == Approx(r).margin(1e-5));
    CHECK(c.g == Approx(g).margin(1e-5));
    CHECK(c.b == Approx(b).margin(1e-5));
}

}  // namespace

TEST_CASE("emission only", "[ref][lighting]") {
    ClsMaterial m = material(c4(0.1f, 0.2f, 0.3f), c4(0.5f, 0.5f, 0.5f), c4(0.8f, 0.8f, 0.8f, 0.5f), kBlack, 0);
    glm::vec4 c = lit(m, {}, lighting_view(0.0f));
    check_rgb(c, 0.1, 0.2, 0.3);
    CHECK(c.a == Approx(0.5));
}

TEST_CASE("global and per-light ambient", "[ref][lighting]") {
    ClsMaterial m = material(kBlack, c4(0.5f, 0.25f, 1.0f), kBlack, kBlack, 0);
    check_rgb(lit(m, {}, lighting_view(0.2f)), 0.1, 0.05, 0.2);
    ClsLight l = light(c4(0, 0, 1, 0));
    l.ambient = c4(0.4f, 0.4f, 0.4f);
    l.diffuse = kBlack;
    // Per-light ambient applies even when the light is behind the surface.
    check_rgb(lit(m, {l}, lighting_view(0.2f), glm::vec3(0), -kUp), 0.1 + 0.2, 0.05 + 0.1, 0.2 + 0.4);
}

TEST_CASE("diffuse at known angles", "[ref][lighting]") {
    ClsMaterial m = material(kBlack, kBlack, c4(0.8f, 0.4f, 0.2f), kBlack, 0);
    for (double angle : {0.0, 30.0, 60.0, 89.0, 90.0, 120.0, 180.0}) {
        INFO("angle " << angle);
        ClsLight l = light(c4(float(std::sin(angle * kDeg)), 0, float(std::cos(angle * kDeg)), 0));
        double k = std::max(0.0, std::cos(angle * kDeg));
        check_rgb(lit(m, {l}, lighting_view()), 0.8 * k, 0.4 * k, 0.2 * k);
    }
}

TEST_CASE("specular with an infinite viewer uses h = normalize(L + (0,0,1))", "[ref][lighting]") {
    ClsMaterial m = material(kBlack, kBlack, kBlack, c4(1, 0.5f, 0.25f), 10.0f);
    // Light straight on: h = n, full highlight.
    check_rgb(lit(m, {light(c4(0, 0, 1, 0))}, lighting_view()), 1.0, 0.5, 0.25);
    // Light at 60 degrees: h is at 30 degrees from n.
    double s = std::pow(std::cos(30 * kDeg), 10.0);
    ClsLight l = light(c4(float(std::sin(60 * kDeg)), 0, float(std::cos(60 * kDeg)), 0));
    check_rgb(lit(m, {l}, lighting_view()), s, 0.5 * s, 0.25 * s);
    // The infinite viewer ignores where the point is.
    check_rgb(lit(m, {l}, lighting_view(), glm::vec3(5, 3, -7)), s, 0.5 * s, 0.25 * s);
}

TEST_CASE("specular with a local viewer uses V = normalize(-p)", "[ref][lighting]") {
    ClsMaterial m = material(kBlack, kBlack, kBlack, kWhite, 8.0f);
    // p = (2, 0, -2): V is 45 degrees off n, the light is along n, so h is 22.5 degrees off.
    double s = std::pow(std::cos(22.5 * kDeg), 8.0);
    check_rgb(lit(m, {light(c4(0, 0, 1, 0))}, lighting_view(0.0f, true), glm::vec3(2, 0, -2)), s, s, s);
    // Straight in front of the eye, V = (0,0,1) again.
    check_rgb(lit(m, {light(c4(0, 0, 1, 0))}, lighting_view(0.0f, true), glm::vec3(0, 0, -3)), 1, 1, 1);
}

TEST_CASE("the f_i gate: no specular when n.L <= 0", "[ref][lighting]") {
    ClsMaterial m = material(kBlack, kBlack, kBlack, kWhite, 1.0f);
    // L slightly below the surface; h = normalize(L + V) is still above it.
    glm::vec3 L = glm::normalize(glm::vec3(1.0f, 0.0f, -0.1f));
    REQUIRE(glm::dot(kUp, glm::normalize(L + kUp)) > 0.0f);
    check_rgb(lit(m, {light(c4(L.x, L.y, L.z, 0))}, lighting_view()), 0, 0, 0);
    // Exactly grazing (n.L == 0) is gated too.
    check_rgb(lit(m, {light(c4(1, 0, 0, 0))}, lighting_view()), 0, 0, 0);
}

TEST_CASE("attenuation: each term, distance from the point to the light", "[ref][lighting]") {
    ClsMaterial m = material(kBlack, kWhite, kWhite, kBlack, 0);
    // Point light 2 units above the point: d = 2, n.L = 1.
    struct Case {
        float k0, k1, k2;
        double att;
    } cases[] = {{2, 0, 0, 0.5}, {0, 1, 0, 0.5}, {0, 0, 1, 0.25}, {1, 1, 1, 1.0 / 7.0}, {1, 0, 0, 1.0}};
    for (const Case& c : cases) {
        INFO("k = " << c.k0 << ", " << c.k1 << ", " << c.k2);
        ClsLight l = light(c4(0, 0, 2, 1));
        l.k0 = c.k0;
        l.k1 = c.k1;
        l.k2 = c.k2;
        l.ambient = c4(0.5f, 0.5f, 0.5f);
        // Attenuation scales the light's ambient term too.
        double e = std::min(1.0, c.att * 1.5);  // clamped
        check_rgb(lit(m, {l}, lighting_view()), e, e, e);
    }
    // Homogeneous position: (0, 0, 4, 2) is the point (0, 0, 2).
    ClsLight l = light(c4(0, 0, 4, 2));
    l.k2 = 1.0f;
    l.k0 = 0.0f;
    check_rgb(lit(m, {l}, lighting_view()), 0.25, 0.25, 0.25);
    // Directional lights are never attenuated.
    ClsLight d = light(c4(0, 0, 1, 0));
    d.k0 = 4.0f;
    check_rgb(lit(m, {d}, lighting_view()), 1, 1, 1);
}

TEST_CASE("spotlight: inside, outside, on the cutoff, exponent", "[ref][lighting]") {
    ClsMaterial m = material(kBlack, kBlack, kWhite, kBlack, 0);
    ClsLight l = light(c4(0, 0, 0, 1));  // at the eye, pointing down -z
    l.is_spot = 1;
    l.spot_cos_cutoff = float(std::cos(45 * kDeg));
    auto at = [&](glm::vec3 p, const ClsLight& light) {
        glm::vec3 n = glm::normalize(-p);  // facing the light, so n.L = 1
        return light_ref(p, n, m, {light}, lighting_view()).r;
    };
    CHECK(at(glm::vec3(0, 0, -1), l) == Approx(1.0));     // on the axis
    CHECK(at(glm::vec3(0.5f, 0, -1), l) == Approx(1.0));  // inside, exponent 0
    CHECK(at(glm::vec3(1.0f, 0, -1), l) == Approx(1.0));  // exactly on the cutoff: inside
    CHECK(at(glm::vec3(1.01f, 0, -1), l) == 0.0f);        // just outside
    CHECK(at(glm::vec3(0, 0, 1), l) == 0.0f);             // behind the light
    l.spot_exponent = 2.0f;
    CHECK(at(glm::vec3(0.5f, 0, -1), l) == Approx(0.8).margin(1e-5));  // cos^2 = 1 / 1.25
    CHECK(at(glm::vec3(1.0f, 0, -1), l) == Approx(0.5).margin(1e-5));  // cos^2(45)
    // Cutoff 90 is a hemisphere.
    l.spot_cos_cutoff = float(std::cos(90 * kDeg));
    l.spot_exponent = 0.0f;
    CHECK(at(glm::vec3(10, 0, -0.01f), l) == Approx(1.0));
    CHECK(at(glm::vec3(10, 0, 0.01f), l) == 0.0f);
}

TEST_CASE("the sum is clamped to [0,1] and alpha is the diffuse alpha", "[ref][lighting]") {
    ClsMaterial m = material(c4(0.7f, 0.2f, 0.0f), kBlack, c4(0.9f, 0.9f, 0.9f, 0.25f), kBlack, 0);
    ClsLight l = light(c4(0, 0, 1, 0));
    glm::vec4 c = lit(m, {l, l}, lighting_view());
    check_rgb(c, 1.0, 1.0, 1.0);
    CHECK(c.a == Approx(0.25));
    // Several lights add up.
    ClsMaterial dim = material(kBlack, kBlack, c4(0.1f, 0.1f, 0.1f), kBlack, 0);
    check_rgb(lit(dim, {l, l, l}, lighting_view()), 0.3, 0.3, 0.3);
}

TEST_CASE("8-bit colour is round(clamp(c, 0, 1) * 255) of the float colour, outputs are optional", "[cl][end-to-end]") {
    RenderOptions o;
    o.outputs.colour8 = true;
    auto cl = test::cl_renderer(o);
    REQUIRE_CL(cl);
    Scene s = test::scenes().front().scene;
    cl->upload(s);
    Frame f = cl->render();
    CHECK(f.colour8.pixels == to_8bit(f.colour).pixels);
    CHECK(to_8bit(0.5f / 255.0f) == 1);  // halves round up
    CHECK(to_8bit(-1.0f) == 0);
    CHECK(to_8bit(2.0f) == 255);
    // Only what is asked for comes back; the counters always do.
    o.outputs = Outputs::none();
    o.outputs.colour8 = true;
    auto lean = test::cl_renderer(o);
    lean->upload(s);
    Frame g = lean->render();
    CHECK(g.colour.pixels.empty());
    CHECK(g.depth.pixels.empty());
    CHECK(g.triangle.empty());
    CHECK(g.colour8.pixels == f.colour8.pixels);
    CHECK(g.stats.pixels_covered == f.stats.pixels_covered);
    auto ref = open_reference_renderer(o.outputs);
    ref->upload(s);
    Frame r = ref->render();
    CHECK(r.colour.pixels.empty());
    CHECK(r.colour8.pixels.size() == f.colour8.pixels.size());
}

TEST_CASE("object ids, eye distance, normals and barycentrics match the reference", "[cl][end-to-end]") {
    RenderOptions o;
    o.outputs = Outputs::all();
    o.outputs.colour8 = false;
    auto cl = test::cl_renderer(o);
    REQUIRE_CL(cl);
    auto ref = open_reference_renderer(o.outputs);
    double measured[4] = {0, 0, 0, 0};
    for (test::NamedScene& ns : test::scenes()) {
        cl->upload(ns.scene);
        ref->upload(ns.scene);
        Frame a = cl->render(), b = ref->render();
        INFO(ns.name);
        REQUIRE(a.triangle == b.triangle);
        CHECK(a.object == b.object);
        auto worst = [](const Image& x, const Image& y, bool relative) {
            REQUIRE(x.pixels.size() == y.pixels.size());
            double m = 0.0;
            for (size_t i = 0; i < x.pixels.size(); ++i) {
                if (std::isnan(x.pixels[i]) || std::isnan(y.pixels[i])) return double(INFINITY);  // NaN: a mismatch
                double d = std::fabs(double(x.pixels[i]) - double(y.pixels[i]));
                if (relative) d /= std::max(1.0, std::fabs(double(y.pixels[i])));
                m = std::max(m, d);
            }
            return m;
        };
        double e[4] = {worst(a.eye_distance, b.eye_distance, true), worst(a.normal_eye, b.normal_eye, false),
                       worst(a.normal_world, b.normal_world, false), worst(a.barycentric, b.barycentric, false)};
        for (int k = 0; k < 4; ++k) measured[k] = std::max(measured[k], e[k]);
        CHECK(e[0] <= test::kEyeDistanceTolerance);
        CHECK(e[1] <= test::kNormalTolerance);
        CHECK(e[2] <= test::kNormalTolerance);
        CHECK(e[3] <= test::kBarycentricTolerance);
        // Object ids are exact and say which object owns the pixel.
        size_t covered = 0;
        for (size_t p = 0; p < a.object.size(); ++p) {
            covered += a.object[p] != 0xFFFFFFFFu;
            if (a.triangle[p] == 0xFFFFFFFFu) CHECK(a.object[p] == 0xFFFFFFFFu);
        }
        CHECK(covered == a.stats.pixels_covered);
    }
    std::printf(
        "extras vs reference: eye distance %.3g (relative), eye normal %.3g, world normal %.3g, barycentric %.3g\n",
        measured[0], measured[1], measured[2], measured[3]);
}

TEST_CASE("eye-space positions match the reference, and their lengths are the eye distances", "[cl][end-to-end]") {
    Outputs want = Outputs::none();
    want.triangle = want.position_eye = want.eye_distance = true;
    RenderOptions o;
    o.outputs = want;
    auto cl = test::cl_renderer(o);
    REQUIRE_CL(cl);
    auto ref = open_reference_renderer(want);
    double worst = 0.0, worst_length = 0.0;
    for (test::NamedScene& ns : test::scenes()) {
        cl->upload(ns.scene);
        ref->upload(ns.scene);
        Frame a = cl->render(), b = ref->render();
        INFO(ns.name);
        REQUIRE(a.triangle == b.triangle);
        REQUIRE(a.position_eye.channels == 3);
        REQUIRE(a.position_eye.pixels.size() == b.position_eye.pixels.size());
        for (size_t p = 0; p < a.triangle.size(); ++p) {
            const float* x = &a.position_eye.pixels[p * 3];
            const float* y = &b.position_eye.pixels[p * 3];
            const double scale = std::max(1.0, double(glm::length(glm::vec3(y[0], y[1], y[2]))));
            for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(double(x[c]) - double(y[c])) / scale);
            // 0 where no triangle covers the centre; the distance is the position's length.
            const double length = glm::length(glm::dvec3(x[0], x[1], x[2]));
            if (a.triangle[p] == 0xFFFFFFFFu) CHECK(length == 0.0);
            worst_length = std::max(worst_length, std::fabs(length - a.eye_distance.pixels[p]) / scale);
        }
    }
    std::printf("position_eye vs reference %.3g (relative), |position_eye| vs eye_distance %.3g\n", worst,
                worst_length);
    CHECK(worst <= test::kEyeDistanceTolerance);
    CHECK(worst_length <= 3e-7);
}
