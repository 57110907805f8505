# tests/fuzz: the libFuzzer harnesses (CLSHADE_FUZZ=ON, clang only; the top-level
# CMakeLists.txt then builds all of clshade with -fsanitize=fuzzer-no-link,address,undefined)
# and one CTest test per harness that replays its seed corpus and its regression inputs
# (tests/fuzz/replay.sh), with whole allocation stacks so that lsan.supp's suppressions
# match. tests/fuzz/run.sh builds these and fuzzes for a while.
foreach(target scene jobs mesh texture)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE clshade_internal)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  add_test(NAME fuzz_regressions_${target}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/replay.sh $<TARGET_FILE:fuzz_${target}> ${target})
  set_tests_properties(fuzz_regressions_${target} PROPERTIES TIMEOUT 600
    ENVIRONMENT "ASAN_OPTIONS=fast_unwind_on_malloc=0;LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/sanitizers/lsan.supp:print_suppressions=0")
endforeach()
