#!/usr/bin/env bash
# format.sh: apply .clang-format to every C, C++ and OpenCL source git tracks (without
# git: every one under the project's folders); --check changes nothing and fails,
# listing the files, if any is not formatted.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v clang-format-14 >/dev/null; then
    sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends clang-format-14
fi
# The sources git tracks; outside a git checkout (a tarball, or no git), every source
# under the project's own folders. No file at all is an error, not a pass.
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    mapfile -t files < <(git ls-files '*.c' '*.h' '*.cpp' '*.hpp' '*.cl')
else
    mapfile -t files < <(find bench examples host include kernels python tests tools -type f \
        \( -name '*.c' -o -name '*.h' -o -name '*.cpp' -o -name '*.hpp' -o -name '*.cl' \) | sort)
fi
if ((${#files[@]} == 0)); then
    echo "format: no source file found" >&2
    exit 1
fi
if [ "${1:-}" = "--check" ]; then
    bad=()
    for f in "${files[@]}"; do
        clang-format-14 --dry-run --Werror "$f" >/dev/null 2>&1 || bad+=("$f")
    done
    if ((${#bad[@]})); then
        echo "format: not formatted (run scripts/format.sh): ${bad[*]}" >&2
        exit 1
    fi
    echo "format: ${#files[@]} files formatted"
else
    clang-format-14 -i "${files[@]}"
fi
