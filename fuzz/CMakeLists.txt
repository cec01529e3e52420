# Fuzz harnesses of magadcs's readers (docs/robustness.md, "Fuzzing").
#
# - MAGADCS_FUZZ=ON (clang): one libFuzzer program fuzz_<harness> per harness, everything built
#   with -fsanitize=fuzzer-no-link,address,undefined (top-level CMakeLists.txt).
# - MAGADCS_BUILD_TESTS=ON (any compiler, the normal build): magadcs_fuzz_replay, which runs
#   every stored input of corpus/<harness>/ (the minimised corpus) and regressions/<harness>/
#   (the inputs that found a defect, each named after it) through its harness; ctest runs it
#   for each harness (label fuzz-replay), in the Release and the ASan + UBSan phase of
#   tools/test.sh.
set(magadcs_fuzz_harnesses coefficients scenario requirements field_csv tle)
set(magadcs_fuzz_sources common.cpp coefficients.cpp scenario.cpp field_csv.cpp tle.cpp)

if(MAGADCS_FUZZ)
  add_library(magadcs_fuzz_harnesses STATIC ${magadcs_fuzz_sources})
  target_link_libraries(magadcs_fuzz_harnesses PUBLIC magadcs magadcs_field_cli magadcs_options)
  foreach(h IN LISTS magadcs_fuzz_harnesses)
    add_executable(fuzz_${h} libfuzzer_main.cpp)
    target_compile_definitions(fuzz_${h} PRIVATE MAGADCS_FUZZ_HARNESS=${h})
    target_link_libraries(fuzz_${h} PRIVATE magadcs_fuzz_harnesses)
    target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${h} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  endforeach()
elseif(MAGADCS_BUILD_TESTS)
  add_executable(magadcs_fuzz_replay replay_main.cpp ${magadcs_fuzz_sources})
  target_link_libraries(magadcs_fuzz_replay PRIVATE magadcs magadcs_field_cli magadcs_options)
  foreach(h IN LISTS magadcs_fuzz_harnesses)
    set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${h})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${h})
      list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${h})
    endif()
    add_test(NAME fuzz_replay.${h} COMMAND magadcs_fuzz_replay ${h} ${inputs})
    set_tests_properties(fuzz_replay.${h} PROPERTIES LABELS fuzz-replay TIMEOUT 120)
  endforeach()
endif()
