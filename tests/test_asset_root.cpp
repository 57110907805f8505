// test_asset_root.cpp [textures][scene]: the folder a model may read from: its own, or
// an asset root given by the caller (MeshOptions::asset_root, the scene file's
// "asset_root", --asset-root, Python's asset_root=) that holds it, symlinks resolved
// before the check, and still nothing outside it.
#include <filesystem>
#include <fstream>

#include "helpers.hpp"

using namespace clshade;
namespace fs = std::filesystem;

namespace {

// A library laid out as asset libraries are: models/quad.obj (and its MTL) naming
// `map`, textures/skin.ppm beside models/.
fs::path library(const std::string& name, const std::string& map) {
    const fs::path d = fs::path(CLSHADE_TEST_TMP) / "asset-root" / name;
    fs::remove_all(d);
    fs::create_directories(d / "models");
    fs::create_directories(d / "textures");
    std::ofstream(d / "textures" / "skin.ppm", std::ios::binary)
        << std::string("P6\n2 2\n255\n\xff\0\0\0\xff\0\0\0\xff\xff\xff\xff", 23);
    std::ofstream(d / "models" / "quad.mtl") << "newmtl skin\nKd 1 1 1\nmap_Kd " + map + "\n";
    std::ofstream(d / "models" / "quad.obj")
        << "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
           "vn 0 0 1\nusemtl skin\nf 1/1/1 2/2/1 3/3/1 4/4/1\n";
    return d;
}

MeshOptions rooted(const fs::path& root) {
    MeshOptions o;
    o.asset_root = root.string();
    return o;
}

}  // namespace

TEST_CASE("an asset root lets a model read a sibling folder, and nothing outside it", "[textures][scene]") {
    const fs::path d = library("sibling", "..\\textures\\skin.ppm");
    const std::string model = (d / "models" / "quad.obj").string();
    // The model's own folder: refused, with a warning that names it.
    const Mesh alone = load_mesh(model);
    CHECK(!alone.parts[0].material.texture);
    REQUIRE(alone.warnings.size() == 1);
    CHECK(alone.warnings[0].find("outside the model's folder " + fs::canonical(d / "models").string()) !=
          std::string::npos);
    // The library as the asset root: read.
    const Mesh rooted_mesh = load_mesh(model, rooted(d));
    REQUIRE(rooted_mesh.parts[0].material.texture);
    CHECK(rooted_mesh.parts[0].material.texture->source == fs::canonical(d / "textures" / "skin.ppm").string());
    CHECK(rooted_mesh.warnings.empty());
    // Beyond the asset root: still refused, naming the asset root.
    const Mesh below = load_mesh(model, rooted(d / "models"));
    CHECK(!below.parts[0].material.texture);
    REQUIRE(below.warnings.size() == 1);
    CHECK(below.warnings[0].find("outside the asset root " + fs::canonical(d / "models").string()) !=
          std::string::npos);
}

TEST_CASE("a symlink is resolved before the asset root's check", "[textures][scene]") {
    const fs::path d = library("symlink", "link.ppm");
    fs::create_symlink(d / "textures" / "skin.ppm", d / "models" / "link.ppm");
    const std::string model = (d / "models" / "quad.obj").string();
    CHECK(!load_mesh(model).parts[0].material.texture);  // it leads out of the model's folder
    CHECK(load_mesh(model, rooted(d)).parts[0].material.texture);
}

TEST_CASE("an asset root must be a folder that holds the model", "[textures][scene][bad-input]") {
    const fs::path d = library("holds", "skin.ppm");
    const std::string model = (d / "models" / "quad.obj").string();
    CHECK_THROWS_WITH(load_mesh(model, rooted(d / "textures")),
                      model + ": the model is outside its asset root " + fs::canonical(d / "textures").string());
    CHECK_THROWS_WITH(load_mesh(model, rooted(d / "none")),
                      Catch::Matchers::StartsWith("asset root \"" + (d / "none").string() + "\": not a folder"));
}

TEST_CASE("the scene file's asset_root and --asset-root", "[textures][scene][cli]") {
    const fs::path d = library("scene-key", "../textures/skin.ppm");
    std::ofstream(d / "scene.json") << R"({"asset_root": ".", "objects": [{"mesh": "models/quad.obj"}]})";
    std::ofstream(d / "bare.json") << R"({"objects": [{"mesh": "models/quad.obj"}]})";
    CHECK(load_scene((d / "scene.json").string()).warnings.empty());
    CHECK(load_scene((d / "bare.json").string()).warnings.size() == 1);
    CHECK(load_scene((d / "bare.json").string(), d.string()).warnings.empty());
    const std::string out = (d / "out.png").string();
    test::CliRun r = test::run_cli("render \"" + (d / "models" / "quad.obj").string() + "\" -o \"" + out +
                                   "\" --device reference --strict --asset-root \"" + d.string() + "\"");
    INFO(r.output);
    CHECK(r.code == 0);
    r = test::run_cli("render \"" + (d / "models" / "quad.obj").string() + "\" -o \"" + out +
                      "\" --device reference --strict");
    CHECK(r.code != 0);
    CHECK(r.output.find("outside the model's folder") != std::string::npos);
}
