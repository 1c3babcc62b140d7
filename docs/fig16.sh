#!/usr/bin/env bash
# Remakes docs/fig16.png and docs/results/fig16-llvmpipe.csv: miss ratio and
# time against the A-buffer side (the paper's Fig. 16) for each mode, on this
# machine. Needs a build (bash .ci/setup); installs gnuplot if it is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v gnuplot >/dev/null; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends gnuplot-nox
fi
mkdir -p docs/results
csv=docs/results/fig16-llvmpipe.csv
ABCD_FIG16_CSV="$csv" "${ABCD_BUILD:-build}"/tests/abcd-tests "[fig16]"
gnuplot -e "csv='$csv'" docs/fig16.gnuplot
echo "wrote docs/fig16.png from $csv"
