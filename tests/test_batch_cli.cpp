// test_batch_cli.cpp: `clshade batch` and `clshade render --orbit` through the real CLI:
// every frame written, resumed runs skip what exists, an interrupted run (killed after
// it has written frames) leaves no truncated file and resumes, shards cover every frame exactly once, a batch frame
// equals a single render of the same camera, and bad jobs files are bad input.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "helpers.hpp"

namespace fs = std::filesystem;

namespace {

using Run = test::CliRun;

Run run(const std::string& args) { return test::run_cli(args); }

fs::path fresh(const std::string& name) {
    fs::path d = fs::path(CLSHADE_TEST_TMP) / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

size_t count_rendered(const std::string& out) {
    std::smatch m;
    REQUIRE(std::regex_search(out, m, std::regex(R"((\d+) rendered)")));
    return std::stoul(m[1]);
}

std::set<std::string> files(const fs::path& d) {
    std::set<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(d))
        if (e.is_regular_file()) out.insert(fs::relative(e.path(), d).string());
    return out;
}

// A small jobs file: 10 orbit frames of one scene and 3 listed cameras of another.
std::string jobs(const fs::path& d, int orbit_frames = 10) {
    std::string scene = std::string(CLSHADE_SOURCE_DIR) + "/examples/shading_modes.json";
    std::ofstream((d / "jobs.json").string()) << R"({"jobs": [
        {"scene": ")" << scene << R"(", "output": "orbit/%03d.png", "orbit": {"frames": )"
                                              << orbit_frames << R"(}},
        {"scene": ")" << scene << R"(", "output": "list/%d.png", "depth": "list/depth%d.exr",
         "frames": [{"eye": [0, 0, 9]}, {"eye": [3, 1, 8]}, {"eye": [-3, 1, 8], "fovy": 30}]}]})";
    return (d / "jobs.json").string();
}

}  // namespace

TEST_CASE("batch: every frame is written, and a second run skips them", "[cli][batch]") {
    fs::path d = fresh("batch_all");
    std::string j = jobs(d);
    Run first = run("batch " + j + " -o " + (d / "out").string() + " --device cpu");
    INFO(first.output);
    REQUIRE(first.code == 0);
    CHECK(count_rendered(first.output) == 13);
    CHECK(files(d / "out").size() == 16);  // 13 colour + 3 depth
    CHECK(fs::exists(d / "out/orbit/009.png"));
    CHECK(fs::exists(d / "out/list/depth2.exr"));
    Run again = run("batch " + j + " -o " + (d / "out").string() + " --device cpu");
    CHECK(again.code == 0);
    CHECK(count_rendered(again.output) == 0);
    CHECK(again.output.find("13 already there") != std::string::npos);
    // Missing outputs (a colour, a depth) are rendered again, and only those.
    fs::remove(d / "out/orbit/004.png");
    fs::remove(d / "out/list/depth1.exr");
    Run resume = run("batch " + j + " -o " + (d / "out").string() + " --device cpu");
    CHECK(count_rendered(resume.output) == 2);
    CHECK(files(d / "out").size() == 16);
    Run forced = run("batch " + j + " -o " + (d / "out").string() + " --device cpu --force");
    CHECK(count_rendered(forced.output) == 13);
}

TEST_CASE("batch: frames split among several devices are the same files", "[cli][batch]") {
    fs::path d = fresh("batch_devices");
    std::string j = jobs(d);
    REQUIRE(run("batch " + j + " -o " + (d / "one").string() + " --device cpu").code == 0);
    Run two = run("batch " + j + " -o " + (d / "two").string() + " --device cpu,cpu --views 2");
    INFO(two.output);
    REQUIRE(two.code == 0);
    CHECK(count_rendered(two.output) == 13);
    for (const std::string& f : files(d / "one")) {
        INFO(f);
        CHECK(clshade::read_image((d / "one" / f).string()).pixels ==
              clshade::read_image((d / "two" / f).string()).pixels);
    }
}

TEST_CASE("batch: a killed run leaves no truncated file and resumes", "[cli][batch]") {
    fs::path d = fresh("batch_killed");
    std::string j = jobs(d, 400);
    // Start the batch, wait until it has written some frames, then kill it (SIGKILL: no
    // chance to clean up).
    pid_t pid = fork();
    if (pid == 0) {
        int null = open("/dev/null", O_WRONLY);
        dup2(null, 1);
        dup2(null, 2);
        setenv("POCL_DEVICES", "pthread", 1);
        std::string out = (d / "out").string();
        execl(CLSHADE_CLI, CLSHADE_CLI, "batch", j.c_str(), "-o", out.c_str(), "--device", "cpu", "--views", "2",
              nullptr);
        _exit(127);
    }
    auto finished = [&] {
        size_t n = 0;
        std::error_code ec;
        for (fs::recursive_directory_iterator it(d / "out", ec), end; !ec && it != end; it.increment(ec))
            n += it->is_regular_file() && it->path().filename().string().rfind(".clshade-tmp-", 0) != 0;
        return n;
    };
    auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (finished() < 5 && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    size_t before = finished();
    INFO(before << " files after the kill");
    REQUIRE(before >= 5);
    CHECK(before < 406);
    // What is there under a final name is whole.
    for (const auto& e : fs::directory_iterator(d / "out/orbit")) {
        std::string name = e.path().filename().string();
        if (name.rfind(".clshade-tmp-", 0) == 0) continue;
        clshade::Image img = clshade::read_image(e.path().string());
        CHECK(img.width == 720);
        CHECK(img.height == 260);
    }
    // The killed writer's temporaries are removed by the next run; a user's file that
    // merely looks like a temporary is not.
    std::ofstream((d / "out/orbit/000.tmp-4242.png").string()) << "mine";
    Run resume = run("batch " + j + " -o " + (d / "out").string() + " --device cpu");
    INFO(resume.output);
    CHECK(resume.code == 0);
    CHECK(count_rendered(resume.output) == 403 - before);  // 403 frames; the kill came within the 400 orbit frames
    std::set<std::string> all = files(d / "out");
    CHECK(all.size() == 407);
    CHECK(all.count("orbit/000.tmp-4242.png") == 1);
}

TEST_CASE("batch: shards K/N cover every frame exactly once", "[cli][batch]") {
    fs::path d = fresh("batch_shards");
    std::string j = jobs(d);
    size_t total = 0;
    for (int k = 0; k < 3; ++k) {
        Run r = run("batch " + j + " -o " + (d / "out").string() + " --device cpu --shard " + std::to_string(k) + "/3");
        INFO(r.output);
        CHECK(r.code == 0);
        total += count_rendered(r.output);
    }
    CHECK(total == 13);
    CHECK(files(d / "out").size() == 16);
    // Frame index % 3 == K: shard 1 of 3 has frames 1, 4, 7 of the orbit (indices 1, 4, 7, 10 = list/0).
    fs::path d2 = fresh("batch_shard_one");
    std::string j2 = jobs(d2);
    run("batch " + j2 + " -o " + (d2 / "out").string() + " --device cpu --shard 1/3");
    CHECK(files(d2 / "out") ==
          std::set<std::string>{"orbit/001.png", "orbit/004.png", "orbit/007.png", "list/0.png", "list/depth0.exr"});
    CHECK(run("batch " + j + " -o " + (d / "out").string() + " --shard 3/3").code == 2);
    // Numbers past what an unsigned long holds are a bad shard too, not a library's "stoul".
    Run huge = run("batch " + j + " -o " + (d / "out").string() + " --shard 1/99999999999999999999");
    INFO(huge.output);
    CHECK(huge.code == 2);
    CHECK(huge.output.find("--shard \"1/99999999999999999999\": expected K/N with 0 <= K < N") != std::string::npos);
}

TEST_CASE("an orbit's first frame equals a plain render of the scene's camera", "[cli][batch]") {
    fs::path d = fresh("batch_orbit");
    std::string scene = std::string(CLSHADE_SOURCE_DIR) + "/examples/shading_modes.json";
    REQUIRE(run("render " + scene + " --orbit 4 -o " + (d / "f%02d.png").string() + " --device cpu").code == 0);
    REQUIRE(run("render " + scene + " -o " + (d / "single.png").string() + " --device cpu").code == 0);
    clshade::Image a = clshade::read_image((d / "f00.png").string()),
                   b = clshade::read_image((d / "single.png").string());
    CHECK(a.pixels == b.pixels);
    CHECK(clshade::read_image((d / "f01.png").string()).pixels != b.pixels);
    // A pattern without a frame number is bad input.
    Run bad = run("render " + scene + " --orbit 4 -o " + (d / "plain.png").string());
    CHECK(bad.code == 2);
    CHECK(bad.output.find("frame number") != std::string::npos);
}

TEST_CASE("bad jobs files are bad input", "[cli][batch][bad-input]") {
    fs::path d = fresh("batch_bad");
    std::string scene = std::string(CLSHADE_SOURCE_DIR) + "/examples/shading_modes.json";
    struct {
        std::string text, expected;
    } cases[] = {
        {R"({"jobz": []})", "jobz: unknown key"},
        {R"({"jobs": [{"output": "a/%d.png", "orbit": {"frames": 2}}]})", "jobs[0].scene"},
        {R"({"jobs": [{"scene": ")" + scene + R"(", "output": "a.png", "orbit": {"frames": 2}}]})", "frame number"},
        {R"({"jobs": [{"scene": ")" + scene + R"(", "output": "a/%d.xyz", "orbit": {"frames": 2}}]})",
         "unknown image extension"},
        {R"({"jobs": [{"scene": ")" + scene + R"(", "output": "a/%d.png"}]})", "either \"frames\""},
        {R"({"jobs": [{"scene": ")" + scene + R"(", "output": "a/%d.png", "frames": [{"eye": [1, 2]}]}]})",
         "jobs[0].frames[0].eye"},
        {R"({"jobs": [{"scene": ")" + scene + R"(", "output": "a/%d.png", "orbit": {"frames": 0}}]})",
         "jobs[0].orbit.frames"},
        {R"({"jobs": [{"scene": "missing.json", "output": "a/%d.png", "orbit": {"frames": 2}}]})", "missing.json"},
        {"{ not json", "invalid JSON"},
    };
    int i = 0;
    for (const auto& c : cases) {
        std::string f = (d / ("jobs" + std::to_string(i++) + ".json")).string();
        std::ofstream(f) << c.text;
        Run r = run("batch " + f + " -o " + (d / "out").string());
        INFO(c.text << "\n" << r.output);
        CHECK(r.code == 2);
        CHECK(r.output.find(c.expected) != std::string::npos);
        CHECK_FALSE(fs::exists(d / "out"));
    }
}

TEST_CASE("clshade --version and clshade::version() say the project's version", "[cli][api]") {
    const std::string v = clshade::version();
    // MAJOR.MINOR.PATCH, the same as the Python package's (pyproject.toml).
    REQUIRE(std::count(v.begin(), v.end(), '.') == 2);
    std::ifstream pyproject(std::string(CLSHADE_SOURCE_DIR) + "/pyproject.toml");
    std::stringstream text;
    text << pyproject.rdbuf();
    CHECK(text.str().find("version = \"" + v + "\"") != std::string::npos);
    test::CliRun r = test::run_cli("--version");
    CHECK(r.code == 0);
    CHECK(r.output == "clshade " + v + "\n");
}
