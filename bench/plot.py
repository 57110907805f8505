#!/usr/bin/env python3
"""plot.py [CSV] [PNG]: bench/latest.csv -> bench/plot-latest.png by default (needs
matplotlib). The default output is ignored by git; the committed plot of the run of
record is made with `plot.py bench/RESULTS.csv bench/RESULTS.png` (bench/RESULTS.md).

Left: ms per frame of clshade and Mesa llvmpipe for every 1080p scene and shading
mode, from one bench run. Right: the scaling rows (clshade only)."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

src = sys.argv[1] if len(sys.argv) > 1 else "bench/latest.csv"
out = sys.argv[2] if len(sys.argv) > 2 else "bench/plot-latest.png"
rows = list(csv.DictReader(open(src)))


def num(v):
    try:
        return float(v)
    except ValueError:
        return float("nan")


# The first row of each scene and mode: the lights-count rows later repeat "8 lights 1080p".
main, seen = [], set()
for r in rows:
    key = (r["scene"], r["shading"])
    if r["scene"] in ("engine 1080p", "sphere 1M 1080p", "8 lights 1080p") and key not in seen:
        seen.add(key)
        main.append(r)
fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2), dpi=80)
labels = [f'{r["scene"].replace(" 1080p", "")}\n{r["shading"]}' for r in main]
x = range(len(main))
a.bar([i - 0.2 for i in x], [num(r["clshade_ms"]) for r in main], 0.4, label="clshade (PoCL CPU)")
a.bar([i + 0.2 for i in x], [num(r["llvmpipe_ms"]) for r in main], 0.4, label="Mesa llvmpipe")
a.set_xticks(list(x))
a.set_xticklabels(labels, fontsize=7)
a.set_ylabel("ms per frame (median)")
a.set_title("1920x1080, same scenes, same run")
a.legend(fontsize=8)

scaling = [
    ("sphere", ["sphere 1M 1080p", "sphere 10M 1080p"], "phong"),
    ("engine", ["engine 1080p", "engine 3840x2160", "engine 16384x16384"], "phong"),
    ("lights", ["1 lights 1080p", "8 lights 1080p", "64 lights 1080p", "256 lights 1080p"], "phong"),
]
for name, scenes, shading in scaling:
    last = {r["scene"]: num(r["clshade_ms"]) for r in rows if r["shading"] == shading}  # the later row wins
    pts = [(s, last[s]) for s in scenes if s in last]
    if pts:
        b.plot([p[0].replace(" 1080p", "") for p in pts], [p[1] for p in pts], marker="o", label=name)
b.set_yscale("log")
b.set_ylabel("clshade ms per frame (log)")
b.set_title("Scaling (phong)")
b.tick_params(axis="x", labelsize=7, rotation=30)
b.legend(fontsize=8)
fig.tight_layout()
fig.savefig(out)
print("wrote", out)
