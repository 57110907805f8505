// test_vertex_colours.cpp [cl][ref]: a model file's vertex colours replace its
// material's ambient and diffuse colour, exactly as OpenGL's
// glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE): per vertex for Gouraud,
// interpolated per pixel for Phong, the mean of the three for flat shading; alpha is
// the colour's. Only with the file's material ("material": "file"); an object's own
// material ignores them.
#include <algorithm>
#include <filesystem>
#include <fstream>

#include <glm/gtc/matrix_transform.hpp>

#include "helpers.hpp"

namespace fs = std::filesystem;

namespace {

// Colour tolerance of kernels against reference (float lighting in both; measured
// below 0.02/255 on these scenes), and of the closed-form values.
constexpr float kColourTolerance = 0.1f / 255.0f;

fs::path tmp_dir() {
    fs::path d = fs::path(CLSHADE_TEST_TMP) / "vertex-colours";
    fs::create_directories(d);
    return d;
}

// A PLY quad, z = 0, facing +z, |x|,|y| <= 1: vertex colours (8-bit) per corner.
std::string write_quad(const std::string& name, const int (&rgba)[4][4]) {
    fs::path p = tmp_dir() / name;
    std::ofstream f(p);
    f << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
         "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n"
         "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
    const float xy[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (int v = 0; v < 4; ++v) {
        f << xy[v][0] << " " << xy[v][1] << " 0 " << rgba[v][0] << " " << rgba[v][1] << " " << rgba[v][2] << " "
          << rgba[v][3] << "\n";
    }
    f << "3 0 1 2\n3 0 2 3\n";
    return p.string();
}

// The quad seen head-on, lit by one white directional light along the view (no
// specular, the default global ambient 0.2): a pixel's colour is 1.2 x its colour.
clshade::Scene head_on(const std::string& model, clshade::Shading shading) {
    clshade::Scene s;
    s.image.width = 48;
    s.image.height = 48;
    s.camera.eye = glm::vec3(0, 0, 3);
    s.camera.target = glm::vec3(0);
    s.camera.fovy = 50.0f;
    s.shading = shading;
    clshade::Light l;
    l.position = glm::vec4(0, 0, 1, 0);
    l.specular = glm::vec4(0.0f);
    s.lights = {l};
    clshade::Object o;
    o.mesh = std::make_shared<clshade::Mesh>(clshade::load_mesh(model));
    o.file_materials = true;
    s.objects = {o};
    return s;
}

glm::vec4 pixel(const clshade::Frame& f, int x, int y) {
    glm::vec4 c;
    for (int k = 0; k < 4; ++k) c[k] = f.colour.at(x, y, k);
    return c;
}

constexpr clshade::Shading kModes[] = {clshade::Shading::Flat, clshade::Shading::Gouraud, clshade::Shading::Phong};

// The outputs the kernels-against-reference tests compare: colour, depth, triangle ids.
clshade::RenderOptions compared_outputs() {
    clshade::RenderOptions opt;
    opt.outputs = clshade::Outputs::none();
    opt.outputs.colour = opt.outputs.depth = opt.outputs.triangle = true;
    return opt;
}

// The scene on the kernels, held to the reference (colour within kColourTolerance, the
// same triangle on every pixel); returns the kernels' frame.
clshade::Frame checked_against_reference(clshade::Renderer& cl, clshade::Renderer& ref, const clshade::Scene& s) {
    cl.upload(s);
    ref.upload(s);
    clshade::Frame a = cl.render(), b = ref.render();
    test::Diff d = test::compare(a, b, kColourTolerance);
    INFO(d.describe());
    CHECK(d.ok());
    return a;
}

}  // namespace

TEST_CASE("vertex colours are read from the file, per part", "[ref][vertex-colours]") {
    const int rgba[4][4] = {{255, 0, 0, 255}, {0, 255, 0, 255}, {0, 0, 255, 255}, {255, 255, 255, 51}};
    clshade::Mesh m = clshade::load_mesh(write_quad("quad.ply", rgba));
    REQUIRE(m.colours.size() == m.positions.size());
    REQUIRE(m.parts.size() == 1);
    CHECK(m.parts[0].vertex_colours);
    // Every corner's colour is there, scaled from 8 bits.
    int found = 0;
    for (const glm::vec4& c : m.colours) {
        for (const auto& want : rgba) {
            glm::vec4 w(want[0] / 255.0f, want[1] / 255.0f, want[2] / 255.0f, want[3] / 255.0f);
            found += glm::all(glm::lessThan(glm::abs(c - w), glm::vec4(1e-6f)));
        }
    }
    CHECK(found == 4);
    // A file without them: no colours, no part marked.
    std::ofstream(tmp_dir() / "plain.obj") << "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n";
    clshade::Mesh plain = clshade::load_mesh((tmp_dir() / "plain.obj").string());
    CHECK(plain.colours.empty());
    REQUIRE(plain.parts.size() == 1);
    CHECK_FALSE(plain.parts[0].vertex_colours);
}

TEST_CASE("one vertex colour everywhere: every mode gives the closed-form colour", "[cl][ref][vertex-colours]") {
    // (51, 153, 102, 128)/255 at every corner: 1.2 x the colour, alpha the colour's.
    const int rgba[4][4] = {{51, 153, 102, 128}, {51, 153, 102, 128}, {51, 153, 102, 128}, {51, 153, 102, 128}};
    const std::string model = write_quad("uniform.ply", rgba);
    const glm::vec4 expect(1.2f * 51 / 255, 1.2f * 153 / 255, 1.2f * 102 / 255, 128.0f / 255);
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    auto ref = clshade::open_reference_renderer();
    for (clshade::Shading mode : kModes) {
        INFO("shading " << clshade::to_string(mode));
        clshade::Scene s = head_on(model, mode);
        for (clshade::Renderer* r : {cl.get(), ref.get()}) {
            r->upload(s);
            clshade::Frame f = r->render();
            glm::vec4 c = pixel(f, 24, 24);
            INFO(r->device_name() << ": " << c.r << " " << c.g << " " << c.b << " " << c.a);
            CHECK(glm::all(glm::lessThan(glm::abs(c - expect), glm::vec4(1e-6f))));
        }
    }
}

TEST_CASE("vertex colours: flat takes the mean, Gouraud and Phong interpolate, kernels match the reference",
          "[cl][ref][vertex-colours]") {
    const int rgba[4][4] = {{255, 0, 0, 255}, {0, 255, 0, 255}, {0, 0, 255, 255}, {255, 255, 255, 51}};
    const std::string model = write_quad("corners.ply", rgba);
    const clshade::RenderOptions opt = compared_outputs();
    auto cl = test::cl_renderer(opt);
    REQUIRE_CL(cl);
    auto ref = clshade::open_reference_renderer(opt.outputs);
    for (clshade::Shading mode : kModes) {
        INFO("shading " << clshade::to_string(mode));
        const clshade::Frame a = checked_against_reference(*cl, *ref, head_on(model, mode));
        // Triangle 0 (corners 0, 1, 2: red, green, blue): flat is 1.2 x their mean
        // everywhere on it. Gouraud lights and clamps each vertex (1.2 red -> 1) and
        // interpolates: the channels sum to 1. Phong interpolates, then lights: 1.2 x
        // the interpolated colour, whose channels sum to 1 (none reaches 1 / 1.2 here).
        const int x = 30, y = 34;  // inside triangle 0, off its centroid
        REQUIRE(a.triangle[size_t(y) * 48 + x] == 0);
        glm::vec4 c = pixel(a, x, y);
        if (mode == clshade::Shading::Flat) {
            glm::vec4 expect(1.2f / 3, 1.2f / 3, 1.2f / 3, 1.0f);
            CHECK(glm::all(glm::lessThan(glm::abs(c - expect), glm::vec4(1e-6f))));
        } else {
            CHECK(c.a == 1.0f);
            const float sum = mode == clshade::Shading::Gouraud ? 1.0f : 1.2f;
            CHECK(std::fabs(c.r + c.g + c.b - sum) < 1e-5f);
            CHECK(std::max({c.r, c.g, c.b}) < 1.0f);
            CHECK(c.r != c.g);
        }
    }
}

// A caller's mesh may hold vertex colours outside [0, 1], and each mode clamps alpha
// where OpenGL does, as the reference does: flat the mean's, Gouraud each vertex's
// before interpolating, phong the interpolated one per pixel.
TEST_CASE("vertex-colour alphas beyond [0, 1] come out clamped in every mode", "[cl][ref][vertex-colours]") {
    const int rgba[4][4] = {{255, 0, 0, 255}, {0, 255, 0, 255}, {0, 0, 255, 255}, {255, 255, 255, 255}};
    const clshade::Scene quad = head_on(write_quad("alpha-beyond.ply", rgba), clshade::Shading::Phong);
    auto mesh = std::make_shared<clshade::Mesh>(*quad.objects[0].mesh);
    const float alphas[4] = {3.0f, 2.5f, -1.5f, 4.0f};
    for (int v = 0; v < 4; ++v) mesh->colours[size_t(v)].a = alphas[v];
    const clshade::RenderOptions opt = compared_outputs();
    auto cl = test::cl_renderer(opt);
    REQUIRE_CL(cl);
    auto ref = clshade::open_reference_renderer(opt.outputs);
    for (clshade::Shading mode : kModes) {
        INFO("shading " << clshade::to_string(mode));
        clshade::Scene s = quad;
        s.objects[0].mesh = mesh;
        s.shading = mode;
        const clshade::Frame a = checked_against_reference(*cl, *ref, s);
        // Near corner 0 (alpha 3) of triangle 0 (alphas 3, 2.5, -1.5): the mean and
        // the interpolated alpha are above 1, the clamped corners' (1, 1, 0) below.
        REQUIRE(a.triangle[size_t(40) * 48 + 10] == 0);
        const float alpha = pixel(a, 10, 40).a;
        if (mode == clshade::Shading::Gouraud)
            CHECK((alpha > 0.9f && alpha < 1.0f));
        else
            CHECK(alpha == 1.0f);
    }
}

// The shading records of a view are as long as its most demanding object needs
// (types.h, CLS_RECORD_*): here the first object's (phong with vertex colours, 176
// bytes), not the last one's (flat, 32 bytes).
TEST_CASE("objects of every mode in one view: the shading records hold the longest", "[cl][ref][vertex-colours]") {
    const int rgba[4][4] = {{255, 0, 0, 255}, {0, 255, 0, 255}, {0, 0, 255, 255}, {255, 255, 255, 51}};
    clshade::Scene s = head_on(write_quad("mixed.ply", rgba), clshade::Shading::Phong);
    // Three quads side by side: phong, gouraud, flat.
    s.objects[0].world_from_object =
        glm::scale(glm::translate(glm::mat4(1.0f), glm::vec3(-0.7f, 0, 0)), glm::vec3(0.33f));
    for (clshade::Shading mode : {clshade::Shading::Gouraud, clshade::Shading::Flat}) {
        clshade::Object o = s.objects[0];
        o.shading = mode;
        o.world_from_object[3].x += mode == clshade::Shading::Flat ? 1.4f : 0.7f;
        s.objects.push_back(o);
    }
    const clshade::RenderOptions opt = compared_outputs();
    auto cl = test::cl_renderer(opt);
    REQUIRE_CL(cl);
    auto ref = clshade::open_reference_renderer(opt.outputs);
    const clshade::Frame a = checked_against_reference(*cl, *ref, s);
    CHECK(a.stats.pixels_covered > 3 * 100);
}

TEST_CASE("an object's own material ignores the file's vertex colours", "[cl][ref][vertex-colours]") {
    const int rgba[4][4] = {{255, 0, 0, 255}, {0, 255, 0, 255}, {0, 0, 255, 255}, {255, 255, 255, 51}};
    clshade::Scene s = head_on(write_quad("ignored.ply", rgba), clshade::Shading::Phong);
    s.objects[0].file_materials = false;
    s.objects[0].material = clshade::Material{};  // OpenGL's default: ambient 0.2, diffuse 0.8
    auto ref = clshade::open_reference_renderer();
    ref->upload(s);
    glm::vec4 c = pixel(ref->render(), 24, 24);
    const float grey = 0.2f * 0.2f + 0.2f * 0.0f + 0.8f;  // global ambient x ambient + diffuse
    CHECK(std::fabs(c.r - grey) < 1e-6f);
    CHECK(std::fabs(c.g - grey) < 1e-6f);
    CHECK(c.a == 1.0f);
}

TEST_CASE("vertex-colour alpha under an alpha test: the kernels cut the reference's holes",
          "[cl][ref][vertex-colours][textures]") {
    // Alpha 1 at three corners, 0 at corner 1: with a cutoff of 0.6, Gouraud and Phong
    // (alpha interpolated) cut the corner where alpha < 0.6 off triangle (0, 1, 2), 0.36
    // of its area; flat shading keeps or drops whole triangles by their mean alpha (that
    // triangle's 2/3 is under a cutoff of 0.7, the other's 1 is not).
    const int rgba[4][4] = {{255, 255, 255, 255}, {255, 255, 255, 0}, {255, 255, 255, 255}, {255, 255, 255, 255}};
    const std::string model = write_quad("alpha.ply", rgba);
    const clshade::RenderOptions opt = compared_outputs();
    auto cl = test::cl_renderer(opt);
    REQUIRE_CL(cl);
    auto ref = clshade::open_reference_renderer(opt.outputs);
    for (clshade::Shading mode : kModes) {
        INFO("shading " << clshade::to_string(mode));
        clshade::Scene s = head_on(model, mode);
        auto mesh = std::make_shared<clshade::Mesh>(*s.objects[0].mesh);
        mesh->parts[0].material.alpha_cutoff = mode == clshade::Shading::Flat ? 0.7f : 0.6f;
        s.objects[0].mesh = mesh;
        const clshade::Frame a = checked_against_reference(*cl, *ref, s);
        const size_t covered =
            a.triangle.size() - size_t(std::count(a.triangle.begin(), a.triangle.end(), 0xFFFFFFFFu));
        const size_t quad = 34 * 34;  // about the pixels the quad covers
        if (mode == clshade::Shading::Flat) {
            CHECK(covered > quad * 4 / 10);  // one triangle of two
            CHECK(covered < quad * 6 / 10);
        } else {
            CHECK(covered > quad * 75 / 100);  // 1 - 0.36 / 2 = 0.82
            CHECK(covered < quad * 88 / 100);
        }
    }
}
