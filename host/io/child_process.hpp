// child_process.hpp (internal): work that may meet a hostile file (mesh import, texture
// and image decoding) runs in a forked child with bounded time and address space, and answers
// through a pipe; whatever happens to the child (a crash, a hang, all memory taken)
// reaches the caller as a wait status, never as a crash or a hang of its own.
#pragma once

#include <sys/resource.h>
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace clshade {

#if defined(__SANITIZE_ADDRESS__)
#define CLSHADE_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CLSHADE_ASAN 1
#endif
#endif

// Whether images are decoded in child processes: not under AddressSanitizer, whose
// allocator (GCC 12's libasan) has no fork handlers, so that a child forked while
// another thread allocates (OpenImageIO's logging pool starting as its module loads)
// waits for ever on the allocator's lock; there the decoders run in the caller's
// process. (glibc's malloc is fork-safe; the mesh importer, whose tests need a real
// child, forks in every build.)
#ifdef CLSHADE_ASAN
constexpr bool kDecodeInChild = false;
#else
constexpr bool kDecodeInChild = true;
#endif

// The exit status of a child that ran out of memory (std::bad_alloc).
constexpr int kChildOutOfMemory = 4;

// Seconds a child may take over `file_bytes` bytes of input: CLSHADE_IMPORT_TIMEOUT,
// else 30 s + 1 s per MiB.
double import_seconds(uint64_t file_bytes);

// The address space a child may take beyond the caller's: CLSHADE_IMPORT_MEMORY_MB, else
// the machine's physical memory; 0 (no limit) under AddressSanitizer, which reserves far
// more address space than it uses.
rlim_t import_memory();

// All of `bytes` written (again after EINTR); false on an error.
bool write_all(int fd, const void* data, size_t bytes);

// A child process running body(fd) (fd: the pipe's write end), its exit status what
// body returns. In the child the fault signals are the default ones (a fault dies by its
// own signal, whatever handlers the caller installed), stdout and stderr go to
// /dev/null (the library never prints) and the address space is limited to the
// caller's plus `memory` (0: unlimited).
class ChildProcess {
  public:
    // Throws Error "<what>: cannot start ...: <call>: <reason>".
    ChildProcess(const std::string& what, rlim_t memory, double seconds, const std::function<int(int)>& body);
    ~ChildProcess();  // kills and reaps the child if finish() was not called
    ChildProcess(const ChildProcess&) = delete;
    ChildProcess& operator=(const ChildProcess&) = delete;

    // Reads `bytes` of the answer before the deadline; false at its end, on an error or
    // when the deadline passes (timed_out()).
    bool read(void* data, size_t bytes);
    template <typename T>
    bool read_vector(std::vector<T>& v, uint64_t n) {
        v.resize(size_t(n));
        return read(v.data(), v.size() * sizeof(T));
    }
    bool timed_out() const { return timed_out_; }

    // Ends the child (killed first if the deadline passed) and reaps it: its wait status.
    int finish();
    // "crashed on this file (signal 11, Segmentation fault)", "did not finish within
    // 30 s (CLSHADE_IMPORT_TIMEOUT sets the limit)", "ran out of memory
    // (CLSHADE_IMPORT_MEMORY_MB sets the limit)" or "" (the child exited 0).
    std::string failure(int status) const;

  private:
    pid_t pid_ = -1;
    int fd_ = -1;
    double seconds_;
    std::chrono::steady_clock::time_point deadline_;
    bool timed_out_ = false;
};

}  // namespace clshade
