#!/usr/bin/env bash
# test.sh: set up, build, and run the whole test suite (Catch2 through CTest, kernels
# on PoCL's CPU device; PoCL's kernel cache lives in build/pocl-cache).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cd build
ctest --output-on-failure -j"$(nproc)" "$@"
