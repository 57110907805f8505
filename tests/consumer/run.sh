#!/usr/bin/env bash
# run.sh BUILD_DIR WORK_DIR: install clshade from BUILD_DIR into WORK_DIR/prefix, then
# build and run a consumer with find_package(clshade) (shared and static) and with
# pkg-config. CXXFLAGS and LDFLAGS in the environment apply to all three builds.
set -euo pipefail
build=$1 work=$2 here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work" && mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
cmake -S "$here" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log"
cmake --build "$work/build" -j2 > "$work/build.log"
"$work/build/consumer_static"
LD_LIBRARY_PATH="$work/prefix/lib" "$work/build/consumer_shared"
export PKG_CONFIG_PATH="$work/prefix/lib/pkgconfig"
# CXXFLAGS and LDFLAGS as CMake takes them (the sanitizer build links the runtimes this way).
# shellcheck disable=SC2046,SC2086
g++ ${CXXFLAGS:-} -std=c++17 "$here/consumer.cpp" -o "$work/consumer_pc" $(pkg-config --cflags --libs clshade) ${LDFLAGS:-}
LD_LIBRARY_PATH="$work/prefix/lib" "$work/consumer_pc"
echo "consumer: installed package OK"
