// test_texture_files.cpp: textures from model files: UV set 0 and the image's rows in
// OpenGL's order (t = 0 the bottom row); a missing, unreadable, empty or out-of-folder texture
// and a texture on a mesh without texture coordinates are warnings, naming the file and
// the material, and the part renders untextured; glTF's alpha modes; the textured
// models of assimp-testmodels (files next to the model and embedded); float texels
// that are NaN, infinite or huge are clamped.
#include <algorithm>
#include <cmath>
#include <limits>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "helpers.hpp"

using namespace clshade;
using namespace std::string_literals;
namespace fs = std::filesystem;

namespace {

const std::string kModels = "/usr/share/assimp/models";

fs::path dir(const std::string& name) {
    fs::path p = fs::path(CLSHADE_TEST_TMP) / "texture-files" / name;
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// A 2 x 2 binary PPM, top row first: red, green / blue, white.
void write_ppm(const fs::path& p) { write(p, std::string("P6\n2 2\n255\n") + "\xff\0\0\0\xff\0\0\0\xff\xff\xff\xff"s); }

// An OBJ quad (texture coordinates unless `uvs` is false) with material "skin", whose
// MTL names `map` as its diffuse texture.
std::string obj_quad(const fs::path& d, const std::string& map, bool uvs = true) {
    write(d / "quad.mtl", "newmtl skin\nKd 1 1 1\nmap_Kd " + map + "\n");
    std::string faces = uvs ? "f 1/1/1 2/2/1 3/3/1 4/4/1\n" : "f 1//1 2//1 3//1 4//1\n";
    write(d / "quad.obj",
          "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
          "vn 0 0 1\nusemtl skin\n" +
              faces);
    return (d / "quad.obj").string();
}

bool has_warning(const std::vector<std::string>& warnings, std::initializer_list<std::string> parts) {
    for (const std::string& w : warnings) {
        bool all = true;
        for (const std::string& p : parts) all = all && w.find(p) != std::string::npos;
        if (all) return true;
    }
    return false;
}

}  // namespace

TEST_CASE("an OBJ's texture: UV set 0, the image's bottom row is t = 0", "[textures][scene]") {
    fs::path d = dir("obj");
    write_ppm(d / "tex.ppm");
    Mesh m = load_mesh(obj_quad(d, "tex.ppm"));
    REQUIRE(m.uvs.size() == m.positions.size());
    REQUIRE(m.parts.size() == 1);
    REQUIRE(m.parts[0].material.texture);
    CHECK(m.warnings.empty());
    const Texture& t = *m.parts[0].material.texture;
    CHECK(t.width == 2);
    CHECK(t.height == 2);
    CHECK(t.wrap_s == Wrap::Repeat);
    CHECK(t.source == (d / "tex.ppm").string());
    REQUIRE(t.rgba8.size() == 4);  // an 8-bit file: 8-bit texels
    CHECK(t.texels.empty());
    CHECK(t.texel(0) == glm::vec4(0, 0, 1, 1));  // the file's bottom row first
    CHECK(t.texel(1) == glm::vec4(1, 1, 1, 1));
    CHECK(t.texel(2) == glm::vec4(1, 0, 0, 1));
    CHECK(t.texel(3) == glm::vec4(0, 1, 0, 1));
    // Each position keeps its coordinates (the OBJ's vt, v = 0 at the bottom).
    for (size_t i = 0; i < m.positions.size(); ++i) CHECK(m.uvs[i] == glm::vec2(m.positions[i].x, m.positions[i].y));
}

TEST_CASE("a missing or unreadable texture is a warning naming file and material", "[textures][scene]") {
    fs::path d = dir("missing");
    Scene s = model_scene(obj_quad(d, "missing.png"));
    CHECK(!s.objects[0].mesh->parts[0].material.texture);
    CHECK(has_warning(s.warnings, {(d / "missing.png").string(), "\"skin\"", "untextured"}));
    // It renders, untextured.
    auto r = open_reference_renderer();
    r->upload(s);
    CHECK(r->render().stats.pixels_covered > 0);
    // Not an image.
    write(d / "text.png", "this is not an image");
    Mesh m = load_mesh(obj_quad(d, "text.png"));
    CHECK(!m.parts[0].material.texture);
    CHECK(has_warning(m.warnings, {(d / "text.png").string(), "\"skin\"", "cannot read"}));
    // Too large: 16385 texels across.
    write(d / "wide.ppm", "P6\n16385 1\n255\n" + std::string(16385 * 3, '\x80'));
    Mesh wide = load_mesh(obj_quad(d, "wide.ppm"));
    CHECK(!wide.parts[0].material.texture);
    CHECK(has_warning(wide.warnings, {(d / "wide.ppm").string(), "\"skin\"", "16385 x 1", "at most 16384"}));
}

TEST_CASE("a JPEG cut short is a warning, as a cut PNG is, not a texture half grey", "[textures][scene]") {
    fs::path d = dir("cut-jpeg");
    Image img(64, 64, 3);
    for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = float((i * 37) % 256) / 255.0f;
    write_image((d / "whole.jpg").string(), img);
    std::ifstream in(d / "whole.jpg", std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), {});
    write(d / "half.jpg", bytes.substr(0, bytes.size() / 2));
    Mesh whole = load_mesh(obj_quad(d, "whole.jpg"));
    CHECK(whole.parts[0].material.texture);
    CHECK(whole.warnings.empty());
    Mesh half = load_mesh(obj_quad(d, "half.jpg"));
    CHECK(!half.parts[0].material.texture);
    CHECK(has_warning(half.warnings, {(d / "half.jpg").string(), "\"skin\"", "cut short", "untextured"}));
}

TEST_CASE("a texture over the size limits is read downscaled, with a warning", "[textures][scene]") {
    // 16386 x 4: halved to 8193 x 2, each texel the mean of a 2 x 2 block. Red alternates
    // 0, 1 across (mean 1/2); green is 1 in the top two rows of the file, 0 below.
    fs::path d = dir("downscale");
    std::string ppm = "P6\n16386 4\n255\n";
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 16386; ++x) ppm += {char(x % 2 ? 255 : 0), char(y < 2 ? 255 : 0), char(0)};
    write(d / "big.ppm", ppm);
    Mesh m = load_mesh(obj_quad(d, "big.ppm"));
    REQUIRE(m.parts[0].material.texture);
    const Texture& t = *m.parts[0].material.texture;
    CHECK(t.width == 8193);
    CHECK(t.height == 2);
    // Red: the rounded mean of 0, 255, 0, 255, (510 + 2) / 4 = 128.
    CHECK(t.rgba8[0] == glm::u8vec4(128, 0, 0, 255));       // row 0: the file's bottom rows
    CHECK(t.rgba8[8193] == glm::u8vec4(128, 255, 0, 255));  // row 1: its top rows
    CHECK(has_warning(m.warnings, {(d / "big.ppm").string(), "\"skin\"", "16386 x 4", "downscaled to 8193 x 2"}));
}

TEST_CASE("a float texture's NaN, infinite and huge texels are clamped, with a warning", "[cl][ref][textures]") {
    // A 2 x 2 EXR, top row first: (NaN, .5, .5, 1), (inf, 0, 0, 1) / (1e30, -1e30, .2, 1), (.25, .5, .75, 1).
    fs::path d = dir("nan-texels");
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    Image exr(2, 2, 4);
    exr.pixels = {nan, 0.5f, 0.5f, 1, inf, 0, 0, 1, 1e30f, -1e30f, 0.2f, 1, 0.25f, 0.5f, 0.75f, 1};
    write_image((d / "bad.exr").string(), exr);
    Scene s = model_scene(obj_quad(d, "bad.exr"));
    const Texture& t = *s.objects[0].mesh->parts[0].material.texture;
    REQUIRE(t.texels.size() == 4);
    CHECK(t.texels[0] == glm::vec4(kMaxTexelValue, -kMaxTexelValue, 0.2f, 1.0f));  // the file's bottom row
    CHECK(t.texels[1] == glm::vec4(0.25f, 0.5f, 0.75f, 1.0f));
    CHECK(t.texels[2] == glm::vec4(0.0f, 0.5f, 0.5f, 1.0f));
    CHECK(t.texels[3] == glm::vec4(kMaxTexelValue, 0.0f, 0.0f, 1.0f));
    CHECK(has_warning(s.warnings, {(d / "bad.exr").string(), "\"skin\"", "4 texel channels were NaN"}));
    // Both renderers draw it, without a NaN, to the same 8-bit colours.
    RenderOptions opt;
    opt.outputs = Outputs::none();
    opt.outputs.colour = opt.outputs.colour8 = opt.outputs.depth = opt.outputs.triangle = true;
    auto cl = test::cl_renderer(opt);
    REQUIRE_CL(cl);
    auto ref = open_reference_renderer(opt.outputs);
    for (Shading mode : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
        s.shading = mode;
        cl->upload(s);
        ref->upload(s);
        Frame a = cl->render(), b = ref->render();
        test::Diff diff = test::compare(a, b, test::kTexturedColourTolerance);
        INFO(to_string(mode) << ": " << diff.describe());
        CHECK(diff.colour_nan == 0);
        CHECK(diff.owner_mismatch == 0);
        int worst = 0;
        for (size_t i = 0; i < a.colour8.pixels.size(); ++i)
            worst = std::max(worst, std::abs(int(a.colour8.pixels[i]) - int(b.colour8.pixels[i])));
        CHECK(worst <= 1);
    }
    // A scene built in code is held to the same limit.
    auto texture = std::make_shared<Texture>(t);
    texture->texels[1].g = nan;
    auto mesh = std::make_shared<Mesh>(*s.objects[0].mesh);
    mesh->parts[0].material.texture = texture;
    s.objects[0].mesh = mesh;
    CHECK_THROWS_WITH(cl->upload(s), Catch::Contains("texel 1 channel 1 is nan"));
}

TEST_CASE("a texture with no image (an empty data: URI) is a warning", "[textures][scene]") {
    // A glTF quad with texture coordinates whose base colour texture is "data:image/png;base64,".
    fs::path d = dir("empty-data-uri");
    write(d / "quad.gltf",
          R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]}],
        "materials": [{"name": "skin", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
        "textures": [{"source": 0}], "images": [{"uri": "data:image/png;base64,"}],
        "buffers": [{"byteLength": 92, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAACAPwAAgD8AAAAAAAAAAAAAgD8AAAAAAAAAAAAAAAAAAIA/AAAAAAAAgD8AAIA/AAAAAAAAgD8AAAEAAgAAAAIAAwA="}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 32},
                        {"buffer": 0, "byteOffset": 80, "byteLength": 12}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                      {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
                      {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}]})");
    Mesh m = load_mesh((d / "quad.gltf").string());
    REQUIRE(m.parts.size() == 1);
    CHECK(!m.parts[0].material.texture);
    CHECK(has_warning(m.warnings, {"quad.gltf", "\"skin\"", "has no image", "untextured"}));
    // And --strict makes it an error, as every texture warning.
    test::CliRun r = test::run_cli("render \"" + (d / "quad.gltf").string() + "\" -o \"" + (d / "out.png").string() +
                                   "\" --device reference --strict");
    INFO(r.output);
    CHECK(r.code == 2);
    CHECK_FALSE(fs::exists(d / "out.png"));
}

TEST_CASE("a texture named in another case than its file is found, if only one matches", "[textures][scene]") {
    // Old formats spell TEST.PNG for test.png (3DS/cube_with_diffuse_texture.3DS).
    fs::path d = dir("case");
    write_ppm(d / "skin.ppm");
    Mesh m = load_mesh(obj_quad(d, "SKIN.PPM"));
    REQUIRE(m.parts[0].material.texture);
    CHECK(m.parts[0].material.texture->source == (d / "skin.ppm").string());
    CHECK(m.warnings.empty());
    // Two files that differ only in case: neither is guessed.
    fs::path two = dir("case-two");
    write_ppm(two / "skin.ppm");
    write_ppm(two / "Skin.ppm");
    Mesh ambiguous = load_mesh(obj_quad(two, "SKIN.PPM"));
    CHECK(!ambiguous.parts[0].material.texture);
    CHECK(has_warning(ambiguous.warnings, {"SKIN.PPM", "no such file"}));
}

TEST_CASE("a texture outside the model's folder is not read", "[textures][scene]") {
    fs::path d = dir("confined");
    fs::create_directories(d / "model");
    write_ppm(d / "outside.ppm");
    for (const std::string& ref : {"../outside.ppm"s, (d / "outside.ppm").string(), "link.ppm"s}) {
        if (ref == "link.ppm") fs::create_symlink(d / "outside.ppm", d / "model" / "link.ppm");
        Mesh m = load_mesh(obj_quad(d / "model", ref));
        INFO(ref);
        CHECK(!m.parts[0].material.texture);
        CHECK(has_warning(m.warnings, {"\"skin\"", "outside the model's folder", (d / "model").string()}));
    }
    // Inside, through a subfolder and back: read.
    fs::create_directories(d / "model" / "sub");
    write_ppm(d / "model" / "in.ppm");
    CHECK(load_mesh(obj_quad(d / "model", "sub/../in.ppm")).parts[0].material.texture);
}

TEST_CASE("a Windows absolute texture path is looked for by its file name beside the model, with a warning",
          "[textures][scene]") {
    fs::path d = dir("windows-path");
    write_ppm(d / "skin.ppm");
    Mesh m = load_mesh(obj_quad(d, "D:\\projects\\art\\skin.ppm"));
    REQUIRE(m.parts[0].material.texture);
    CHECK(m.parts[0].material.texture->source == (d / "skin.ppm").string());
    REQUIRE(m.warnings.size() == 1);
    CHECK(has_warning(m.warnings, {"\"skin\"", "Windows absolute path", "\"skin.ppm\" in the model's folder"}));
}

TEST_CASE("a texture on a mesh without texture coordinates is a warning", "[textures][scene]") {
    fs::path d = dir("no-uvs");
    write_ppm(d / "tex.ppm");
    Mesh m = load_mesh(obj_quad(d, "tex.ppm", false));
    CHECK(m.uvs.empty());
    CHECK(!m.parts[0].material.texture);
    CHECK(has_warning(m.warnings, {"quad.obj", "\"skin\"", "no texture coordinates"}));
}

TEST_CASE("glTF alpha modes: MASK with its cutoff (default 0.5), BLEND opaque with a warning", "[textures][scene]") {
    fs::path d = dir("alpha");
    float data[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    std::ofstream(d / "t.bin", std::ios::binary).write(reinterpret_cast<const char*>(data), 36);
    auto gltf = [&](const std::string& name, const std::string& material) {
        write(d / name, R"({"asset": {"version": "2.0"}, "buffers": [{"uri": "t.bin", "byteLength": 36}],
            "bufferViews": [{"buffer": 0, "byteLength": 36}],
            "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "max": [1, 1, 0], "min": [0, 0, 0]}],
            "materials": [)" +
                            material + R"(],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "material": 0}]}],
            "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0})");
        return (d / name).string();
    };
    CHECK(
        load_mesh(gltf("mask.gltf", R"({"alphaMode": "MASK", "alphaCutoff": 0.25})")).parts[0].material.alpha_cutoff ==
        0.25f);
    CHECK(load_mesh(gltf("default.gltf", R"({"alphaMode": "MASK"})")).parts[0].material.alpha_cutoff == 0.5f);
    CHECK(load_mesh(gltf("opaque.gltf", R"({"alphaMode": "OPAQUE"})")).parts[0].material.alpha_cutoff < 0.0f);
    Mesh blend = load_mesh(gltf("blend.gltf", R"({"name": "glass", "alphaMode": "BLEND"})"));
    CHECK(blend.parts[0].material.alpha_cutoff < 0.0f);
    CHECK(blend.warnings.size() == 1);
    CHECK(has_warning(blend.warnings, {"blend.gltf", "BLEND", "\"glass\"", "opaque"}));
}

TEST_CASE("the textured test models load with their textures", "[textures][scene]") {
    struct Model {
        std::string file;
        int parts_textured, width, height;
    };
    const Model models[] = {
        {"glTF2/BoxTextured-glTF/BoxTextured.gltf", 1, 211, 211},           // a PNG next to it
        {"glTF2/BoxTextured-glTF-Binary/BoxTextured.glb", 1, 211, 211},     // embedded
        {"glTF2/BoxTextured-glTF-Embedded/BoxTextured.gltf", 1, 211, 211},  // a data URI
        {"Collada/duck.dae", 1, 512, 512},                                  // duckCM.tga
        {"glTF/CesiumMilkTruck/CesiumMilkTruck.gltf", 3, 2048, 2048},       // glTF 1.0
    };
    for (const Model& model : models) {
        INFO(model.file);
        Scene s = model_scene(kModels + "/" + model.file);
        CHECK(s.warnings.empty());
        const Mesh& m = *s.objects[0].mesh;
        CHECK(m.uvs.size() == m.positions.size());
        int textured = 0;
        for (const MeshPart& p : m.parts) {
            if (!p.material.texture) continue;
            ++textured;
            CHECK(p.material.texture->width == model.width);
            CHECK(p.material.texture->height == model.height);
            CHECK(p.material.texture->count() == size_t(model.width) * model.height);
        }
        CHECK(textured == model.parts_textured);
    }
    // The glTF sampler's wrap modes: MIRRORED_REPEAT across, CLAMP_TO_EDGE up.
    Mesh box = load_mesh(kModels + "/glTF2/BoxTextured-glTF/BoxTextured.gltf");
    CHECK(box.parts[0].material.texture->wrap_s == Wrap::MirroredRepeat);
    CHECK(box.parts[0].material.texture->wrap_t == Wrap::ClampToEdge);
}

TEST_CASE("textured models: the kernels match the reference in every shading mode", "[cl][ref][textures]") {
    RenderOptions opt;
    opt.outputs = Outputs::none();
    opt.outputs.colour = opt.outputs.depth = opt.outputs.triangle = true;
    auto cl = test::cl_renderer(opt);
    REQUIRE_CL(cl);
    auto ref = open_reference_renderer(opt.outputs);
    for (const char* file : {"glTF/CesiumMilkTruck/CesiumMilkTruck.gltf", "Collada/duck.dae",
                             "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb"}) {
        Scene s = model_scene(kModels + "/" + file);
        for (Shading mode : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
            INFO(file << ", " << to_string(mode));
            s.shading = mode;
            cl->upload(s);
            ref->upload(s);
            Frame a = cl->render(), b = ref->render();
            test::Diff d = test::compare(a, b, test::kTexturedColourTolerance);
            INFO(d.describe());
            CHECK(d.ok());
            CHECK(d.pixels - size_t(std::count(a.triangle.begin(), a.triangle.end(), 0xFFFFFFFFu)) > d.pixels / 10);
        }
    }
    // The sampler on other lane widths (one lane: the GPU build): the same pixels, to the
    // last bit of a colour (another build of the kernels, test_raster_determinism.cpp).
    Scene duck = model_scene(kModels + "/Collada/duck.dae");
    cl->upload(duck);
    const Frame wide = cl->render();
    for (int lanes : {1, 4}) {
        RenderOptions narrow = opt;
        narrow.lanes = lanes;
        if (lanes == 1) narrow.target = KernelTarget::gpu;
        auto r = test::cl_renderer(narrow);
        r->upload(duck);
        test::Diff d = test::compare(wide, r->render(), 2e-7f);
        INFO(lanes << " lanes: " << d.describe());
        CHECK(d.ok());
    }
}

TEST_CASE("vertices split at creases keep their texture coordinates", "[textures][scene]") {
    // Two triangles folded 90 degrees along the shared edge (0,0,0)-(1,0,0); uv = (x, y + z).
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    m.uvs = {{0, 0}, {1, 0}, {0, 1}, {0, 1.5f}};
    m.positions[3] = {1, 0, 1};
    m.uvs[3] = {1, 1};
    m.triangles = {{0, 1, 2}, {1, 0, 3}};
    compute_crease_normals(m, 30.0f);
    REQUIRE(m.positions.size() == 6);  // the edge's two vertices split
    REQUIRE(m.uvs.size() == 6);
    for (size_t i = 0; i < m.positions.size(); ++i) {
        const glm::vec3& p = m.positions[i];
        CHECK(m.uvs[i] == glm::vec2(p.x, p.y + p.z));
    }
    // And through the import: an OBJ with flat normals.
    fs::path d = dir("crease");
    write_ppm(d / "tex.ppm");
    MeshOptions flat;
    flat.normals = Normals::Flat;
    Mesh q = load_mesh(obj_quad(d, "tex.ppm"), flat);
    REQUIRE(q.uvs.size() == q.positions.size());
    for (size_t i = 0; i < q.positions.size(); ++i) CHECK(q.uvs[i] == glm::vec2(q.positions[i].x, q.positions[i].y));
}
