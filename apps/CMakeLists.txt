find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_executable(collide collide/main.cpp collide/batch.cpp collide/cli.cpp collide/report.cpp collide/scene_run.cpp
               collide/picture.cpp collide/export.cpp)
# assimp directly too: collide writes --export files with assimp's exporter.
target_link_libraries(collide PRIVATE abcd::io CLI11::CLI11 nlohmann_json::nlohmann_json assimp::assimp)
target_compile_options(collide PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
# lib/src for io/strict_json.hpp alone: --batch lines are read with the scene
# files' strict JSON rules (header-only; collide links the public library).
target_include_directories(collide PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
install(TARGETS collide)

# The response example (docs/volume.md, "Pushing objects apart"); its test
# is in tests/CMakeLists.txt.
add_executable(abcd-push-apart push_apart/main.cpp)
target_link_libraries(abcd-push-apart PRIVATE abcd::io CLI11::CLI11)
# apps/bench for data_dir.hpp: the bundled bunny, installed or in the source tree.
target_include_directories(abcd-push-apart PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bench)
target_compile_definitions(abcd-push-apart PRIVATE ABCD_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_compile_options(abcd-push-apart PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
install(TARGETS abcd-push-apart)
