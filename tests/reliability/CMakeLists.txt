# Reliability: fuzz harnesses (libFuzzer with clang: -DSTRAW_FUZZ=ON), corpus replay in every
# normal test run, the bad-input corpus.
set(FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
set(CORPUS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

# straw_fuzz_lib(LIB OUT): an instrumented copy LIB_fuzzcov of one of our libraries (and of the
# straw_* libraries it links), compiled with coverage and the sanitizers.  Without it only the
# harness itself is instrumented: libFuzzer gets no coverage feedback from the readers and ASan
# does not see their out-of-bounds accesses.
function(straw_fuzz_lib lib out)
  set(copy ${lib}_fuzzcov)
  if(NOT TARGET ${copy})
    get_target_property(srcs ${lib} SOURCES)
    get_target_property(dir ${lib} SOURCE_DIR)
    set(abs "")
    foreach(s ${srcs})
      if(IS_ABSOLUTE ${s})
        list(APPEND abs ${s})
      else()
        list(APPEND abs ${dir}/${s})
      endif()
    endforeach()
    add_library(${copy} STATIC EXCLUDE_FROM_ALL ${abs})
    get_target_property(inc ${lib} INCLUDE_DIRECTORIES)
    if(inc)
      target_include_directories(${copy} PUBLIC ${inc})
    endif()
    get_target_property(libs ${lib} LINK_LIBRARIES)
    set(deps "")
    foreach(l ${libs})
      if(l MATCHES "^straw_" AND TARGET ${l})
        straw_fuzz_lib(${l} dep)
        list(APPEND deps ${dep})
      elseif(l)
        list(APPEND deps ${l})
      endif()
    endforeach()
    target_link_libraries(${copy} PUBLIC ${deps})
    target_compile_options(${copy} PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
  endif()
  set(${out} ${copy} PARENT_SCOPE)
endfunction()

# straw_add_fuzz(NAME SOURCES ... LIBS ...): a replay test always; a libFuzzer binary with STRAW_FUZZ.
function(straw_add_fuzz name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(replay_${name} ${F_SOURCES} ${FUZZ_DIR}/replay_main.cpp)
  target_link_libraries(replay_${name} PRIVATE ${F_LIBS})
  target_compile_definitions(replay_${name} PRIVATE STRAW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME fuzz_replay_${name} COMMAND replay_${name} ${CORPUS_DIR}/${name})
  set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS quick)
  if(STRAW_FUZZ)
    add_executable(fuzz_${name} ${F_SOURCES})
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    set(libs "")
    foreach(l ${F_LIBS})
      straw_fuzz_lib(${l} copy)
      list(APPEND libs ${copy})
    endforeach()
    target_link_libraries(fuzz_${name} PRIVATE ${libs})
    target_compile_definitions(fuzz_${name} PRIVATE STRAW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endfunction()

straw_add_fuzz(case_file
  SOURCES ${FUZZ_DIR}/case_file_fuzz.cpp ${FUZZ_DIR}/fuzz_targets.cpp
  LIBS straw_case)

# The recording readers (one harness, the format detected from the content as in `straw diagnose`)
# and the series manifest with the recordings it names.
straw_add_fuzz(recording SOURCES ${FUZZ_DIR}/recording_fuzz.cpp LIBS straw_diagnosis)
straw_add_fuzz(series SOURCES ${FUZZ_DIR}/series_fuzz.cpp LIBS straw_diagnosis)

# The bad-input corpus (needs the full program: FE sections are validated by the FE reader).
if(STRAW_WITH_FEM)
  straw_add_test(test_bad_inputs SOURCES test_bad_inputs.cpp LIBS straw_case LABELS quick)
endif()
