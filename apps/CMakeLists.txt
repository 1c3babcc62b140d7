find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_executable(collide collide/main.cpp collide/batch.cpp collide/cli.cpp collide/report.cpp collide/scene_run.cpp
               collide/picture.cpp collide/export.cpp)
# assimp directly too: collide writes --export files with assimp's exporter.
target_link_libraries(collide PRIVATE abcd::abcd CLI11::CLI11 nlohmann_json::nlohmann_json assimp::assimp)
target_compile_options(collide PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
# lib/src for strict_json.hpp alone: --batch lines are read with the scene
# files' strict JSON rules (header-only; collide links the public library).
target_include_directories(collide PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
install(TARGETS collide)
