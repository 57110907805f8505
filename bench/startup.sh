#!/usr/bin/env bash
# startup.sh: wall time of one `clshade render` of a small scene, with PoCL's kernel
# cache cold (a fresh cache folder) and warm (the same folder again); median of 5 each.
set -euo pipefail
cd "$(dirname "$0")/.."
cli=build/clshade
scene=examples/shading_modes.json
median() { sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
run() { /usr/bin/time -f "%e" "$cli" render "$scene" -o /tmp/clshade-startup.png --device cpu 2>&1 >/dev/null | tail -1; }
cold=$(for i in 1 2 3 4 5; do d=$(mktemp -d); POCL_CACHE_DIR=$d run; rm -rf "$d"; done | median)
warm_dir=$(mktemp -d)
POCL_CACHE_DIR=$warm_dir run >/dev/null
warm=$(for i in 1 2 3 4 5; do POCL_CACHE_DIR=$warm_dir run; done | median)
help=$(for i in 1 2 3 4 5; do /usr/bin/time -f "%e" "$cli" --help 2>&1 >/dev/null | tail -1; done | median)
rm -rf "$warm_dir"
echo "startup_cold_s=$cold startup_warm_s=$warm process_start_only_s=$help"
