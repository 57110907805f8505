// test_hostile_input.cpp: files a user hands in may be hostile. Each case goes through
// the real CLI and must end in clshade's own message, exit code 2 and no output: mesh
// files that crash or hang the importer, models that refer to files outside their
// folder, devices and huge files as scenes, huge values in messages, tessellations past
// what memory and the index type allow, broken paths, jobs files with bad cameras or
// outputs that point out of OUTDIR, and renders that cover no pixel (a warning, an
// error with --strict).
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "helpers.hpp"

using namespace clshade;
namespace fs = std::filesystem;

namespace {

using Run = test::CliRun;

// One folder for all cases (CTest runs them in parallel: every name in it is distinct).
fs::path dir() {
    fs::path p = fs::path(CLSHADE_TEST_TMP) / "hostile";
    fs::create_directories(p);
    return p;
}

void symlink(const std::string& target, const fs::path& link) {
    fs::remove(link);
    fs::create_symlink(target, link);
}

std::string write(const std::string& name, const std::string& text) {
    fs::path p = dir() / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
}

// Render `scene` with the reference; the output must not appear unless the run succeeded.
Run render(const std::string& scene, const std::string& extra = "") {
    fs::path out = dir() / (fs::path(scene).filename().string() + ".out.png");
    fs::remove(out);
    Run r = test::run_cli("render \"" + scene + "\" -o \"" + out.string() + "\" --device reference " + extra);
    if (r.code != 0) CHECK_FALSE(fs::exists(out));
    return r;
}

std::string mesh_scene(const std::string& name, const std::string& mesh) {
    return write(name, R"({"lights": [{}], "objects": [{"mesh": )" + mesh + "}]}");
}

const char* kTriangleVertices = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";

// A glTF triangle whose buffer is `uri`.
std::string gltf(const std::string& uri) {
    return R"({"asset": {"version": "2.0"}, "buffers": [{"uri": ")" + uri + R"(", "byteLength": 36}],
        "bufferViews": [{"buffer": 0, "byteLength": 36}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                       "max": [1, 1, 0], "min": [0, 0, 0]}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0})";
}

}  // namespace

TEST_CASE("mesh files that crash or hang the importer are bad input", "[cli][hostile]") {
    // An ASCII PLY with a face of no indices: an assertion inside assimp (SIGABRT).
    write("zero_face.ply", std::string("ply\nformat ascii 1.0\n") + kTriangleVertices +
                               "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                               "0 0 0\n1 0 0\n0 1 0\n0\n");
    Run crash = render(mesh_scene("zero_face.json", "\"zero_face.ply\""));
    INFO(crash.output);
    CHECK(crash.code == 2);
    CHECK(crash.output.find("zero_face.json: objects[0].mesh: ") != std::string::npos);
    CHECK(crash.output.find("zero_face.ply: the mesh importer crashed on this file (signal 6") != std::string::npos);
    CHECK(crash.output.find("ai_assert") == std::string::npos);  // the importer's own print stays hidden

    // A PLY header without end_header: the importer loops forever.
    write("no_end.ply", std::string("ply\nformat ascii 1.0\n") + kTriangleVertices + "0 0 0\n1 0 0\n0 1 0\n");
    auto t0 = std::chrono::steady_clock::now();
    Run hang = render(mesh_scene("no_end.json", "\"no_end.ply\""));
    INFO(hang.output);
    CHECK(hang.code == 2);
    CHECK(hang.output.find("no_end.ply: cannot read mesh: a PLY file whose header has no end_header") !=
          std::string::npos);
    CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10));

    // Any import that overruns its time is stopped (here a real mesh with a tiny limit).
    std::string engine = "\"/usr/share/assimp/models/OBJ/spider.obj\"";
    Run slow = render(mesh_scene("slow.json", engine), "");
    REQUIRE(slow.code == 0);
    Run overrun = test::run_cli_in_shell("CLSHADE_IMPORT_TIMEOUT=0.001 \"" + std::string(CLSHADE_CLI) + "\" render \"" +
                                         (dir() / "slow.json").string() + "\" -o \"" + (dir() / "slow.png").string() +
                                         "\" --device reference");
    INFO(overrun.output);
    CHECK(overrun.code == 2);
    CHECK(overrun.output.find("spider.obj: the mesh importer did not finish within") != std::string::npos);
    CHECK_FALSE(fs::exists(dir() / "slow.png"));
}

TEST_CASE("a model may read only files inside its own folder", "[cli][hostile]") {
    // Inside: a buffer beside the model loads.
    const float tri[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    fs::create_directories(dir() / "model");
    std::ofstream(dir() / "model/tri.bin", std::ios::binary).write(reinterpret_cast<const char*>(tri), sizeof tri);
    write("model/ok.gltf", gltf("tri.bin"));
    CHECK(render(mesh_scene("model_ok.json", "\"model/ok.gltf\"")).code == 0);
    // Outside: '..' up to the password file, a symlink out of the folder, '..' to a file
    // beside the folder. (assimp's glTF reader takes an absolute URI as relative to the
    // model's folder, where no such file is.)
    symlink("/etc/passwd", dir() / "model/link.bin");
    const std::string root = fs::canonical(dir() / "model").string();
    auto refusal = [&](const std::string& resolved) {
        return "refers to " + resolved + ", which is outside the model's folder " + root;
    };
    const std::pair<std::string, std::string> refused[] = {
        {"../../../../../../../../../../etc/passwd", refusal("/etc/passwd")},
        {"link.bin", refusal("/etc/passwd")},
        {"../model_ok.json", refusal((dir() / "model_ok.json").string())},
        {"/etc/passwd", "could not open referenced file"},
    };
    int i = 0;
    for (const auto& [uri, expected] : refused) {
        std::string name = "evil" + std::to_string(i++);
        write("model/" + name + ".gltf", gltf(uri));
        Run r = render(mesh_scene(name + ".json", "\"model/" + name + ".gltf\""));
        INFO(uri << ":\n" << r.output);
        CHECK(r.code == 2);
        CHECK(r.output.find(name + ".json: objects[0].mesh: ") != std::string::npos);
        CHECK(r.output.find(expected) != std::string::npos);
    }
}

TEST_CASE("only regular files of bounded size are read as scenes and jobs", "[cli][hostile]") {
    Run zero = render("/dev/zero");  // not .json: a model file
    INFO(zero.output);
    CHECK(zero.code == 2);
    CHECK(zero.output.find("/dev/zero: mesh file is not a regular file") != std::string::npos);
    fs::remove(dir() / "zero_link.json");
    fs::create_symlink("/dev/zero", dir() / "zero_link.json");
    Run zero_json = render((dir() / "zero_link.json").string());
    CHECK(zero_json.code == 2);
    CHECK(zero_json.output.find("zero_link.json: scene file is not a regular file") != std::string::npos);
    fs::remove(dir() / "fifo.json");
    mkfifo((dir() / "fifo.json").c_str(), 0600);
    Run fifo = render((dir() / "fifo.json").string());
    CHECK(fifo.code == 2);
    CHECK(fifo.output.find("fifo.json: scene file is not a regular file") != std::string::npos);
    CHECK(render(dir().string()).output.find("hostile: mesh file is not a regular file") != std::string::npos);
    // A sparse file over the limit is refused by its size, without reading it.
    fs::path big = dir() / "big.json";
    std::ofstream(big.string()) << " ";
    fs::resize_file(big, (uintmax_t(64) << 20) + 1);
    Run huge = render(big.string());
    INFO(huge.output);
    CHECK(huge.code == 2);
    CHECK(huge.output.find("big.json: scene file has 67108865 bytes; at most 67108864 are read") != std::string::npos);
    Run jobs = test::run_cli("batch /dev/zero -o \"" + (dir() / "jobs_out").string() + "\" --device reference");
    CHECK(jobs.code == 2);
    CHECK(jobs.output.find("/dev/zero: jobs file is not a regular file") != std::string::npos);
}

TEST_CASE("huge values are cut in messages", "[cli][hostile]") {
    const std::string value(1 << 20, 'x');
    const std::string cases[] = {
        R"({"shading": ")" + value + "\"}",
        R"({"cull": ")" + value + "\"}",
        R"({"objects": [{"mesh": {"primitive": ")" + value + "\"}}]}",
        R"({"objects": [{"mesh": ")" + value + "\"}]}",
        R"({"image": {"width": ")" + value + "\"}}",
        R"({"image": ")" + value,  // unterminated: the JSON parser's message quotes the text
    };
    int i = 0;
    for (const std::string& text : cases) {
        Run r = render(write("long" + std::to_string(i++) + ".json", text));
        INFO(r.output.substr(0, 400));
        CHECK(r.code == 2);
        CHECK(r.output.size() < 1000);
    }
}

TEST_CASE("tessellations are bounded by their total, with the JSON path", "[cli][hostile]") {
    const std::pair<std::string, std::string> cases[] = {
        {R"({"primitive": "sphere", "segments": 65536, "rings": 65536})", "makes 8589803520 triangles"},
        {R"({"primitive": "torus", "segments": 65536, "rings": 65536})", "makes 8589934592 triangles"},
        {R"({"primitive": "plane", "divisions": [65536, 65536]})", "makes 8589934592 triangles"},
        {R"({"primitive": "sphere", "segments": 1000000000, "rings": 2})", "makes 2000000000 triangles"},
        {R"({"primitive": "plane", "divisions": [33554432, 2]})", "makes 134217728 triangles"},
    };
    int i = 0;
    for (const auto& [mesh, expected] : cases) {
        Run r = render(mesh_scene("tess" + std::to_string(i++) + ".json", mesh));
        INFO(mesh << ":\n" << r.output);
        CHECK(r.code == 2);
        CHECK(r.output.find("objects[0].mesh: ") != std::string::npos);
        CHECK(r.output.find(expected + "; a primitive may have at most 33554432 (2^25)") != std::string::npos);
    }
    // The same rule for code that calls the library directly.
    CHECK_THROWS_AS(clshade::make_sphere(1.0f, 65536, 65536), clshade::InputError);
    CHECK_THROWS_AS(clshade::make_plane(1.0f, 1.0f, 0, 4), clshade::InputError);
    CHECK(clshade::make_plane(1.0f, 1.0f, 4096, 4096).triangles.size() == 2u * 4096 * 4096);
}

TEST_CASE("mesh paths that are loops, too long or not files are bad input with the JSON path", "[cli][hostile]") {
    symlink("loop_b.obj", dir() / "loop_a.obj");
    symlink("loop_a.obj", dir() / "loop_b.obj");
    const std::pair<std::string, std::string> cases[] = {
        {"\"loop_a.obj\"", "loop_a.obj: cannot open mesh file: Too many levels of symbolic links"},
        {"\"" + std::string(5000, 'a') + ".obj\"", "a mesh path of "},
        {"\"" + std::string(300, 'a') + ".obj\"", "cannot open mesh file: File name too long"},
        {"\"missing.obj\"", "missing.obj: mesh file not found"},
        {"\".\"", "mesh file is not a regular file"},
        {"\"/dev/zero\"", "/dev/zero: mesh file is not a regular file"},
    };
    int i = 0;
    for (const auto& [mesh, expected] : cases) {
        Run r = render(mesh_scene("path" + std::to_string(i++) + ".json", mesh));
        INFO(r.output.substr(0, 600));
        CHECK(r.code == 2);
        CHECK(r.output.find("objects[0].mesh: ") != std::string::npos);
        CHECK(r.output.find(expected) != std::string::npos);
    }
}

TEST_CASE("jobs files are validated like scene files, with JSON paths", "[cli][hostile][batch]") {
    std::string scene = std::string(CLSHADE_SOURCE_DIR) + "/examples/shading_modes.json";
    const std::pair<std::string, std::string> cases[] = {
        {R"("frames": [{"fovy": 0}])", "jobs[0].frames[0].fovy: 0 is out of range; allowed: (0, 180) degrees"},
        {R"("frames": [{}, {"fovy": 200}])", "jobs[0].frames[1].fovy: 200 is out of range"},
        {R"("frames": [{"near": 0}])", "jobs[0].frames[0].near: 0 is out of range; allowed: > 0"},
        {R"("frames": [{"near": 5, "far": 2}])", "jobs[0].frames[0].far: 2 must be finite and greater than near (5)"},
        {R"("frames": [{"eye": [0, 0, 0], "target": [0, 0, 0]}])",
         "jobs[0].frames[0].target: equals jobs[0].frames[0].eye"},
        {R"("frames": [{"up": [0, 0, 0]}])", "jobs[0].frames[0].up: is zero or parallel to the view direction"},
        {R"("frames": [{"fovy": "wide"}])", "jobs[0].frames[0].fovy: expected a number, got a string"},
        {R"("frames": [{"zoom": 2}])", "jobs[0].frames[0].zoom: unknown key"},
        {R"("orbit": {"frames": 4, "degrees": "abc"})", "jobs[0].orbit.degrees: expected a number of degrees"},
    };
    int i = 0;
    for (const auto& [frames, expected] : cases) {
        std::string jobs = write("jobs" + std::to_string(i) + ".json",
                                 R"({"jobs": [{"scene": ")" + scene + R"(", "output": "f%d.png", )" + frames + "}]}");
        fs::path out = dir() / ("jobs_out" + std::to_string(i++));
        Run r = test::run_cli("batch \"" + jobs + "\" -o \"" + out.string() + "\" --device reference");
        INFO(frames << ":\n" << r.output);
        CHECK(r.code == 2);
        CHECK(r.output.find(expected) != std::string::npos);
        CHECK_FALSE(fs::exists(out));
    }
    // Two jobs that would write the same file.
    std::string twice = write("jobs_twice.json", R"({"jobs": [
        {"scene": ")" + scene + R"(", "output": "a/%d.png", "orbit": {"frames": 3}},
        {"scene": ")" + scene + R"(", "output": "a/./%d.png", "frames": [{}, {}, {}, {}]}]})");
    Run r = test::run_cli("batch \"" + twice + "\" -o \"" + (dir() / "twice").string() + "\" --device reference");
    INFO(r.output);
    CHECK(r.code == 2);
    CHECK(r.output.find("jobs[1].output: ") != std::string::npos);
    CHECK(r.output.find("0.png\" is also written by jobs[0] (frame 0)") != std::string::npos);
    CHECK_FALSE(fs::exists(dir() / "twice"));
    // A long output folder: the path is cut in the middle, and the file name stays.
    const fs::path deep = dir() / std::string(200, 'd');
    Run long_dir = test::run_cli("batch \"" + twice + "\" -o \"" + deep.string() + "\" --device reference");
    INFO(long_dir.output);
    CHECK(long_dir.code == 2);
    // The head's share of d's depends on where the test folder is; the tail is all d's.
    const std::string whole = (deep / "a/./0.png").string();
    CHECK(long_dir.output.find(whole) == std::string::npos);
    CHECK(long_dir.output.find(whole.substr(0, 48) + "...dddd") != std::string::npos);
    CHECK(long_dir.output.find("/a/./0.png\" (" + std::to_string(whole.size()) + " characters)") != std::string::npos);
    CHECK(long_dir.output.find("is also written by jobs[0] (frame 0)") != std::string::npos);
}

TEST_CASE("a render that covers no pixel warns, and fails with --strict", "[cli][hostile]") {
    // The camera looks away from the only object.
    std::string scene = write("away.json", R"({"image": {"width": 32, "height": 24},
        "camera": {"eye": [0, 0, 5], "target": [0, 0, 10]}, "lights": [{}],
        "objects": [{"mesh": {"primitive": "cube"}}]})");
    Run r = render(scene);
    INFO(r.output);
    CHECK(r.code == 0);
    CHECK(r.output.find("clshade: warning: " + scene + ": the render covers no pixel") != std::string::npos);
    Run strict = render(scene, "--strict");
    INFO(strict.output);
    CHECK(strict.code == 2);
    CHECK(strict.output.find("the render covers no pixel") != std::string::npos);
    // In a batch: a summary warning, or with --strict an error.
    std::string jobs =
        write("away_jobs.json", R"({"jobs": [{"scene": ")" + scene +
                                    R"(", "output": "%d.png", "frames": [{}, {"target": [0, 0, 0]}]}]})");
    Run b =
        test::run_cli("batch \"" + jobs + "\" -o \"" + (dir() / "away_out").string() + "\" --device reference --force");
    INFO(b.output);
    CHECK(b.code == 0);
    CHECK(b.output.find("warning: 1 frame(s) cover no pixel") != std::string::npos);
    Run bs = test::run_cli("batch \"" + jobs + "\" -o \"" + (dir() / "away_strict").string() +
                           "\" --device reference --strict");
    CHECK(bs.code == 2);
    CHECK_FALSE(fs::exists(dir() / "away_strict/0.png"));
}

TEST_CASE("a vertex near w = 0 after clipping is dropped, not snapped (found by fuzzing)", "[cl][hostile]") {
    // A torus whose matrix puts 2^32 in the w row: clipped vertices reach the projection
    // with w ~ 0, so their screen coordinates are not finite (converting them to the
    // fixed-point grid was undefined behaviour, caught by UBSan in the sanitizer build).
    Scene s = load_scene(write("huge_w.json", R"({"image": {"width": 32, "height": 12},
        "camera": {"eye": [1, 0, 2], "near": 0.5, "far": 20, "fovy": 50}, "lights": [{}],
        "objects": [{"mesh": {"primitive": "torus", "rings": 4, "segments": 9},
                     "transform": {"matrix": [1, 0, 0, -1.0, 0, 1, 0, 4294967296, 0, 0, 1, 8, 0, 0, -2, 1]}},
                    {"mesh": {"primitive": "sphere", "radius": 0.5, "rings": 3, "segments": 3}}]})"));
    auto cl = test::cl_renderer();
    REQUIRE_CL(cl);
    auto ref = open_reference_renderer();
    cl->upload(s);
    ref->upload(s);
    Frame a = cl->render(), b = ref->render();
    CHECK(a.triangle == b.triangle);
    CHECK(a.stats.pixels_covered == b.stats.pixels_covered);
    CHECK(a.stats.pixels_covered > 0);  // the sphere
}

TEST_CASE("a jobs file writes only inside OUTDIR", "[cli][hostile][batch]") {
    const std::string scene = std::string(CLSHADE_SOURCE_DIR) + "/examples/shading_modes.json";
    const fs::path outside = dir() / "outdir_outside";
    fs::remove_all(outside);
    fs::create_directories(outside);
    auto jobs = [&](const std::string& name, const std::string& output) {
        return write(name, R"({"jobs": [{"scene": ")" + scene + R"(", "output": ")" + output +
                               R"(", "orbit": {"frames": 2}}]})");
    };
    // Patterns that point out: refused when the file is read, with the JSON path.
    const std::pair<std::string, std::string> cases[] = {
        {"../outdir_outside/%d.png", "jobs[0].output: \"../outdir_outside/%d.png\" leaves OUTDIR (-o) through \"..\""},
        {"a/../../outdir_outside/%d.png", "leaves OUTDIR (-o) through \"..\""},
        {(outside / "%d.png").string(), "is an absolute path; outputs are written inside OUTDIR (-o)"},
    };
    int i = 0;
    for (const auto& [output, expected] : cases) {
        const fs::path out = dir() / ("outdir_case" + std::to_string(i));
        fs::remove_all(out);
        Run r = test::run_cli("batch \"" + jobs("outdir" + std::to_string(i++) + ".json", output) + "\" -o \"" +
                              out.string() + "\" --device reference");
        INFO(output << ":\n" << r.output);
        CHECK(r.code == 2);
        CHECK(r.output.find(expected) != std::string::npos);
        CHECK(fs::is_empty(outside));
        CHECK_FALSE(fs::exists(out));
    }
    // A symbolic link inside OUTDIR that points out: refused before anything is written.
    const fs::path out = dir() / "outdir_link";
    fs::remove_all(out);
    fs::create_directories(out);
    symlink(outside.string(), out / "away");
    Run r = test::run_cli("batch \"" + jobs("outdir_link.json", "away/sub/%d.png") + "\" -o \"" + out.string() +
                          "\" --device reference");
    INFO(r.output);
    CHECK(r.code == 2);
    CHECK(r.output.find("outside OUTDIR") != std::string::npos);
    CHECK(r.output.find("a symbolic link inside it points out") != std::string::npos);
    CHECK(fs::is_empty(outside));
    // Inside, through "." and a trailing separator: written.
    Run fine = test::run_cli("batch \"" + jobs("outdir_fine.json", "./views/%d.png") + "\" -o \"" + out.string() +
                             "/\" --device reference");
    INFO(fine.output);
    CHECK(fine.code == 0);
    CHECK(fs::exists(out / "views" / "1.png"));
}
