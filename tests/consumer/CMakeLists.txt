# A consumer of abcd, built two ways by tests/consumer/run.sh:
#   -DABCD_CONSUMER_ROUTE=package      find_package(abcd) from an installed prefix
#   -DABCD_CONSUMER_ROUTE=subdirectory add_subdirectory(ABCD_SOURCE_DIR)
# It sets no C++ standard of its own: abcd::abcd must bring C++20. Where
# abcd::io was built it links that too (its spheres); a library-only abcd
# gives the core alone.
cmake_minimum_required(VERSION 3.22)
project(abcd-consumer LANGUAGES CXX)

set(ABCD_CONSUMER_ROUTE package CACHE STRING "package or subdirectory")
if(ABCD_CONSUMER_ROUTE STREQUAL "package")
  find_package(abcd 0.1 REQUIRED OPTIONAL_COMPONENTS io)
elseif(ABCD_CONSUMER_ROUTE STREQUAL "subdirectory")
  add_subdirectory(${ABCD_SOURCE_DIR} abcd)
else()
  message(FATAL_ERROR "ABCD_CONSUMER_ROUTE: package or subdirectory, not '${ABCD_CONSUMER_ROUTE}'")
endif()

add_executable(consumer main.cpp)
if(TARGET abcd::io)
  target_link_libraries(consumer PRIVATE abcd::io)
  target_compile_definitions(consumer PRIVATE ABCD_CONSUMER_IO)
else()
  target_link_libraries(consumer PRIVATE abcd::abcd)
endif()
