#!/usr/bin/env bash
# Builds the core library alone on a Debian 12 with none of assimp,
# nlohmann_json, FCL, Bullet and CGAL installed: a fresh debootstrap chroot
# with the core's build dependencies only (README, "Using abcd from your
# project"). As root; needs debootstrap and the Debian mirror.
# Usage: tools/library_only_chroot.sh [CHROOT_DIR] [LOG_DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
chroot_dir=${1:-/var/tmp/abcd-library-only}
logs=$(mkdir -p "${2:-$chroot_dir.logs}" && cd "${2:-$chroot_dir.logs}" && pwd)
core_packages=g++,cmake,make,pkg-config,libepoxy-dev,libegl-dev,libegl-mesa0,libgl1-mesa-dri,libglm-dev,libgmp-dev,libpng-dev
if [ ! -x "$chroot_dir/usr/bin/cmake" ]; then
    debootstrap --variant=minbase --include="$core_packages" bookworm "$chroot_dir" http://deb.debian.org/debian \
        > "$logs/debootstrap.log"
fi
rm -rf "$chroot_dir/src" && mkdir -p "$chroot_dir/src"
git -C "$root" ls-files -z | (cd "$root" && tar --null -T - -cf -) | tar -xf - -C "$chroot_dir/src"
chroot "$chroot_dir" /bin/bash -c '
    set -euo pipefail
    cd /src
    echo "== packages of abcd::io, the peers and the tests installed (none expected):"
    dpkg-query -W -f="\${Package}\n" | grep -E "^(libassimp|nlohmann|libfcl|libbullet|libcgal|catch2)" || echo none
    cmake -S . -B build-lib -DABCD_BUILD_APPS=OFF -DABCD_BUILD_BENCH=OFF -DABCD_BUILD_TESTS=OFF' 2>&1 | tee "$logs/configure.log"
chroot "$chroot_dir" /bin/bash -c 'cd /src && cmake --build build-lib -j"$(nproc)" && ls -l build-lib/libabcd.a' 2>&1 |
    tee "$logs/build.log"
echo "library_only_chroot: logs in $logs"
