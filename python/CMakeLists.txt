# The Python package `abcd` (docs/python.md): the extension abcd._abcd and
# the typed layer over it (abcd/__init__.py), put together in
# ${PROJECT_BINARY_DIR}/python/abcd so that PYTHONPATH=build/python finds
# it; setup.py builds this target for `pip install .`. ABCD_PYTHON_FOUND and
# Python3_EXECUTABLE come from the top-level CMakeLists.txt.
set(abcd_package_dir ${PROJECT_BINARY_DIR}/python/abcd)
pybind11_add_module(abcd_python MODULE abcd_module.cpp)
# The file name must be _abcd.<ext>: that is what `from . import _abcd` loads.
set_target_properties(abcd_python PROPERTIES OUTPUT_NAME _abcd LIBRARY_OUTPUT_DIRECTORY ${abcd_package_dir})
foreach(file IN ITEMS __init__.py py.typed)
  configure_file(abcd/${file} ${abcd_package_dir}/${file} COPYONLY)
endforeach()
# The static libabcd is position-independent (abcd_objects) and links in
# whole; with a shared libabcd the module needs it at run time (RPATH of the
# build tree, or the installed library).
target_link_libraries(abcd_python PRIVATE abcd::io)
target_compile_options(abcd_python PRIVATE -Wall -Wextra -Wshadow)

# Under the sanitizers (tools/sanitize.sh) the interpreter itself is not
# instrumented: ASan's runtime must be loaded first, with libstdc++ beside
# it (ASan finds the __cxa_throw it intercepts at start-up, and python3
# links no libstdc++), and LeakSanitizer stays off, since CPython keeps
# objects alive to its exit by design.
set(abcd_python_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
if(CMAKE_BUILD_TYPE STREQUAL "Asan")
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE abcd_libasan
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so OUTPUT_VARIABLE abcd_libstdcxx
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND abcd_python_env "LD_PRELOAD=${abcd_libasan}:${abcd_libstdcxx}" "ASAN_OPTIONS=detect_leaks=0")
endif()

# The extension's stub, _abcd.pyi, from the module just built: mypy's
# stubgen reads the signatures pybind11 writes (the types abcd_module.cpp
# names, NumPy's among them), so the stub cannot drift from the module.
# Debian's mypy is compiled: stubgen has no `python3 -m` entry, only main().
# Without mypy (Debian: python3-mypy) the package has no stub: its Python
# layer is still typed, the extension's classes are Any to a checker.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import mypy.stubgen" RESULT_VARIABLE abcd_stubgen_rc
                OUTPUT_QUIET ERROR_QUIET)
set(ABCD_PYTHON_STUBS OFF)
if(abcd_stubgen_rc EQUAL 0)
  set(ABCD_PYTHON_STUBS ON)
  add_custom_command(TARGET abcd_python POST_BUILD
                     COMMAND ${CMAKE_COMMAND} -E env ${abcd_python_env}
                             ${Python3_EXECUTABLE} -c "import sys, mypy.stubgen; sys.exit(mypy.stubgen.main())"
                             -q -m abcd._abcd -o ${PROJECT_BINARY_DIR}/python
                     COMMENT "stubgen: abcd/_abcd.pyi" VERBATIM)
else()
  message(STATUS "Python module: no .pyi stub: ${Python3_EXECUTABLE} has no mypy (Debian: python3-mypy)")
endif()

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
  install(TARGETS abcd_python LIBRARY DESTINATION ${ABCD_PYTHON_INSTALL_DIR}/abcd)
  install(FILES abcd/__init__.py abcd/py.typed DESTINATION ${ABCD_PYTHON_INSTALL_DIR}/abcd)
  if(ABCD_PYTHON_STUBS)
    install(FILES ${abcd_package_dir}/_abcd.pyi DESTINATION ${ABCD_PYTHON_INSTALL_DIR}/abcd)
  endif()
  # A shared libabcd: the installed module finds it from its own place.
  if(BUILD_SHARED_LIBS)
    file(RELATIVE_PATH abcd_module_to_lib /root/${ABCD_PYTHON_INSTALL_DIR}/abcd /root/${CMAKE_INSTALL_LIBDIR})
    set_target_properties(abcd_python PROPERTIES INSTALL_RPATH "$ORIGIN/${abcd_module_to_lib}")
  endif()
endif()

if(ABCD_BUILD_TESTS AND ABCD_PYTHON_STUBS)
  # The typed script passes mypy --strict against the package in the build
  # tree (its annotations and the generated stub), then runs.
  add_test(NAME "python: mypy --strict on python/tests/typed_use.py"
           COMMAND ${Python3_EXECUTABLE} -m mypy --strict --no-incremental ${CMAKE_CURRENT_SOURCE_DIR}/tests/typed_use.py)
  add_test(NAME "python: python/tests/typed_use.py runs"
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/typed_use.py)
  set_tests_properties("python: mypy --strict on python/tests/typed_use.py" "python: python/tests/typed_use.py runs"
                       PROPERTIES ENVIRONMENT "${abcd_python_env};ABCD_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
endif()

# `pip install .` as the README gives it, into a fresh environment under the
# build tree, then the README's example with its interpreter: a build of
# the library from nothing (2 to 3 minutes on 2 cores), so labelled slow
# (ctest -L slow runs it, ctest -LE slow leaves it out).
if(ABCD_BUILD_TESTS)
  add_test(NAME "python: pip install . into a fresh venv runs the README example"
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/pip_install_check.py ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR}/python-venv)
  set_tests_properties("python: pip install . into a fresh venv runs the README example" PROPERTIES
                       LABELS slow TIMEOUT 900)
endif()

if(ABCD_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest" RESULT_VARIABLE abcd_pytest_rc
                  OUTPUT_QUIET ERROR_QUIET)
  if(NOT abcd_pytest_rc EQUAL 0)
    message(WARNING "${Python3_EXECUTABLE} has no pytest (Debian: python3-pytest): the Python tests are not added")
  else()
    # The package from the build tree; collide (when built) for the check
    # against the C++ program's pairs; the bundled data.
    list(APPEND abcd_python_env "ABCD_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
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
