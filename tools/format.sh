#!/usr/bin/env bash
# Formats the C++ sources with the repository's .clang-format (Debian:
# clang-format). --check lists the files that differ and exits 1 instead.
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files 'lib/*.cpp' 'lib/*.hpp' 'apps/*.cpp' 'apps/*.hpp' 'tests/*.cpp' 'tests/*.hpp' \
                                  'python/*.cpp')
if [ "${1:-}" = "--check" ]; then
  status=0
  for f in "${files[@]}"; do
    clang-format "$f" | cmp -s - "$f" || { echo "not formatted: $f"; status=1; }
  done
  exit $status
fi
clang-format -i "${files[@]}"
