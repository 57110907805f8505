#!/usr/bin/env bash
# run.sh install BUILD_DIR WORK_DIR: install clshade from BUILD_DIR into WORK_DIR/prefix,
# then build and run this consumer with find_package(clshade) (shared and static) and
# with pkg-config.
# run.sh subdirectory SOURCE_DIR WORK_DIR: build and run it with clshade's SOURCE_DIR as
# a subdirectory of its build (add_subdirectory; the library is compiled again, with
# clshade's defaults for a subproject: no tests, bench, Python module or examples).
# CXX (the compiler; default c++), CXXFLAGS and LDFLAGS in the environment apply to every
# build (the sanitizer build links the runtimes this way); JOBS (default 2) is the make
# parallelism.
set -euo pipefail
mode=$1 from=$2 work=$3 here=$(cd "$(dirname "$0")" && pwd)
jobs=${JOBS:-2}
rm -rf "$work" && mkdir -p "$work"
case $mode in
install)
    cmake --install "$from" --prefix "$work/prefix" > "$work/install.log"
    cmake -S "$here" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log"
    cmake --build "$work/build" -j"$jobs" > "$work/build.log" 2>&1 || { cat "$work/build.log"; exit 1; }
    "$work/build/consumer_static"
    LD_LIBRARY_PATH="$work/prefix/lib" "$work/build/consumer_shared"
    export PKG_CONFIG_PATH="$work/prefix/lib/pkgconfig"
    # CXXFLAGS and LDFLAGS as CMake takes them.
    # shellcheck disable=SC2046,SC2086
    "${CXX:-c++}" ${CXXFLAGS:-} -std=c++17 "$here"/consumer.cpp "$here"/interop_opencl_hpp_*.cpp -o "$work/consumer_pc" \
        $(pkg-config --cflags --libs clshade) ${LDFLAGS:-} 2> "$work/pkg-config-build.log" \
        || { cat "$work/pkg-config-build.log"; exit 1; }
    LD_LIBRARY_PATH="$work/prefix/lib" "$work/consumer_pc"
    echo "consumer: installed package OK"
    ;;
subdirectory)
    cmake -S "$here" -B "$work/build" -DCLSHADE_SOURCE_DIR="$from" > "$work/configure.log"
    cmake --build "$work/build" -j"$jobs" > "$work/build.log" 2>&1 || { cat "$work/build.log"; exit 1; }
    "$work/build/consumer_static"
    "$work/build/consumer_shared"
    echo "consumer: clshade as a subdirectory OK"
    ;;
*)
    echo "usage: run.sh install BUILD_DIR WORK_DIR | run.sh subdirectory SOURCE_DIR WORK_DIR" >&2
    exit 2
    ;;
esac
