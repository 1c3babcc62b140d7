#!/usr/bin/env bash
# The whole test suite under AddressSanitizer, LeakSanitizer and UBSan
# (docs/fuzzing.md): builds the Asan build type in build-asan, checks that the
# test binary really links libasan (an Asan build without its flags builds
# plain binaries), and runs ctest with leak checks on and UBSan fatal. No
# leak is suppressed: the suite ran clean without (docs/fuzzing.md).
#   bash tools/sanitize.sh                 # everything
#   bash tools/sanitize.sh -R load_mesh    # extra arguments go to ctest
set -euo pipefail
cd "$(dirname "$0")/.."
build=${ABCD_ASAN_BUILD:-build-asan}
jobs=${JOBS:-2}

cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Asan >/dev/null
cmake --build "$build" -j "$jobs"
if ! ldd "$build/tests/abcd-tests" | grep -q libasan; then
  echo "$build/tests/abcd-tests does not link libasan: the Asan flags did not reach the build" >&2
  exit 1
fi

export ASAN_OPTIONS=detect_leaks=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}
ctest --test-dir "$build" -j "$jobs" --output-on-failure "$@"
