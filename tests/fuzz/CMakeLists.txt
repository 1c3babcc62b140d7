# libFuzzer harnesses (docs/fuzzing.md). The library itself is built with
# -fsanitize=fuzzer-no-link by the top-level CMakeLists.txt, so that its
# branches guide the fuzzer; only the harnesses get libFuzzer's main().
foreach(harness fuzz_mesh fuzz_scene)
  add_executable(${harness} ${harness}.cpp)
  target_link_libraries(${harness} PRIVATE abcd::io)
  target_compile_options(${harness} PRIVATE -fsanitize=fuzzer -Wall -Wextra)
  target_link_options(${harness} PRIVATE -fsanitize=fuzzer)
endforeach()

# Conservative mode against the exact reference (tests/support/reference.hpp: CGAL,
# headers and GMP); it runs queries, so it needs a GL context (llvmpipe).
find_package(CGAL REQUIRED)
add_executable(fuzz_collide fuzz_collide.cpp)
target_link_libraries(fuzz_collide PRIVATE abcd::io CGAL::CGAL PkgConfig::abcd_gmp)
target_include_directories(fuzz_collide PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
# tests/support/poses.hpp (included by reference.hpp) names the data folders.
target_compile_definitions(fuzz_collide PRIVATE ABCD_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
                           ABCD_TESTMODELS_DIR="/usr/share/assimp/models")
target_compile_options(fuzz_collide PRIVATE -fsanitize=fuzzer -Wall -Wextra)
target_link_options(fuzz_collide PRIVATE -fsanitize=fuzzer)
