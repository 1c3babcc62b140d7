#!/usr/bin/env bash
# Builds and runs tests/consumer (a program using abcd as its users do) by
# every documented route, against this checkout:
#   1. find_package(abcd) from a prefix that BUILD_DIR was installed into,
#   2. pkg-config, from the same prefix (static libraries: --static), for
#      abcd-io and for the core abcd alone,
#   3. add_subdirectory, as a shared libabcd built as the library alone
#      (assimp and nlohmann_json hidden from CMake, so that abcd::io is not
#      built and the core cannot use them), whose soname and exported
#      symbols (abcd:: names only) are then checked on the binary.
# It first configures every combination of the build options.
# Usage: tests/consumer/run.sh [BUILD_DIR]   (default: build, a built abcd)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
jobs=$(nproc)
fail() { echo "consumer: FAILED: $*" >&2; exit 1; }

echo "== every combination of ABCD_BUILD_APPS, ABCD_BUILD_BENCH and ABCD_BUILD_TESTS configures"
for apps in ON OFF; do for bench in ON OFF; do for tests in ON OFF; do
    dir=$work/options-$apps-$bench-$tests
    cmake -S "$root" -B "$dir" -DABCD_BUILD_APPS=$apps -DABCD_BUILD_BENCH=$bench -DABCD_BUILD_TESTS=$tests \
          > "$dir.log" 2>&1 || { tail -20 "$dir.log"; fail "APPS=$apps BENCH=$bench TESTS=$tests does not configure"; }
done; done; done
# collide alone needs none of the benchmark's peers.
! grep -q '^fcl_DIR' "$work/options-ON-OFF-OFF/CMakeCache.txt" || fail "collide alone looks for FCL"

echo "== install $build into a temporary prefix"
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
[ -f "$prefix/share/abcd/bunny.obj" ] && [ -d "$prefix/share/abcd/scenes" ] || fail "bundled data not installed"

echo "== 1. find_package(abcd)"
cmake -S "$root/tests/consumer" -B "$work/package" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
      > "$work/package.log" || { cat "$work/package.log"; fail "find_package consumer does not configure"; }
cmake --build "$work/package" -j "$jobs" > "$work/package-build.log" ||
    { cat "$work/package-build.log"; fail "find_package consumer does not build"; }
"$work/package/consumer"

echo "== 2. pkg-config"
pc=$(dirname "$(find "$prefix" -name abcd.pc | head -1)")
[ -f "$pc/abcd-io.pc" ] || fail "no abcd-io.pc installed"
[ -n "$pc" ] || fail "no abcd.pc installed"
flags=$(PKG_CONFIG_PATH="$pc" pkg-config --cflags --libs --static abcd)
echo "pkg-config --cflags --libs --static abcd: $flags"
# shellcheck disable=SC2086  # the flags are words
g++ -std=c++20 -O1 "$root/tests/consumer/main.cpp" $flags -o "$work/pkg-config-consumer"
"$work/pkg-config-consumer"
flags=$(PKG_CONFIG_PATH="$pc" pkg-config --cflags --libs --static abcd-io)
echo "pkg-config --cflags --libs --static abcd-io: $flags"
# shellcheck disable=SC2086  # the flags are words
g++ -std=c++20 -O1 -DABCD_CONSUMER_IO "$root/tests/consumer/main.cpp" $flags -o "$work/pkg-config-io-consumer"
"$work/pkg-config-io-consumer"

echo "== 3. add_subdirectory, shared libabcd, the library alone (no assimp, no nlohmann_json)"
cmake -S "$root/tests/consumer" -B "$work/subdirectory" -DABCD_CONSUMER_ROUTE=subdirectory \
      -DABCD_SOURCE_DIR="$root" -DBUILD_SHARED_LIBS=ON \
      -DCMAKE_DISABLE_FIND_PACKAGE_assimp=ON -DCMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=ON \
      > "$work/subdirectory.log" ||
    { cat "$work/subdirectory.log"; fail "add_subdirectory consumer does not configure"; }
# abcd leaves the parent's build type alone (the parent set none) and builds
# none of its programs or tests inside another project.
grep -qx 'CMAKE_BUILD_TYPE:STRING=' "$work/subdirectory/CMakeCache.txt" ||
    fail "abcd wrote a build type into the parent's cache: $(grep '^CMAKE_BUILD_TYPE' "$work/subdirectory/CMakeCache.txt")"
cmake --build "$work/subdirectory" -j "$jobs" > "$work/subdirectory-build.log" ||
    { tail -30 "$work/subdirectory-build.log"; fail "add_subdirectory consumer does not build"; }
for program in collide abcd-bench abcd-tests; do
    [ -z "$(find "$work/subdirectory" -name "$program" -type f)" ] || fail "built $program inside the parent project"
done
"$work/subdirectory/consumer"
grep -q "abcd::io: not built" "$work/subdirectory.log" || fail "abcd::io was built without assimp and nlohmann_json"
# Its libraries, read once: grep -q stops reading early, and ldd would then
# fail on a closed pipe (pipefail).
libraries=$(ldd "$work/subdirectory/consumer")
! grep -q assimp <<< "$libraries" || fail "the core library loads assimp"

lib=$(find "$work/subdirectory/abcd" -name 'libabcd.so.*.*.*' -type f | head -1)
[ -n "$lib" ] || fail "no versioned libabcd.so"
soname=$(readelf -d "$lib" | sed -n 's/.*Library soname: \[\(.*\)\]/\1/p')
echo "$(basename "$lib"): soname $soname"
[[ "$soname" =~ ^libabcd\.so\.[0-9]+\.[0-9]+$ ]] || fail "soname '$soname' is not libabcd.so.MAJOR.MINOR"
grep -q "$soname => " <<< "$libraries" || fail "the consumer does not load $soname"
# Every defined dynamic symbol is the public API: abcd:: names, their
# typeinfo and vtables. Nothing of the internals, std or the dependencies.
nm -D --defined-only -C "$lib" | sed 's/^[0-9a-f]* [A-Za-z] //' > "$work/symbols.txt"
others=$(grep -Ev '^((typeinfo|typeinfo name|vtable) for )?abcd::' "$work/symbols.txt" | grep -Ev '^ABCD_[0-9.]+$' || true)
[ -z "$others" ] || { echo "$others" | head -20; fail "libabcd exports symbols outside abcd::"; }
internal=$(grep -E '^((typeinfo|typeinfo name|vtable) for )?abcd::detail::' "$work/symbols.txt" || true)
[ -z "$internal" ] || { echo "$internal" | head -20; fail "libabcd exports abcd::detail"; }
echo "$(wc -l < "$work/symbols.txt") exported symbols, all abcd:: (public API); for example:"
head -5 "$work/symbols.txt" | sed 's/^/  /'
echo "consumer: all routes passed"
