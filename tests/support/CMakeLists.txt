# What the tests and abcd-bench share, in one place that depends on the
# library alone: the peers (peer.hpp: FCL, Bullet and the exact CGAL
# reference, each as its users would use it), the exact oracles
# (reference.hpp: pairs; exact_volume.hpp: CGAL's corefinement volume) and
# the meshes and poses both place (poses.hpp, shapes.hpp).
# FCL's CMake package, not its pkg-config file: that one adds -std=c++11.
find_package(fcl 0.7 REQUIRED)
# Bullet's default (single-precision) build, the one its users link.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
find_package(CGAL REQUIRED)

add_library(abcd-bench-peers STATIC collect.cpp peer_fcl.cpp peer_bullet.cpp peer_exact.cpp exact_volume.cpp)
target_include_directories(abcd-bench-peers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(abcd-bench-peers PUBLIC ${ABCD_IO_INTERNAL} PRIVATE fcl PkgConfig::BULLET CGAL::CGAL
                      PkgConfig::abcd_gmp)
# poses.hpp names the data folders; so do the tests and the bench, which include it.
set(ABCD_SUPPORT_DIRS ABCD_DATA_DIR="${PROJECT_SOURCE_DIR}/data" ABCD_TESTMODELS_DIR="/usr/share/assimp/models")
target_compile_definitions(abcd-bench-peers PUBLIC ${ABCD_SUPPORT_DIRS})
target_compile_options(abcd-bench-peers PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
