#!/usr/bin/env bash
# test-sanitize.sh [CTEST ARGS...]: the whole test suite built with AddressSanitizer and
# UndefinedBehaviorSanitizer (g++, RelWithDebInfo) in ./build-asan, the installed
# package's consumer included (it builds and links with the same flags, from
# CXXFLAGS/LDFLAGS); the subdirectory consumer, which builds the whole library once more
# and tests the build system rather than the code, runs in the plain suite only. The
# Python module is left out of this build (loading an ASan library into an
# uninstrumented python would need libasan preloaded), and so is the bench (no test runs
# it). Any sanitizer report fails its test; leaks are
# reported except those tests/sanitizers/lsan.supp names (inside the OpenCL driver and
# LLVM only). Runs scripts/setup.sh first for the packages.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh >/dev/null

# float-cast-overflow: a float out of an integer's range (NaN included) converted to it;
# g++'s -fsanitize=undefined leaves it out.
flags="-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer"
# CMake takes these as its initial flags; tests/consumer/run.sh passes them on to its builds.
export CXXFLAGS="$flags" LDFLAGS="-fsanitize=address,undefined,float-cast-overflow"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=g++ -DCMAKE_CXX_FLAGS="$flags" \
      -DCLSHADE_BUILD_PYTHON=OFF -DCLSHADE_BUILD_BENCH=OFF -DCLSHADE_POCL_CACHE_DIR="$PWD/build/pocl-cache" >/dev/null
cmake --build build-asan -j2

# Every report ends the process with an error (ASan's default; UBSan's with
# halt_on_error and -fno-sanitize-recover), so its test fails.
# fast_unwind_on_malloc=0: whole allocation stacks through PoCL and LLVM (built without
# frame pointers), which lsan.supp's one suppression needs to match (costs time in
# LLVM's compiles). check_initialization_order/strict_init_order: static-initialisation
# order bugs. No option is needed for PoCL's JIT-compiled kernels (dlopen'ed, not
# instrumented, so not checked).
export ASAN_OPTIONS="detect_leaks=1:fast_unwind_on_malloc=0:check_initialization_order=1:strict_init_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0"
cd build-asan
# LeakSanitizer's own tracer sometimes crashes at a test's exit while PoCL's threads wind
# down ("LeakSanitizer has encountered a fatal error", after every assertion passed; seen
# once in 2026-12-25's CI on a test that passes alone). Such a test, and only such, runs
# once more: when every failure is that crash, the failed tests are rerun and must pass;
# a leak report, any other sanitizer report or a failed assertion fails at once.
log=$(mktemp)
trap 'rm -f "$log"' EXIT
if ctest --output-on-failure -j2 -E '^subdirectory_consumer$' "$@" 2>&1 | tee "$log"; [ "${PIPESTATUS[0]}" -eq 0 ]; then
    exit 0
fi
failed=$(wc -l < Testing/Temporary/LastTestsFailed.log)
crashes=$(grep -c "LeakSanitizer has encountered a fatal error" "$log" || true)
if [ "$failed" -gt 0 ] && [ "$crashes" -eq "$failed" ]; then
    echo "test-sanitize.sh: $failed failure(s), each LeakSanitizer's tracer crashing: rerunning them once"
    ctest --output-on-failure --rerun-failed
else
    exit 1
fi
