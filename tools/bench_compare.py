#!/usr/bin/env python3
"""Compare abcd-bench runs of two builds, table by table.

    python3 tools/bench_compare.py BASE_DIR... -- NEW_DIR...

Each directory is an abcd-bench --out folder. For every table both sides
have (volume.csv, volume-sizes.csv, scaling.csv), each row's median wall ms
over the runs of each side, their ratio (new / base), and whether the
columns that are not times (volumes, brackets, pairs found, PCSs) are equal
in every run: a speed change must not change a result.
"""
import csv
import statistics
import sys
from pathlib import Path

# Table: (file, the columns that name a row, the time column, columns that are results).
TABLES = [
    ("volume.csv", ("pair", "resolution"), "time_ms", ("volume", "lower", "upper", "deep_pixels")),
    ("volume-sizes.csv", ("triangles_a", "triangles_b"), "time_ms", ("rel_error", "bracket_rel", "holds")),
    ("scaling.csv", ("triangles", "method", "frame"), "ms",
     ("pcs", "passes", "complete", "true_pairs", "found", "false_positives")),
]


def rows(path, key):
    with open(path, newline="") as f:
        return {tuple(r[k] for k in key): r for r in csv.DictReader(f)}


def main(argv):
    if "--" not in argv:
        sys.exit(__doc__)
    cut = argv.index("--")
    base, new = [Path(d) for d in argv[:cut]], [Path(d) for d in argv[cut + 1:]]
    if not base or not new:
        sys.exit(__doc__)
    for name, key, time, results in TABLES:
        if not all((d / name).exists() for d in base + new):
            continue
        b = [rows(d / name, key) for d in base]
        n = [rows(d / name, key) for d in new]
        print(f"{name}: base {', '.join(map(str, base))}; new {', '.join(map(str, new))}")
        if key[-1] == "frame":  # one line a size and method: the median over frames and runs
            groups = sorted({k[:-1] for k in b[0]}, key=lambda k: (k[1], int(k[0])))
        else:
            groups = list(b[0])
        for g in groups:
            def match(k):
                return k[:len(g)] == g
            tb = statistics.median(float(r[time]) for t in b for k, r in t.items() if match(k))
            present = [r for t in n for k, r in t.items() if match(k)]
            if not present:
                print(f"  {' '.join(g):44s} base {tb:9.1f} ms   (not in the new runs)")
                continue
            tn = statistics.median(float(r[time]) for r in present)
            same = all(t[k][c] == b[0][k][c] for t in n for k in t if match(k) and k in b[0]
                       for c in results if c in t[k])
            print(f"  {' '.join(g):44s} base {tb:9.1f} ms  new {tn:9.1f} ms  ratio {tn / tb:5.2f}"
                  f"  results {'equal' if same else 'DIFFER'}")


if __name__ == "__main__":
    main(sys.argv[1:])
