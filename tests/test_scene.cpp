// test_scene.cpp [ref]: the scene format's defaults and transforms, the built-in
// primitives, mesh import (real meshes from assimp-testmodels, node hierarchies,
// points and lines), and the camera/light matrices of a frame.
#include <filesystem>
#include <fstream>

#include <glm/gtc/matrix_transform.hpp>

#include "scene_buffers.hpp"
#include "helpers.hpp"
#include "scenes.hpp"
#include "shared/coverage.h"

using namespace clshade;

namespace {

const std::string kModels = "/usr/share/assimp/models";

Scene parse(const std::string& json) { return parse_scene(json, "test.json", CLSHADE_SOURCE_DIR); }

std::string tmp_path(const std::string& name) {
    std::filesystem::create_directories(CLSHADE_TEST_TMP);
    return std::string(CLSHADE_TEST_TMP) + "/" + name;
}

// Every triangle's winding agrees with its vertex normals (front = counter-clockwise).
void check_winding(const Mesh& m) {
    size_t bad = 0;
    for (const glm::uvec3& t : m.triangles) {
        glm::vec3 n = glm::cross(m.positions[t.y] - m.positions[t.x], m.positions[t.z] - m.positions[t.x]);
        bad += glm::dot(n, m.normals[t.x] + m.normals[t.y] + m.normals[t.z]) <= 0.0f;
    }
    CHECK(bad == 0);
}

bool near(glm::vec3 a, glm::vec3 b, float eps = 1e-5f) { return glm::length(a - b) <= eps; }

}  // namespace

TEST_CASE("an empty scene has every default", "[ref][scene]") {
    Scene s = parse("{}");
    CHECK(s.image.width == 640);
    CHECK(s.image.height == 480);
    CHECK(s.image.background == glm::vec4(0, 0, 0, 1));
    CHECK(s.camera.eye == glm::vec3(0, 0, 5));
    CHECK(s.camera.fovy == 45.0f);
    CHECK(s.camera.near == 0.1f);
    CHECK(s.camera.far == 100.0f);
    CHECK(s.shading == Shading::Phong);
    CHECK(s.cull == Cull::None);
    CHECK(s.light_model.ambient == glm::vec4(0.2f, 0.2f, 0.2f, 1.0f));
    CHECK_FALSE(s.light_model.local_viewer);
    CHECK_FALSE(s.light_model.two_side);
    CHECK(s.lights.empty());
    CHECK(s.objects.empty());
}

TEST_CASE("light and material defaults are the scene format's", "[ref][scene]") {
    Scene s = parse(R"({"lights": [{}], "objects": [{"mesh": {"primitive": "cube"}}]})");
    const Light& l = s.lights.at(0);
    CHECK(l.position == glm::vec4(1, 1, 1, 0));
    CHECK(l.ambient == glm::vec4(0, 0, 0, 1));
    CHECK(l.diffuse == glm::vec4(1, 1, 1, 1));
    CHECK(l.specular == glm::vec4(1, 1, 1, 1));
    CHECK(l.attenuation == glm::vec3(1, 0, 0));
    CHECK(l.spot_direction == glm::vec3(0, 0, -1));
    CHECK(l.spot_cutoff == 180.0f);
    CHECK(l.spot_exponent == 0.0f);
    const Material& m = s.objects.at(0).material;
    CHECK(m.emission == glm::vec4(0, 0, 0, 1));
    CHECK(m.ambient == glm::vec4(0.2f, 0.2f, 0.2f, 1.0f));
    CHECK(m.diffuse == glm::vec4(0.8f, 0.8f, 0.8f, 1.0f));
    CHECK(m.specular == glm::vec4(0, 0, 0, 1));
    CHECK(m.shininess == 0.0f);
    CHECK(s.objects[0].world_from_object == glm::mat4(1.0f));
}

TEST_CASE("transforms are T * R * S, or a column-major matrix", "[ref][scene]") {
    Scene s = parse(R"({"objects": [
        {"mesh": {"primitive": "cube"}, "transform": {"translate": [1, 2, 3], "rotate": [90, 0, 0, 1], "scale": [2, 1, 1]}},
        {"mesh": {"primitive": "cube"}, "transform": {"matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 5,6,7,1]}}]})");
    glm::mat4 m = s.objects[0].world_from_object;
    // Scale x by 2, rotate +90 degrees about z (x -> y), then translate.
    CHECK(near(glm::vec3(m * glm::vec4(1, 0, 0, 1)), glm::vec3(1, 4, 3)));
    CHECK(near(glm::vec3(m * glm::vec4(0, 1, 0, 1)), glm::vec3(0, 2, 3)));
    CHECK(near(glm::vec3(s.objects[1].world_from_object * glm::vec4(0, 0, 0, 1)), glm::vec3(5, 6, 7)));
}

TEST_CASE("colours take 3 or 4 components", "[ref][scene]") {
    Scene s = parse(R"({"image": {"background": [0.5, 0.25, 1]},
        "objects": [{"mesh": {"primitive": "cube"}, "material": {"diffuse": [0.1, 0.2, 0.3, 0.4]}}]})");
    CHECK(s.image.background == glm::vec4(0.5f, 0.25f, 1.0f, 1.0f));
    CHECK(s.objects[0].material.diffuse == glm::vec4(0.1f, 0.2f, 0.3f, 0.4f));
}

TEST_CASE("primitives have the documented tessellation", "[ref][scene]") {
    Mesh sphere = make_sphere(2.0f, 8, 4);
    CHECK(sphere.positions.size() == 9 * 5);
    CHECK(sphere.triangles.size() == 8 * (2 * 4 - 2));
    for (size_t i = 0; i < sphere.positions.size(); ++i) {
        CHECK(glm::length(sphere.positions[i]) == Approx(2.0f));
        CHECK(near(sphere.normals[i], sphere.positions[i] / 2.0f));
    }
    CHECK(near(sphere.positions[0], glm::vec3(0, 2, 0)));          // ring 0 is the north pole
    CHECK(near(sphere.positions[2 * 9], glm::vec3(0, 0, 2)));      // equator, segment 0 faces +Z
    CHECK(near(sphere.positions[2 * 9 + 2], glm::vec3(2, 0, 0)));  // a quarter turn on: +X
    check_winding(sphere);
    Mesh torus = make_torus(1.0f, 0.25f, 6, 4);
    CHECK(torus.positions.size() == 7 * 5);
    CHECK(torus.triangles.size() == 6 * 4 * 2);
    CHECK(near(torus.positions[0], glm::vec3(0, 0, 1.25f)));
    check_winding(torus);
    Mesh plane = make_plane(4.0f, 2.0f, 2, 3);
    CHECK(plane.positions.size() == 3 * 4);
    CHECK(plane.triangles.size() == 2 * 3 * 2);
    CHECK(near(plane.positions[0], glm::vec3(-2, 0, -1)));
    CHECK(near(plane.positions.back(), glm::vec3(2, 0, 1)));
    check_winding(plane);
    Mesh cube = make_cube(2.0f);
    CHECK(cube.positions.size() == 24);
    CHECK(cube.triangles.size() == 12);
    for (const glm::vec3& p : cube.positions)
        CHECK(glm::max(glm::abs(p.x), glm::max(glm::abs(p.y), glm::abs(p.z))) == 1.0f);
    check_winding(cube);
}

TEST_CASE("smooth normals are area-weighted", "[ref][scene]") {
    // Two triangles share vertex 0: a big one facing +z, a small one facing +x.
    Mesh m;
    m.positions = {{0, 0, 0}, {4, 0, 0}, {0, 4, 0}, {0, 0, -1}, {0, 1, 0}};
    m.triangles = {{0, 1, 2}, {0, 3, 4}};
    compute_smooth_normals(m);
    glm::vec3 expect = glm::normalize(glm::vec3(0, 0, 16) + glm::vec3(1, 0, 0));  // areas 8 and 0.5
    CHECK(near(m.normals[0], expect));
    CHECK(near(m.normals[1], glm::vec3(0, 0, 1)));
    CHECK(near(m.normals[3], glm::vec3(1, 0, 0)));
}

TEST_CASE("real meshes import through assimp", "[ref][scene][mesh]") {
    Mesh cube = load_mesh(kModels + "/PLY/cube.ply");  // six quads, no normals
    CHECK(cube.triangles.size() == 12);
    CHECK(cube.normals.size() == cube.positions.size());
    Mesh wuson = load_mesh(kModels + "/PLY/Wuson.ply");
    CHECK(wuson.triangles.size() > 3000);
    for (const glm::vec3& n : wuson.normals) CHECK(glm::length(n) == Approx(1.0f).margin(1e-3));
    // Points and lines are dropped, the quads triangulated.
    CHECK(load_mesh(kModels + "/OBJ/testmixed.obj").triangles.size() == 12);
    // The engine: a deep node hierarchy, flattened.
    Mesh engine = load_mesh(kModels + "/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb");
    CHECK(engine.triangles.size() > 100000);
}

TEST_CASE("node transforms are flattened, normals go by the inverse transpose", "[ref][scene][mesh]") {
    // One triangle under a child node scaled (2,1,1), under a parent rotated 90 degrees
    // about +y and moved to x = 10.
    float data[18] = {0,           0, 0,           1,           0, 0,           0,           1, 0,
                      0.70710678f, 0, 0.70710678f, 0.70710678f, 0, 0.70710678f, 0.70710678f, 0, 0.70710678f};
    uint16_t idx[3] = {0, 1, 2};
    std::string bin = tmp_path("tri.bin");
    {
        std::ofstream out(bin, std::ios::binary);
        out.write(reinterpret_cast<const char*>(data), sizeof data);
        out.write(reinterpret_cast<const char*>(idx), sizeof idx);
    }
    std::string gltf = tmp_path("tri.gltf");
    std::ofstream(gltf) << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
      "nodes": [{"translation": [10, 0, 0], "rotation": [0, 0.70710678, 0, 0.70710678], "children": [1]},
                {"scale": [2, 1, 1], "mesh": 0}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2}]}],
      "buffers": [{"byteLength": 78, "uri": "tri.bin"}],
      "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 36},
                      {"buffer": 0, "byteOffset": 72, "byteLength": 6}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                    {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"},
                    {"bufferView": 2, "componentType": 5123, "count": 3, "type": "SCALAR"}]})";
    Mesh m = load_mesh(gltf);
    REQUIRE(m.triangles.size() == 1);
    CHECK(near(m.positions[m.triangles[0].x], glm::vec3(10, 0, 0), 1e-4f));
    CHECK(near(m.positions[m.triangles[0].y], glm::vec3(10, 0, -2), 1e-4f));
    CHECK(near(m.positions[m.triangles[0].z], glm::vec3(10, 1, 0), 1e-4f));
    // (1,0,1)/sqrt2 scaled by the inverse transpose diag(1/2,1,1), then rotated.
    glm::vec3 n = glm::normalize(glm::vec3(0.5f, 0.0f, 1.0f));
    CHECK(near(m.normals[0], glm::vec3(n.z, 0.0f, -n.x), 1e-4f));
}

TEST_CASE("the camera is gluLookAt + gluPerspective, lights go to eye space", "[ref][scene]") {
    Scene s = parse(R"({"image": {"width": 200, "height": 100},
        "camera": {"eye": [0, 0, 10], "target": [0, 0, 0], "fovy": 90, "near": 1, "far": 21},
        "lights": [{"position": [0, 10, 0, 1], "spot_direction": [0, 0, -2], "spot_cutoff": 60}],
        "objects": [{"mesh": {"primitive": "cube"}}]})");
    SceneBuffers b = flatten_scene(s);
    PreparedView prepared = prepare_view(s, s.camera, b);
    auto project = [&](glm::vec3 p) {
        ClsClipVert c = cls_clip_position(&prepared.objects[0], p.x, p.y, p.z);
        return glm::vec3(c.x / c.w, c.y / c.w, c.z / c.w);
    };
    CHECK(near(project({0, 0, 0}), glm::vec3(0, 0, project({0, 0, 0}).z)));  // the target is the centre
    CHECK(project({0, 0, 9}).z == Approx(-1.0f).margin(1e-5));               // the near plane
    CHECK(project({0, 0, -11}).z == Approx(1.0f).margin(1e-5));              // the far plane
    CHECK(project({0, 10, 0}).y == Approx(1.0f).margin(1e-5));               // fovy 90: top edge at distance 10
    CHECK(project({20, 0, 0}).x == Approx(1.0f).margin(1e-5));               // aspect 2
    const ClsLight& l = prepared.lights[0];
    CHECK(near(glm::vec3(l.position.x, l.position.y, l.position.z), glm::vec3(0, 10, -10)));
    CHECK(l.position.w == 1.0f);
    CHECK(near(glm::vec3(l.spot_direction.x, l.spot_direction.y, l.spot_direction.z), glm::vec3(0, 0, -1)));
    CHECK(l.spot_cos_cutoff == Approx(0.5f));
    CHECK(l.is_spot == 1u);
    CHECK(prepared.params.tiles_x == 13);
    CHECK(prepared.params.tiles_y == 7);
}

TEST_CASE("scenes built in code are held to the same rules", "[ref][scene]") {
    Scene s;
    s.objects = {test::object(make_cube(1.0f))};
    s.lights.emplace_back();
    s.lights[0].diffuse.g = NAN;
    CHECK_THROWS_WITH(validate_scene(s), Catch::Contains("lights[0].diffuse: component 1 is not a finite number"));
    s.lights[0].diffuse.g = 1.0f;
    s.objects[0].material.shininess = 129.0f;
    CHECK_THROWS_WITH(validate_scene(s), Catch::Contains("objects[0].material.shininess"));
    s.objects[0].material.shininess = 1.0f;
    Mesh broken = make_cube(1.0f);
    broken.triangles[3].y = 99;
    s.objects[0].mesh = test::mesh(broken);
    CHECK_THROWS_WITH(validate_scene(s), Catch::Contains("triangle 3 uses vertex 99"));
    s.objects[0].mesh = test::mesh(Mesh{});
    CHECK_THROWS_WITH(validate_scene(s), Catch::Contains("has no triangles"));
}
