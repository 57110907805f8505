// textured_quads.hpp: what the closed-form texturing tests (test_textures_*.cpp) share:
// textures made texel by texel, quads on the screen plane with texture coordinates,
// unlit and head-on lit materials, and scenes rendered by the reference and by the
// kernels, each to be held to the closed form.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "helpers.hpp"
#include "scenes.hpp"
#include "scene/texture.hpp"
#include <type_traits>

#include "scene_buffers.hpp"

namespace test::textures {

using namespace clshade;

// A texture of width x height texels, texel (i, j) = f(i, j), row j = 0 the bottom: an
// 8-bit one if f gives glm::u8vec4, else float.
template <typename F>
std::shared_ptr<Texture> texture(int width, int height, F f, Wrap wrap = Wrap::Repeat) {
    auto t = std::make_shared<Texture>();
    t->width = width;
    t->height = height;
    for (int j = 0; j < height; ++j)
        for (int i = 0; i < width; ++i) {
            if constexpr (std::is_same_v<decltype(f(i, j)), glm::u8vec4>)
                t->rgba8.push_back(f(i, j));
            else
                t->texels.push_back(f(i, j));
        }
    t->wrap_s = t->wrap_t = wrap;
    t->source = "test texture";
    return t;
}

// A quad on the plane z (ScreenPlane) covering screen x0..x1, y0..y1 (pixels, y down),
// with texture coordinates s0..s1 across and t0 (bottom, y1) .. t1 (top, y0).
inline Mesh quad(const test::ScreenPlane& sp, double x0, double y0, double x1, double y1, glm::vec2 st0, glm::vec2 st1,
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
inline Material unlit(std::shared_ptr<const Texture> t) {
    Material m;
    m.emission = glm::vec4(1.0f);
    m.ambient = m.diffuse = glm::vec4(0, 0, 0, 1);
    m.texture = std::move(t);
    return m;
}

// A white directional light along the view: n.L = n.h = 1 on a quad facing the camera.
inline Light head_on_light() {
    Light l;
    l.position = glm::vec4(0, 0, 1, 0);
    l.diffuse = l.specular = glm::vec4(1.0f);
    return l;
}

inline Scene scene_of(const test::ScreenPlane& sp) {
    Scene s;
    s.image.width = sp.width;
    s.image.height = sp.height;
    s.camera = sp.camera();
    s.light_model.ambient = glm::vec4(0, 0, 0, 1);
    return s;
}

// The scene rendered by the reference and by the kernels (every output), each to be
// held to the closed form.
inline std::vector<std::pair<std::string, Frame>> render_both(const Scene& s) {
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

inline glm::vec4 pixel(const Frame& f, int x, int y) {
    return glm::vec4(f.colour.at(x, y, 0), f.colour.at(x, y, 1), f.colour.at(x, y, 2), f.colour.at(x, y, 3));
}

inline bool close(glm::vec4 a, glm::vec4 b, float eps = 2e-4f) {
    return glm::all(glm::lessThanEqual(glm::abs(a - b), glm::vec4(eps)));
}

}  // namespace test::textures
