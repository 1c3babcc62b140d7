#!/usr/bin/env bash
# docs/batch.md's measurement: 20 queries of the bundled bunny against a
# turned, moved copy of itself (some colliding, some apart), run (a) as one
# `collide --batch` over 20 lines and (b) as 20 `collide --json` processes,
# interleaved, REPS times; checks that both give the same pairs, query by
# query, and writes each run's wall time and the medians to the results folder
# (by default docs/results/amd-epyc-2c-llvmpipe/batch.{csv,md}). build/ must hold collide.
#   tools/batch_vs_processes.sh [results-dir] [reps]
# Needs jq (to compare the pairs).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-docs/results/amd-epyc-2c-llvmpipe}
reps=${2:-5}
collide=./build/apps/collide
bunny=$PWD/data/bunny.obj
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"

# Pose i: turned 18i degrees about y, moved 0.6i along x (and a little in y, z):
# the bunny is 9.9 wide, so the first poses interpenetrate and the last are apart.
args=()
: > "$work/batch.jsonl"
for i in $(seq 0 19); do
  deg=$((18 * i))
  x=$(awk "BEGIN {printf \"%.1f\", 0.6 * $i}")
  args+=("--rotate-b $deg,0,1,0 --translate-b $x,0.05,0.1")
  printf '{"a": "%s", "b": "%s", "pose_b": {"rotate": [%s, 0, 1, 0], "translate": [%s, 0.05, 0.1]}}\n' \
    "$bunny" "$bunny" "$deg" "$x" >> "$work/batch.jsonl"
done
count=${#args[@]}

now_ms() { echo $(( $(date +%s%N) / 1000000 )); }
run_batch() { "$collide" --batch "$work/batch.jsonl" > "$work/batch.out"; }
run_processes() {
  : > "$work/processes.out"
  for a in "${args[@]}"; do
    # shellcheck disable=SC2086  # the pose options are words
    "$collide" "$bunny" "$bunny" $a --json >> "$work/processes.out"
  done
}

# Other work on the machine slows both alike but adds noise: say how much there was.
load_before=$(cut -d' ' -f1 /proc/loadavg)
echo "rep,method,queries,wall_ms,per_query_ms" > "$out/batch.csv"
for rep in $(seq 1 "$reps"); do
  # Alternate which goes first, so that neither always runs on a warmer machine.
  if [ $((rep % 2)) -eq 1 ]; then order="batch processes"; else order="processes batch"; fi
  for method in $order; do
    start=$(now_ms)
    "run_$method"
    wall=$(( $(now_ms) - start ))
    echo "$rep,$method,$count,$wall,$(awk "BEGIN {printf \"%.1f\", $wall / $count}")" >> "$out/batch.csv"
  done
  if ! diff <(jq -c '.pairs' "$work/batch.out") <(jq -c '.pairs' "$work/processes.out") > /dev/null; then
    echo "batch_vs_processes: rep $rep: --batch and the separate processes gave different pairs" >&2
    exit 1
  fi
done

colliding=$(jq -c 'select((.pairs | length) > 0)' "$work/batch.out" | wc -l)
pairs=$(jq '.pairs | length' "$work/batch.out" | paste -sd, -)
median() { grep ",$1," "$out/batch.csv" | cut -d, -f4 | sort -n | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
batch_ms=$(median batch)
processes_ms=$(median processes)
# Each rep's processes over its batch, and their median: a rep's two runs see the same machine.
ratio=$(awk -F, 'NR > 1 {ms[$1 "," $2] = $4} END {for (r = 1; (r ",batch") in ms; ++r) print ms[r ",processes"] / ms[r ",batch"]}' \
  "$out/batch.csv" | sort -g | awk '{v[NR] = $1} END {printf "%.1f", (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}')
# Inside the batch: the first query (it pays for llvmpipe compiling the shaders) and the median of the others.
first=$(jq -s '.[0].stats.total_ms' "$work/batch.out")
rest=$(jq -s '[.[1:][].stats.total_ms] | sort | .[(length / 2 | floor)]' "$work/batch.out")
{
echo "# collide --batch against separate processes"
echo
echo "\`tools/batch_vs_processes.sh${*:+ $*}\` on $(hostname -s 2>/dev/null || echo this machine), $(date -u +%Y-%m-%d), $(jq -r '.stats.renderer' "$work/batch.out" | head -1); runs in batch.csv"
echo
echo "load average (1 min) $load_before before, $(cut -d' ' -f1 /proc/loadavg) after; $(nproc) CPUs"
echo
echo "same pairs in every rep; $colliding of $count queries collide (pairs per query: $pairs)"
awk -v reps="$reps" -v n="$count" -v b="$batch_ms" -v p="$processes_ms" 'BEGIN {
  printf "median of %d reps: --batch %d ms (%.1f ms a query), %d processes %d ms (%.1f ms a query): %.1f times\n",
         reps, b, b / n, n, p, p / n, p / b }'
echo "median of the reps' own ratios (processes / batch): $ratio times"
printf 'last --batch run: the first query took %.1f ms, the median of the other %d %.1f ms (stats.total_ms)\n' \
  "$first" $((count - 1)) "$rest"
} | tee "$out/batch.md"
echo "wrote $out/batch.csv and $out/batch.md"
