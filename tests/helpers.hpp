// helpers.hpp: what the tests share: scenes built in code, renderers, and image
// comparisons that report their numbers when they fail.
#pragma once

#include <cmath>
#include <memory>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "clshade/clshade.hpp"

namespace test {

// A renderer on PoCL's CPU device; the test is skipped (with a message) without one.
inline std::unique_ptr<clshade::Renderer> cl_renderer(const clshade::RenderOptions& options = {}) {
    try {
        return clshade::open_renderer("cpu", options);
    } catch (const clshade::DeviceError& e) {
        if (std::string(e.what()).find("no OpenCL") != std::string::npos) return nullptr;
        throw;
    }
}
#define REQUIRE_CL(r)                                               \
    do {                                                            \
        if (!(r)) {                                                 \
            WARN("no OpenCL CPU device: kernel test skipped");      \
            return;                                                 \
        }                                                           \
    } while (0)

inline std::shared_ptr<clshade::Mesh> mesh(clshade::Mesh m) { return std::make_shared<clshade::Mesh>(std::move(m)); }

// One object with the given mesh and material.
inline clshade::Object object(clshade::Mesh m, const clshade::Material& mat = {}, const glm::mat4& xf = glm::mat4(1.0f)) {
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

// How two frames differ.
struct Diff {
    size_t pixels = 0, owner_mismatch = 0, colour_over = 0;
    float max_colour = 0.0f, max_depth = 0.0f;
    std::string describe() const {
        std::ostringstream s;
        s << pixels << " pixels: " << owner_mismatch << " owned by another triangle, max colour difference "
          << max_colour * 255.0f << "/255 (" << colour_over << " pixels over tolerance), max depth difference " << max_depth;
        return s.str();
    }
};

inline Diff compare(const clshade::Frame& a, const clshade::Frame& b, float tolerance) {
    Diff d;
    REQUIRE(a.colour.width == b.colour.width);
    REQUIRE(a.colour.height == b.colour.height);
    d.pixels = a.triangle.size();
    for (size_t p = 0; p < d.pixels; ++p) {
        d.owner_mismatch += a.triangle[p] != b.triangle[p];
        float worst = 0.0f;
        for (int c = 0; c < 4; ++c) worst = std::max(worst, std::fabs(a.colour.pixels[p * 4 + c] - b.colour.pixels[p * 4 + c]));
        d.max_colour = std::max(d.max_colour, worst);
        d.colour_over += worst > tolerance;
        d.max_depth = std::max(d.max_depth, std::fabs(a.depth.pixels[p] - b.depth.pixels[p]));
    }
    return d;
}

inline bool identical(const clshade::Frame& a, const clshade::Frame& b) {
    return a.colour.pixels == b.colour.pixels && a.depth.pixels == b.depth.pixels && a.triangle == b.triangle;
}

}  // namespace test
