# Documents made from the build: collide's man page from its own --help and
# --version (help2man), and the API reference from the public headers
# (Doxygen). Included by the top-level CMakeLists.txt after the programs and
# the tests, so that `collide` and enable_testing() are known here.

# --- collide.1: built with collide (part of the default build), installed
# beside it, and checked by a test. help2man strips the program's folder
# from its usage line, so the page says `collide`.
if(TARGET collide)
  find_program(ABCD_HELP2MAN help2man)
  if(ABCD_HELP2MAN)
    set(ABCD_MAN_PAGE ${PROJECT_BINARY_DIR}/man/collide.1)
    add_custom_command(
      OUTPUT ${ABCD_MAN_PAGE}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/man
      COMMAND ${ABCD_HELP2MAN} --no-info --section=1
              "--name=find the triangle pairs where two meshes collide, on OpenGL 4.5 (headless EGL)"
              --include=${PROJECT_SOURCE_DIR}/cmake/collide.h2m
              --output=${ABCD_MAN_PAGE} $<TARGET_FILE:collide>
      DEPENDS collide ${PROJECT_SOURCE_DIR}/cmake/collide.h2m
      COMMENT "Making collide.1 from collide --help (help2man)" VERBATIM)
    add_custom_target(collide-man ALL DEPENDS ${ABCD_MAN_PAGE})
    # OPTIONAL: an install after a build of other targets only has no page.
    install(FILES ${ABCD_MAN_PAGE} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 OPTIONAL)
    if(ABCD_BUILD_TESTS)
      # Fails when the page lacks an option that --help lists, names another
      # version, or is not valid roff for man (cmake/check_man_page.cmake).
      find_program(ABCD_MAN man)
      add_test(NAME "collide.1: every --help option, the version, rendered by man"
               COMMAND ${CMAKE_COMMAND} -DPAGE=${ABCD_MAN_PAGE} -DCOLLIDE=$<TARGET_FILE:collide>
                       -DMAN=${ABCD_MAN} -P ${PROJECT_SOURCE_DIR}/cmake/check_man_page.cmake)
    endif()
  else()
    message(STATUS "collide.1: not made: no help2man (Debian: help2man)")
  endif()
endif()

# --- the API reference: `cmake --build build --target docs`, not part of the
# default build; <build>/docs/api/html/index.html. Fails on any doxygen
# warning (cmake/Doxyfile.in says which ones it prints). Only in abcd's own
# build: a parent project may have a docs target of its own.
if(NOT ABCD_TOP_LEVEL)
  return()
endif()
find_program(ABCD_DOXYGEN doxygen)
if(ABCD_DOXYGEN)
  configure_file(${PROJECT_SOURCE_DIR}/cmake/Doxyfile.in ${PROJECT_BINARY_DIR}/docs/Doxyfile @ONLY)
  file(GLOB ABCD_DOC_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lib/include/abcd/*.hpp)
  # A stamp written only when doxygen succeeds: a failed run, which still
  # writes its pages, is run again by the next build.
  set(ABCD_DOC_STAMP ${PROJECT_BINARY_DIR}/docs/api.stamp)
  add_custom_command(
    OUTPUT ${ABCD_DOC_STAMP}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${PROJECT_BINARY_DIR}/docs/api
    COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/docs/api
    COMMAND ${ABCD_DOXYGEN} ${PROJECT_BINARY_DIR}/docs/Doxyfile
    COMMAND ${CMAKE_COMMAND} -E touch ${ABCD_DOC_STAMP}
    DEPENDS ${ABCD_DOC_HEADERS} ${PROJECT_BINARY_DIR}/docs/Doxyfile
            ${PROJECT_BINARY_DIR}/generated/include/abcd/version.hpp
    COMMENT "API reference (Doxygen): ${PROJECT_BINARY_DIR}/docs/api/html/index.html" VERBATIM)
  add_custom_target(docs DEPENDS ${ABCD_DOC_STAMP})
else()
  message(STATUS "API reference: not made: no doxygen (Debian: doxygen); the docs target says so")
  add_custom_target(docs
    COMMAND ${CMAKE_COMMAND} -E echo "docs: doxygen was not found when this build was configured (Debian: doxygen)"
    COMMAND ${CMAKE_COMMAND} -E false VERBATIM)
endif()
