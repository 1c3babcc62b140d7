find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_executable(collide collide.cpp)
target_link_libraries(collide PRIVATE abcd::abcd CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(collide PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
install(TARGETS collide)

add_subdirectory(bench)  # the benchmark's peers: FCL, Bullet, the exact reference
