#!/usr/bin/python3
"""A warm query from Python against the same query from C++ (docs/python.md).

    PYTHONPATH=build/python /usr/bin/python3 tools/python_timing.py build/apps/collide [--mode M] [--repeat N]
        [--float64]

Both sides run the bundled bunny against its turned, moved copy (collide
--rotate-b 40,0,1,0 --translate-b 0.4,0.05,0.1), N queries on one detector
after one to warm up. C++: collide --repeat N+1 --json, whose stats are the
last query's (total_ms, the library's own clock), run 5 times: the median. Python: the median over N
of the wall time of detector.collide() measured with time.perf_counter
around the call (argument checks, GIL release, result arrays and stats dict
included), beside the median of the library's total_ms inside those calls.
--float64: Python passes float64 vertices and int32 indices (both read in
place, as load_mesh's float32 and uint32 ones are).
"""
import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

import abcd

parser = argparse.ArgumentParser()
parser.add_argument("collide")
parser.add_argument("--mode", default="fast")
parser.add_argument("--repeat", type=int, default=20)
parser.add_argument("--float64", action="store_true")
args = parser.parse_args()

bunny = str(Path(__file__).resolve().parent.parent / "data" / "bunny.obj")
c, s = np.cos(np.radians(40.0)), np.sin(np.radians(40.0))
pose_b = np.array([[c, 0, s, 0.4], [0, 1, 0, 0.05], [-s, 0, c, 0.1], [0, 0, 0, 1.0]])

# C++: the last of repeat + 1 queries (the first warms up), of 5 runs.
runs = [json.loads(subprocess.run(
    [args.collide, bunny, bunny, "--rotate-b", "40,0,1,0", "--translate-b", "0.4,0.05,0.1", "--mode", args.mode,
     "--repeat", str(args.repeat + 1), "--json"], check=True, capture_output=True, text=True).stdout)
    for _ in range(5)]
cli = runs[0]
cpp_ms = [run["stats"]["total_ms"] for run in runs]

context = abcd.Context()
detector = abcd.Detector(context)
v, t = abcd.load_mesh(bunny)
if args.float64:
    v, t = v.astype(np.float64), t.astype(np.int32)
detector.collide(v, t, None, v, t, pose_b, mode=args.mode)  # warm-up: buffers grown, shaders run once
wall, inside = [], []
for _ in range(args.repeat):
    start = time.perf_counter()
    r = detector.collide(v, t, None, v, t, pose_b, mode=args.mode)
    wall.append((time.perf_counter() - start) * 1e3)
    inside.append(r.stats["total_ms"])
assert r.pairs.tolist() == cli["pairs"], "Python and C++ pairs differ"
assert r.stats["python_bytes_copied"] == 0

print(f"{context.renderer}, mode {args.mode}, {len(r.pairs)} pairs, {args.repeat} warm queries, "
      f"Python's arrays {v.dtype} and {t.dtype}")
print(f"C++ collide, last query total_ms (median of 5 runs): {statistics.median(cpp_ms):8.2f} ms"
      f" (min {min(cpp_ms):.2f}, max {max(cpp_ms):.2f})")
print(f"Python detector.collide, median wall time:          {statistics.median(wall):8.2f} ms"
      f" (min {min(wall):.2f}, max {max(wall):.2f})")
print(f"  of which the library's total_ms (median):          {statistics.median(inside):8.2f} ms")
print(f"  binding overhead (median wall - total_ms):         "
      f"{statistics.median(w - i for w, i in zip(wall, inside)):8.3f} ms")
sys.exit(0)
