#!/usr/bin/env bash
# startup.sh: start-up, process start to image written, on examples/showcase.json
# (960 x 540, 8 samples), median of 5 runs each:
#   warm         `clshade render` with PoCL's and clshade's caches filled
#   cold         both caches empty: the program and every kernel it runs compile
#   cold_warmed  PoCL's cache empty, clshade's program cache filled by `clshade warmup`
#                (a container or CI job that ran warmup when its image was built)
#   python_warm  python3 -c: import clshade, Renderer, load, upload, first render
#   process_only `clshade --help` (the dynamic loader and nothing else)
# Usage: bench/startup.sh [BUILD_DIR]   (default build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
cli=$build/clshade
# The python3 the build made the module for (CMake's Python3_EXECUTABLE), or $PYTHON.
python=${PYTHON:-$(sed -n 's/^_\{0,1\}Python3_EXECUTABLE:[A-Z]*=//p' "$build/CMakeCache.txt" | head -1)}
scene=examples/showcase.json
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
export POCL_DEVICES=pthread CLSHADE_DEVICE=cpu
median() { sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
timed() { /usr/bin/time -f "%e" "$@" 2>&1 >/dev/null | tail -1; }
render() { timed "$cli" render "$scene" -o "$out/s.png"; }
fresh() { rm -rf "$out/$1"; mkdir -p "$out/$1"; echo "$out/$1"; }

warm_pocl=$(fresh pocl-warm) warm_cls=$(fresh cls-warm)
POCL_CACHE_DIR=$warm_pocl CLSHADE_CACHE_DIR=$warm_cls "$cli" warmup >/dev/null
warm=$(for i in 1 2 3 4 5; do POCL_CACHE_DIR=$warm_pocl CLSHADE_CACHE_DIR=$warm_cls render; done | median)
cold=$(for i in 1 2 3 4 5; do POCL_CACHE_DIR=$(fresh p) CLSHADE_CACHE_DIR=$(fresh c) render; done | median)
cold_warmed=$(for i in 1 2 3 4 5; do POCL_CACHE_DIR=$(fresh p) CLSHADE_CACHE_DIR=$warm_cls render; done | median)
py="import clshade; r = clshade.Renderer('cpu'); r.upload(clshade.Scene.load('$scene')); r.render()"
python_warm=$(for i in 1 2 3 4 5; do
    POCL_CACHE_DIR=$warm_pocl CLSHADE_CACHE_DIR=$warm_cls PYTHONPATH=$build/python timed "${python:-python3}" -c "$py"
done | median)
process_only=$(for i in 1 2 3 4 5; do timed "$cli" --help; done | median)
echo "warm_s=$warm cold_s=$cold cold_warmed_s=$cold_warmed python_warm_s=$python_warm process_only_s=$process_only"
