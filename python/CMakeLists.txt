# The Python module `abcd` (docs/python.md), built into ${PROJECT_BINARY_DIR}/python
# so that PYTHONPATH=build/python finds it. ABCD_PYTHON_FOUND and
# Python3_EXECUTABLE come from the top-level CMakeLists.txt.
pybind11_add_module(abcd_python MODULE abcd_module.cpp)
# The module's file name must be abcd.<ext>: that is what `import abcd` loads.
set_target_properties(abcd_python PROPERTIES OUTPUT_NAME abcd
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
# The static libabcd is position-independent (abcd_objects) and links in
# whole; with a shared libabcd the module needs it at run time (RPATH of the
# build tree, or the installed library).
target_link_libraries(abcd_python PRIVATE abcd::abcd)
target_compile_options(abcd_python PRIVATE -Wall -Wextra -Wshadow)

if(ABCD_INSTALL)
  # Relative to CMAKE_INSTALL_PREFIX, so that `cmake --install build --prefix
  # P` stays inside P: the interpreter's own site directory relative to its
  # prefix (P/lib/python3.11/site-packages). Debian's python3 reads
  # <prefix>/lib/python3.11/dist-packages under both /usr and /usr/local instead (its
  # sysconfig names /usr/local even for /usr), so that one there.
  if(NOT DEFINED ABCD_PYTHON_INSTALL_DIR)
    execute_process(
      COMMAND ${Python3_EXECUTABLE} -c
              "import sys, sysconfig, os; print(os.path.relpath(sysconfig.get_path('platlib'), sys.prefix))"
      OUTPUT_VARIABLE abcd_python_site OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE abcd_python_rc)
    set(abcd_python_lib lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR})
    if(abcd_python_site MATCHES "dist-packages$")
      set(abcd_python_site ${abcd_python_lib}/dist-packages)
    elseif(NOT abcd_python_rc EQUAL 0 OR abcd_python_site STREQUAL "" OR abcd_python_site MATCHES "^[.][.]")
      set(abcd_python_site ${abcd_python_lib}/site-packages)
    endif()
    set(ABCD_PYTHON_INSTALL_DIR ${abcd_python_site} CACHE PATH
        "Where the Python module is installed, relative to CMAKE_INSTALL_PREFIX")
  endif()
  install(TARGETS abcd_python LIBRARY DESTINATION ${ABCD_PYTHON_INSTALL_DIR})
  # A shared libabcd: the installed module finds it from its own place.
  if(BUILD_SHARED_LIBS)
    file(RELATIVE_PATH abcd_module_to_lib /root/${ABCD_PYTHON_INSTALL_DIR} /root/${CMAKE_INSTALL_LIBDIR})
    set_target_properties(abcd_python PROPERTIES INSTALL_RPATH "$ORIGIN/${abcd_module_to_lib}")
  endif()
endif()

if(ABCD_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest" RESULT_VARIABLE abcd_pytest_rc
                  OUTPUT_QUIET ERROR_QUIET)
  if(NOT abcd_pytest_rc EQUAL 0)
    message(WARNING "${Python3_EXECUTABLE} has no pytest (Debian: python3-pytest): the Python tests are not added")
  else()
    # The module from the build tree; collide (when built) for the check
    # against the C++ program's pairs; the bundled data.
    set(abcd_python_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "ABCD_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
    # Under the sanitizers (tools/sanitize.sh) the interpreter itself is not
    # instrumented: ASan's runtime must be loaded first, with libstdc++
    # beside it (ASan finds the __cxa_throw it intercepts at start-up, and
    # python3 links no libstdc++), and LeakSanitizer stays off, since
    # CPython keeps objects alive to its exit by design.
    if(CMAKE_BUILD_TYPE STREQUAL "Asan")
      execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE abcd_libasan
                      OUTPUT_STRIP_TRAILING_WHITESPACE)
      execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so OUTPUT_VARIABLE abcd_libstdcxx
                      OUTPUT_STRIP_TRAILING_WHITESPACE)
      list(APPEND abcd_python_env "LD_PRELOAD=${abcd_libasan}:${abcd_libstdcxx}" "ASAN_OPTIONS=detect_leaks=0")
    endif()
    if(TARGET collide)
      list(APPEND abcd_python_env "ABCD_COLLIDE_EXE=$<TARGET_FILE:collide>")
    endif()
    add_test(NAME "python: pytest python/tests"
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties("python: pytest python/tests" PROPERTIES ENVIRONMENT "${abcd_python_env}")
    # The Python module's pairs on the bundled pair are collide --json's,
    # as one `python3 -c`: the same meshes, B's pose built here from the
    # same rotation and translation (collide: --translate-b after --rotate-b).
    if(TARGET collide)
      string(CONCAT abcd_one_liner
          "import abcd, json, os, subprocess, numpy as np; "
          "d = os.environ['ABCD_DATA_DIR'] + '/bunny.obj'; "
          "cli = json.loads(subprocess.run([os.environ['ABCD_COLLIDE_EXE'], d, d, '--rotate-b', '40,0,1,0', "
          "'--translate-b', '0.4,0.05,0.1', '--json'], check=True, capture_output=True, text=True).stdout); "
          "v, t = abcd.load_mesh(d); c, s = np.cos(np.radians(40)), np.sin(np.radians(40)); "
          "pose_b = np.array([[c, 0, s, 0.4], [0, 1, 0, 0.05], [-s, 0, c, 0.1], [0, 0, 0, 1]]); "
          "r = abcd.Detector(abcd.Context()).collide(v, t, None, v, t, pose_b); "
          "assert np.allclose(pose_b.ravel(), cli['pose_b'], rtol=0, atol=1e-12), 'pose differs'; "
          "assert len(cli['pairs']) > 0 and r.pairs.tolist() == cli['pairs'], (len(r.pairs), len(cli['pairs'])); "
          "print(len(r.pairs), 'pairs, the same as collide --json')")
      add_test(NAME "python: python3 -c on the bunny pair gives collide --json's pairs"
               COMMAND ${Python3_EXECUTABLE} -c "${abcd_one_liner}")
      set_tests_properties("python: python3 -c on the bunny pair gives collide --json's pairs"
                           PROPERTIES ENVIRONMENT "${abcd_python_env}")
    endif()
  endif()
endif()
