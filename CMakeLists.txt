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

set(ABCD_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(ABCD_TOP_LEVEL ON)
endif()
# A build type only for abcd's own build: inside another project (through
# add_subdirectory) the parent's cache is the parent's.
if(ABCD_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The library's targets carry their C++20 requirement (cxx_std_20 below);
# this sets it for abcd's own programs and tests.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(ABCD_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
endif()

# Independent of each other: any combination configures.
option(ABCD_BUILD_APPS "Build collide" ${ABCD_TOP_LEVEL})
option(ABCD_BUILD_BENCH "Build abcd-bench (needs FCL, Bullet, CGAL)" ${ABCD_TOP_LEVEL})
option(ABCD_BUILD_TESTS "Build the Catch2 tests (needs CGAL, FCL, Bullet)" ${ABCD_TOP_LEVEL})
option(ABCD_INSTALL "Install the library, its CMake package and pkg-config file" ${ABCD_TOP_LEVEL})
option(ABCD_BUILD_FUZZERS "Build the libFuzzer harnesses of tests/fuzz (clang only)" OFF)
# The standard switch; declared only here, never in a parent project's cache.
if(ABCD_TOP_LEVEL)
  option(BUILD_SHARED_LIBS "Build libabcd as a shared library" OFF)
endif()
# abcd::io (lib/src/io): mesh files through assimp, scene files through
# nlohmann_json, motion, tearing and the built-in shapes. The core library
# takes meshes as arrays and needs neither; io is built where both are
# found, and everything of abcd's own that reads files needs it.
find_package(assimp QUIET)
find_package(nlohmann_json 3 QUIET)
set(ABCD_IO_FOUND OFF)
if(assimp_FOUND AND nlohmann_json_FOUND)
  set(ABCD_IO_FOUND ON)
endif()
option(ABCD_BUILD_IO "Build abcd::io: mesh and scene files, shapes (needs assimp, nlohmann_json)" ${ABCD_IO_FOUND})
if(ABCD_BUILD_IO AND NOT ABCD_IO_FOUND)
  message(FATAL_ERROR "abcd::io needs assimp and nlohmann_json (Debian: libassimp-dev nlohmann-json3-dev), "
                      "and CMake did not find both")
endif()
if(NOT ABCD_BUILD_IO)
  foreach(part IN ITEMS APPS BENCH TESTS FUZZERS)
    if(ABCD_BUILD_${part})
      message(FATAL_ERROR "ABCD_BUILD_${part} needs abcd::io, which is not built: install assimp and nlohmann_json "
                          "(Debian: libassimp-dev nlohmann-json3-dev), or -DABCD_BUILD_${part}=OFF for the library alone")
    endif()
  endforeach()
  message(STATUS "abcd::io: not built (it needs assimp and nlohmann_json): the core library only")
endif()

# The Python module (python/, docs/python.md): on by default where pybind11
# and a Python 3 with NumPy are found, in abcd's own build; not with the
# fuzzers, whose instrumentation needs libFuzzer's runtime in the process.
set(ABCD_PYTHON_FOUND OFF)
if((ABCD_TOP_LEVEL AND ABCD_BUILD_IO AND NOT ABCD_BUILD_FUZZERS) OR ABCD_BUILD_PYTHON)
  # The interpreter whose NumPy the tests use. FindPython takes the first
  # python3 on PATH, which may be a build without NumPy (pyenv's): then the
  # system one. -DPython3_EXECUTABLE=... chooses another.
  if(NOT DEFINED Python3_EXECUTABLE)
    find_program(abcd_python3 NAMES python3 NO_CACHE)
    foreach(candidate IN ITEMS ${abcd_python3} /usr/bin/python3)
      execute_process(COMMAND ${candidate} -c "import numpy" RESULT_VARIABLE abcd_numpy_rc OUTPUT_QUIET ERROR_QUIET)
      if(abcd_numpy_rc EQUAL 0)
        set(Python3_EXECUTABLE ${candidate})
        break()
      endif()
    endforeach()
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
  # After Python3: pybind11 then uses it instead of its own, older search.
  if(Python3_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(ABCD_PYTHON_FOUND ON)
    message(STATUS "Python module: pybind11 ${pybind11_VERSION}, ${Python3_EXECUTABLE} ${Python3_VERSION}")
  elseif(NOT Python3_FOUND)
    message(STATUS "Python module: not built: no Python 3 with its headers and NumPy (tried "
                   "'${Python3_EXECUTABLE}'; Debian: python3-dev python3-numpy)")
  else()
    message(STATUS "Python module: not built: no pybind11 (Debian: pybind11-dev)")
  endif()
endif()
option(ABCD_BUILD_PYTHON "Build the Python module (needs pybind11, Python 3 with NumPy)"
       ${ABCD_PYTHON_FOUND})
if(ABCD_BUILD_PYTHON AND NOT ABCD_BUILD_IO)
  message(FATAL_ERROR "ABCD_BUILD_PYTHON needs abcd::io (assimp, nlohmann_json), which is not built")
endif()
if(ABCD_BUILD_PYTHON AND NOT ABCD_PYTHON_FOUND)
  message(FATAL_ERROR "ABCD_BUILD_PYTHON needs pybind11 and Python 3 with its development files and NumPy "
                      "(Debian: pybind11-dev python3-dev python3-numpy); found: Python3 ${Python3_FOUND} "
                      "(${Python3_EXECUTABLE}), pybind11 ${pybind11_FOUND}")
endif()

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

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
# Prefixed names, so that neither these nor the lookups that abcdConfig.cmake
# repeats for a static consumer clash with the consumer's own.
pkg_check_modules(abcd_epoxy REQUIRED IMPORTED_TARGET epoxy)
find_package(glm REQUIRED)
pkg_check_modules(abcd_gmp REQUIRED IMPORTED_TARGET gmp gmpxx)
pkg_check_modules(abcd_png REQUIRED IMPORTED_TARGET libpng)  # abcd::write_png

# --- shaders, embedded as string literals so an installed program needs no files
file(GLOB ABCD_SHADERS CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/glsl/*.vert ${PROJECT_SOURCE_DIR}/glsl/*.geom
     ${PROJECT_SOURCE_DIR}/glsl/*.frag ${PROJECT_SOURCE_DIR}/glsl/*.comp
     ${PROJECT_SOURCE_DIR}/glsl/*.glsl   # .glsl: shared declarations, #include-d
     ${PROJECT_SOURCE_DIR}/glsl/*.h)     # .h: shared with the C++ side too
set(ABCD_SHADER_CPP ${PROJECT_BINARY_DIR}/generated/shaders.cpp)
string(REPLACE ";" "|" ABCD_SHADER_LIST "${ABCD_SHADERS}")
add_custom_command(
  OUTPUT ${ABCD_SHADER_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${ABCD_SHADER_CPP} "-DSHADERS=${ABCD_SHADER_LIST}"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  DEPENDS ${ABCD_SHADERS} ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  COMMENT "Embedding GLSL shaders" VERBATIM)

# --- the libraries
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/generated/include/abcd/version.hpp @ONLY)
# The core: the public API's definitions (lib/src/*.cpp) and the stages
# (pipeline/, volume/, gl/, exact/, picture/); lib/src/io is abcd::io's.
file(GLOB ABCD_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/src/*.cpp
     ${PROJECT_SOURCE_DIR}/lib/src/pipeline/*.cpp ${PROJECT_SOURCE_DIR}/lib/src/volume/*.cpp
     ${PROJECT_SOURCE_DIR}/lib/src/gl/*.cpp ${PROJECT_SOURCE_DIR}/lib/src/exact/*.cpp
     ${PROJECT_SOURCE_DIR}/lib/src/picture/*.cpp)
file(GLOB ABCD_IO_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/src/io/*.cpp)
# The public headers of abcd::io; every other one is the core's.
set(ABCD_IO_HEADERS mesh_file.hpp scene.hpp shapes.hpp)

# The objects once, for the libraries and for the tests, which reach
# internal stages that a shared library does not export. Private headers
# are named from lib/src (#include "pipeline/pcs.hpp").
function(abcd_objects target)
  add_library(${target} OBJECT ${ARGN})
  target_include_directories(${target}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/lib/include>
           $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated/include>
    PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
  # Position-independent: a static library links into plugins and Python
  # extensions too. Hidden by default: only ABCD_API declarations are exported.
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON
                        CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
endfunction()
abcd_objects(abcd_objects ${ABCD_SOURCES} ${ABCD_SHADER_CPP})
# dlopen (CMAKE_DL_LIBS): a GLX context is asked for only where the process has loaded libGLX.
set(ABCD_CORE_PRIVATE PkgConfig::abcd_epoxy PkgConfig::abcd_gmp PkgConfig::abcd_png ${CMAKE_DL_LIBS})
target_link_libraries(abcd_objects PUBLIC glm::glm PRIVATE ${ABCD_CORE_PRIVATE})

# What a library's users see: the headers, C++20, GLM (and for io the
# core); the rest is private.
function(abcd_usage target)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/lib/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_link_libraries(${target} PUBLIC glm::glm ${ARGN})
endfunction()
add_library(abcd $<TARGET_OBJECTS:abcd_objects>)
add_library(abcd::abcd ALIAS abcd)
abcd_usage(abcd PRIVATE ${ABCD_CORE_PRIVATE})
# The tests and the benchmark's peers reach internal stages: with a shared
# libabcd, which exports none, they link a static copy of the same objects.
if(BUILD_SHARED_LIBS)
  add_library(abcd_static STATIC $<TARGET_OBJECTS:abcd_objects>)
  abcd_usage(abcd_static PRIVATE ${ABCD_CORE_PRIVATE})
  set(ABCD_INTERNAL abcd_static)
else()
  set(ABCD_INTERNAL abcd)
endif()
# 0.x: every minor version may change the ABI, so the soname carries it.
set_target_properties(abcd PROPERTIES VERSION ${PROJECT_VERSION}
                      SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})

if(ABCD_BUILD_IO)
  abcd_objects(abcd_io_objects ${ABCD_IO_SOURCES})
  target_link_libraries(abcd_io_objects PUBLIC glm::glm PRIVATE assimp::assimp nlohmann_json::nlohmann_json)
  add_library(abcd_io $<TARGET_OBJECTS:abcd_io_objects>)
  add_library(abcd::io ALIAS abcd_io)
  abcd_usage(abcd_io PUBLIC abcd PRIVATE assimp::assimp nlohmann_json::nlohmann_json)
  set_target_properties(abcd_io PROPERTIES EXPORT_NAME io OUTPUT_NAME abcd-io VERSION ${PROJECT_VERSION}
                        SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  # With a shared build, the internal users' io goes with their static core
  # (one copy of the core in a process).
  if(BUILD_SHARED_LIBS)
    add_library(abcd_io_static STATIC $<TARGET_OBJECTS:abcd_io_objects>)
    abcd_usage(abcd_io_static PUBLIC abcd_static PRIVATE assimp::assimp nlohmann_json::nlohmann_json)
    set(ABCD_IO_INTERNAL abcd_io_static)
  else()
    set(ABCD_IO_INTERNAL abcd_io)
  endif()
endif()
if(BUILD_SHARED_LIBS)
  foreach(target IN ITEMS abcd abcd_io)
    if(TARGET ${target})
      target_link_options(${target} PRIVATE "LINKER:--version-script=${PROJECT_SOURCE_DIR}/cmake/abcd.map"
                          "LINKER:--no-undefined")
      set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${PROJECT_SOURCE_DIR}/cmake/abcd.map)
    endif()
  endforeach()
endif()

# --- installation: headers, library, CMake package, pkg-config file, data
if(ABCD_INSTALL)
  include(CMakePackageConfigHelpers)
  install(TARGETS abcd EXPORT abcdTargets)
  # The core's headers, and io's only with io.
  set(abcd_header_exclude "")
  foreach(header IN LISTS ABCD_IO_HEADERS)
    list(APPEND abcd_header_exclude PATTERN ${header} EXCLUDE)
  endforeach()
  install(DIRECTORY lib/include/abcd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} ${abcd_header_exclude})
  if(ABCD_BUILD_IO)
    install(TARGETS abcd_io EXPORT abcdTargets)
    list(TRANSFORM ABCD_IO_HEADERS PREPEND lib/include/abcd/ OUTPUT_VARIABLE abcd_io_header_paths)
    install(FILES ${abcd_io_header_paths} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/abcd)
  endif()
  install(FILES ${PROJECT_BINARY_DIR}/generated/include/abcd/version.hpp
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/abcd)
  set(ABCD_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/abcd)
  install(EXPORT abcdTargets NAMESPACE abcd:: DESTINATION ${ABCD_CMAKE_DIR})
  configure_package_config_file(cmake/abcdConfig.cmake.in ${PROJECT_BINARY_DIR}/abcdConfig.cmake
                                INSTALL_DESTINATION ${ABCD_CMAKE_DIR})
  # 0.x: a consumer asking for 0.1 gets 0.1.y only.
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/abcdConfigVersion.cmake
                                   COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/abcdConfig.cmake ${PROJECT_BINARY_DIR}/abcdConfigVersion.cmake
          DESTINATION ${ABCD_CMAKE_DIR})
  # Relocatable: the prefix is found from the .pc file's own place, so that
  # `cmake --install build --prefix P` gives a P/.../abcd.pc that names P.
  file(RELATIVE_PATH ABCD_PC_TO_PREFIX /root/${CMAKE_INSTALL_LIBDIR}/pkgconfig /root)
  configure_file(cmake/abcd.pc.in ${PROJECT_BINARY_DIR}/abcd.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/abcd.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
  if(ABCD_BUILD_IO)
    configure_file(cmake/abcd-io.pc.in ${PROJECT_BINARY_DIR}/abcd-io.pc @ONLY)
    install(FILES ${PROJECT_BINARY_DIR}/abcd-io.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
  endif()
  # The bundled mesh and scenes, for the installed programs (apps/bench/data_dir.hpp).
  install(FILES data/bunny.obj DESTINATION ${CMAKE_INSTALL_DATADIR}/abcd)
  install(DIRECTORY data/scenes DESTINATION ${CMAKE_INSTALL_DATADIR}/abcd)
  # The licence and the user-facing documents, in share/doc/abcd (named here:
  # CMAKE_INSTALL_DOCDIR may be a parent project's, cached before abcd's).
  install(FILES LICENSE README.md CHANGELOG.md CONTRIBUTING.md
          DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/doc/abcd)
  # docs/ beside README.md, so that the installed README's links and the
  # docs/*.md that collide --help and the headers name are there too.
  install(DIRECTORY docs DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/doc/abcd)
endif()

if(ABCD_BUILD_APPS)
  add_subdirectory(apps)
endif()
# The benchmark's peers (FCL, Bullet, the exact reference) serve the tests too.
if(ABCD_BUILD_BENCH OR ABCD_BUILD_TESTS)
  add_subdirectory(tests/support)
endif()
if(ABCD_BUILD_BENCH)
  add_subdirectory(apps/bench)
endif()
if(ABCD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ABCD_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
if(ABCD_BUILD_PYTHON)
  add_subdirectory(python)
endif()
# collide's man page (help2man) and the API reference (Doxygen, the docs target).
include(cmake/docs.cmake)
