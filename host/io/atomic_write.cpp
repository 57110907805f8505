// atomic_write.cpp: whole-or-nothing output files (see atomic_write.hpp).
#include "io/atomic_write.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <random>
#include <regex>

#include "clshade/errors.hpp"

namespace clshade {
namespace fs = std::filesystem;
namespace {

constexpr const char* kPrefix = ".clshade-tmp-";

// The host name with every character but letters and digits made '_' (so that '-'
// separates the fields of a temporary's name), at most 64 characters.
std::string host_name() {
    char buf[256] = {};
    if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
    std::string h(buf);
    if (h.size() > 64) h.resize(64);
    for (char& c : h)
        if (!std::isalnum((unsigned char)c)) c = '_';
    return h.empty() ? "unknown" : h;
}

// The inode of this process's PID namespace ("pid:[4026531836]"), 0 if unknown.
unsigned long long pid_namespace() {
    char buf[64] = {};
    ssize_t n = readlink("/proc/self/ns/pid", buf, sizeof buf - 1);
    if (n <= 0) return 0;
    const char* open = std::strchr(buf, '[');
    return open ? std::strtoull(open + 1, nullptr, 10) : 0;
}

std::string random_token() {
    static std::mutex mutex;
    static std::mt19937_64 gen{std::random_device{}() ^ (uint64_t(getpid()) << 32) ^
                               uint64_t(std::chrono::steady_clock::now().time_since_epoch().count())};
    std::lock_guard<std::mutex> lock(mutex);
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", (unsigned long long)gen());
    return buf;
}

const std::regex& temporary_pattern() {
    static const std::regex re(R"(\.clshade-tmp-([A-Za-z0-9_]{1,64})-([0-9]{1,20})-([0-9]{1,10})-[0-9a-f]{16}\..+)");
    return re;
}

std::string temporary_path(const std::string& target) {
    fs::path t(target);
    std::string name = kPrefix + host_name() + "-" + std::to_string(pid_namespace()) + "-" + std::to_string(getpid()) +
                       "-" + random_token() + "." + t.filename().string();
    return (t.parent_path() / name).string();
}

// Is process pid of this PID namespace still running (a zombie, killed but not yet
// reaped, is not)?
bool running(long long pid) {
    if (pid <= 0 || pid > 4194304) return false;  // beyond Linux's PID_MAX_LIMIT
    if (kill(pid_t(pid), 0) != 0 && errno == ESRCH) return false;
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    if (!std::getline(stat, line)) return true;
    size_t close = line.rfind(')');
    return close == std::string::npos || close + 2 >= line.size() || line[close + 2] != 'Z';
}

// A failed system call on `path`: bad input where the path itself is at fault,
// otherwise a plain Error (a full disk, an I/O error).
[[noreturn]] void fail(const std::string& path, const std::string& what, int err) {
    std::string msg = path + ": " + what + ": " + std::strerror(err);
    if (err == ENOENT || err == ENOTDIR || err == EISDIR || err == EACCES || err == EROFS || err == ENAMETOOLONG ||
        err == ELOOP) {
        throw InputError(msg);
    }
    throw Error(msg);
}

// Write the bytes to a new file and flush them to disk; every result is checked.
void write_and_sync(const std::string& tmp, const std::string& target, const std::vector<unsigned char>& bytes,
                    unsigned mode) {
    int fd = open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
    if (fd < 0) fail(target, "cannot create a temporary file beside it", errno);
    size_t done = 0;
    while (done < bytes.size()) {
        ssize_t n = write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            int err = n < 0 ? errno : EIO;
            close(fd);
            unlink(tmp.c_str());
            fail(target,
                 "cannot write " + std::to_string(bytes.size()) + " bytes (" + std::to_string(done) + " written)", err);
        }
        done += size_t(n);
    }
    if (fsync(fd) != 0) {
        int err = errno;
        close(fd);
        unlink(tmp.c_str());
        fail(target, "cannot flush the file to disk (fsync)", err);
    }
    if (close(fd) != 0) {
        int err = errno;
        unlink(tmp.c_str());
        fail(target, "cannot close the file", err);
    }
}

// Make a rename durable: flush the folder that holds the new name.
void sync_folder(const fs::path& dir) {
    int fd = open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;  // the file is complete either way; only its durability is at stake
    fsync(fd);
    close(fd);
}

}  // namespace

bool is_temporary_name(const std::string& filename) { return std::regex_match(filename, temporary_pattern()); }

void write_files_atomically(const std::vector<FileBytes>& files) {
    // Targets that cannot take a file are refused before anything is written.
    for (const FileBytes& f : files) {
        struct stat st;
        if (stat(f.path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
            throw InputError(f.path + ": is a folder; give the name of an image file");
        }
        fs::path dir = fs::path(f.path).parent_path();
        if (!dir.empty() && (stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))) {
            throw InputError(f.path + ": the folder " + dir.string() + " does not exist");
        }
    }
    std::vector<std::string> temporaries, renamed;
    auto undo = [&] {
        for (const std::string& t : temporaries) unlink(t.c_str());
        for (const std::string& r : renamed) unlink(r.c_str());
    };
    try {
        for (const FileBytes& f : files) {
            std::string tmp = temporary_path(f.path);
            write_and_sync(tmp, f.path, *f.bytes, f.mode);
            temporaries.push_back(tmp);
        }
        for (size_t i = 0; i < files.size(); ++i) {
            if (rename(temporaries[i].c_str(), files[i].path.c_str()) != 0) {
                fail(files[i].path, "cannot rename the finished file into place", errno);
            }
            renamed.push_back(files[i].path);
            temporaries[i].clear();
            sync_folder(fs::path(files[i].path).parent_path());
        }
    } catch (...) {
        undo();
        throw;
    }
}

size_t remove_stale_temporaries(const std::string& dir) {
    const std::string host = host_name();
    const std::string pidns = std::to_string(pid_namespace());
    const auto now = fs::file_time_type::clock::now();
    size_t removed = 0;
    std::error_code ec;
    for (fs::directory_iterator it(dir.empty() ? fs::path(".") : fs::path(dir), ec), end; !ec && it != end;
         it.increment(ec)) {
        std::string name = it->path().filename().string();
        std::smatch m;
        if (name.compare(0, std::strlen(kPrefix), kPrefix) != 0 || !std::regex_match(name, m, temporary_pattern())) {
            continue;
        }
        std::error_code e;
        if (!it->is_regular_file(e)) continue;
        bool dead = m[1] == host && m[2] == pidns && !running(std::stoll(m[3]));
        if (!dead) {
            auto age = std::chrono::duration<double>(now - fs::last_write_time(it->path(), e)).count();
            dead = !e && age > kStaleTemporarySeconds;
        }
        if (dead && fs::remove(it->path(), e)) ++removed;
    }
    return removed;
}

}  // namespace clshade
