# libFuzzer harnesses (docs/fuzzing.md). The library itself is built with
# -fsanitize=fuzzer-no-link by the top-level CMakeLists.txt, so that its
# branches guide the fuzzer; only the harnesses get libFuzzer's main().
foreach(harness fuzz_mesh fuzz_scene)
  add_executable(${harness} ${harness}.cpp)
  target_link_libraries(${harness} PRIVATE abcd::abcd)
  target_compile_options(${harness} PRIVATE -fsanitize=fuzzer -Wall -Wextra)
  target_link_options(${harness} PRIVATE -fsanitize=fuzzer)
endforeach()
