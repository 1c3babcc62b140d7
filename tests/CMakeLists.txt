find_package(Catch2 2 REQUIRED)
find_package(CGAL REQUIRED)          # exact reference: tests only, never linked into the library
find_package(nlohmann_json 3 REQUIRED)
include(Catch)

file(GLOB ABCD_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
# The hooks that look inside the stages, kept out of libabcd (inspect.cpp).
list(APPEND ABCD_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/inspect.cpp)
if(NOT TARGET collide)
  list(FILTER ABCD_TEST_SOURCES EXCLUDE REGEX "test_collide_(cli|picture|output)[.]cpp$")
endif()
# The tests' own shaders (tests/glsl: reading an A-buffer back), embedded in
# the tests only, beside the library's glsl/ files.
file(GLOB ABCD_TEST_SHADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/glsl/*.comp)
set(ABCD_TEST_SHADER_CPP ${CMAKE_CURRENT_BINARY_DIR}/test_shaders.cpp)
string(REPLACE ";" "|" abcd_test_shader_list "${ABCD_TEST_SHADERS}")
add_custom_command(
  OUTPUT ${ABCD_TEST_SHADER_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${ABCD_TEST_SHADER_CPP} "-DSHADERS=${abcd_test_shader_list}"
          -DFUNCTION=abcd::test::shader_sources -DPREFIX=tests/glsl/ -P ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  DEPENDS ${ABCD_TEST_SHADERS} ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
  COMMENT "Embedding the tests' GLSL shaders" VERBATIM)
list(APPEND ABCD_TEST_SOURCES ${ABCD_TEST_SHADER_CPP})
add_executable(abcd-tests ${ABCD_TEST_SOURCES})
# tests/support: the peers (test_peers.cpp), the exact oracles, the meshes and poses.
target_link_libraries(abcd-tests PRIVATE ${ABCD_IO_INTERNAL} Catch2::Catch2 CGAL::CGAL PkgConfig::abcd_gmp
                      PkgConfig::abcd_epoxy nlohmann_json::nlohmann_json abcd-bench-peers)
# Tests reach internal stages (the A-buffer, the reduction) through lib/src headers.
target_include_directories(abcd-tests PRIVATE ${PROJECT_SOURCE_DIR}/lib/src ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(abcd-tests PRIVATE -Wall -Wextra)
target_compile_definitions(abcd-tests PRIVATE ABCD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The command-line tests run collide, when it is built (ABCD_BUILD_APPS).
if(TARGET collide)
  target_compile_definitions(abcd-tests PRIVATE ABCD_COLLIDE_EXE="$<TARGET_FILE:collide>")
  add_dependencies(abcd-tests collide)
  # test_collide_picture.cpp reads collide's PNGs (libpng) and exports
  # (assimp), looking for the colours of abcd::palette (abcd/picture.hpp).
  pkg_check_modules(abcd_png REQUIRED IMPORTED_TARGET libpng)
  target_link_libraries(abcd-tests PRIVATE PkgConfig::abcd_png assimp::assimp)
endif()
# The default loop while working, `ctest -LE slow` (about a minute on two
# cores), leaves out the cases labelled slow: those tagged [slow], the
# soak, and on the paper's pipeline those tagged [slow-stencil]. The full
# suite (plain ctest, what CI runs) has them all.
catch_discover_tests(abcd-tests TEST_SPEC "~[slow]~[.]")  # [.]: hidden, run by hand (docs)
catch_discover_tests(abcd-tests TEST_SPEC "[slow]" PROPERTIES LABELS slow)
# The whole-pipeline cases once more on the paper's own pipeline (stencil
# routing, transform-feedback reduction): both A-buffers answer every case.
# Catch's specs: a comma is "or", tags side by side "and".
set(ABCD_STENCIL_TAGS "[e2e]" "[stability]" "[scene]~[cli]" "[world]" "[partition]")
set(ABCD_STENCIL_QUICK "")
set(ABCD_STENCIL_SLOW "")
foreach(tags IN LISTS ABCD_STENCIL_TAGS)
  list(APPEND ABCD_STENCIL_QUICK "${tags}~[slow]~[slow-stencil]")
  list(APPEND ABCD_STENCIL_SLOW "${tags}[slow]" "${tags}[slow-stencil]")
endforeach()
list(JOIN ABCD_STENCIL_QUICK "," ABCD_STENCIL_QUICK)
list(JOIN ABCD_STENCIL_SLOW "," ABCD_STENCIL_SLOW)
catch_discover_tests(abcd-tests TEST_SPEC "${ABCD_STENCIL_QUICK}" TEST_PREFIX "stencil: "
                     PROPERTIES ENVIRONMENT ABCD_TEST_PIPELINE=stencil+feedback)
catch_discover_tests(abcd-tests TEST_SPEC "${ABCD_STENCIL_SLOW}" TEST_PREFIX "stencil: "
                     PROPERTIES ENVIRONMENT ABCD_TEST_PIPELINE=stencil+feedback LABELS slow)

# A soak: one World over many frames of a deforming scene, its memory and GL
# objects flat and its pairs those of a fresh World (docs/robustness.md). The
# default loop runs 1,000 frames; tools/soak.sh runs 10,000 and charts them.
add_executable(abcd-soak soak.cpp)
target_link_libraries(abcd-soak PRIVATE ${ABCD_IO_INTERNAL} PkgConfig::abcd_epoxy)
set(ABCD_SOAK_TEST "soak: 1,000 frames of a deforming scene in one World")
add_test(NAME "${ABCD_SOAK_TEST}" COMMAND abcd-soak
         ${PROJECT_SOURCE_DIR}/data/scenes/b_deforming.json --frames 1000 --every 100)
set_tests_properties("${ABCD_SOAK_TEST}" PROPERTIES LABELS slow)

# A GLFW window's context (GLX on X11) adopted: the pair query finds what it
# finds on abcd's own EGL context and leaves the window's GL state as it was.
# Under a headless X server (xvfb-run, a second or two), or on $DISPLAY
# where xvfb-run is missing; exit 77 (skipped) with no X display at all.
find_package(glfw3 3.3 REQUIRED)
add_executable(abcd-glx-adopt glx_adopt.cpp)
target_link_libraries(abcd-glx-adopt PRIVATE ${ABCD_IO_INTERNAL} glfw PkgConfig::abcd_epoxy)
target_include_directories(abcd-glx-adopt PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
target_compile_options(abcd-glx-adopt PRIVATE -Wall -Wextra)
target_compile_definitions(abcd-glx-adopt PRIVATE ABCD_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
find_program(ABCD_XVFB_RUN xvfb-run)
set(ABCD_GLX_TEST "adopt: a GLFW window's GLX context")
if(ABCD_XVFB_RUN)
  add_test(NAME "${ABCD_GLX_TEST}" COMMAND ${ABCD_XVFB_RUN} -a -s "-screen 0 640x480x24" $<TARGET_FILE:abcd-glx-adopt>)
else()
  add_test(NAME "${ABCD_GLX_TEST}" COMMAND abcd-glx-adopt)
endif()
set_tests_properties("${ABCD_GLX_TEST}" PROPERTIES SKIP_RETURN_CODE 77)

# Every public header compiles by itself (one translation unit each, built
# with the tests), and so does the umbrella <abcd/abcd.hpp>.
file(GLOB ABCD_PUBLIC_HEADERS RELATIVE ${PROJECT_SOURCE_DIR}/lib/include CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/lib/include/abcd/*.hpp)
list(APPEND ABCD_PUBLIC_HEADERS abcd/version.hpp)
set(ABCD_HEADER_UNITS "")
foreach(header IN LISTS ABCD_PUBLIC_HEADERS)
  string(MAKE_C_IDENTIFIER "${header}" unit)
  set(file ${CMAKE_CURRENT_BINARY_DIR}/headers/${unit}.cpp)
  file(CONFIGURE OUTPUT ${file} CONTENT "#include <${header}>\n#include <${header}>  // and twice\n")
  list(APPEND ABCD_HEADER_UNITS ${file})
endforeach()
add_library(abcd-header-check OBJECT ${ABCD_HEADER_UNITS})
target_link_libraries(abcd-header-check PRIVATE abcd::io)
target_compile_options(abcd-header-check PRIVATE -Wall -Wextra -Werror)
add_dependencies(abcd-tests abcd-header-check)

# A view of a temporary mesh does not compile (World::add_view's deleted
# rvalue overload); the control, a named mesh, does.
set(ABCD_COMPILE_FLAGS -std=c++20 -fsyntax-only -I${PROJECT_SOURCE_DIR}/lib/include
    -I${PROJECT_BINARY_DIR}/generated/include)
add_test(NAME "World::add_view of a temporary mesh does not compile"
         COMMAND ${CMAKE_CXX_COMPILER} ${ABCD_COMPILE_FLAGS} ${CMAKE_CURRENT_SOURCE_DIR}/compile/add_view_temporary.cpp
         COMMAND_EXPAND_LISTS)
# Failing is not enough: it must fail on the deleted overload (GCC and clang word it so).
set_tests_properties("World::add_view of a temporary mesh does not compile" PROPERTIES PASS_REGULAR_EXPRESSION
                     "deleted (member )?function")
add_test(NAME "World::add_view of a named mesh compiles (the control)"
         COMMAND ${CMAKE_CXX_COMPILER} ${ABCD_COMPILE_FLAGS} -DABCD_LVALUE_CONTROL
                 ${CMAKE_CURRENT_SOURCE_DIR}/compile/add_view_temporary.cpp
         COMMAND_EXPAND_LISTS)

# The response example pushes two spheres apart; it fails itself where the
# upper bound is not zero within the frame cap or the volume rises by more
# than the previous frame's bracket width (apps/push_apart/main.cpp).
if(TARGET abcd-push-apart)
  add_test(NAME "push-apart: two spheres apart, rigidly" COMMAND abcd-push-apart --spheres --frames 60)
  add_test(NAME "push-apart: two spheres apart, vertex by vertex" COMMAND abcd-push-apart --spheres --deformable
           --both --frames 80)
endif()
