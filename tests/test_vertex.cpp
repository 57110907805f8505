// test_vertex.cpp [cl][ref]: the vertex stage and the shared host preparation it reads
// (host/scene_buffers.cpp: the view, the normal matrices, lights and spot directions in eye
// space, attenuation, cutoff cosines, the light-model flags) checked end to end against
// closed-form colours.
// Kernels and reference both read what scene_buffers.cpp prepares, so comparing them with each
// other cannot catch its mistakes; here the expected colour of every covered pixel is
// worked out independently in world space (double precision, the OpenGL 2.1 lighting
// equation term by term, the eye ray through the pixel centre built from the camera's
// own vectors), for a rotated camera, a non-uniformly scaled and rotated planar object
// and each light type, in every shading mode, with an infinite and a local viewer, and
// for a back face with and without two-sided lighting; also the window depth and the
// normal outputs.
#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

#include "helpers.hpp"
#include "scenes.hpp"

using namespace clshade;

namespace {

// Largest difference from the closed form, per channel, over every covered pixel.
// Measured 2026-12-15 (PoCL 3.1, this project's machine): kernels 2.8e-6, reference
// 5.7e-7 (float rounding; the kernels' pow is exp2/log2); a wrong matrix or light
// parameter moves colours by 1e-3 and more.
constexpr double kTolerance = 1e-5;
// The normal outputs: measured 1.5e-7 (kernels), 3.8e-8 (reference): float rounding.
constexpr double kNormalTolerance = 1e-5;
// Window depth (the image is 72 = 4.5 tiles wide: partial tiles too): measured 3.9e-6 on
// both renderers (the depth plane runs through the vertices snapped to 1/256 pixel).
constexpr double kDepthTolerance = 1e-5;

const glm::dvec3 kEye(3.0, 2.0, 4.5), kTarget(0.3, -0.2, 0.1), kUp(0.15, 1.0, 0.25);
constexpr double kFovy = 50.0;
constexpr int kWidth = 72, kHeight = 56;
constexpr double kHalf = 2.2;  // the quad spans [-kHalf, kHalf]^2 in its own plane

glm::mat4 world_from_object() {
    glm::mat4 m = glm::translate(glm::mat4(1.0f), glm::vec3(0.2f, -0.1f, 0.3f));
    m = glm::rotate(m, glm::radians(35.0f), glm::normalize(glm::vec3(0.3f, 1.0f, 0.2f)));
    return glm::scale(m, glm::vec3(2.5f, 0.6f, 1.4f));
}

// The object: a quad through the origin with normal `n` (object space), two triangles
// wound counter-clockwise about n; `a`, `b` span it.
struct Quad {
    glm::dvec3 n, a, b;
    glm::dvec3 corner(int i) const {
        const double s[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
        return kHalf * (s[i][0] * a + s[i][1] * b);
    }
    static constexpr int tris[2][3] = {{0, 1, 2}, {0, 2, 3}};
};

Quad quad(bool flip) {
    Quad q;
    q.n = glm::normalize(glm::dvec3(1, 1, 0.3));
    q.a = glm::normalize(glm::cross(q.n, glm::dvec3(0, 0, 1)));
    q.b = glm::cross(q.n, q.a);
    if (glm::dot(glm::cross(q.a, q.b), q.n) < 0) std::swap(q.a, q.b);
    if (flip) {
        q.n = -q.n;
        std::swap(q.a, q.b);
    }
    return q;
}

Mesh quad_mesh(const Quad& q) {
    Mesh m;
    for (int i = 0; i < 4; ++i) {
        m.positions.push_back(glm::vec3(q.corner(i)));
        m.normals.push_back(glm::vec3(q.n));
    }
    for (auto& t : Quad::tris) m.triangles.emplace_back(t[0], t[1], t[2]);
    return m;
}

struct Case {
    std::string name;
    Light light;
    bool local_viewer = false, two_side = false, flip = false;
};

Material material() {
    Material m;
    m.emission = glm::vec4(0.03f, 0.02f, 0.05f, 1.0f);
    m.ambient = glm::vec4(0.3f, 0.25f, 0.2f, 1.0f);
    m.diffuse = glm::vec4(0.6f, 0.5f, 0.35f, 0.75f);
    m.specular = glm::vec4(0.5f, 0.45f, 0.4f, 1.0f);
    m.shininess = 24.0f;
    return m;
}

Scene scene_for(const Case& c, Shading mode) {
    Scene s;
    s.image.width = kWidth;
    s.image.height = kHeight;
    s.image.background = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
    s.camera.eye = glm::vec3(kEye);
    s.camera.target = glm::vec3(kTarget);
    s.camera.up = glm::vec3(kUp);
    s.camera.fovy = float(kFovy);
    s.camera.near = 0.5f;
    s.camera.far = 40.0f;
    s.shading = mode;
    s.light_model.ambient = glm::vec4(0.1f, 0.15f, 0.2f, 1.0f);
    s.light_model.local_viewer = c.local_viewer;
    s.light_model.two_side = c.two_side;
    s.lights = {c.light};
    s.objects = {test::object(quad_mesh(quad(c.flip)), material(), world_from_object())};
    return s;
}

// World space, from the scene's own values.
struct World {
    glm::dmat4 M;
    glm::dvec3 normal;  // the lit normal of the front face (inverse transpose of M's 3x3)
    glm::dvec3 corner[4];
};

World world(const Case& c) {
    World w;
    w.M = glm::dmat4(world_from_object());
    Quad q = quad(c.flip);
    w.normal = glm::normalize(glm::transpose(glm::inverse(glm::dmat3(w.M))) * q.n);
    for (int i = 0; i < 4; ++i) w.corner[i] = glm::dvec3(w.M * glm::dvec4(q.corner(i), 1.0));
    return w;
}

glm::dvec3 rgb(const glm::vec4& v) { return glm::dvec3(v); }

// OpenGL 2.1 section 2.14.1 in world space (the same value as in eye space: the view is
// rigid). `n` is the normal used, `spot_margin` gets |spot cosine - cutoff cosine|.
glm::dvec3 lit(const Case& c, const glm::dvec3& p, const glm::dvec3& n, double* spot_margin) {
    const Material m = material();
    const Light& l = c.light;
    glm::dvec3 colour = rgb(m.emission) + rgb(m.ambient) * glm::dvec3(0.1, 0.15, 0.2);
    glm::dvec3 L;
    double att = 1.0;
    if (l.position.w == 0.0f) {
        L = glm::normalize(glm::dvec3(l.position));
    } else {
        glm::dvec3 to = glm::dvec3(l.position) / double(l.position.w) - p;
        double d = glm::length(to);
        L = to / d;
        att = 1.0 / (l.attenuation.x + l.attenuation.y * d + l.attenuation.z * d * d);
    }
    double spot = 1.0;
    *spot_margin = 1.0;
    if (l.spot_cutoff != 180.0f) {
        double cs = glm::dot(-L, glm::normalize(glm::dvec3(l.spot_direction)));
        double cut = std::cos(double(l.spot_cutoff) * 3.14159265358979323846 / 180.0);
        *spot_margin = std::fabs(cs - cut);
        spot = cs >= cut ? std::pow(std::max(cs, 0.0), double(l.spot_exponent)) : 0.0;
    }
    glm::dvec3 V = c.local_viewer ? glm::normalize(kEye - p) : glm::normalize(kEye - kTarget);
    double ndl = glm::dot(n, L);
    glm::dvec3 term = rgb(m.ambient) * rgb(l.ambient) + std::max(ndl, 0.0) * rgb(m.diffuse) * rgb(l.diffuse);
    if (ndl > 0.0) {
        glm::dvec3 h = glm::normalize(L + V);
        term += std::pow(std::max(glm::dot(n, h), 0.0), double(m.shininess)) * rgb(m.specular) * rgb(l.specular);
    }
    colour += att * spot * term;
    return glm::clamp(colour, 0.0, 1.0);
}

// Where the eye ray through the centre of pixel (x, y) meets the plane of the quad.
glm::dvec3 hit(const World& w, int x, int y) {
    glm::dvec3 forward = glm::normalize(kTarget - kEye);
    glm::dvec3 right = glm::normalize(glm::cross(forward, kUp));
    glm::dvec3 up = glm::cross(right, forward);
    double t = std::tan(kFovy * 3.14159265358979323846 / 360.0), aspect = double(kWidth) / kHeight;
    double ndc_x = (x + 0.5) / (0.5 * kWidth) - 1.0, ndc_y = 1.0 - (y + 0.5) / (0.5 * kHeight);
    glm::dvec3 dir = forward + ndc_x * t * aspect * right + ndc_y * t * up;
    double s = glm::dot(w.corner[0] - kEye, w.normal) / glm::dot(dir, w.normal);
    return kEye + s * dir;
}

// Barycentrics of p (on the plane) in triangle (a, b, c).
glm::dvec3 barycentrics(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    glm::dvec3 n = glm::cross(b - a, c - a);
    double nn = glm::dot(n, n);
    double wa = glm::dot(n, glm::cross(b - p, c - p)) / nn, wb = glm::dot(n, glm::cross(c - p, a - p)) / nn;
    return glm::dvec3(wa, wb, 1.0 - wa - wb);
}

// The expected colour of a pixel that triangle `tri` owns.
glm::dvec3 expected(const Case& c, Shading mode, const World& w, int tri, int x, int y, double* spot_margin) {
    // The normal lighting uses: the front normal, or (two-sided, seen from behind) negated.
    bool back = glm::dot(kEye - w.corner[0], w.normal) < 0.0;
    glm::dvec3 n = c.two_side && back ? -w.normal : w.normal;
    const int* v = Quad::tris[tri];
    glm::dvec3 p = hit(w, x, y);
    if (mode == Shading::Phong) return lit(c, p, n, spot_margin);
    if (mode == Shading::Flat) {
        // Lit once at the centroid, with the geometric normal of the winding (= the
        // quad's normal: the mesh is wound about it).
        glm::dvec3 centroid = (w.corner[v[0]] + w.corner[v[1]] + w.corner[v[2]]) / 3.0;
        return lit(c, centroid, n, spot_margin);
    }
    // Gouraud: the vertices' colours, interpolated (perspective-correct = barycentric in
    // world space).
    glm::dvec3 b = barycentrics(p, w.corner[v[0]], w.corner[v[1]], w.corner[v[2]]);
    glm::dvec3 out(0.0);
    *spot_margin = 1.0;
    for (int k = 0; k < 3; ++k) {
        double margin;
        out += b[k] * lit(c, w.corner[v[k]], n, &margin);
        *spot_margin = std::min(*spot_margin, margin);
    }
    return out;
}

std::vector<Case> cases() {
    std::vector<Case> out;
    Light dir;
    dir.position = glm::vec4(0.6f, 1.0f, 0.7f, 0.0f);
    dir.ambient = glm::vec4(0.1f, 0.1f, 0.1f, 1.0f);
    dir.diffuse = glm::vec4(0.9f, 0.85f, 0.8f, 1.0f);
    dir.specular = glm::vec4(1.0f, 1.0f, 0.9f, 1.0f);
    Light point = dir;
    point.position = glm::vec4(2.4f, 3.0f, 2.2f, 1.0f);
    point.attenuation = glm::vec3(0.6f, 0.15f, 0.05f);
    Light spot = point;
    spot.position = glm::vec4(1.0f, 3.5f, 2.8f, 1.0f);
    spot.attenuation = glm::vec3(0.9f, 0.05f, 0.02f);
    spot.spot_direction = glm::vec3(-0.6f, -1.8f, -1.5f);  // towards the middle of the quad
    spot.spot_cutoff = 18.0f;
    spot.spot_exponent = 5.0f;
    for (bool local : {false, true}) {
        std::string viewer = local ? ", local viewer" : ", infinite viewer";
        out.push_back({"directional" + viewer, dir, local});
        out.push_back({"point, attenuated" + viewer, point, local});
        out.push_back({"spot" + viewer, spot, local});
    }
    // A cutoff of 180 is no spotlight: its exponent and direction are ignored. A cutoff
    // of 90 is one: a hemisphere, with its exponent.
    Light not_spot = point;
    not_spot.spot_exponent = 20.0f;
    not_spot.spot_direction = glm::vec3(1.0f, 0.0f, 0.0f);
    out.push_back({"point with an exponent, cutoff 180", not_spot, false});
    Light hemisphere = spot;
    hemisphere.spot_cutoff = 90.0f;
    hemisphere.spot_exponent = 2.0f;
    out.push_back({"spot, cutoff 90", hemisphere, true});
    // The back face: lit with the negated normal only under two-sided lighting.
    for (bool two_side : {false, true}) {
        std::string side = two_side ? ", back face, two-sided" : ", back face, one-sided";
        out.push_back({"point" + side, point, true, two_side, true});
        out.push_back({"spot" + side, spot, false, two_side, true});
    }
    return out;
}

void check_closed_form(Renderer& r, const char* which) {
    double worst = 0.0, worst_normal = 0.0, worst_depth = 0.0;
    // The view's rotation, from the camera's own vectors (rows: right, up, back).
    glm::dvec3 forward = glm::normalize(kTarget - kEye), right = glm::normalize(glm::cross(forward, kUp));
    glm::dvec3 up = glm::cross(right, forward);
    glm::dmat3 eye_from_world = glm::transpose(glm::dmat3(right, up, -forward));
    for (const Case& c : cases()) {
        World w = world(c);
        for (Shading mode : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
            r.upload(scene_for(c, mode));
            Frame f = r.render();
            size_t checked = 0, off = 0, lit_by_light = 0, normal_off = 0, depth_off = 0;
            double case_worst = 0.0;
            for (int y = 0; y < kHeight; ++y) {
                for (int x = 0; x < kWidth; ++x) {
                    uint32_t id = f.triangle[size_t(y) * kWidth + x];
                    if (id == 0xFFFFFFFFu) continue;
                    REQUIRE(id < 2);
                    double margin;
                    glm::dvec3 e = expected(c, mode, w, int(id), x, y, &margin);
                    if (margin < 1e-3) continue;  // on the spot cone's edge: either side is right
                    ++checked;
                    for (int k = 0; k < 3; ++k) {
                        double got = f.colour.pixels[(size_t(y) * kWidth + x) * 4 + k];
                        double d = std::isnan(got) ? INFINITY : std::fabs(got - e[k]);
                        case_worst = std::max(case_worst, d);
                        off += d > kTolerance;
                    }
                    lit_by_light += e.r > 0.2;
                    // Window depth of the hit point: gluPerspective's z row, then the viewport.
                    double ze = -glm::dot(hit(w, x, y) - kEye, forward), n = 0.5, fa = 40.0;
                    double z_ndc = ((fa + n) / (fa - n) * ze + 2.0 * fa * n / (fa - n)) / ze;
                    double dz = std::fabs(f.depth.pixels[size_t(y) * kWidth + x] - (0.5 * z_ndc + 0.5));
                    depth_off += !(dz <= kDepthTolerance);
                    worst_depth = std::max(worst_depth, dz);
                    // The normal lighting used, in world and in eye space.
                    bool back = glm::dot(kEye - w.corner[0], w.normal) < 0.0;
                    glm::dvec3 nw = c.two_side && back ? -w.normal : w.normal, ne = eye_from_world * nw;
                    for (int k = 0; k < 3; ++k) {
                        double dw = std::fabs(f.normal_world.pixels[(size_t(y) * kWidth + x) * 3 + k] - nw[k]);
                        double de = std::fabs(f.normal_eye.pixels[(size_t(y) * kWidth + x) * 3 + k] - ne[k]);
                        normal_off += !(dw <= kNormalTolerance) + !(de <= kNormalTolerance);
                        worst_normal = std::max(worst_normal, std::max(dw, de));
                    }
                }
            }
            INFO(which << ", " << c.name << ", " << to_string(mode) << ": " << checked << " pixels checked, " << off
                       << " channels off, worst " << case_worst);
            CHECK(checked > size_t(kWidth * kHeight / 4));  // the quad fills much of the view
            // The light itself shows (not for a one-sided back face, which gets only the
            // ambient terms, nor gouraud under the narrow spot, whose vertices lie outside it).
            bool dark = (c.flip && !c.two_side) || (c.light.spot_cutoff != 180.0f && mode == Shading::Gouraud);
            if (!dark) CHECK(lit_by_light > 0);
            CHECK(off == 0);
            CHECK(normal_off == 0);
            CHECK(depth_off == 0);
            worst = std::max(worst, case_worst);
        }
    }
    std::printf(
        "closed-form lighting (%s): max colour difference %.3g, max normal difference %.3g, max depth difference "
        "%.3g\n",
        which, worst, worst_normal, worst_depth);
}

Outputs outputs() {
    Outputs o;
    o.normal_eye = o.normal_world = true;
    return o;
}

}  // namespace

TEST_CASE("frame preparation: the reference renders closed-form colours (rotated camera, scaled object, each light)",
          "[ref][frame]") {
    auto ref = open_reference_renderer(outputs());
    check_closed_form(*ref, "reference");
}

TEST_CASE("frame preparation: the kernels render closed-form colours (rotated camera, scaled object, each light)",
          "[cl][frame]") {
    RenderOptions o;
    o.outputs = outputs();
    auto cl = test::cl_renderer(o);
    REQUIRE_CL(cl);
    check_closed_form(*cl, "kernels");
}
