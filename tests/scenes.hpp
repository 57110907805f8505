// scenes.hpp: the scenes the tests build in code, and their parts: objects, materials and
// lights, geometry at exact screen positions (ScreenPlane), and the named scenes that
// tests of several stages render. No Catch here: the bench includes it too.
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "clshade/clshade.hpp"

namespace test {

inline std::shared_ptr<clshade::Mesh> mesh(clshade::Mesh m) { return std::make_shared<clshade::Mesh>(std::move(m)); }

// One object with the given mesh and material.
inline clshade::Object object(clshade::Mesh m, const clshade::Material& mat = {},
                              const glm::mat4& xf = glm::mat4(1.0f)) {
    clshade::Object o;
    o.mesh = mesh(std::move(m));
    o.material = mat;
    o.world_from_object = xf;
    return o;
}

inline clshade::Material shiny(glm::vec3 diffuse, float shininess = 32.0f) {
    clshade::Material m;
    m.diffuse = glm::vec4(diffuse, 1.0f);
    m.specular = glm::vec4(0.7f, 0.7f, 0.7f, 1.0f);
    m.shininess = shininess;
    return m;
}

// Geometry placed at exact screen positions: a camera on +z looking straight at the
// origin, and the world point on the plane z = `z` that projects to screen position
// (sx, sy) (pixels, y down) of a width x height image. Points at pixel centres (k + 0.5)
// snap exactly onto them (the rounding of the float transforms is far below the 1/256
// grid), and every point of the plane z = 0 has the same window depth bit for bit (the
// view has no rotation), so overlapping triangles there tie exactly.
struct ScreenPlane {
    int width = 64, height = 64;
    double distance = 4.0, fovy = 40.0;
    clshade::Camera camera() const {
        clshade::Camera c;
        c.eye = glm::vec3(0.0f, 0.0f, float(distance));
        c.target = glm::vec3(0.0f);
        c.up = glm::vec3(0.0f, 1.0f, 0.0f);
        c.fovy = float(fovy);
        c.near = 0.5f;
        c.far = 20.0f;
        return c;
    }
    glm::vec3 at(double sx, double sy, double z = 0.0) const {
        double t = std::tan(fovy * 3.14159265358979323846 / 360.0), aspect = double(width) / height;
        double ndc_x = sx / (0.5 * width) - 1.0, ndc_y = 1.0 - sy / (0.5 * height);
        double depth = distance - z;
        return glm::vec3(float(ndc_x * t * aspect * depth), float(ndc_y * t * depth), float(z));
    }
};

// A width x height scene lit by one directional light (otherwise the light's defaults)
// at `light_position` (w = 0).
inline clshade::Scene lit_scene(int width, int height, glm::vec4 light_position = glm::vec4(1, 2, 3, 0)) {
    clshade::Scene s;
    s.image.width = width;
    s.image.height = height;
    clshade::Light l;
    l.position = light_position;
    s.lights = {l};
    return s;
}

// Lights: directional (towards a direction), attenuated point and spot lights.
inline clshade::Light directional(glm::vec3 towards, glm::vec3 colour) {
    clshade::Light l;
    l.position = glm::vec4(towards, 0.0f);
    l.diffuse = glm::vec4(colour, 1.0f);
    l.specular = glm::vec4(colour, 1.0f);
    return l;
}

inline clshade::Light point(glm::vec3 at, glm::vec3 colour, glm::vec3 attenuation) {
    clshade::Light l;
    l.position = glm::vec4(at, 1.0f);
    l.diffuse = glm::vec4(colour, 1.0f);
    l.specular = glm::vec4(colour, 1.0f);
    l.ambient = glm::vec4(0.05f, 0.05f, 0.05f, 1.0f);
    l.attenuation = attenuation;
    return l;
}

inline clshade::Light spot(glm::vec3 at, glm::vec3 dir, float cutoff, float exponent) {
    clshade::Light l = point(at, glm::vec3(1.0f, 0.95f, 0.8f), glm::vec3(1.0f, 0.05f, 0.01f));
    l.spot_direction = dir;
    l.spot_cutoff = cutoff;
    l.spot_exponent = exponent;
    return l;
}

inline clshade::Scene base_scene(int w = 160, int h = 120) {
    clshade::Scene s;
    s.image.width = w;
    s.image.height = h;
    s.image.background = glm::vec4(0.1f, 0.2f, 0.3f, 1.0f);
    s.camera.eye = glm::vec3(0.5f, 1.5f, 5.0f);
    s.camera.target = glm::vec3(0.0f, 0.0f, 0.0f);
    return s;
}

inline glm::mat4 trs(glm::vec3 t, float angle = 0.0f, glm::vec3 axis = glm::vec3(0, 1, 0),
                     glm::vec3 s = glm::vec3(1.0f)) {
    glm::mat4 m = glm::translate(glm::mat4(1.0f), t);
    if (angle != 0.0f) m = glm::rotate(m, glm::radians(angle), axis);
    return glm::scale(m, s);
}

// Geometry at exact screen positions (see ScreenPlane): a triangle, and a w x h
// rectangle at (x, y) as two triangles split along its diagonal (clockwise if `cw`).
inline void add_screen_tri(clshade::Mesh& m, const ScreenPlane& sp, glm::dvec2 a, glm::dvec2 b, glm::dvec2 c,
                           double z = 0.0) {
    uint32_t base = uint32_t(m.positions.size());
    for (glm::dvec2 p : {a, b, c}) {
        m.positions.push_back(sp.at(p.x, p.y, z));
        m.normals.emplace_back(0.0f, 0.0f, 1.0f);
    }
    m.triangles.emplace_back(base, base + 1, base + 2);
}

inline void add_screen_quad(clshade::Mesh& m, const ScreenPlane& sp, double x, double y, double w, double h, bool cw,
                            double z = 0.0) {
    glm::dvec2 p00(x, y), p10(x + w, y), p11(x + w, y + h), p01(x, y + h);
    // Screen y runs down: (p01, p11, p10) is counter-clockwise in window space.
    if (cw) {
        add_screen_tri(m, sp, p01, p10, p11, z);
        add_screen_tri(m, sp, p01, p00, p10, z);
    } else {
        add_screen_tri(m, sp, p01, p11, p10, z);
        add_screen_tri(m, sp, p01, p10, p00, z);
    }
}

// The comparison scenes (end-to-end, setup and shade tests): every light type, every
// shading mode, two-sided lighting, the local viewer, culling, clipping, edges through
// pixel centres, exact depth ties and a real mesh.
struct NamedScene {
    std::string name;
    clshade::Scene scene;
};

inline std::vector<NamedScene> scenes() {
    std::vector<NamedScene> out;
    {
        clshade::Scene s = base_scene();
        s.lights = {directional({1, 1, 1}, {1, 0.9f, 0.8f}), directional({-1, 0.2f, 0.5f}, {0.2f, 0.3f, 0.6f})};
        s.objects = {object(clshade::make_sphere(1.0f, 12, 6), shiny({0.8f, 0.3f, 0.2f}, 20.0f)),
                     object(clshade::make_plane(6, 6, 3, 3), clshade::Material{}, trs({0, -1, 0}))};
        out.push_back({"directional lights, coarse sphere", s});
    }
    {
        clshade::Scene s = base_scene();
        s.light_model.local_viewer = true;
        s.lights = {point({1.5f, 1.0f, 1.5f}, {1, 1, 1}, {0.5f, 0.2f, 0.05f}),
                    point({-2, 0.5f, 0.5f}, {0.3f, 0.6f, 1}, {1, 0, 0.2f})};
        s.objects = {object(clshade::make_torus(1.0f, 0.35f, 24, 12), shiny({0.3f, 0.7f, 0.3f}, 64.0f),
                            trs({0, 0, 0}, 60, {1, 0, 0})),
                     object(clshade::make_plane(8, 8, 8, 8), clshade::Material{}, trs({0, -1.2f, 0}))};
        out.push_back({"attenuated point lights, local viewer", s});
    }
    {
        clshade::Scene s = base_scene();
        s.camera.eye = glm::vec3(0, 4, 4);
        s.lights = {spot({0, 3, 0}, {0, -1, 0}, 30.0f, 8.0f), spot({2, 2, 2}, {-1, -1, -1}, 20.0f, 0.0f)};
        s.objects = {object(clshade::make_plane(6, 6, 24, 24), shiny({0.9f, 0.9f, 0.9f}, 10.0f))};
        out.push_back({"spotlights on a tessellated plane", s});
    }
    {
        // An open, tilted plane seen from behind, two-sided: lit with the negated normal.
        clshade::Scene s = base_scene();
        s.light_model.two_side = true;
        s.lights = {directional({0.3f, 0.5f, 1}, {1, 1, 1})};
        clshade::Material m = shiny({0.2f, 0.5f, 0.9f}, 16.0f);
        s.objects = {object(clshade::make_plane(3, 3, 4, 4), m, trs({0, 0, 0}, 110, {1, 0, 0})),
                     object(clshade::make_sphere(0.6f, 10, 6), m, trs({1.2f, 0.5f, 0.5f}))};
        out.push_back({"two-sided lighting", s});
    }
    {
        clshade::Scene s = base_scene();
        s.cull = clshade::Cull::Back;
        s.lights = {directional({1, 2, 3}, {1, 1, 1})};
        s.objects = {object(clshade::make_cube(1.5f), shiny({0.7f, 0.7f, 0.2f}), trs({0, 0, 0}, 35, {1, 1, 0})),
                     object(clshade::make_plane(3, 3, 2, 2), clshade::Material{}, trs({0, -1.5f, 0}, 180, {1, 0, 0}))};
        out.push_back({"back-face culling", s});
        s.cull = clshade::Cull::Front;
        out.push_back({"front-face culling", s});
    }
    {
        // The camera inside a big sphere and just above a floor: near-plane clipping.
        clshade::Scene s = base_scene();
        s.camera.eye = glm::vec3(0, 0.3f, 0);
        s.camera.target = glm::vec3(0, 0, -1);
        s.camera.near = 0.5f;
        s.camera.far = 20.0f;
        s.light_model.two_side = true;
        s.lights = {point({0, 2, -2}, {1, 1, 1}, {1, 0.1f, 0.02f})};
        s.objects = {object(clshade::make_plane(40, 40, 10, 10), shiny({0.6f, 0.6f, 0.6f}, 4.0f)),
                     object(clshade::make_sphere(8.0f, 16, 8), clshade::Material{}, trs({0, 0, 0})),
                     object(clshade::make_cube(1.0f), shiny({1, 0, 0}), trs({0.4f, 0.2f, -1.0f}, 30))};
        out.push_back({"near and far clipping", s});
    }
    {
        // Edges through pixel centres: squares with corners on pixel centres share their
        // sides with their neighbours, and their diagonals pass through pixel centres too;
        // every other square winds clockwise. The fill rule decides every edge pixel.
        ScreenPlane sp{96, 64};
        clshade::Scene s = base_scene(sp.width, sp.height);
        s.camera = sp.camera();
        // The third light grazes the surface exactly (n.L == 0): the f_i gate keeps its
        // highlight off, although n.h > 0.
        s.lights = {directional({0.3f, 0.4f, 1}, {1, 1, 1}),
                    point({0.5f, 0.5f, 1.0f}, {0.6f, 0.5f, 0.3f}, {1, 0.2f, 0.1f}),
                    directional({1, 0, 0}, {0.5f, 0.5f, 0.5f})};
        clshade::Mesh m;
        for (int j = 0; j < 5; ++j)
            for (int i = 0; i < 8; ++i) add_screen_quad(m, sp, 4.5 + 11 * i, 3.5 + 11 * j, 11, 11, (i + j) % 2 == 1);
        // A fan whose edges have slopes 1:2 and 2:1 through pixel centres.
        add_screen_tri(m, sp, {40.5, 60.5}, {50.5, 55.5}, {60.5, 60.5});
        add_screen_tri(m, sp, {40.5, 60.5}, {45.5, 50.5}, {50.5, 55.5});
        s.objects = {object(m, shiny({0.7f, 0.6f, 0.4f}, 12.0f))};
        out.push_back({"edges through pixel centres", s});
    }
    {
        // Depth ties: coplanar overlapping quads on z = 0 (the same window depth bit for
        // bit), an exact duplicate, and one quad in front of part of them. Where depths
        // are equal the earlier triangle in scene order keeps the pixel.
        ScreenPlane sp{80, 64};
        clshade::Scene s = base_scene(sp.width, sp.height);
        s.camera = sp.camera();
        s.lights = {directional({-0.2f, 0.5f, 1}, {1, 1, 1})};
        clshade::Mesh a, b, c, front;
        add_screen_quad(a, sp, 8.5, 8.5, 40, 30, false);
        add_screen_quad(b, sp, 24.5, 16.5, 40, 30, true);
        add_screen_quad(b, sp, 8.5, 8.5, 40, 30, false);  // an exact duplicate of a's quad
        add_screen_quad(c, sp, 16.25, 4.75, 30.5, 50.5, false);
        add_screen_quad(front, sp, 30.5, 30.5, 20, 20, false, 0.5);
        // Hierarchical depth rejection at its margin: a tile filled by 24 coplanar quads
        // (so the raster's farthest-depth bound has been refreshed), then, later in scene
        // order, a quad a few float steps of window depth nearer, which must still win.
        clshade::Mesh stack, nearer;
        for (int k = 0; k < 24; ++k) add_screen_quad(stack, sp, 48.0, 32.0, 32.0, 32.0, k % 2 == 0);
        add_screen_quad(nearer, sp, 52.5, 36.5, 20.0, 20.0, false, 1e-5);
        s.objects = {object(a, shiny({1, 0.2f, 0.2f})),        object(b, shiny({0.2f, 1, 0.2f})),
                     object(c, shiny({0.2f, 0.2f, 1})),        object(front, shiny({1, 1, 0.2f})),
                     object(stack, shiny({0.5f, 0.5f, 0.5f})), object(nearer, shiny({0.9f, 0.5f, 0.1f}))};
        out.push_back({"depth ties between coplanar triangles", s});
    }
    {
        clshade::Scene s = base_scene();
        s.camera.eye = glm::vec3(0, 0.5f, 3.2f);
        s.lights = {directional({1, 1, 1}, {1, 1, 1}), point({-1, 1, 2}, {0.5f, 0.3f, 0.2f}, {1, 0, 0})};
        clshade::Material m = shiny({0.7f, 0.6f, 0.5f}, 50.0f);
        m.emission = glm::vec4(0.05f, 0.0f, 0.1f, 1.0f);
        m.diffuse.a = 0.6f;
        s.objects = {object(clshade::load_mesh("/usr/share/assimp/models/PLY/Wuson.ply"), m, trs({0, -1, 0}, -30))};
        out.push_back({"real mesh (Wuson.ply)", s});
    }
    return out;
}

// Overlapping, coplanar and intersecting geometry, so that depth ties and the bin
// order matter: two identical spheres (a tie on every pixel) and a plane through them.
inline clshade::Scene tricky_scene() {
    clshade::Scene s = lit_scene(150, 110);
    s.camera.eye = glm::vec3(0.3f, 1.0f, 4.0f);
    s.objects = {object(clshade::make_sphere(1.0f, 40, 20), shiny({1, 0, 0})),
                 object(clshade::make_sphere(1.0f, 40, 20), shiny({0, 1, 0})),
                 object(clshade::make_plane(4, 4, 16, 16), clshade::Material{}, glm::mat4(1.0f))};
    return s;
}

// A torus and a cube beside it, for many views of one upload.
inline clshade::Scene two_objects() {
    clshade::Scene s = lit_scene(96, 72);
    s.objects = {object(clshade::make_torus(1.0f, 0.3f, 24, 12), shiny({0.9f, 0.5f, 0.1f})),
                 object(clshade::make_cube(0.8f), shiny({0.2f, 0.4f, 0.9f}),
                        glm::translate(glm::mat4(1.0f), glm::vec3(1.5f, 0, 0)))};
    return s;
}

// A sphere over a plane in a big image (more than 32 MiB of float colour).
inline clshade::Scene big_scene() {
    clshade::Scene s = lit_scene(1600, 1400);
    s.camera.eye = glm::vec3(0.5f, 1.0f, 4.0f);
    s.objects = {object(clshade::make_sphere(1.0f, 48, 24), shiny({0.8f, 0.4f, 0.2f})),
                 object(clshade::make_plane(6, 6, 8, 8), clshade::Material{},
                        glm::translate(glm::mat4(1.0f), glm::vec3(0, -1, 0)))};
    return s;
}

// Stacked screen-filling quads: far more (tile, piece) pairs than a new renderer's first
// guess, so that the first attempt at every view overflows and is drawn again.
inline clshade::Scene overflowing_scene(float r, float g, float b) {
    clshade::Scene s = lit_scene(320, 240, glm::vec4(0.3f, 0.5f, 1.0f, 0.0f));
    s.camera.eye = glm::vec3(0.0f, 0.0f, 5.0f);
    clshade::Mesh m;
    for (int k = 0; k < 40; ++k) {
        float z = -0.05f * float(k), y = 0.02f * float(k);
        uint32_t base = uint32_t(m.positions.size());
        m.positions.insert(m.positions.end(), {glm::vec3(-4, -3 + y, z), glm::vec3(4, -3, z), glm::vec3(4, 3, z),
                                               glm::vec3(-4, 3 - y, z)});
        for (int i = 0; i < 4; ++i) m.normals.emplace_back(0.0f, 0.2f * float(k % 3), 1.0f);
        m.triangles.emplace_back(base, base + 1, base + 2);
        m.triangles.emplace_back(base, base + 2, base + 3);
    }
    s.objects = {object(m, shiny({r, g, b}))};
    return s;
}

// The overflow tests' scenes, each built so that a first attempt cannot fit.
inline clshade::Light sun() {
    clshade::Light l;
    l.position = glm::vec4(0.3f, 0.6f, 1.0f, 0.0f);
    l.specular = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
    return l;
}

// Layers of screen-filling quads at different depths: every triangle touches every tile.
inline clshade::Scene many_pairs_scene() {
    clshade::Scene s;
    s.image.width = 320;
    s.image.height = 240;
    s.camera.eye = glm::vec3(0.0f, 0.0f, 5.0f);
    s.lights = {sun()};
    clshade::Mesh m;
    for (int k = 0; k < 40; ++k) {
        float z = -0.05f * float(k), tilt = 0.01f * float(k % 7);
        uint32_t base = uint32_t(m.positions.size());
        m.positions.insert(m.positions.end(), {glm::vec3(-4, -3, z), glm::vec3(4, -3, z + tilt), glm::vec3(4, 3, z),
                                               glm::vec3(-4, 3, z - tilt)});
        for (int i = 0; i < 4; ++i) m.normals.emplace_back(0.0f, 0.0f, 1.0f);
        // Alternate which diagonal splits the quad, so the layers do not share edges.
        if (k % 2) {
            m.triangles.emplace_back(base, base + 1, base + 2);
            m.triangles.emplace_back(base, base + 2, base + 3);
        } else {
            m.triangles.emplace_back(base, base + 1, base + 3);
            m.triangles.emplace_back(base + 1, base + 2, base + 3);
        }
    }
    // A holed pattern in front, so that deeper layers show through in places.
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 4; ++j) {
            if ((i + j) % 2) continue;
            float x = -3.6f + 1.2f * float(i), y = -2.4f + 1.2f * float(j);
            uint32_t base = uint32_t(m.positions.size());
            m.positions.insert(m.positions.end(), {glm::vec3(x, y, 0.5f), glm::vec3(x + 1.1f, y, 0.5f),
                                                   glm::vec3(x + 1.1f, y + 1.1f, 0.6f)});
            for (int k = 0; k < 3; ++k) m.normals.emplace_back(0.0f, 0.0f, 1.0f);
            m.triangles.emplace_back(base, base + 1, base + 2);
        }
    clshade::Material mat = shiny({0.6f, 0.5f, 0.4f});
    s.objects = {object(m, mat)};
    return s;
}

// A fan of long triangles from behind the eye into the view: each is cut by the near
// plane into a quad, i.e. two pieces, both on screen.
inline clshade::Scene many_extra_pieces_scene(int n) {
    clshade::Scene s;
    s.image.width = 160;
    s.image.height = 120;
    s.camera.eye = glm::vec3(0.0f);
    s.camera.target = glm::vec3(0.0f, 0.0f, -1.0f);
    s.camera.near = 0.5f;
    s.lights = {sun()};
    s.light_model.two_side = true;
    clshade::Mesh m;
    for (int i = 0; i < n; ++i) {
        glm::mat4 r = glm::rotate(glm::mat4(1.0f), glm::radians(360.0f * float(i) / float(n)), glm::vec3(0, 0, 1));
        uint32_t base = uint32_t(m.positions.size());
        m.positions.push_back(glm::vec3(0.0f, 0.0f, 1.0f));
        m.positions.push_back(glm::vec3(r * glm::vec4(0.45f, -0.12f, -2.0f - 0.001f * float(i % 50), 1.0f)));
        m.positions.push_back(glm::vec3(r * glm::vec4(0.45f, 0.12f, -2.0f, 1.0f)));
        for (int k = 0; k < 3; ++k) m.normals.emplace_back(0.0f, 0.0f, 1.0f);
        m.triangles.emplace_back(base, base + 1, base + 2);
    }
    s.objects = {object(m, shiny({0.3f, 0.7f, 0.5f}))};
    return s;
}

}  // namespace test
