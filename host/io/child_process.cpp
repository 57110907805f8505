// child_process.cpp: the forked child of child_process.hpp, its pipe and its deadline.
#include "io/child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "clshade/errors.hpp"

#ifdef CLSHADE_ASAN
#include <sanitizer/common_interface_defs.h>
#endif

namespace clshade {
namespace {

// Moves `bytes` bytes at `p` by calls of `step(p, n)` (a read or a write of at most n
// bytes: how many it moved, 0 at end of file, or -1 with errno), again after EINTR;
// false if a step fails or ends the file first.
template <typename Byte, typename Step>
bool transfer_all(Byte* p, size_t bytes, Step step) {
    while (bytes) {
        ssize_t n = step(p, bytes);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        p += n;
        bytes -= size_t(n);
    }
    return true;
}

// The caller's address space now, in bytes (0 if unknown).
rlim_t address_space() {
    std::ifstream statm("/proc/self/statm");
    unsigned long long pages = 0;
    long page = sysconf(_SC_PAGESIZE);
    return statm >> pages && page > 0 ? rlim_t(pages) * rlim_t(page) : 0;
}

[[noreturn]] void run_child(int fd, rlim_t limit, const std::function<int(int)>& body) {
    for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGTRAP, SIGSYS}) signal(sig, SIG_DFL);
#ifdef CLSHADE_ASAN
    __sanitizer_set_death_callback(nullptr);  // a fuzzer's, which would report the child's fault as its own
#endif
    int null = open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (null >= 0) {
        dup2(null, STDOUT_FILENO);
        dup2(null, STDERR_FILENO);
    }
    if (limit) {
        struct rlimit lim = {limit, limit};
        setrlimit(RLIMIT_AS, &lim);
    }
    int code = 3;
    try {
        code = body(fd);
    } catch (const std::bad_alloc&) {
        code = kChildOutOfMemory;
    } catch (...) {}
    _exit(code);
}

}  // namespace

double import_seconds(uint64_t file_bytes) {
    if (const char* env = std::getenv("CLSHADE_IMPORT_TIMEOUT")) {
        double s = std::atof(env);
        if (s > 0) return s;
    }
    return 30.0 + double(file_bytes) / double(1 << 20);
}

rlim_t import_memory() {
#ifdef CLSHADE_ASAN
    return 0;
#endif
    if (const char* env = std::getenv("CLSHADE_IMPORT_MEMORY_MB")) {
        long long mb = std::atoll(env);
        if (mb > 0) return rlim_t(mb) << 20;
    }
    long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    return pages > 0 && page > 0 ? rlim_t(pages) * rlim_t(page) : 0;
}

bool write_all(int fd, const void* data, size_t bytes) {
    return transfer_all(static_cast<const char*>(data), bytes,
                        [&](const char* p, size_t n) { return write(fd, p, n); });
}

ChildProcess::ChildProcess(const std::string& what, rlim_t memory, double seconds, const std::function<int(int)>& body)
    : seconds_(seconds) {
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) throw Error(what + ": cannot start: pipe: " + std::strerror(errno));
    const rlim_t limit = memory ? address_space() + memory : 0;
    pid_ = fork();
    if (pid_ < 0) {
        int err = errno;
        close(fds[0]);
        close(fds[1]);
        throw Error(what + ": cannot start: fork: " + std::strerror(err));
    }
    if (pid_ == 0) {
        close(fds[0]);
        run_child(fds[1], limit, body);
    }
    close(fds[1]);
    fd_ = fds[0];
    deadline_ = std::chrono::steady_clock::now() +
                std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(seconds));
}

ChildProcess::~ChildProcess() {
    if (pid_ > 0) {
        timed_out_ = true;  // killed: whatever it was doing is not waited for
        finish();
    }
}

bool ChildProcess::read(void* data, size_t bytes) {
    return transfer_all(static_cast<char*>(data), bytes, [&](char* p, size_t n) -> ssize_t {
        int ms = int(std::chrono::duration_cast<std::chrono::milliseconds>(deadline_ - std::chrono::steady_clock::now())
                         .count());
        if (ms <= 0) {
            timed_out_ = true;
            return 0;
        }
        struct pollfd pfd = {fd_, POLLIN, 0};
        int r = poll(&pfd, 1, ms);
        if (r == 0) timed_out_ = true;
        if (r <= 0) return r;  // 0: the deadline passed; -1: poll's errno (EINTR: polled again)
        return ::read(fd_, p, n);
    });
}

int ChildProcess::finish() {
    close(fd_);
    fd_ = -1;
    if (timed_out_) kill(pid_, SIGKILL);
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {}
    pid_ = -1;
    return status;
}

std::string ChildProcess::failure(int status) const {
    if (timed_out_) {
        return "did not finish within " + std::to_string(int(seconds_)) + " s (CLSHADE_IMPORT_TIMEOUT sets the limit)";
    }
    if (WIFSIGNALED(status)) {
        return "crashed on this file (signal " + std::to_string(WTERMSIG(status)) + ", " + strsignal(WTERMSIG(status)) +
               ")";
    }
    if (WIFEXITED(status) && WEXITSTATUS(status) == kChildOutOfMemory)
        return "ran out of memory (CLSHADE_IMPORT_MEMORY_MB sets the limit)";
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return "failed on this file";
    return "";
}

}  // namespace clshade
