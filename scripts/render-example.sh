#!/usr/bin/env bash
# render-example.sh: set up, build, and render the showcase scene to
# examples/showcase.png on the default device (a GPU if present, else PoCL's CPU).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
export POCL_CACHE_DIR="$PWD/build/pocl-cache"
build/clshade render examples/showcase.json -o examples/showcase.png --stats "$@"
echo "rendered examples/showcase.png"
