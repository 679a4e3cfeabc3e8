# Reliability: fuzz harnesses (libFuzzer with clang: -DSTRAW_FUZZ=ON), corpus replay in every
# normal test run, the bad-input corpus.
set(FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
set(CORPUS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

# straw_add_fuzz(NAME SOURCES ... LIBS ...): a replay test always; a libFuzzer binary with STRAW_FUZZ.
function(straw_add_fuzz name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(replay_${name} ${F_SOURCES} ${FUZZ_DIR}/replay_main.cpp)
  target_link_libraries(replay_${name} PRIVATE ${F_LIBS})
  add_test(NAME fuzz_replay_${name} COMMAND replay_${name} ${CORPUS_DIR}/${name})
  set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS quick)
  if(STRAW_FUZZ)
    add_executable(fuzz_${name} ${F_SOURCES})
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
  endif()
endfunction()

straw_add_fuzz(case_file
  SOURCES ${FUZZ_DIR}/case_file_fuzz.cpp ${FUZZ_DIR}/fuzz_targets.cpp
  LIBS straw_case)

# The bad-input corpus (needs the full program: FE sections are validated by the FE reader).
if(STRAW_WITH_FEM)
  straw_add_test(test_bad_inputs SOURCES test_bad_inputs.cpp LIBS straw_case LABELS quick)
endif()
