// program_cache.cpp: the compiled-program cache (program_cache.hpp).
//
// An entry file is
//   "clshade program binary 2\n"
//   "identity <bytes>\n" <identity>
//   "binary <bytes> <checksum of identity and binary, 32 hex digits>\n" <binary>
// and is used only if every part reads back and matches.
#include "cl/program_cache.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/atomic_write.hpp"

namespace clshade {
namespace {

const char kMagic[] = "clshade program binary 2\n";

// FNV-1a, 128 bits.
std::string hash128(const std::string& bytes) {
    using u128 = unsigned __int128;
    const u128 prime = (u128(1) << 88) | 0x13b;
    u128 h = (u128(0x6c62272e07bb0142ull) << 64) | 0x62b821756295c58dull;
    for (unsigned char c : bytes) h = (h ^ c) * prime;
    char hex[33];
    std::snprintf(hex, sizeof hex, "%016llx%016llx", (unsigned long long)(h >> 64), (unsigned long long)h);
    return hex;
}

std::string env(const char* name, bool* set = nullptr) {
    const char* v = std::getenv(name);
    if (set) *set = v != nullptr;
    return v ? v : "";
}

// Is the file or folder this user's, and writable by no one else? Why not, if not.
std::string not_own(const struct stat& st, const std::string& what) {
    if (st.st_uid != geteuid()) {
        return what + " belongs to user " + std::to_string(st.st_uid) + ", not to this one (" +
               std::to_string(geteuid()) + ")";
    }
    if (st.st_mode & (S_IWGRP | S_IWOTH)) {
        char mode[8];
        std::snprintf(mode, sizeof mode, "%04o", unsigned(st.st_mode & 07777));
        return what + " may be written by others (mode " + mode + ")";
    }
    return "";
}

}  // namespace

std::string program_cache_refusal(const std::string& dir) {
    struct stat st;
    if (stat(dir.c_str(), &st) != 0) return "";  // made (0700) when the first entry is kept
    if (!S_ISDIR(st.st_mode)) return dir + " is not a folder";
    return not_own(st, dir);
}

std::string program_cache_dir() {
    // Kernels read from CLSHADE_KERNEL_DIR: their includes are not part of the source
    // hashed, so nothing is cached.
    if (std::getenv("CLSHADE_KERNEL_DIR")) return "";
    bool set = false;
    std::string dir = env("CLSHADE_CACHE_DIR", &set);
    if (set) return dir;
    if (std::string xdg = env("XDG_CACHE_HOME"); !xdg.empty()) return xdg + "/clshade";
    if (std::string home = env("HOME"); !home.empty()) return home + "/.cache/clshade";
    return "";
}

ProgramCacheEntry program_cache_entry(const cl::Device& device, const std::string& source, const std::string& options) {
    cl::Platform platform(device.getInfo<CL_DEVICE_PLATFORM>());
    std::string identity = "platform " + platform.getInfo<CL_PLATFORM_NAME>() + "\n" + "platform version " +
                           platform.getInfo<CL_PLATFORM_VERSION>() + "\n" + "device " +
                           device.getInfo<CL_DEVICE_NAME>() + "\n" + "vendor " + device.getInfo<CL_DEVICE_VENDOR>() +
                           "\n" + "device version " + device.getInfo<CL_DEVICE_VERSION>() + "\n" + "driver " +
                           device.getInfo<CL_DRIVER_VERSION>() + "\n" + "options " + options + "\n" + "source " +
                           hash128(source) + " " + std::to_string(source.size()) + "\n";
    const std::string dir = program_cache_dir();
    if (dir.empty() || !program_cache_refusal(dir).empty()) return {"", identity};
    return {dir + "/" + hash128(identity) + ".clbin", identity};
}

std::optional<std::vector<unsigned char>> load_program_binary(const ProgramCacheEntry& entry) {
    if (entry.path.empty()) return std::nullopt;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(entry.path, ec)) return std::nullopt;  // not a FIFO, a folder, ...
    struct stat st;
    if (stat(entry.path.c_str(), &st) != 0 || !not_own(st, entry.path).empty()) return std::nullopt;
    std::ifstream in(entry.path, std::ios::binary);
    if (!in) return std::nullopt;
    std::string magic(sizeof kMagic - 1, '\0'), word, checksum;
    size_t identity_bytes = 0, binary_bytes = 0;
    if (!in.read(magic.data(), magic.size()) || magic != kMagic) return std::nullopt;
    if (!(in >> word >> identity_bytes) || word != "identity" || in.get() != '\n' ||
        identity_bytes != entry.identity.size()) {
        return std::nullopt;
    }
    std::string identity(identity_bytes, '\0');
    if (!in.read(identity.data(), identity.size()) || identity != entry.identity) return std::nullopt;
    if (!(in >> word >> binary_bytes >> checksum) || word != "binary" || in.get() != '\n') return std::nullopt;
    const auto file_size = std::filesystem::file_size(entry.path, ec);
    const auto at = static_cast<uintmax_t>(in.tellg());
    if (ec || at > file_size || file_size - at != binary_bytes) return std::nullopt;
    std::vector<unsigned char> binary(binary_bytes);
    if (!in.read(reinterpret_cast<char*>(binary.data()), binary.size())) return std::nullopt;
    if (hash128(identity + std::string(binary.begin(), binary.end())) != checksum) return std::nullopt;
    return binary;
}

std::vector<unsigned char> program_cache_file(const ProgramCacheEntry& entry,
                                              const std::vector<unsigned char>& binary) {
    std::ostringstream head;
    head << kMagic << "identity " << entry.identity.size() << "\n"
         << entry.identity << "binary " << binary.size() << " "
         << hash128(entry.identity + std::string(binary.begin(), binary.end())) << "\n";
    const std::string h = head.str();
    std::vector<unsigned char> bytes(h.begin(), h.end());
    bytes.insert(bytes.end(), binary.begin(), binary.end());
    return bytes;
}

bool store_program_binary(const ProgramCacheEntry& entry, const cl::Program& program) {
    if (entry.path.empty()) return false;
    try {
        std::vector<std::vector<unsigned char>> binaries = program.getInfo<CL_PROGRAM_BINARIES>();
        if (binaries.size() != 1 || binaries[0].empty()) return false;
        const std::vector<unsigned char> bytes = program_cache_file(entry, binaries[0]);
        const std::filesystem::path dir = std::filesystem::path(entry.path).parent_path();
        if (std::filesystem::create_directories(dir))
            std::filesystem::permissions(dir, std::filesystem::perms::owner_all,
                                         std::filesystem::perm_options::replace);
        if (!program_cache_refusal(dir.string()).empty()) return false;
        write_files_atomically({FileBytes{entry.path, &bytes, 0600}});
        return true;
    } catch (const std::exception&) {
        return false;  // a read-only or full cache folder: build from source next time
    }
}

}  // namespace clshade
