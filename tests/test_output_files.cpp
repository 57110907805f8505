// test_output_files.cpp: output files are whole or absent. A write that fails (a full
// disk, simulated with RLIMIT_FSIZE, which fails write() with EFBIG exactly where a full
// disk fails it with ENOSPC) leaves no file under the final name and no temporary, in
// every format; several outputs are written all or none; the same image gives the same
// bytes; only clshade's provably dead temporaries are ever removed.
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <limits>
#include <fstream>
#include <thread>

#include "helpers.hpp"
#include "io/atomic_write.hpp"

namespace fs = std::filesystem;

namespace {

fs::path fresh(const std::string& name) {
    fs::path d = fs::path(CLSHADE_TEST_TMP) / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

std::vector<std::string> names(const fs::path& d) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(d)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
}

// A small picture with some structure (so that it does not compress to nothing).
clshade::Image test_image(int w, int h) {
    clshade::Image img(w, h, 4);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 4; ++c) img.at(x, y, c) = float((x * 7 + y * 13 + c * 31) % 97) / 96.0f;
    return img;
}

// Run f in a child process whose files may not grow past `bytes` (SIGXFSZ ignored, so
// write() fails with EFBIG as on a full disk). Returns the child's exit code: 0 if f
// threw clshade::Error, 1 if it returned normally, 2 for any other exception. (f only
// writes: an encoder's thread pool, started in the parent, does not exist in the child.)
template <typename F>
int with_file_size_limit(rlim_t bytes, F f) {
    pid_t pid = fork();
    if (pid == 0) {
        signal(SIGXFSZ, SIG_IGN);
        struct rlimit lim = {bytes, bytes};
        setrlimit(RLIMIT_FSIZE, &lim);
        int code = 1;
        try {
            f();
        } catch (const clshade::Error&) {
            code = 0;
        } catch (...) {
            code = 2;
        }
        _exit(code);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

const char* kFormats[] = {".png", ".jpg", ".tif", ".exr", ".bmp", ".tga", ".ppm", ".hdr"};

}  // namespace

TEST_CASE("a write that fails leaves neither the file nor a temporary, in every format", "[io]") {
    fs::path d = fresh("full_disk");
    const clshade::Image img = test_image(200, 150);
    for (const char* ext : kFormats) {
        std::string path = (d / (std::string("img") + ext)).string();
        const std::vector<clshade::EncodedImage> file = {clshade::encode_image(path, img)};
        const size_t size = file[0].bytes.size();
        INFO(ext << ": " << size << " bytes");
        REQUIRE(size > 1024);
        // Room for a part of the file only: the write must fail, and say so.
        int code = with_file_size_limit(size / 2, [&] { clshade::write_images(file); });
        CHECK(code == 0);
        CHECK(names(d).empty());
        // With room, the same call writes the whole file.
        CHECK(with_file_size_limit(size + 1, [&] { clshade::write_images(file); }) == 1);
        CHECK(fs::file_size(path) == size);
        fs::remove(path);
    }
}

TEST_CASE("the CLI on a full disk: exit code 1, clshade's message, nothing written, for every format", "[cli][io]") {
    fs::path d = fresh("full_disk_cli");
    std::string scene = std::string(CLSHADE_SOURCE_DIR) + "/examples/shading_modes.json";
    for (const char* ext : kFormats) {
        std::string out = (d / (std::string("out") + ext)).string();
        // 8 KiB of room (ulimit -f counts 512-byte blocks): less than any of these images.
        test::CliRun r = test::run_cli_in_shell("trap '' XFSZ; ulimit -f 16; exec \"" + std::string(CLSHADE_CLI) +
                                                "\" render \"" + scene + "\" -o \"" + out + "\" --device reference");
        INFO(ext << ": " << r.output);
        CHECK(r.code == 1);
        CHECK(r.output.find("clshade: error: " + out + ": cannot write") != std::string::npos);
        CHECK(r.output.find("File too large") != std::string::npos);
        CHECK(names(d).empty());
    }
}

TEST_CASE("several outputs are written all or none", "[io]") {
    fs::path d = fresh("all_or_none");
    const clshade::Image small = test_image(40, 30), big = test_image(400, 300);
    std::vector<clshade::EncodedImage> files = {clshade::encode_image((d / "colour.png").string(), small),
                                                clshade::encode_image((d / "depth.exr").string(), big)};
    REQUIRE(files[0].bytes.size() < files[1].bytes.size() / 2);
    // Room for the first file but not the second: neither appears.
    CHECK(with_file_size_limit(files[0].bytes.size() + 16, [&] { clshade::write_images(files); }) == 0);
    CHECK(names(d).empty());
    // A target that is a folder is refused before anything is written, with a message that
    // says what is wrong (not "Success").
    fs::create_directories(d / "depth.exr");
    try {
        clshade::write_images(files);
        FAIL("a folder as the target was accepted");
    } catch (const clshade::InputError& e) {
        CHECK(std::string(e.what()) == (d / "depth.exr").string() + ": is a folder; give the name of an image file");
    }
    CHECK(names(d) == std::vector<std::string>{"depth.exr"});
    fs::remove(d / "depth.exr");
    clshade::write_images(files);
    CHECK(names(d) == std::vector<std::string>{"colour.png", "depth.exr"});
}

TEST_CASE("the CLI with -o and --depth on a full disk writes neither", "[cli][io]") {
    fs::path d = fresh("all_or_none_cli");
    std::string scene = std::string(CLSHADE_SOURCE_DIR) + "/examples/shading_modes.json";
    std::string png = (d / "c.png").string(), exr = (d / "z.exr").string();
    test::CliRun ok =
        test::run_cli("render \"" + scene + "\" -o \"" + png + "\" --depth \"" + exr + "\" --device reference");
    REQUIRE(ok.code == 0);
    const uintmax_t png_size = fs::file_size(png), exr_size = fs::file_size(exr);
    INFO("png " << png_size << " bytes, exr " << exr_size << " bytes");
    REQUIRE(png_size < exr_size);
    fs::remove(png);
    fs::remove(exr);
    // Room for the PNG, not for the EXR.
    std::string blocks = std::to_string((png_size + 511) / 512 + 1);
    test::CliRun r = test::run_cli_in_shell("trap '' XFSZ; ulimit -f " + blocks + "; exec \"" +
                                            std::string(CLSHADE_CLI) + "\" render \"" + scene + "\" -o \"" + png +
                                            "\" --depth \"" + exr + "\" --device reference");
    INFO(r.output);
    CHECK(r.code == 1);
    CHECK(r.output.find(exr + ": cannot write") != std::string::npos);
    CHECK(names(d).empty());
    // A folder given as -o: exit 2 and a message that says so.
    fs::create_directories(d / "folder.png");
    test::CliRun f =
        test::run_cli("render \"" + scene + "\" -o \"" + (d / "folder.png").string() + "\" --device reference");
    INFO(f.output);
    CHECK(f.code == 2);
    CHECK(f.output.find("folder.png: is a folder") != std::string::npos);
}

TEST_CASE("the same image gives the same bytes in every format", "[io]") {
    const clshade::Image img = test_image(64, 48);
    std::vector<std::vector<unsigned char>> first;
    for (const char* ext : kFormats) first.push_back(clshade::encode_image(std::string("a") + ext, img).bytes);
    // TIFF and EXR stamp the time of writing by default, to the second.
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));
    for (size_t i = 0; i < std::size(kFormats); ++i) {
        INFO(kFormats[i]);
        CHECK(clshade::encode_image(std::string("a") + kFormats[i], img).bytes == first[i]);
    }
}

// Colour is stored as given whatever its alpha (straight, as OpenGL computed it), and
// read back as stored: OpenImageIO's default, dividing colour by alpha on writing PNG,
// TIFF and TGA and multiplying on reading, changed every pixel whose alpha is below 1.
TEST_CASE("images of every channel count and alpha read back as written", "[io]") {
    for (const char* ext : {".png", ".tif", ".tga", ".exr"}) {
        for (int channels = 1; channels <= 4; ++channels) {
            INFO(ext << ", " << channels << " channels");
            clshade::Image img(37, 11, channels);  // odd sizes: no row padding assumed
            for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = float((i * 7919) % 256) / 255.0f;
            const fs::path file = fresh("channels") / (std::string("a") + ext);
            clshade::write_image(file.string(), img);
            const clshade::Image back = clshade::read_image(file.string());
            CHECK(back.width == 37);
            CHECK(back.height == 11);
            CHECK(back.channels == channels);
            CHECK(clshade::to_8bit(back).pixels == clshade::to_8bit(img).pixels);
        }
    }
    CHECK_THROWS_WITH(clshade::encode_image("a.png", clshade::Image(2, 2, 5)), "PNG holds 1 to 4 channels, not 5");
}

TEST_CASE("8-bit conversion is defined for every float: NaN is 0, as the kernels have it", "[io]") {
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    CHECK(clshade::to_8bit(nan) == 0);
    CHECK(clshade::to_8bit(-nan) == 0);
    CHECK(clshade::to_8bit(inf) == 255);
    CHECK(clshade::to_8bit(-inf) == 0);
    CHECK(clshade::to_8bit(1e30f) == 255);
    // And a float image with them written as PNG (undefined behaviour before: UBSan stopped it).
    clshade::Image img(2, 1, 2);
    img.pixels = {nan, inf, -inf, 0.5f};
    const fs::path file = fresh("nan") / "a.png";
    clshade::write_image(file.string(), img);
    CHECK(clshade::to_8bit(clshade::read_image(file.string())).pixels == std::vector<unsigned char>{0, 255, 0, 128});
}

TEST_CASE("read_image takes only regular files: a FIFO or a device is refused at once", "[io]") {
    const fs::path fifo = fresh("fifo") / "pipe.png";
    REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
    CHECK_THROWS_WITH(clshade::read_image(fifo.string()),
                      Catch::Contains("pipe.png: cannot read image: not a regular file"));
    CHECK_THROWS_WITH(clshade::read_image("/dev/zero"),
                      Catch::Contains("/dev/zero: cannot read image: not a regular file"));
    CHECK_THROWS_WITH(clshade::read_image((fifo.parent_path() / "none.png").string()), Catch::Contains("no such file"));
}

// OpenImageIO's ~260 libraries are loaded only when an image needs them (a read, or a
// format other than PNG): a PNG render does not pay their 0.2 s.
TEST_CASE("a PNG render does not load OpenImageIO, an EXR render does", "[cli][io]") {
    REQUIRE_CL(test::cl_renderer());
    const fs::path d = fresh("oiio-lazy");
    const std::string scene = std::string(CLSHADE_SOURCE_DIR) + "/examples/shading_modes.json";
    auto loads_oiio = [&](const std::string& out) {
        // Without LeakSanitizer in the sanitizer build: its exit check, slowed by LD_DEBUG's
        // loader, sometimes met OpenImageIO's logging threads still starting ("Tracer
        // caught signal 11", a fatal error and exit 1: 1 run in 12).
        test::CliRun r = test::run_cli_in_shell(
            "ASAN_OPTIONS=\"$ASAN_OPTIONS:detect_leaks=0\" LD_DEBUG=files \"" CLSHADE_CLI "\" render " + scene +
            " -o " + (d / out).string() + " --width 64 --height 48");
        REQUIRE(r.code == 0);
        REQUIRE(fs::exists(d / out));
        return r.output.find("libOpenImageIO.so") != std::string::npos;
    };
    CHECK_FALSE(loads_oiio("a.png"));
    CHECK(loads_oiio("a.exr"));
}

TEST_CASE("upper-case extensions are the same formats", "[io]") {
    const clshade::Image img = test_image(16, 16);
    CHECK(clshade::is_image_path("x.PNG"));
    CHECK(clshade::is_float_image_path("x.EXR"));
    CHECK(clshade::encode_image("x.PNG", img).bytes == clshade::encode_image("x.png", img).bytes);
    CHECK_THROWS_AS(clshade::check_image_path("x.webp", "-o"), clshade::InputError);
    CHECK_THROWS_AS(clshade::check_image_path("x.png", "--depth", true), clshade::InputError);
}

TEST_CASE("start-up cleanup removes only clshade's temporaries of dead writers", "[io][batch]") {
    fs::path d = fresh("stale_temporaries");
    char host[256] = {};
    gethostname(host, sizeof host - 1);
    std::string me(host);
    for (char& c : me)
        if (!std::isalnum((unsigned char)c)) c = '_';
    std::string pidns = fs::read_symlink("/proc/self/ns/pid").string();
    pidns = pidns.substr(pidns.find('[') + 1);
    pidns.pop_back();
    // A process id that is certainly dead: a child that has been reaped.
    pid_t dead = fork();
    if (dead == 0) _exit(0);
    waitpid(dead, nullptr, 0);
    const std::string token = "-0123456789abcdef.";
    auto plant = [&](const std::string& name, bool old = false) {
        std::ofstream((d / name).string()) << "half";
        if (old) fs::last_write_time(d / name, fs::file_time_type::clock::now() - std::chrono::hours(25));
    };
    const std::string ours_dead = ".clshade-tmp-" + me + "-" + pidns + "-" + std::to_string(dead) + token + "0.png";
    const std::string ours_alive =
        ".clshade-tmp-" + me + "-" + pidns + "-" + std::to_string(getpid()) + token + "1.png";
    const std::string other_host = ".clshade-tmp-elsewhere-" + pidns + "-" + std::to_string(dead) + token + "2.png";
    const std::string other_host_old = ".clshade-tmp-elsewhere-" + pidns + "-" + std::to_string(dead) + token + "3.png";
    const std::string other_ns = ".clshade-tmp-" + me + "-1-" + std::to_string(dead) + token + "4.png";
    const std::string users = "000.tmp-4242.jpg", users_huge = "frame.tmp-99999999999999999999999999.png";
    const std::string huge_pid = ".clshade-tmp-" + me + "-" + pidns + "-99999999999999999999999" + token + "5.png";
    plant(ours_dead);
    plant(ours_alive);
    plant(other_host);
    plant(other_host_old, true);
    plant(other_ns);
    plant(users);
    plant(users_huge, true);
    plant(huge_pid);
    CHECK(clshade::is_temporary_name(ours_dead));
    CHECK_FALSE(clshade::is_temporary_name(users));
    CHECK(clshade::remove_stale_temporaries(d.string()) == 2);
    std::vector<std::string> left = {other_host, users_huge, users, ours_alive, other_ns, huge_pid};
    std::sort(left.begin(), left.end());
    CHECK(names(d) == left);
}

TEST_CASE("a batch on a full disk leaves no file that a resume would take as done", "[cli][io][batch]") {
    fs::path d = fresh("full_disk_batch");
    std::string scene = std::string(CLSHADE_SOURCE_DIR) + "/examples/shading_modes.json";
    std::ofstream((d / "jobs.json").string())
        << R"({"jobs": [{"scene": ")" << scene
        << R"(", "output": "f/%02d.png", "depth": "f/%02d.exr", "orbit": {"frames": 6}}]})";
    const std::string batch = "\"" + std::string(CLSHADE_CLI) + "\" batch \"" + (d / "jobs.json").string() +
                              "\" -o \"" + (d / "out").string() + "\" --device reference";
    // 16 KiB of room: less than one frame's depth file.
    test::CliRun full = test::run_cli_in_shell("trap '' XFSZ; ulimit -f 32; exec " + batch);
    INFO(full.output);
    CHECK(full.code == 1);
    CHECK(full.output.find("cannot write") != std::string::npos);
    CHECK(names(d / "out/f").empty());
    // With room, a resume renders every frame.
    test::CliRun resume = test::run_cli_in_shell("exec " + batch);
    INFO(resume.output);
    CHECK(resume.code == 0);
    CHECK(resume.output.find("0 already there (skipped), 6 rendered") != std::string::npos);
    CHECK(names(d / "out/f").size() == 12);
}
