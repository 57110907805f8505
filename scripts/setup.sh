#!/usr/bin/env bash
# setup.sh: install what clshade needs on Debian 12 (only what is missing), then
# configure and build it in ./build. Used by both README commands.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(g++ make cmake pkg-config ocl-icd-opencl-dev opencl-c-headers opencl-clhpp-headers pocl-opencl-icd
          libglm-dev libosmesa6-dev libopenimageio-dev libpng-dev libassimp-dev assimp-testmodels nlohmann-json3-dev libcli11-dev catch2
          python3-dev python3-pybind11 python3-numpy python3-pytest mypy strace)
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
    echo "setup: installing ${missing[*]}"
    sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
