cmake_minimum_required(VERSION 3.22)
# Sanitizer build type: cmake -DCMAKE_BUILD_TYPE=Asan (tools/sanitize.sh).
# The *_INIT values must be set before project(): project() itself creates
# the CMAKE_*_FLAGS_<CONFIG> cache entries of the build type, from these, and
# a later set(... CACHE) leaves such an entry as it is (empty). A -D on the
# command line still overrides them.
set(ABCD_SANITIZE "-fsanitize=address,undefined")
set(CMAKE_CXX_FLAGS_ASAN_INIT "-O1 -g ${ABCD_SANITIZE} -fno-omit-frame-pointer")
set(CMAKE_EXE_LINKER_FLAGS_ASAN_INIT "${ABCD_SANITIZE}")
set(CMAKE_SHARED_LINKER_FLAGS_ASAN_INIT "${ABCD_SANITIZE}")
project(abcd VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "A-buffer collision detection for triangle meshes on OpenGL 4.5")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

set(ABCD_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(ABCD_TOP_LEVEL ON)
endif()
option(ABCD_BUILD_APPS "Build collide" ${ABCD_TOP_LEVEL})
option(ABCD_BUILD_TESTS "Build the Catch2 tests" ${ABCD_TOP_LEVEL})
option(ABCD_BUILD_FUZZERS "Build the libFuzzer harnesses of tests/fuzz (clang only)" OFF)
if(ABCD_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ABCD_BUILD_FUZZERS needs clang for libFuzzer: CXX=clang++ cmake ...")
  endif()
  # Everything, the library included: its coverage guides the fuzzer and the
  # sanitizers check it. UBSan must abort, or libFuzzer never sees a finding.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
find_package(glm REQUIRED)
find_package(assimp REQUIRED)
pkg_check_modules(GMP REQUIRED IMPORTED_TARGET gmp gmpxx)
find_package(nlohmann_json 3 REQUIRED)   # scene files

# --- shaders, embedded as string literals so an installed program needs no files
file(GLOB ABCD_SHADERS CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/glsl/*.vert ${PROJECT_SOURCE_DIR}/glsl/*.geom
     ${PROJECT_SOURCE_DIR}/glsl/*.frag ${PROJECT_SOURCE_DIR}/glsl/*.comp
     ${PROJECT_SOURCE_DIR}/glsl/*.glsl)  # .glsl: shared declarations, #include-d
set(ABCD_SHADER_CPP ${PROJECT_BINARY_DIR}/generated/shaders.cpp)
string(REPLACE ";" "|" ABCD_SHADER_LIST "${ABCD_SHADERS}")
add_custom_command(
  OUTPUT ${ABCD_SHADER_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${ABCD_SHADER_CPP} "-DSHADERS=${ABCD_SHADER_LIST}"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  DEPENDS ${ABCD_SHADERS} ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  COMMENT "Embedding GLSL shaders" VERBATIM)

# --- the library
file(GLOB ABCD_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/src/*.cpp)
add_library(abcd ${ABCD_SOURCES} ${ABCD_SHADER_CPP})
add_library(abcd::abcd ALIAS abcd)
target_include_directories(abcd
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/lib/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
target_link_libraries(abcd PUBLIC glm::glm PRIVATE PkgConfig::EPOXY assimp::assimp PkgConfig::GMP
                      nlohmann_json::nlohmann_json)
target_compile_options(abcd PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# KHR_debug output reaches the log in debug builds only.
target_compile_definitions(abcd PRIVATE $<$<CONFIG:Debug,Asan>:ABCD_GL_DEBUG=1>)

include(GNUInstallDirs)
install(TARGETS abcd EXPORT abcdTargets)
install(DIRECTORY lib/include/abcd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT abcdTargets NAMESPACE abcd:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/abcd)

if(ABCD_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(ABCD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ABCD_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
