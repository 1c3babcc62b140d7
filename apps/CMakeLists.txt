find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_executable(collide collide/main.cpp collide/batch.cpp collide/cli.cpp collide/report.cpp collide/scene_run.cpp)
target_link_libraries(collide PRIVATE abcd::abcd CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(collide PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
install(TARGETS collide)

