// test_pbr_files.cpp [scene][pbr]: glTF files' metallic-roughness materials as the
// importer reads them (factors, every texture, KHR_materials_emissive_strength) and as
// they render: the kernels against the reference, and sRGB output for model files.
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>

#include "helpers.hpp"
#include "model_files.hpp"
#include "scenes.hpp"
#include "textured_quads.hpp"

using namespace clshade;
using namespace test::model_files;

namespace {

// The quad's corners' glTF texture coordinates (v runs down the image): 0..1.
using QuadUvs = std::array<glm::vec2, 4>;
const QuadUvs kQuadUvs = {glm::vec2(0, 1), glm::vec2(1, 1), glm::vec2(1, 0), glm::vec2(0, 0)};

// A unit quad in z = 0 facing +z with texture coordinates `uv`, its material `material`
// (JSON), with the images `images` (JSON) and textures `textures` (JSON).
std::string quad_gltf(const std::string& name, const std::string& material, const std::string& images = "[]",
                      const std::string& textures = "[]", const QuadUvs& uv = kQuadUvs) {
    const float positions[12] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
    const float normals[12] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    const float uvs[8] = {uv[0].x, uv[0].y, uv[1].x, uv[1].y, uv[2].x, uv[2].y, uv[3].x, uv[3].y};
    const uint16_t indices[6] = {0, 1, 2, 0, 2, 3};
    std::string bin(140, '\0');
    std::memcpy(&bin[0], positions, 48);
    std::memcpy(&bin[48], normals, 48);
    std::memcpy(&bin[96], uvs, 32);
    std::memcpy(&bin[128], indices, 12);
    std::ofstream(dir() / (name + ".bin"), std::ios::binary) << bin;
    return write(name + ".gltf", R"({"asset": {"version": "2.0"},
        "buffers": [{"uri": ")" + name +
                                     R"(.bin", "byteLength": 140}],
        "bufferViews": [{"buffer": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 48},
                        {"buffer": 0, "byteOffset": 96, "byteLength": 32}, {"buffer": 0, "byteOffset": 128, "byteLength": 12}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "max": [1, 1, 0], "min": [-1, -1, 0]},
                      {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
                      {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"},
                      {"bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR"}],
        "images": )" + images + R"(, "textures": )" +
                                     textures + R"(,
        "samplers": [{}],
        "materials": [)" + material + R"(],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3, "material": 0}]}],
        "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0})");
}

// A w x h PNG, texel (i, j) = f(i, j) (j = 0 the top row, as files store it).
template <typename F>
void png(const std::string& name, int w, int h, F f) {
    Image img(w, h, 4);
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
            for (int c = 0; c < 4; ++c) img.at(i, j, c) = f(i, j)[c];
    write_image((dir() / name).string(), img);
}

// Four PNGs and a material that uses each: base colour, metallic-roughness, emissive
// (with a strength) and occlusion (with a strength).
std::string textured_pbr_gltf() {
    png("pbr_base.png", 4, 4, [](int i, int j) { return glm::vec4(0.2f + 0.2f * i, 0.8f - 0.2f * j, 0.5f, 1); });
    png("pbr_mr.png", 2, 2, [](int i, int j) { return glm::vec4(0, 0.3f + 0.4f * i, 1.0f - 0.5f * j, 1); });
    png("pbr_emissive.png", 2, 1, [](int i, int) { return glm::vec4(0.6f * i, 0.2f, 0.4f, 1); });
    png("pbr_occlusion.png", 2, 2, [](int i, int j) { return glm::vec4(0.5f + 0.25f * (i + j), 0, 0, 1); });
    return quad_gltf("pbr_textured", R"({"name": "all", "pbrMetallicRoughness": {
            "baseColorFactor": [1, 0.9, 0.8, 1], "baseColorTexture": {"index": 0},
            "metallicFactor": 0.7, "roughnessFactor": 0.6, "metallicRoughnessTexture": {"index": 1}},
          "emissiveFactor": [0.5, 0.25, 1], "emissiveTexture": {"index": 2},
          "occlusionTexture": {"index": 3, "strength": 0.5},
          "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 2}}})",
                     R"([{"uri": "pbr_base.png"}, {"uri": "pbr_mr.png"}, {"uri": "pbr_emissive.png"},
                         {"uri": "pbr_occlusion.png"}])",
                     R"([{"source": 0, "sampler": 0}, {"source": 1, "sampler": 0}, {"source": 2, "sampler": 0},
                         {"source": 3, "sampler": 0}])");
}

}  // namespace

TEST_CASE("glTF metallic-roughness is a PBR material with the file's factors and glTF's defaults",
          "[scene][materials][pbr]") {
    Mesh m = load_mesh(quad_gltf("pbr_factors", R"({"pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.4, 0.2, 0.9],
        "metallicFactor": 0.25, "roughnessFactor": 0.5}, "emissiveFactor": [0.1, 0.2, 0.3]})"));
    REQUIRE(m.parts.size() == 1);
    const Material& mat = m.parts[0].material;
    CHECK(mat.model == MaterialModel::Pbr);
    CHECK(mat.base_colour == glm::vec4(0.8f, 0.4f, 0.2f, 0.9f));
    CHECK(mat.metallic == 0.25f);
    CHECK(mat.roughness == 0.5f);
    CHECK(near(glm::vec3(mat.emission), {0.1f, 0.2f, 0.3f}));
    // Factors left out: metallic 1 and roughness 1 (a rough metal, not black).
    Mesh d = load_mesh(quad_gltf("pbr_defaults", R"({"pbrMetallicRoughness": {}})"));
    CHECK(d.parts[0].material.model == MaterialModel::Pbr);
    CHECK(d.parts[0].material.metallic == 1.0f);
    CHECK(d.parts[0].material.roughness == 1.0f);
    CHECK(d.parts[0].material.base_colour == glm::vec4(1.0f));
}

TEST_CASE("glTF's textures fill their slots: base colour, metallic-roughness, emissive, occlusion",
          "[scene][materials][pbr]") {
    Mesh m = load_mesh(textured_pbr_gltf());
    INFO((m.warnings.empty() ? "" : m.warnings[0]));
    CHECK(m.warnings.empty());
    REQUIRE(m.parts.size() == 1);
    const Material& mat = m.parts[0].material;
    REQUIRE(mat.texture);
    REQUIRE(mat.metallic_roughness_texture);
    REQUIRE(mat.emissive_texture);
    REQUIRE(mat.occlusion_texture);
    CHECK(mat.texture->source.find("pbr_base.png") != std::string::npos);
    CHECK(mat.metallic_roughness_texture->source.find("pbr_mr.png") != std::string::npos);
    CHECK(mat.emissive_texture->source.find("pbr_emissive.png") != std::string::npos);
    CHECK(mat.occlusion_texture->source.find("pbr_occlusion.png") != std::string::npos);
    CHECK(mat.occlusion_strength == 0.5f);
    CHECK(near(glm::vec3(mat.emission), {1.0f, 0.5f, 2.0f}));  // x the emissive strength
}

TEST_CASE("a textured glTF PBR model renders the same on the kernels as on the reference, in sRGB", "[cl][ref][pbr]") {
    Scene s = load_scene(textured_pbr_gltf());
    s.image.width = 96;
    s.image.height = 72;
    auto ref = open_reference_renderer(Outputs::all());
    ref->upload(s);
    const Frame expected = ref->render();
    RenderOptions options;
    options.outputs = Outputs::all();
    auto cl = test::cl_renderer(options);
    REQUIRE_CL(cl);
    cl->upload(s);
    const Frame got = cl->render();
    const test::Diff d = test::compare(got, expected, test::kTexturedColourTolerance);
    INFO(d.describe());
    CHECK(d.ok());
    // A model file whose materials are PBR writes sRGB: the 8-bit colour is the encoded float.
    CHECK(got.colour8.pixels == to_8bit(got.colour, true).pixels);
}

TEST_CASE("a model file's sides: glTF doubleSided lights both sides, single-sided culls back faces",
          "[scene][materials]") {
    const Scene both = model_scene(quad_gltf("double_sided", R"({"doubleSided": true, "pbrMetallicRoughness": {}})"));
    CHECK(both.light_model.two_side);
    CHECK(both.cull == Cull::None);
    const Scene front = model_scene(quad_gltf("single_sided", R"({"pbrMetallicRoughness": {}})"));
    CHECK(!front.light_model.two_side);
    CHECK(front.cull == Cull::Back);
    // assimp's two-sided flag (OFF files): both sides lit; the file says nothing of culling.
    const Scene wuson = model_scene(kModels + "/OFF/Wuson.off");
    CHECK(wuson.light_model.two_side);
    CHECK(wuson.cull == Cull::None);
    // A format without either: the defaults.
    const Scene duck = model_scene(kModels + "/Collada/duck.dae");
    CHECK(!duck.light_model.two_side);
    CHECK(duck.cull == Cull::None);
}

TEST_CASE("KHR_texture_transform: a transformed texture renders as its coordinates transformed in the file",
          "[cl][ref][pbr]") {
    png("tt_base.png", 8, 8, [](int i, int j) { return glm::vec4(0.1f * i, 0.12f * j, 0.9f - 0.1f * (i ^ j), 1); });
    const float ox = 0.2f, oy = -0.1f, sx = 1.5f, sy = 0.75f, r = 0.4f;
    const std::string transform = R"(, "extensions": {"KHR_texture_transform": {"offset": [0.2, -0.1],
        "rotation": 0.4, "scale": [1.5, 0.75]}})";
    auto material = [](const std::string& info) {
        return R"({"pbrMetallicRoughness": {"baseColorTexture": {"index": 0)" + info +
               R"(}, "metallicFactor": 0, "roughnessFactor": 0.8}})";
    };
    const std::string images = R"([{"uri": "tt_base.png"}])", textures = R"([{"source": 0, "sampler": 0}])";
    // The same map applied to the file's coordinates: uv' = T R S uv.
    QuadUvs mapped = kQuadUvs;
    for (glm::vec2& uv : mapped) {
        const glm::vec2 s(sx * uv.x, sy * uv.y);
        uv = glm::vec2(std::cos(r) * s.x + std::sin(r) * s.y + ox, -std::sin(r) * s.x + std::cos(r) * s.y + oy);
    }
    Mesh a = load_mesh(quad_gltf("tt_transformed", material(transform), images, textures));
    Mesh b = load_mesh(quad_gltf("tt_mapped", material(""), images, textures, mapped));
    CHECK(a.parts[0].material.transforms[0] == TextureTransform{{ox, oy}, {sx, sy}, r});
    CHECK(b.parts[0].material.transforms[0] == TextureTransform{});
    std::vector<Frame> frames;
    for (const Mesh& m : {a, b}) {
        Scene s;
        s.image.width = s.image.height = 48;
        s.camera.eye = {0.3f, 0.2f, 3};
        s.lights = {Light{}};
        s.objects.push_back(test::object(m));
        s.objects.back().file_materials = true;
        for (const auto& [device, f] : test::textures::render_both(s)) frames.push_back(f);
    }
    REQUIRE(frames.size() == 4);  // a on the reference and the kernels, then b
    for (int k = 0; k < 2; ++k) {
        INFO((k ? "kernels" : "reference"));
        const test::Diff d = test::compare(frames[size_t(k)], frames[size_t(2 + k)], test::kTexturedColourTolerance);
        INFO(d.describe());
        CHECK(d.ok());
    }
    const test::Diff d = test::compare(frames[1], frames[0], test::kTexturedColourTolerance);
    INFO("kernels against the reference: " << d.describe());
    CHECK(d.ok());
}

TEST_CASE("a texture that reads another texture coordinate set says so", "[scene][pbr]") {
    png("tc_base.png", 2, 2, [](int, int) { return glm::vec4(1); });
    Mesh m = load_mesh(quad_gltf("tex_coord_1", R"({"name": "second", "pbrMetallicRoughness": {
        "baseColorTexture": {"index": 0, "texCoord": 1}}})",
                                 R"([{"uri": "tc_base.png"}])", R"([{"source": 0}])"));
    REQUIRE(m.warnings.size() == 1);
    CHECK(m.warnings[0].find("material \"second\": its texture reads texture coordinate set 1") != std::string::npos);
}
