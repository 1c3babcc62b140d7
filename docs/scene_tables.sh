#!/usr/bin/env bash
# The per-frame tables of the five bundled scenes (the paper's Table 1:
# frame, PCSs, collisions, GPU, CPU and total time), at collide's default
# options, written to docs/scenes-<renderer>.md with the machine named.
#   docs/scene_tables.sh [BUILD_DIR]     (default: build)
# ABCD_PLATFORM picks the renderer as for collide (device: a GPU, surfaceless: llvmpipe).
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
collide=$build/apps/collide
[[ -x $collide ]] || { echo "scene_tables.sh: no collide at $collide (build it first)" >&2; exit 2; }
scenes=(a_bunnies b_deforming c_torn_cloth d_cloth_self e_deep)

renderer=$("$collide" --scene "$root/data/scenes/d_cloth_self.json" --frames 1 --json |
           sed -n 's/.*"renderer":"\([^"]*\)".*/\1/p')
# The file is named for the renderer's first word: llvmpipe, NVIDIA, ...
slug=$(echo "${renderer%% *}" | tr '[:upper:]' '[:lower:]' | tr -c 'a-z0-9\n' '-')
out=$root/docs/scenes-$slug.md
cpu=$(lscpu 2>/dev/null | sed -n 's/^Model name: *//p' | head -1)
[[ -n $cpu ]] || cpu=$(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -1)
commit=$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)
git -C "$root" diff --quiet HEAD 2>/dev/null || commit="$commit with uncommitted changes"

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for s in "${scenes[@]}"; do
    echo "scene_tables.sh: $s" >&2
    (cd "$root" && "$collide" --scene "data/scenes/$s.json") > "$tmp/$s.txt"
done

{
    echo "# The bundled scenes, frame by frame, on $slug"
    echo
    echo "Written by \`docs/scene_tables.sh\` on $(date -u +%Y-%m-%d) at commit $commit."
    echo
    echo "- renderer: $renderer"
    echo "- CPU: $cpu, $(nproc) logical CPUs available"
    echo "- options: collide's defaults (\`collide --scene FILE\`: fast mode, resolution 128, eps one pixel, one view, fragment lists, compute reduction)"
    echo "- GPU ms: surface buffering and PCS reduction (timer queries); CPU ms: broad phase and narrow phase;"
    echo "  total ms: the whole \`World::collide\` call. The first frame with GPU work also pays for the driver"
    echo "  compiling its shaders: the means and maxima below leave it out."
    echo
    echo "The scenes are described in [scenes.md](scenes.md)."
    echo
    echo "| scene | objects | frames | frames with collisions | PCSs | collisions | total ms, mean | total ms, max |"
    echo "|---|---:|---:|---:|---:|---:|---:|---:|"
    for s in "${scenes[@]}"; do
        objects=$(sed -n 's/^scene [^:]*: \([0-9]*\) objects.*/\1/p' "$tmp/$s.txt")
        awk -F'|' -v s="$s" -v objects="$objects" '
            /^\| +[0-9]+ \|/ {
                p = $3 + 0; c = $4 + 0; g = $5 + 0; t = $7 + 0; n++
                if (c > 0) hit++
                if (n == 1 || p < pmin) pmin = p; if (p > pmax) pmax = p
                if (n == 1 || c < cmin) cmin = c; if (c > cmax) cmax = c
                if (g > 0 && !gpu) gpu = 1
                else { sum += t; m++; if (t > tmax) tmax = t }
            }
            END { printf "| %s | %s | %d | %d | %d to %d | %d to %d | %.1f | %.1f |\n",
                         s, objects, n, hit, pmin, pmax, cmin, cmax, m ? sum / m : 0, tmax }' "$tmp/$s.txt"
    done
    for s in "${scenes[@]}"; do
        echo
        echo "## $s"
        echo
        # collide's header lines as paragraphs; its table and blank lines as they are.
        awk '/^\|/ || /^$/ { print; next } { print; print "" }' "$tmp/$s.txt"
    done
} > "$out"
echo "scene_tables.sh: wrote $out" >&2
