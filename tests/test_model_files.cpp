// test_model_files.cpp: what is read from a model file: up axes (given, from the file,
// .blend); normals with a crease angle (a cube with shared vertices stays a cube);
// mirrored nodes keep their front faces; each part's material (OBJ/MTL, glTF's
// metallic-roughness). (test_framing.cpp: model files rendered from the file alone.)
#include <filesystem>
#include <fstream>
#include <sstream>

#include "helpers.hpp"
#include "model_files.hpp"
#include "scenes.hpp"

using namespace clshade;
using namespace test::model_files;
namespace fs = std::filesystem;

namespace {

// A binary glTF-less PLY box of size (sx, sy, sz), one quad per face, 8 shared vertices.
std::string box_ply(const std::string& name, glm::vec3 s) {
    std::ostringstream o;
    o << "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 6\nproperty list uchar int vertex_indices\nend_header\n";
    for (int i = 0; i < 8; ++i) o << (i & 1 ? s.x : 0) << " " << (i & 2 ? s.y : 0) << " " << (i & 4 ? s.z : 0) << "\n";
    // Counter-clockwise seen from outside.
    o << "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n";
    return write(name, o.str());
}

// A glTF of one triangle, counter-clockwise towards +z with normals +z; `materials` is
// the JSON of its materials list (or empty), `node` the fields of its one node.
std::string triangle_gltf(const std::string& name, const std::string& materials, const std::string& node) {
    float data[18] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    std::ofstream(dir() / (name + ".bin"), std::ios::binary).write(reinterpret_cast<const char*>(data), sizeof data);
    return write(name + ".gltf", R"({"asset": {"version": "2.0"},
        "buffers": [{"uri": ")" + name +
                                     R"(.bin", "byteLength": 72}],
        "bufferViews": [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 36}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "max": [1, 1, 0], "min": [0, 0, 0]},
                      {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"}],)" +
                                     (materials.empty() ? "" : R"("materials": )" + materials + ",") + R"(
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1})" +
                                     (materials.empty() ? "" : R"(, "material": 0)") + R"(}]}],
        "nodes": [{"mesh": 0)" + node +
                                     R"(}], "scenes": [{"nodes": [0]}], "scene": 0})");
}

}  // namespace
TEST_CASE("up axes: given, from the file, and Blender's +Z", "[scene][framing]") {
    std::string tall = box_ply("tall_z.ply", {1, 2, 5});  // tallest along z
    auto extent = [](const Mesh& m) {
        glm::vec3 lo(1e30f), hi(-1e30f);
        for (const glm::vec3& p : m.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
        return hi - lo;
    };
    CHECK(near(extent(load_mesh(tall)), {1, 2, 5}));
    const std::pair<UpAxis, glm::vec3> turns[] = {
        {UpAxis::PosZ, {1, 5, 2}}, {UpAxis::NegZ, {1, 5, 2}}, {UpAxis::PosX, {2, 1, 5}}, {UpAxis::NegY, {1, 2, 5}}};
    for (const auto& [axis, expected] : turns) {
        MeshOptions o;
        o.up = axis;
        Mesh m = load_mesh(tall, o);
        CHECK(near(extent(m), expected));
        // A turn, not a mirror: the winding still matches the outward normals.
        for (const glm::uvec3& t : m.triangles) {
            glm::vec3 n = glm::cross(m.positions[t.y] - m.positions[t.x], m.positions[t.z] - m.positions[t.x]);
            CHECK(glm::dot(n, m.normals[t.x]) > 0.0f);
        }
    }
    // +Z in the file goes to +Y: the top of the box (z = 5) is at y = 5 after the turn.
    MeshOptions z;
    z.up = UpAxis::PosZ;
    float top = -1e30f;
    for (const glm::vec3& p : load_mesh(tall, z).positions) top = std::max(top, p.y);
    CHECK(top == 5.0f);
    // Blender files are Z-up: the standing human is tallest along +Y once imported.
    glm::vec3 human = extent(load_mesh(kModels + "/BLEND/HUMAN.blend"));
    CHECK(human.y > 2.0f * std::max(human.x, human.z));
    // The scene file's "up" and its errors.
    std::string scene = write("up.json", R"({"objects": [{"mesh": "tall_z.ply", "up": "+z"}]})");
    CHECK(near(extent(*load_scene(scene).objects[0].mesh), {1, 5, 2}));
    CHECK_THROWS_WITH(load_scene(write("up_bad.json", R"({"objects": [{"mesh": "tall_z.ply", "up": "z"}]})")),
                      Catch::Contains("objects[0].up: \"z\" is not an axis"));
    CHECK_THROWS_WITH(
        load_scene(write("up_prim.json", R"({"objects": [{"mesh": {"primitive": "cube"}, "up": "+z"}]})")),
        Catch::Contains("objects[0].up: only mesh files take this key"));
}

TEST_CASE("generated normals keep creases: a cube with shared vertices stays a cube", "[scene][framing]") {
    std::string cube = box_ply("shared_cube.ply", {1, 1, 1});
    Mesh m = load_mesh(cube);  // auto: no normals in the file, smooth with a 60 degree crease
    CHECK(m.triangles.size() == 12);
    CHECK(m.positions.size() == 24);  // each corner split three ways
    for (const glm::uvec3& t : m.triangles) {
        glm::vec3 face =
            glm::normalize(glm::cross(m.positions[t.y] - m.positions[t.x], m.positions[t.z] - m.positions[t.x]));
        for (int k = 0; k < 3; ++k) CHECK(near(m.normals[t[k]], face));
    }
    // Past the crease angle the corners are smoothed: 8 vertices, normals pointing out
    // through the corner (weighted by the areas of the triangles that meet there).
    MeshOptions wide;
    wide.normals = Normals::Smooth;
    wide.crease_angle = 91.0f;
    Mesh s = load_mesh(cube, wide);
    CHECK(s.positions.size() == 8);
    for (size_t i = 0; i < s.positions.size(); ++i) {
        glm::vec3 outward = glm::normalize(s.positions[i] - glm::vec3(0.5f));
        CHECK(glm::dot(s.normals[i], outward) > 0.8f);
    }
    // Flat: each triangle's corners take its own face normal, on a smooth model too.
    MeshOptions flat;
    flat.normals = Normals::Flat;
    Mesh f = load_mesh(kModels + "/PLY/Wuson.ply", flat);
    size_t off = 0;
    for (const glm::uvec3& t : f.triangles) {
        glm::vec3 n = glm::cross(f.positions[t.y] - f.positions[t.x], f.positions[t.z] - f.positions[t.x]);
        if (glm::length(n) == 0.0f) continue;
        n = glm::normalize(n);
        for (int k = 0; k < 3; ++k) off += !near(f.normals[t[k]], n, 1e-4f);
    }
    CHECK(off == 0);
    // STL facet normals are recomputed from the winding, even where the file says otherwise.
    std::string stl = write("opposed.stl",
                            "solid t\nfacet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                            "vertex 0 1 0\nendloop\nendfacet\nendsolid t\n");
    Mesh st = load_mesh(stl);
    for (const glm::vec3& n : st.normals) CHECK(near(n, {0, 0, 1}));
    MeshOptions file;
    file.normals = Normals::File;
    for (const glm::vec3& n : load_mesh(stl, file).normals) CHECK(near(n, {0, 0, -1}));
}

TEST_CASE("a mirroring node transform keeps front faces in front", "[scene][framing]") {
    // One triangle, counter-clockwise towards +z with its normal +z, under a node that
    // mirrors x.
    Mesh m = load_mesh(triangle_gltf("mirror", "", R"(, "scale": [-1, 1, 1])"));
    REQUIRE(m.triangles.size() == 1);
    const glm::uvec3 t = m.triangles[0];
    glm::vec3 winding = glm::cross(m.positions[t.y] - m.positions[t.x], m.positions[t.z] - m.positions[t.x]);
    CHECK(winding.z > 0.0f);  // still counter-clockwise seen from +z
    CHECK(near(m.normals[t.x], {0, 0, 1}));
}

TEST_CASE("each part keeps the file's material: OBJ/MTL colours in the lighting equation", "[cl][framing][materials]") {
    // Two quads side by side, facing +z, with materials "red" and "blue" from the MTL.
    write("two.mtl",
          "newmtl red\nKa 0.1 0.0 0.0\nKd 0.9 0.1 0.1\nKs 0.5 0.5 0.5\nKe 0.05 0 0\nNs 300\nd 0.5\n"
          "newmtl blue\nKa 0.0 0.0 0.2\nKd 0.1 0.2 0.8\nKs 0 0 0\nNs 10\n");
    write("two.obj",
          "mtllib two.mtl\nv -2 -1 0\nv 0 -1 0\nv 0 1 0\nv -2 1 0\nv 0 -1 0\nv 2 -1 0\nv 2 1 0\nv 0 1 0\n"
          "vn 0 0 1\nusemtl red\nf 1//1 2//1 3//1 4//1\nusemtl blue\nf 5//1 6//1 7//1 8//1\n");
    Mesh m = load_mesh((dir() / "two.obj").string());
    REQUIRE(m.parts.size() == 2);
    const Material& red = m.parts[0].material;
    CHECK(red.diffuse == glm::vec4(0.9f, 0.1f, 0.1f, 0.5f));
    CHECK(red.ambient == glm::vec4(0.1f, 0.0f, 0.0f, 1.0f));
    CHECK(red.emission == glm::vec4(0.05f, 0.0f, 0.0f, 1.0f));
    CHECK(red.shininess == 128.0f);  // Ns 300, clamped
    // A directional light head-on, the viewer on +z: N.L = N.H = 1 in each pixel.
    Scene s;
    s.image.width = 64;
    s.image.height = 32;
    s.camera.eye = glm::vec3(0, 0, 6);
    Light l;
    l.position = glm::vec4(0, 0, 1, 0);
    l.ambient = glm::vec4(0.1f, 0.1f, 0.1f, 1.0f);
    l.diffuse = glm::vec4(0.8f, 0.8f, 0.8f, 1.0f);
    l.specular = glm::vec4(0.6f, 0.6f, 0.6f, 1.0f);
    s.lights = {l};
    s.objects = {test::object(m)};
    s.objects[0].file_materials = true;
    RenderOptions options;
    options.outputs.object = true;
    auto cl = test::cl_renderer(options);
    REQUIRE_CL(cl);
    auto ref = open_reference_renderer(options.outputs);
    for (Renderer* r : {cl.get(), ref.get()}) {
        r->upload(s);
        Frame f = r->render();
        INFO(r->device_name());
        for (int side = 0; side < 2; ++side) {
            const Material& mat = m.parts[size_t(side)].material;
            glm::vec3 expected = glm::vec3(mat.emission) + glm::vec3(mat.ambient) * 0.2f +  // global ambient
                                 glm::vec3(mat.ambient) * 0.1f + glm::vec3(mat.diffuse) * 0.8f +
                                 glm::vec3(mat.specular) * 0.6f;  // (N.H)^shininess = 1
            const int x = side == 0 ? 24 : 40;
            for (int c = 0; c < 3; ++c)
                CHECK(f.colour.at(x, 16, c) == Approx(std::min(expected[c], 1.0f)).margin(1e-5));
            CHECK(f.colour.at(x, 16, 3) == Approx(mat.diffuse.a));
            CHECK(f.object[16 * 64 + size_t(x)] == 0u);  // the scene's object, whatever its part
        }
    }
    // A material given in the scene overrides the file's for the whole object.
    std::string scene =
        write("two.json", R"({"objects": [{"mesh": "two.obj"}, {"mesh": "two.obj", "material": {"diffuse": [0, 1, 0]}},
                                              {"mesh": "two.obj", "material": "file"}]})");
    Scene loaded = load_scene(scene);
    CHECK(loaded.objects[0].file_materials);
    CHECK_FALSE(loaded.objects[1].file_materials);
    CHECK(loaded.objects[2].file_materials);
    CHECK_THROWS_WITH(
        load_scene(write("two_bad.json", R"({"objects": [{"mesh": {"primitive": "cube"}, "material": "file"}]})")),
        Catch::Contains("objects[0].material: \"file\" is for mesh files"));
}

TEST_CASE("a file without materials gets OpenGL's default material", "[scene][materials]") {
    Mesh plain = load_mesh(box_ply("plain.ply", {1, 1, 1}));
    REQUIRE(plain.parts.size() == 1);
    CHECK(plain.parts[0].material.model == MaterialModel::BlinnPhong);
    CHECK(plain.parts[0].material.diffuse == Material{}.diffuse);
    CHECK(plain.parts[0].material.ambient == Material{}.ambient);
    CHECK(plain.parts[0].material.specular == Material{}.specular);
}

TEST_CASE("a classic material's highlight: the shininess strength applies, no exponent means no highlight",
          "[scene][materials]") {
    auto obj = [](const std::string& name, const std::string& mtl) {
        write(name + ".mtl", "newmtl m\n" + mtl);
        return write(name + ".obj", "mtllib " + name + ".mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m\nf 1 2 3\n");
    };
    // Ks without Ns: OpenGL's exponent 0 would light the whole lit side white.
    const Material wash = load_mesh(obj("no_ns", "Kd 0.5 0.5 0.5\nKs 1 1 1\n")).parts[0].material;
    CHECK(glm::vec3(wash.specular) == glm::vec3(0.0f));
    const Material shiny = load_mesh(obj("ns", "Kd 0.5 0.5 0.5\nKs 0.5 0.5 0.5\nNs 20\n")).parts[0].material;
    CHECK(glm::vec3(shiny.specular) == glm::vec3(0.5f));
    CHECK(shiny.shininess == 20.0f);
    // LightWave's surface without glossiness: assimp gives it no exponent.
    const Mesh earth = load_mesh(kModels + "/LWO/LWO2/MappingModes/earth_uv_cylindrical_y.lwo");
    CHECK(glm::vec3(earth.parts[0].material.specular) == glm::vec3(0.0f));
}

TEST_CASE("a file of lights without geometry says so", "[scene][bad-input]") {
    const std::string path = kModels + "/Collada/lights.dae";
    try {
        load_mesh(path);
        FAIL("loaded");
    } catch (const InputError& e) {
        CHECK(std::string(e.what()) ==
              path + ": has no geometry to render (5 light(s), 0 camera(s) and no complete mesh)");
    }
}

TEST_CASE("MD2's placeholder texture name is no warning", "[scene][textures]") {
    CHECK(load_mesh(kModels + "/MD2/faerie.md2").warnings.empty());
}

TEST_CASE("Z-up formats are turned upright by their convention: the SMD grail stands, the HMP terrain lies",
          "[scene][framing]") {
    auto extent = [](const Mesh& m) {
        glm::vec3 lo(1e30f), hi(-1e30f);
        for (const glm::vec3& p : m.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
        return hi - lo;
    };
    const glm::vec3 grail = extent(load_mesh(kModels + "/SMD/holy_grailref.smd"));
    INFO("grail " << grail.x << " x " << grail.y << " x " << grail.z);
    CHECK(grail.y > 1.2f * std::max(grail.x, grail.z));
    const glm::vec3 terrain = extent(load_mesh(kModels + "/HMP/terrain.hmp"));
    INFO("terrain " << terrain.x << " x " << terrain.y << " x " << terrain.z);
    CHECK(terrain.y < 0.5f * std::min(terrain.x, terrain.z));
}
