#!/usr/bin/env bash
# replay.sh FUZZER TARGET: run a libFuzzer harness once over every file of its seed
# corpus (tests/fuzz/corpus/TARGET) and its regression inputs (tests/fuzz/regressions/
# TARGET); any crash, sanitizer report or hang (over 10 s) fails. Inputs listed in
# tests/fuzz/known-failing.txt (bugs outside clshade's hands for now, each with its
# reason) must still fail, one process each; one that passes fails the replay too, so that
# it is taken off the list and guarded from then on.
set -uo pipefail
fuzzer=$1 target=$2 here=$(cd "$(dirname "$0")" && pwd)
timeout_s=10
known=()
while read -r name _; do
    [[ $name == "$target"/* ]] && known+=("$here/regressions/$name")
done < <(grep -v '^\s*\(#\|$\)' "$here/known-failing.txt")

inputs=()
for f in "$here/corpus/$target"/* "$here/regressions/$target"/*; do
    [ -f "$f" ] || continue
    skip=0
    for k in "${known[@]}"; do [ "$f" = "$k" ] && skip=1; done
    ((skip)) || inputs+=("$f")
done
status=0
echo "replay $target: ${#inputs[@]} inputs"
log=$(mktemp)
if ((${#inputs[@]})) && ! "$fuzzer" -timeout=$timeout_s -rss_limit_mb=2048 "${inputs[@]}" > "$log" 2>&1; then
    cat "$log"
    echo "replay $target: FAILED (the input is the last 'Running:' line above)"
    status=1
fi
rm -f "$log"
for k in "${known[@]}"; do
    [ -f "$k" ] || { echo "replay $target: $k is listed in known-failing.txt but missing"; status=1; continue; }
    if "$fuzzer" -timeout=$timeout_s -rss_limit_mb=2048 "$k" > /dev/null 2>&1; then
        echo "replay $target: $(basename "$k") passes now: take it off tests/fuzz/known-failing.txt"
        status=1
    else
        echo "replay $target: $(basename "$k") still fails (known, see known-failing.txt)"
    fi
done
((status == 0)) && echo "replay $target: OK"
exit $status
