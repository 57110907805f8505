// test_framing.cpp: model files rendered from the file alone. The framed camera in
// closed form, and the scene file's camera.frame; every model of
// tests/data/framing_models.txt (22 files, 13 formats) framed so that its covered pixels
// span 60-100% of the image's narrower side; eye-space lights; the CLI on model files.
// (test_model_files.cpp: what is read from a model file: up axes, normals, mirrored
// nodes, materials.)
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>

#include "helpers.hpp"
#include "model_files.hpp"
#include "scenes.hpp"

using namespace clshade;
using namespace test::model_files;
namespace fs = std::filesystem;

TEST_CASE("the framed camera in closed form", "[scene][framing]") {
    Scene s;
    s.image.width = 200;
    s.image.height = 100;  // wider than tall: the vertical field of view is the narrower
    Object o;
    o.mesh = test::mesh(make_cube(2.0f));
    o.world_from_object = glm::translate(glm::mat4(1.0f), glm::vec3(1, 2, 3));
    s.objects.push_back(o);
    Bounds b = scene_bounds(s);
    CHECK(near(b.min, {0, 1, 2}));
    CHECK(near(b.max, {2, 3, 4}));
    CHECK(b.radius == Approx(std::sqrt(3.0f)));
    Framing f;
    f.fovy = 60.0f;
    Camera c = frame_camera(s, f);
    const double r = 1.05 * std::sqrt(3.0), d = r / std::sin(glm::radians(30.0));
    const double az = glm::radians(35.0), el = glm::radians(25.0);
    const glm::vec3 dir(float(std::cos(el) * std::sin(az)), float(std::sin(el)), float(std::cos(el) * std::cos(az)));
    CHECK(near(c.target, {1, 2, 3}));
    CHECK(near(c.eye, glm::vec3(1, 2, 3) + float(d) * dir, 1e-4f));
    CHECK(c.near == Approx(d - r).epsilon(1e-5));
    CHECK(c.far == Approx(d + r).epsilon(1e-5));
    CHECK(c.fovy == 60.0f);
    // Taller than wide: the horizontal field of view decides.
    s.image.width = 100;
    s.image.height = 200;
    const double half_h = std::atan(std::tan(glm::radians(30.0)) * 0.5);
    CHECK(glm::length(frame_camera(s, f).eye - c.target) == Approx(r / std::sin(half_h)).epsilon(1e-5));
    // Given eye and target win; near and far still hug the sphere.
    f.eye = glm::vec3(1, 2, 20);
    f.target = glm::vec3(1, 2, 0);
    Camera g = frame_camera(s, f);
    CHECK(g.eye == glm::vec3(1, 2, 20));
    CHECK(g.target == glm::vec3(1, 2, 0));
    CHECK(g.near == Approx(17 - r).epsilon(1e-5));
    CHECK(g.far == Approx(17 + r).epsilon(1e-5));
    // Bad framings are bad input.
    Framing up;
    up.elevation = 90.0f;
    CHECK_THROWS_AS(frame_camera(s, up), InputError);
    CHECK_THROWS_AS(frame_camera(Scene{}), InputError);
    // A framing that float cannot hold is the framing's error, not the camera's (it was
    // "camera.far: 4.009e+32 must be ... greater than near" for a camera no one gave).
    Framing narrow;
    narrow.fovy = 1e-30f;
    CHECK_THROWS_WITH(frame_camera(s, narrow), Catch::StartsWith("fovy: 1e-30 is too narrow to frame the scene"));
    Scene huge = s;
    huge.objects[0].world_from_object = glm::scale(glm::mat4(1.0f), glm::vec3(1e38f));
    CHECK_THROWS_WITH(frame_camera(huge), Catch::StartsWith("objects[0].mesh: ") &&
                                              Catch::Contains("clshade renders coordinates within +-1e+18"));
}

TEST_CASE("coordinates up to 1e18 render as small ones do, and larger ones are refused", "[cl][framing]") {
    // A sphere framed at scale 1 and at 7e17 (its vertices out to 9e17), off the origin: the
    // same image. At 1e19,
    // float's squared lengths overflow (Gouraud and Phong came out nearly black, and the
    // reference disagreed with the kernels): refused, naming the mesh, before framing
    // and in validation.
    RenderOptions options;
    options.outputs.depth = false;
    auto r = test::cl_renderer(options);
    REQUIRE_CL(r);
    auto image_at = [&](float scale, Shading shading) {
        Scene s;
        s.image.width = s.image.height = 64;
        s.lights = default_lights();
        s.shading = shading;
        Object o;
        o.mesh = std::make_shared<Mesh>(make_sphere(1.0f, 24, 12));
        o.world_from_object = glm::scale(glm::mat4(1.0f), glm::vec3(scale)) *
                              glm::translate(glm::mat4(1.0f), glm::vec3(0.3f, -0.2f, 0.1f));
        s.objects.push_back(o);
        s.camera = frame_camera(s);
        r->upload(s);
        return r->render().colour;
    };
    for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
        const Image small = image_at(1.0f, shading), large = image_at(7e17f, shading);
        double worst = 0;
        for (size_t i = 0; i < small.pixels.size(); ++i)
            worst = std::max(worst, double(std::fabs(small.pixels[i] - large.pixels[i])));
        INFO("shading " << int(shading) << ": largest difference " << worst);
        CHECK(worst <= 1e-5);  // measured: 4.6e-6 (Phong), float rounding of the scaled positions
    }
    CHECK_THROWS_WITH(image_at(1e19f, Shading::Phong),
                      Catch::Contains("(world space, component ") &&
                          Catch::Contains("); clshade renders coordinates within +-1e+18"));
    Scene s = test::base_scene();
    s.objects.push_back(test::object(make_sphere(1.0f, 16, 8)));
    s.objects[0].world_from_object = glm::scale(glm::mat4(1.0f), glm::vec3(2e18f));
    CHECK_THROWS_WITH(validate_scene(s), Catch::StartsWith("objects[0].mesh: "));
    s.objects[0].world_from_object = glm::mat4(1.0f);
    validate_scene(s);
    s.camera.eye = glm::vec3(0, 0, 1e19f);
    CHECK_THROWS_WITH(validate_scene(s),
                      Catch::StartsWith("camera.eye: component 2 is 1e+19; allowed: within +-8e+18"));
    s.camera.eye = glm::vec3(0, 0, 5);
    s.lights = {test::point(glm::vec3(9e18f, 0, 0), glm::vec3(1), glm::vec3(1, 0, 0))};
    CHECK_THROWS_WITH(validate_scene(s), Catch::StartsWith("lights[0].position: component 0 is 9e+18"));
}

TEST_CASE("the scene file's camera.frame is frame_camera on the loaded objects", "[scene][framing]") {
    std::string scene = write("framed.json", R"({"image": {"width": 160, "height": 120},
        "camera": {"frame": true, "azimuth": -60, "elevation": 10, "fovy": 30},
        "objects": [{"mesh": {"primitive": "torus"}, "transform": {"translate": [5, 0, 0]}}]})");
    Scene s = load_scene(scene);
    Framing f;
    f.azimuth = -60.0f;
    f.elevation = 10.0f;
    f.fovy = 30.0f;
    Camera c = frame_camera(s, f);
    CHECK(s.camera.eye == c.eye);
    CHECK(s.camera.near == c.near);
    CHECK(s.camera.fovy == 30.0f);
    CHECK_THROWS_WITH(load_scene(write("framed_bad.json", R"({"camera": {"frame": true, "near": 1},
                          "objects": [{"mesh": {"primitive": "cube"}}]})")),
                      Catch::Contains("camera.near: unknown key"));
}

TEST_CASE("every listed model renders framed from its file alone", "[cl][framing]") {
    RenderOptions options;
    options.outputs.colour = options.outputs.depth = false;
    auto r = test::cl_renderer(options);
    REQUIRE_CL(r);
    std::ifstream list(std::string(CLSHADE_SOURCE_DIR) + "/tests/data/framing_models.txt");
    int models = 0;
    for (std::string line; std::getline(list, line);) {
        std::istringstream words(line);
        std::string path, up;
        if (!(words >> path) || path[0] == '#') continue;
        words >> up;
        INFO(path);
        MeshOptions mesh;
        if (!up.empty()) mesh.up = parse_up_axis(up);
        Scene s = model_scene(kModels + "/" + path, mesh);
        s.image.width = 160;
        s.image.height = 120;
        s.camera = frame_camera(s);
        r->upload(s);
        Frame f = r->render();
        int x0 = 160, x1 = -1, y0 = 120, y1 = -1;
        for (int y = 0; y < 120; ++y)
            for (int x = 0; x < 160; ++x)
                if (f.triangle[size_t(y) * 160 + x] != 0xFFFFFFFFu) {
                    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
                }
        REQUIRE(x1 >= 0);  // not blank
        const double span = double(std::max(x1 - x0 + 1, y1 - y0 + 1)) / 120.0;
        INFO("covered pixels span " << span * 100 << "% of the narrower side");
        CHECK(span >= 0.6);
        CHECK(span <= 1.0);
        ++models;
    }
    CHECK(models >= 20);
}

TEST_CASE("eye-space lights stay with the viewer", "[cl][framing]") {
    // A plane facing the camera, lit head-on by an eye-space directional light: the
    // colour is ambient + diffuse whatever the camera's position and orientation.
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    auto ref = open_reference_renderer();
    Light l;
    l.space = LightSpace::Eye;
    l.position = glm::vec4(0, 0, 1, 0);
    l.diffuse = glm::vec4(0.5f, 0.25f, 1.0f, 1.0f);
    Material mat;
    mat.diffuse = glm::vec4(0.8f, 0.6f, 0.4f, 1.0f);
    const glm::vec3 eyes[] = {{0, 0, 4}, {3, 2, -4}, {-5, -1, 0.5f}};
    for (const glm::vec3& eye : eyes) {
        Scene s;
        s.image.width = 32;
        s.image.height = 32;
        s.lights = {l};
        // The plane (normal +Y) turned to face the eye.
        glm::vec3 z = glm::normalize(eye), x = glm::normalize(glm::cross(glm::vec3(0.3f, 1, 0.2f), z)),
                  y = glm::cross(z, x);
        glm::mat4 face(glm::vec4(x, 0), glm::vec4(z, 0), glm::vec4(-y, 0), glm::vec4(0, 0, 0, 1));
        s.objects = {test::object(make_plane(3, 3, 1, 1), mat, face)};
        s.camera.eye = eye;
        s.camera.up = glm::vec3(0.2f, 1, 0.1f);
        for (Renderer* r : {cl.get(), ref.get()}) {
            r->upload(s);
            Frame f = r->render();
            INFO(r->device_name() << " from " << eye.x << "," << eye.y << "," << eye.z);
            REQUIRE(f.triangle[16 * 32 + 16] != 0xFFFFFFFFu);
            // global ambient 0.2 x material ambient 0.2 + diffuse x N.L = 1
            const glm::vec3 expected = glm::vec3(0.04f) + glm::vec3(0.4f, 0.15f, 0.4f);
            for (int c = 0; c < 3; ++c) CHECK(f.colour.at(16, 16, c) == Approx(expected[c]).margin(1e-5));
        }
    }
}

TEST_CASE("the CLI renders model files with the default scene", "[cli][framing]") {
    fs::path out = dir() / "duck.png";
    fs::remove(out);
    test::CliRun r = test::run_cli("render " + kModels + "/Collada/duck.dae -o \"" + out.string() +
                                   "\" --device reference --width 80 --height 60 --azimuth 90 --stats");
    INFO(r.output);
    CHECK(r.code == 0);
    CHECK(fs::exists(out));
    // Only degenerate triangles: nothing to draw is bad input.
    write("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
    fs::path none = dir() / "none.png";
    test::CliRun bad = test::run_cli("render \"" + (dir() / "flat.obj").string() + "\" -o \"" + none.string() +
                                     "\" --device reference");
    INFO(bad.output);
    CHECK(bad.code == 2);
    CHECK(bad.output.find("flat.obj: the model has no drawable triangle") != std::string::npos);
    CHECK_FALSE(fs::exists(none));
    // --up is for model files.
    test::CliRun up = test::run_cli("render \"" + write("s.json", "{}") + "\" -o \"" + none.string() + "\" --up +z");
    CHECK(up.code == 2);
    CHECK(up.output.find("--up and --normals are for model files") != std::string::npos);
}
