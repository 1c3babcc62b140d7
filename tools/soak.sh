#!/usr/bin/env bash
# The soak of docs/robustness.md: 10,000 frames of the deforming scene in one
# World (build/ must hold a build with tests), its resident memory and live GL
# objects every 100 frames into docs/results/<dir>/soak.csv, charted as soak.png.
#   tools/soak.sh [results-dir] [frames]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-docs/results/amd-epyc-2c-llvmpipe}
frames=${2:-10000}
mkdir -p "$out"
./build/tests/abcd-soak data/scenes/b_deforming.json --frames "$frames" --every 100 > "$out/soak.csv"
gnuplot <<GNUPLOT
set terminal pngcairo size 720,360
set output '$out/soak.png'
set datafile separator ','
set key bottom right
set xlabel 'frame'
set ylabel 'resident memory, MiB'
set y2label 'live GL objects'
set y2tics
set yrange [0:*]
set y2range [0:*]
set title 'abcd-soak: b\_deforming.json, one World, $frames frames'
plot '$out/soak.csv' skip 1 using 1:(\$2/1024) with linespoints title 'RSS (MiB)', \
     '' skip 1 using 1:3 axes x1y2 with lines title 'GL objects'
GNUPLOT
echo "wrote $out/soak.csv and $out/soak.png"
