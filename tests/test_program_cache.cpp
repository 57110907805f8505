// test_program_cache.cpp [cl]: compiled programs kept between processes
// (host/cl/program_cache.hpp). warmup() stores the program; a renderer on a new
// context loads it instead of compiling, and draws the same bits; an entry that is
// truncated, of another identity or variant, refused by the driver, or writable by
// others (or in a folder that is) is never used; concurrent
// writers leave one sound entry; a cache that is off or cannot be written costs nothing
// but the compile.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "cl/cl.hpp"
#include "cl/program_cache.hpp"
#include "helpers.hpp"
#include "scenes.hpp"

namespace fs = std::filesystem;

namespace {

// An environment variable set (or, with null, unset) while the object lives.
struct Env {
    std::string name, before;
    bool had;
    Env(const char* n, const char* value) : name(n) {
        const char* b = std::getenv(n);
        had = b != nullptr;
        before = b ? b : "";
        value ? setenv(n, value, 1) : unsetenv(n);
    }
    ~Env() { had ? setenv(name.c_str(), before.c_str(), 1) : unsetenv(name.c_str()); }
};

// CLSHADE_CACHE_DIR set to `dir` (emptied first; "" turns the cache off) while the
// object lives, and the kernels the embedded ones (the cache is off for
// CLSHADE_KERNEL_DIR's, which tests/mutate/run.py sets).
struct CacheDir {
    fs::path dir;
    Env kernels{"CLSHADE_KERNEL_DIR", nullptr};
    Env cache;
    explicit CacheDir(const std::string& name)
        : dir(name.empty() ? "" : fs::path(CLSHADE_TEST_TMP) / name),
          cache("CLSHADE_CACHE_DIR", (dir.empty() ? 0 : fs::remove_all(dir), dir.c_str())) {}
    std::vector<fs::path> files() const {
        std::vector<fs::path> out;
        if (fs::exists(dir))
            for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path());
        return out;
    }
};

// A program for the default CPU lanes (with the texture paths, or without) on a context
// of its own (so the process's live programs are not reused), and whether it came from
// the cache.
struct FreshProgram {
    explicit FreshProgram(int textures = clshade::kProgramTextures)
        : program(clshade::shared_program(context, device, {true, 16, 16, textures})) {}
    cl::Device device = clshade::select_device("cpu");
    cl::Context context{device};
    std::shared_ptr<const cl::Program> program;
    bool from_cache() const { return clshade::program_from_cache(program); }
};

clshade::Frame render_on_new_context(const clshade::Scene& scene) {
    auto r = clshade::open_renderer("cpu");
    r->upload(scene);
    return r->render();
}

std::vector<unsigned char> read_bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::vector<unsigned char>(std::istreambuf_iterator<char>(in), {});
}

void write_bytes(const fs::path& p, const std::vector<unsigned char>& bytes) {
    std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

// A cache that warmup() filled: its entry for the program with textures, as read back,
// and a program loaded from it.
struct Warmed {
    CacheDir cache;
    fs::path file;
    std::vector<unsigned char> sound;
    clshade::ProgramCacheEntry entry;
    FreshProgram program;
    explicit Warmed(const std::string& name) : cache(name), file(warm(cache)), sound(read_bytes(file)) {
        REQUIRE(program.from_cache());
        const std::string text(sound.begin(), sound.end());
        const size_t from = text.find('\n', text.find("identity ")) + 1;
        entry = {file.string(), text.substr(from, text.find("binary ", from) - from)};
    }
    static fs::path warm(const CacheDir& cache) {
        REQUIRE(clshade::warmup("cpu").stored);
        for (const fs::path& f : cache.files()) {
            const std::vector<unsigned char> bytes = read_bytes(f);
            if (std::string(bytes.begin(), bytes.end()).find("-DCLS_TEXTURES=1") != std::string::npos) return f;
        }
        FAIL("no entry has the program with textures");
        return {};
    }
};

}  // namespace

TEST_CASE("warmup stores the program, which a new context loads and draws the same bits with", "[cl][program-cache]") {
    REQUIRE_CL(test::cl_renderer());
    clshade::Scene scene = test::tricky_scene();
    clshade::Frame compiled;
    {
        CacheDir off("");
        compiled = render_on_new_context(scene);
        CHECK_FALSE(FreshProgram().from_cache());
    }
    CacheDir cache("program-cache");
    CHECK_FALSE(FreshProgram().from_cache());  // an empty cache: built from source
    CHECK(cache.files().empty());              // and not stored unasked on PoCL
    const clshade::WarmupResult w = clshade::warmup("cpu");
    CHECK(w.stored);
    CHECK(w.cache_dir == cache.dir.string());
    CHECK(w.device.find("pthread") != std::string::npos);
    REQUIRE(cache.files().size() == 3);  // the program variants: PBR, textures, neither
    for (const fs::path& f : cache.files()) CHECK(f.extension() == ".clbin");
    for (int variant : {clshade::kProgramPbr, clshade::kProgramTextures, clshade::kProgramPlain})
        CHECK(FreshProgram(variant).from_cache());
    CHECK(test::identical(render_on_new_context(scene), compiled));
}

TEST_CASE("a cache entry that is damaged, foreign or refused is not used", "[cl][program-cache]") {
    REQUIRE_CL(test::cl_renderer());
    Warmed warmed("program-cache-damaged");
    const fs::path& file = warmed.file;
    const std::vector<unsigned char>& sound = warmed.sound;
    const clshade::ProgramCacheEntry& entry = warmed.entry;
    const std::string& source_identity = entry.identity;
    const std::vector<unsigned char> binary = warmed.program.program->getInfo<CL_PROGRAM_BINARIES>().at(0);

    SECTION("truncated") {
        write_bytes(file, std::vector<unsigned char>(sound.begin(), sound.end() - 100));
        CHECK_FALSE(clshade::load_program_binary(entry));
    }
    SECTION("one byte of the binary changed") {
        std::vector<unsigned char> bytes = sound;
        bytes[bytes.size() - 1000] ^= 1;
        write_bytes(file, bytes);
        CHECK_FALSE(clshade::load_program_binary(entry));
    }
    SECTION("another identity under this name") {
        std::string other = source_identity;  // of the same length: one digit of the source hash
        other[other.find("source ") + 7] ^= 1;
        write_bytes(file, clshade::program_cache_file({file.string(), other}, binary));
        CHECK_FALSE(clshade::load_program_binary(entry));
        write_bytes(file, clshade::program_cache_file({file.string(), source_identity + "driver 2\n"}, binary));
        CHECK_FALSE(clshade::load_program_binary(entry));
    }
    SECTION("a sound entry whose binary the driver refuses") {
        write_bytes(file, clshade::program_cache_file(entry, std::vector<unsigned char>(4096, 0x5a)));
        CHECK(clshade::load_program_binary(entry));
    }
    SECTION("the other variant's binary under this identity (it rendered without textures)") {
        FreshProgram untextured(false);
        REQUIRE(untextured.from_cache());
        write_bytes(file, clshade::program_cache_file(entry, untextured.program->getInfo<CL_PROGRAM_BINARIES>().at(0)));
        CHECK(clshade::load_program_binary(entry));  // sound as a file: the variant is checked once built
    }
    SECTION("the identity changed with the checksum of the binary alone recomputed") {
        // The checksum covers the identity too: a header edited after the fact is caught.
        std::string text(sound.begin(), sound.end());
        std::string edited = entry.identity;
        edited[edited.find("-DCLS_TEXTURES=1") + 15] = '0';
        text.replace(text.find(entry.identity), edited.size(), edited);
        write_bytes(file, std::vector<unsigned char>(text.begin(), text.end()));
        CHECK_FALSE(clshade::load_program_binary({file.string(), edited}));
    }
    SECTION("an entry, or the folder, that others may write") {
        fs::permissions(file, fs::perms::group_write | fs::perms::others_write, fs::perm_options::add);
        CHECK_FALSE(clshade::load_program_binary(entry));
        fs::permissions(file, fs::perms::group_write | fs::perms::others_write, fs::perm_options::remove);
        CHECK(clshade::load_program_binary(entry));
        fs::permissions(warmed.cache.dir, fs::perms::others_write, fs::perm_options::add);
        CHECK(clshade::program_cache_refusal(warmed.cache.dir.string()).find("may be written by others (mode 0702)") !=
              std::string::npos);
        CHECK(clshade::program_cache_entry(warmed.program.device, "source", "").path.empty());  // the cache is off
        const clshade::WarmupResult off = clshade::warmup("cpu");
        CHECK(off.cache_dir.empty());
        CHECK(off.cache_off.find("may be written by others") != std::string::npos);
        // (and the program below is built from source, with the folder left so)
    }
    FreshProgram p;
    CHECK_FALSE(p.from_cache());  // built from source instead
    auto r = clshade::open_renderer("cpu");
    r->upload(test::tricky_scene());
    CHECK(r->render().stats.pixels_covered > 0);
}

TEST_CASE("concurrent writers leave one sound entry and no temporaries", "[cl][program-cache]") {
    REQUIRE_CL(test::cl_renderer());
    Warmed warmed("program-cache-concurrent");
    const clshade::ProgramCacheEntry& entry = warmed.entry;
    auto sorted_files = [&] {
        std::vector<fs::path> files = warmed.cache.files();
        std::sort(files.begin(), files.end());
        return files;
    };
    const std::vector<fs::path> before = sorted_files();  // warmup's two entries
    FreshProgram& p = warmed.program;
    std::vector<std::thread> writers;
    std::atomic<int> written{0};
    for (int i = 0; i < 4; ++i)
        writers.emplace_back([&] {
            for (int k = 0; k < 5; ++k) written += clshade::store_program_binary(entry, *p.program);
        });
    for (std::thread& t : writers) t.join();
    CHECK(written == 20);
    CHECK(sorted_files() == before);
    CHECK(clshade::load_program_binary(entry));
}

TEST_CASE("a cache that is off or cannot be written only costs the compile", "[cl][program-cache]") {
    REQUIRE_CL(test::cl_renderer());
    SECTION("off") {
        CacheDir off("");
        CHECK(clshade::program_cache_dir().empty());
        const clshade::WarmupResult w = clshade::warmup("cpu");
        CHECK_FALSE(w.stored);
        CHECK(w.cache_dir.empty());
    }
    SECTION("not writable") {
        CacheDir cache("program-cache-file");
        std::ofstream(cache.dir.string()) << "a file where the folder should be";
        CHECK_FALSE(clshade::warmup("cpu").stored);
        CHECK(fs::is_regular_file(cache.dir));
        fs::remove(cache.dir);
    }
    SECTION("the reference has nothing to compile") {
        CacheDir cache("program-cache-reference");
        CHECK_THROWS_WITH(clshade::warmup("reference"), "warmup: the reference renderer has no kernels to compile");
    }
}

TEST_CASE("clshade warmup fills the cache and says where", "[cl][program-cache][cli]") {
    REQUIRE_CL(test::cl_renderer());
    const fs::path dir = fs::path(CLSHADE_TEST_TMP) / "program-cache-cli";
    fs::remove_all(dir);
    test::CliRun r = test::run_cli_in_shell("unset CLSHADE_KERNEL_DIR; CLSHADE_CACHE_DIR='" + dir.string() +
                                            "' \"" CLSHADE_CLI "\" warmup --device cpu");
    CHECK(r.code == 0);
    CHECK(r.output.find("kernels compiled and kept in " + dir.string()) != std::string::npos);
    CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}) == 3);
    r = test::run_cli("warmup --device reference");
    CHECK(r.code == 2);
    CHECK(r.output == "clshade: error: warmup: the reference renderer has no kernels to compile\n");
}
