#!/usr/bin/env bash
# The GPU check, in one short run on a machine with an NVIDIA GPU (the
# workplace's lent device machine, or any): builds abcd if needed, runs
# collide and the test suite on the EGL device platform, then abcd-bench
# --quick, and prints the renderer and the figures. Needs the packages that
# .ci/setup installs; it installs nothing itself (the device machine may have
# no network). Writes its logs under ${OUT:-build-device/out}.
#   bash tools/device-check.sh            # everything, in about 5 minutes
set -uo pipefail
cd "$(dirname "$0")/.."
out=${OUT:-build-device/out}
mkdir -p "$out"
export ABCD_PLATFORM=device
exec > >(tee "$out/device-check.log") 2>&1

echo "== machine"
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader 2>/dev/null || echo "nvidia-smi: none"
nproc
for p in cmake g++ pkg-config; do command -v $p >/dev/null || { echo "missing: $p (run bash .ci/setup first)"; exit 1; }; done

echo "== build"
build=build-device
if [ ! -x "$build/apps/collide" ]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null || exit 1
  cmake --build "$build" -j "$(nproc)" 2>&1 | tail -3
fi
[ -x "$build/apps/collide" ] || { echo "build failed"; exit 1; }
ldd "$build/apps/collide" | grep -Ei 'egl|gl|epoxy'

echo "== renderer on the device platform"
renderer=$("$build/apps/collide" data/bunny.obj data/bunny.obj 2>&1 | head -1)
echo "$renderer"
# Mesa offers a software EGL device too: say so rather than report llvmpipe as a GPU.
case "$renderer" in *llvmpipe*) echo "WARNING: the device platform gave llvmpipe, not a GPU";; esac

echo "== collide on the device platform (renderer, both A-buffers, both modes)"
pair=(data/bunny.obj data/bunny.obj --rotate-b 40,0,1,0 --translate-b 0.4,0.05,0.1 --repeat 20)
for mode in fast conservative; do
  for abuffer in lists stencil; do
    reduction=compute; [ "$abuffer" = stencil ] && reduction=feedback
    echo "-- $mode, $abuffer, $reduction"
    timeout 60 "$build/apps/collide" "${pair[@]}" --mode "$mode" --abuffer "$abuffer" --reduction "$reduction" | head -4
  done
done

echo "== tests on the device platform (slow sweeps excluded)"
timeout 240 ctest --test-dir "$build" -j "$(nproc)" --output-on-failure -E "1,000 random poses" 2>&1 | tail -15

echo "== abcd-bench --quick"
timeout 120 "$build/apps/bench/abcd-bench" --quick --out "$out/bench-quick" --no-charts 2>&1 | tail -30
echo "== done"
