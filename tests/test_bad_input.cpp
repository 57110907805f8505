// test_bad_input.cpp: broken scenes, meshes and arguments, each through the real CLI:
// a clear message naming the file, the JSON path or the value, exit code 2, and no
// output file (not even a temporary one) left behind.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "helpers.hpp"

namespace fs = std::filesystem;

namespace {

using Run = test::CliRun;

Run run(const std::string& args) { return test::run_cli(args); }

fs::path dir() {
    fs::path d = fs::path(CLSHADE_TEST_TMP) / "bad_input";
    fs::create_directories(d);
    return d;
}

std::string write(const std::string& name, const std::string& text) {
    fs::path p = dir() / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
}

// Nothing named like the output, finished or temporary (".clshade-tmp-<...>.<final
// name>"), exists in the folder. Only this output's temporaries count: another test
// case may be writing its own image into the folder meanwhile.
bool no_output(const std::string& stem) {
    for (const auto& e : fs::directory_iterator(dir())) {
        std::string name = e.path().filename().string();
        if (name.rfind(stem, 0) == 0) return false;
        if (name.rfind(".clshade-tmp-", 0) == 0 && name.find("." + stem) != std::string::npos) return false;
    }
    return true;
}

const char* kCube = R"("mesh": {"primitive": "cube"})";

struct BadCase {
    const char* what;
    std::string scene;     // JSON text ("" = use `file` as it is)
    std::string expected;  // a part of the message
};

std::string with_object(const std::string& object_fields) { return R"({"objects": [{)" + object_fields + "}]}"; }

std::string with_light(const std::string& light_fields) {
    return R"({"lights": [{}, {)" + light_fields + R"(}], "objects": [{)" + kCube + "}]}";
}

}  // namespace

TEST_CASE("broken scenes: message, exit code 2, no output", "[cli][bad-input]") {
    write("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3\n");
    write("points.obj", "v 0 0 0\nv 1 0 0\np 1 2\n");
    write("empty.obj", "");
    write("garbage.ply", "ply\nthis is not a mesh at all\n\x01\x02\x03");
    write("garbage.stl", "\x7f\x45\x4c\x46 definitely not an STL mesh");
    write("bad_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    const std::vector<BadCase> cases = {
        {"JSON syntax error", "{\n  \"image\": {\n    \"width\": 640,,\n  }\n}", "line 3, column"},
        {"top-level unknown key", R"({"imgae": {}})", "imgae: unknown key"},
        {"nested unknown key", with_object(std::string(kCube) + R"(, "materal": {})"),
         "objects[0].materal: unknown key"},
        {"unknown material key", with_object(std::string(kCube) + R"(, "material": {"shine": 3})"),
         "objects[0].material.shine: unknown key"},
        {"wrong type", R"({"image": {"width": "640"}})", "image.width: expected a number"},
        {"wrong array length", R"({"camera": {"eye": [0, 1]}})", "camera.eye: expected 3 numbers"},
        {"fractional size", R"({"image": {"width": 64.5}})", "image.width: expected a whole number"},
        {"width 0", R"({"image": {"width": 0}})", "image.width: 0 is out of range"},
        {"height too big", R"({"image": {"height": 16385}})", "image.height: 16385 is out of range"},
        {"samples", R"({"image": {"samples": 3}})", "image.samples: 3 is not a sample count; allowed: 1, 2, 4, 8, 16"},
        {"fovy 0", R"({"camera": {"fovy": 0}})", "camera.fovy"},
        {"fovy 180", R"({"camera": {"fovy": 180}})", "camera.fovy"},
        {"near 0", R"({"camera": {"near": 0}})", "camera.near"},
        {"far below near", R"({"camera": {"near": 5, "far": 1}})", "camera.far"},
        {"eye on target", R"({"camera": {"eye": [0, 0, 0], "target": [0, 0, 0]}})", "camera.target"},
        {"shading", R"({"shading": "toon"})", "shading: \"toon\" is not a shading mode"},
        {"shading not a string", R"({"shading": 3})", "json: shading: expected a string, got a number"},
        {"light space not a string", with_light(R"("space": true)"), "json: lights[1].space: expected a string"},
        {"cull", R"({"cull": "sideways"})", "cull: \"sideways\" is not a cull mode"},
        {"spot cutoff 95", with_light(R"("spot_cutoff": 95)"), "lights[1].spot_cutoff: 95 is out of range"},
        {"spot cutoff -1", with_light(R"("spot_cutoff": -1)"), "lights[1].spot_cutoff"},
        {"spot exponent", with_light(R"("spot_exponent": 129)"), "lights[1].spot_exponent: 129 is out of range"},
        {"negative attenuation", with_light(R"("attenuation": [1, -0.5, 0])"), "lights[1].attenuation"},
        {"zero attenuation", with_light(R"("attenuation": [0, 0, 0])"), "lights[1].attenuation: all three are 0"},
        {"infinite colour", with_light(R"("diffuse": [1e999, 0, 0])"), "number overflow parsing '1e999'"},
        {"shininess", with_object(std::string(kCube) + R"(, "material": {"shininess": 200})"),
         "objects[0].material.shininess: 200"},
        {"negative shininess", with_object(std::string(kCube) + R"(, "material": {"shininess": -1})"),
         "objects[0].material.shininess"},
        {"object without mesh", with_object(R"("material": {})"), "objects[0]: an object needs \"mesh\""},
        {"unknown primitive", with_object(R"("mesh": {"primitive": "cone"})"),
         "objects[0].mesh.primitive: unknown primitive"},
        {"sphere segments", with_object(R"("mesh": {"primitive": "sphere", "segments": 2})"),
         "objects[0].mesh.segments: 2 is out of range"},
        {"matrix and translate",
         with_object(std::string(kCube) +
                     R"(, "transform": {"matrix": [1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1], "translate": [1,0,0]})"),
         "objects[0].transform"},
        {"matrix length", with_object(std::string(kCube) + R"(, "transform": {"matrix": [1, 0, 0]})"),
         "objects[0].transform.matrix: expected 16 numbers"},
        {"missing mesh file", with_object(R"("mesh": "nowhere.obj")"), "nowhere.obj: mesh file not found"},
        {"not a mesh", with_object(R"("mesh": "garbage.ply")"), "garbage.ply: cannot read mesh"},
        {"not an STL", with_object(R"("mesh": "garbage.stl")"), "garbage.stl"},
        {"index out of range", with_object(R"("mesh": "bad_index.obj")"), "bad_index.obj"},
        {"lines only", with_object(R"("mesh": "lines.obj")"), "lines.obj"},
        {"points only", with_object(R"("mesh": "points.obj")"), "points.obj"},
        {"empty mesh", with_object(R"("mesh": "empty.obj")"), "empty.obj"},
    };
    for (size_t i = 0; i < cases.size(); ++i) {
        const BadCase& c = cases[i];
        std::string scene = write("case" + std::to_string(i) + ".json", c.scene);
        std::string out = "out" + std::to_string(i);
        Run r = run("render \"" + scene + "\" -o \"" + (dir() / (out + ".png")).string() + "\" --device reference");
        INFO(c.what << ":\n" << r.output);
        CHECK(r.code == 2);
        CHECK(r.output.find(c.expected) != std::string::npos);
        // Names the file, once (a message re-prefixed on its way up would name it twice).
        const std::string file = "case" + std::to_string(i) + ".json";
        const size_t first = r.output.find(file);
        CHECK(first != std::string::npos);
        CHECK(r.output.find(file, first + 1) == std::string::npos);
        CHECK(no_output(out));
    }
}

TEST_CASE("bad arguments: exit code 2, no output", "[cli][bad-input]") {
    std::string scene = write("ok.json", with_object(kCube));
    struct {
        std::string args, expected;
    } cases[] = {
        {"render missing.json -o " + (dir() / "o1.png").string() + " --device reference", "missing.json: cannot open"},
        {"render " + scene + " -o " + (dir() / "o2.xyz").string() + " --device reference", "unknown image extension"},
        {"render " + scene + " -o " + (dir() / "o3.png").string() + " --depth " + (dir() / "o3.png").string(),
         "--depth"},
        {"render " + scene + " -o " + (dir() / "o4.png").string() + " --device bogus", "bogus"},
        {"render " + scene + " -o " + (dir() / "o5.png").string() + " --device 7:3", "7:3"},
        {"render " + scene + " -o " + (dir() / "o6.png").string() + " --shading toon", "toon"},
        {"render " + scene + " -o " + (dir() / "o7.png").string() + " --width 0", "--width"},
        {"render " + scene, "--output"},
        {"frobnicate", "frobnicate"},
    };
    int i = 1;
    for (const auto& c : cases) {
        Run r = run(c.args);
        INFO(c.args << ":\n" << r.output);
        // A device index that does not exist is a device failure (3); the rest are usage.
        CHECK(r.code == (c.expected == "7:3" ? 3 : 2));
        CHECK(r.output.find(c.expected) != std::string::npos);
        CHECK(no_output("o" + std::to_string(i++)));
    }
}

TEST_CASE("bad triangles inside a good mesh: one warning, the rest renders", "[cli][bad-input]") {
    write("some_bad.obj",
          "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 2 0 0\nv 3 0 0\n"
          "f 1 2 3\nf 2 4 3\nf 1 2 5\nf 1 5 6\n");  // the last two are collinear
    std::string scene = write("some_bad.json", R"({"image": {"width": 64, "height": 48},
        "camera": {"eye": [0.5, 0.5, 3], "target": [0.5, 0.5, 0]}, "lights": [{}],
        "objects": [{"mesh": "some_bad.obj"}]})");
    fs::path out = dir() / "some_bad.png";
    fs::remove(out);
    Run r = run("render \"" + scene + "\" -o \"" + out.string() + "\" --device reference --stats");
    INFO(r.output);
    CHECK(r.code == 0);
    CHECK(fs::exists(out));
    size_t first = r.output.find("warning");
    CHECK(first != std::string::npos);
    CHECK(r.output.find("warning", first + 1) == std::string::npos);
    CHECK(r.output.find("0 triangle(s) with NaN/Inf vertices and 2 of zero area") != std::string::npos);
    CHECK(r.output.find("culled (degenerate or no pixel centre): 2") != std::string::npos);
}

TEST_CASE("rendering before upload is an error on every renderer, not a black frame", "[cl][ref][bad-input]") {
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    auto ref = clshade::open_reference_renderer();
    for (clshade::Renderer* r : {cl.get(), ref.get()}) {
        INFO(r->device_name());
        CHECK_THROWS_WITH(r->render(), Catch::Contains("no scene uploaded"));
        CHECK_THROWS_AS(r->render_batch({clshade::View{}}), clshade::InputError);
    }
}
