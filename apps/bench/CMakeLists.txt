find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_executable(abcd-bench main.cpp volume_table.cpp)
target_link_libraries(abcd-bench PRIVATE abcd-bench-peers CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(abcd-bench PRIVATE ABCD_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_compile_options(abcd-bench PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
install(TARGETS abcd-bench)

# Resolution 0's cost model against measured times on this renderer
# (docs/settings.md, "The resolution"): reads the library's own model
# (lib/src/pipeline/resolution.hpp), so it links the static library's internals.
add_executable(abcd-calibrate calibrate.cpp)
# tests/support's meshes and poses (poses.hpp: fit; shapes.hpp: box_mesh).
target_include_directories(abcd-calibrate PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
target_link_libraries(abcd-calibrate PRIVATE abcd-bench-peers CLI11::CLI11)
target_compile_definitions(abcd-calibrate PRIVATE ABCD_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_compile_options(abcd-calibrate PRIVATE -Wall -Wextra -Wpedantic -Wshadow)

# Options::first_contact against the full query (docs/queries.md).
add_executable(abcd-early-exit early_exit.cpp)
target_link_libraries(abcd-early-exit PRIVATE abcd::io CLI11::CLI11)
target_compile_definitions(abcd-early-exit PRIVATE ABCD_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_compile_options(abcd-early-exit PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
