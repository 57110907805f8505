#!/usr/bin/env bash
# run.sh [SECONDS] [LIBFUZZER OPTION...]: build the libFuzzer harnesses in build-fuzz/
# (clang-14, libFuzzer + ASan + UBSan; installs clang and the packages of
# scripts/setup.sh where missing), replay every seed and regression input (CTest), then
# fuzz each harness for SECONDS (default 60) from its seeds. New inputs go to
# build-fuzz/corpus/TARGET (not in git); a finding is written as build-fuzz/findings/
# TARGET/crash-* (or timeout-*, oom-*, leak-*) and fails the run. Extra arguments go to
# libFuzzer, e.g. run.sh 14400 -fork=2 to fuzz for four hours on two cores.
# A harness whose inputs tests/fuzz/known-failing.txt lists is not fuzzed (it would find
# those again) unless FUZZ_TARGETS names it (FUZZ_TARGETS="scene mesh": those only).
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-60}
shift || true

scripts/setup.sh >/dev/null  # the library's own packages (and ./build, unchanged when up to date)
packages=(clang-14 libclang-rt-14-dev llvm-14)
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
    echo "fuzz: installing ${missing[*]}"
    sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 -DCLSHADE_FUZZ=ON \
      -DCLSHADE_BUILD_TESTS=OFF -DCLSHADE_BUILD_PYTHON=OFF >/dev/null
cmake --build build-fuzz -j2 --target fuzz_scene fuzz_jobs fuzz_mesh fuzz_texture
(cd build-fuzz && ctest --output-on-failure -R '^fuzz_regressions_')

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0}
status=0
for target in ${FUZZ_TARGETS:-scene jobs mesh texture}; do
    if [ -z "${FUZZ_TARGETS:-}" ] && grep -q "^$target/" tests/fuzz/known-failing.txt; then
        echo "fuzz $target: skipped, tests/fuzz/known-failing.txt lists its inputs (FUZZ_TARGETS=$target: fuzz it)"
        continue
    fi
    corpus=build-fuzz/corpus/$target findings=build-fuzz/findings/$target
    mkdir -p "$corpus" "$findings"
    # Mesh files: no leak checks while fuzzing. assimp 5.2 leaks on many malformed files (e.g.
    # regressions/mesh/assimp-stl-leak-truncated-facet), which would end every run within
    # seconds, and the only cure, suppressing libassimp, would hide nothing but the findings
    # the mesh harness exists for. The replays above still check those inputs for leaks.
    # Textures: none at all, not even at exit (the mesh harness's leaks stay in the import's
    # child process; the texture harness decodes in its own). OpenImageIO's PNG reader
    # leaks on every cut PNG (lsan.supp says where), and matching that suppression takes
    # whole stacks (fast_unwind_on_malloc=0), which would slow the fuzzer several times;
    # the replays check leaks with them.
    extra=()
    asan=$ASAN_OPTIONS
    case $target in
        mesh) extra+=(-detect_leaks=0) ;;
        texture) asan="$ASAN_OPTIONS:detect_leaks=0" ;;
    esac
    [ -f "tests/fuzz/$target.dict" ] && extra+=(-dict="tests/fuzz/$target.dict")
    echo "fuzz $target: ${seconds} s"
    # -timeout: an input running over 10 s is a hang, and a finding; -rss_limit_mb: over 2 GiB is one too.
    if ! ASAN_OPTIONS=$asan build-fuzz/fuzz_$target -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
            -print_final_stats=1 -artifact_prefix="$findings/" "${extra[@]}" "$@" \
            "$corpus" "tests/fuzz/corpus/$target" \
            > "build-fuzz/fuzz-$target.log" 2>&1; then
        tail -n 60 "build-fuzz/fuzz-$target.log"
        echo "fuzz $target: FINDING in $findings (log: build-fuzz/fuzz-$target.log)"
        echo "fuzz $target: fix it and keep the input in tests/fuzz/regressions/$target/ (see README.md)"
        status=1
    else
        grep -E '^stat::(number_of_executed_units|new_units_added)' "build-fuzz/fuzz-$target.log" | tr '\n' ' '
        echo
    fi
done
exit $status
