# The benchmark's peers (peer.hpp): FCL, Bullet and the exact CGAL reference,
# each as its users would use it, for abcd-bench (main.cpp) and tests/test_peers.cpp.
# FCL's CMake package, not its pkg-config file: that one adds -std=c++11.
find_package(fcl 0.7 REQUIRED)
# Bullet's default (single-precision) build, the one its users link.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
find_package(CGAL REQUIRED)

add_library(abcd-bench-peers STATIC collect.cpp peer_fcl.cpp peer_bullet.cpp peer_exact.cpp exact_volume.cpp)
target_include_directories(abcd-bench-peers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # reference.hpp, the exact oracle
target_link_libraries(abcd-bench-peers PUBLIC ${ABCD_INTERNAL} PRIVATE fcl PkgConfig::BULLET CGAL::CGAL PkgConfig::abcd_gmp)
# reference.hpp brings the tests' mesh helpers (poses.hpp), which name these folders.
target_compile_definitions(abcd-bench-peers PRIVATE
  ABCD_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  ABCD_TESTMODELS_DIR="/usr/share/assimp/models")
target_compile_options(abcd-bench-peers PRIVATE -Wall -Wextra -Wpedantic -Wshadow)

if(NOT ABCD_BUILD_BENCH)
  return()
endif()
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_executable(abcd-bench main.cpp volume_table.cpp)
target_link_libraries(abcd-bench PRIVATE abcd-bench-peers CLI11::CLI11 nlohmann_json::nlohmann_json)
# The tests' shapes.hpp, for the volume table's boxes (box_mesh).
target_include_directories(abcd-bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(abcd-bench PRIVATE ABCD_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_compile_options(abcd-bench PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
install(TARGETS abcd-bench)

# Resolution 0's cost model against measured times on this renderer
# (docs/settings.md, "The resolution"): reads the library's own model
# (lib/src/resolution.hpp), so it links the static library's internals.
add_executable(abcd-calibrate calibrate.cpp)
# The tests' mesh helpers (poses.hpp: fit; shapes.hpp: box_mesh), which name these folders.
target_include_directories(abcd-calibrate PRIVATE ${PROJECT_SOURCE_DIR}/lib/src ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(abcd-calibrate PRIVATE ${ABCD_INTERNAL} CLI11::CLI11)
target_compile_definitions(abcd-calibrate PRIVATE ABCD_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  ABCD_DATA_DIR="${PROJECT_SOURCE_DIR}/data" ABCD_TESTMODELS_DIR="/usr/share/assimp/models")
target_compile_options(abcd-calibrate PRIVATE -Wall -Wextra -Wpedantic -Wshadow)

# Options::first_contact against the full query (docs/queries.md).
add_executable(abcd-early-exit early_exit.cpp)
target_link_libraries(abcd-early-exit PRIVATE abcd::abcd CLI11::CLI11)
target_compile_definitions(abcd-early-exit PRIVATE ABCD_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_compile_options(abcd-early-exit PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
