#!/usr/bin/env bash
# The measurements behind docs/settings.md that no other committed run has:
# collide's fast-mode settings (one view, three, skew, three skew),
# conservative mode at the same side and the default (conservative mode,
# resolution 0) on the axis-aligned boxes of the stability suite and on the
# README's bunny pair, with times; `resolution` is the side each used. Writes
# docs/results/<machine>/settings.csv (default machine: amd-epyc-2c-llvmpipe).
#   docs/settings.sh [BUILD_DIR] [MACHINE]      (default: build)
# Each setting runs 5 times as `collide ... --repeat 5 --json` (the last,
# warm query of each is reported) and the CSV keeps the median total_ms.
# true_pairs is conservative mode's count: the tests assert that it equals
# the exact reference's (tests/test_stability.cpp, tests/test_end_to_end.cpp).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
machine=${2:-amd-epyc-2c-llvmpipe}
collide=$build/apps/collide
[[ -x $collide ]] || { echo "settings.sh: no collide at $collide (build it first)" >&2; exit 2; }
out=$root/docs/results/$machine/settings.csv
mkdir -p "$(dirname "$out")"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 - "$collide" "$work" "$out" "$root/data/bunny.obj" <<'EOF'
import json, statistics, subprocess, sys

collide, work, out, bunny = sys.argv[1:]

def box(name, lo, hi):
    # The triangulation of box_mesh() in tests/support/shapes.hpp, so that the pairs
    # are those of the stability suite's cases.
    corners = [[hi[k] if i >> k & 1 else lo[k] for k in range(3)] for i in range(8)]
    faces = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    path = f"{work}/{name}.obj"
    with open(path, "w") as f:
        for c in corners:
            f.write("v %.9g %.9g %.9g\n" % tuple(c))
        for a, b, c, d in faces:
            f.write(f"f {a + 1} {b + 1} {c + 1}\nf {a + 1} {c + 1} {d + 1}\n")
    return path

cases = [
    ("edge-on side faces (two boxes)", [box("unit", (0, 0, 0), (1, 1, 1)), box("slab", (0.3, 0.2, 0.6), (1.4, 1.3, 1.5))], 64),
    ("two crossing axis-aligned bars", [box("bar_x", (-1, -0.2, -0.2), (1, 0.2, 0.2)), box("bar_y", (-0.3, -1, -0.1), (0.3, 1, 0.1))], 64),
    ("coplanar faces (box on box)", [box("unit", (0, 0, 0), (1, 1, 1)), box("top", (0.25, 0.25, 1), (0.75, 0.75, 1.5))], 64),
    ("bunny pair of the README", [bunny, bunny, "--rotate-b", "40,0,1,0", "--translate-b", "0.4,0.05,0.1"], 128),
]
# The case's side for every setting but the default (no option: conservative
# mode, resolution 0).
settings = [
    ("fast", ["--mode", "fast"]),
    ("fast --views 3", ["--mode", "fast", "--views", "3"]),
    ("fast --axis skew", ["--mode", "fast", "--axis", "skew"]),
    ("fast --axis skew --views 3", ["--mode", "fast", "--axis", "skew", "--views", "3"]),
    ("conservative", ["--mode", "conservative"]),
    ("conservative --axis skew", ["--mode", "conservative", "--axis", "skew"]),
    ("default (conservative, resolution 0)", []),
]
rows = []
for name, inputs, resolution in cases:
    results = {}
    for label, extra in settings:
        runs = []
        for _ in range(5):
            side = ["--resolution", str(resolution)] if extra else []
            text = subprocess.run([collide, *inputs, *side, *extra, "--repeat", "5", "--json"],
                                  check=True, capture_output=True, text=True).stdout
            runs.append(json.loads(text)["stats"])
        results[label] = runs
    truth = results["conservative"][0]["collisions"]
    for label, runs in results.items():
        found = {r["collisions"] for r in runs}
        assert len(found) == 1, (name, label, found)  # a setting finds the same pairs every run
        found = found.pop()
        hit = "%.1f" % (100.0 * found / truth)
        rows.append([name, runs[0]["resolution"], label, found, truth, hit, runs[0]["pcs_unique"], runs[0]["passes"],
                     "%.2f" % statistics.median(r["total_ms"] for r in runs)])
        print(f"{name:32} {label:28} {hit:>6}% of {truth}, {rows[-1][-1]} ms")
renderer = results["fast"][0]["renderer"]
with open("/proc/loadavg") as f:
    load = f.read().split()[0]
with open(out, "w") as f:
    # Times depend on what else runs: the load average at the end says how busy the cores were.
    f.write(f"# {renderer}; collide --repeat 5, median of 5 runs; load average {load} at the end\n")
    f.write("case,resolution,settings,pairs,true_pairs,hit_percent,pcs_unique,passes,median_total_ms\n")
    for r in rows:
        f.write(",".join('"%s"' % v if isinstance(v, str) and "," in v else str(v) for v in r) + "\n")
print("wrote", out)
EOF
