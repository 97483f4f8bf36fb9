# The parsers' fuzz targets (issue 21): one per input a user names. Each is built with
# libFuzzer when FACSIMILE_FUZZ is on (clang; scripts/sanitize.sh fuzzes each for a
# bounded time on the seed corpus) and, in every build, as a replayer that runs the
# seeds and every input a fuzzer ever found once: the `<name>_fuzz` tests.
#
#   corpus/<name>/    the seeds the project ships
#   findings/<name>/  each input that crashed a fuzz target, kept once fixed

# facsimile_fuzz_target(NAME LIBRARIES ...)
function(facsimile_fuzz_target name)
  add_executable(${name}_fuzz ${name}_fuzz.cpp fuzz_input.cpp)
  target_include_directories(${name}_fuzz PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name}_fuzz PRIVATE ${ARGN})
  set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/findings/${name})
    list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/findings/${name})
  endif()
  if(FACSIMILE_FUZZ)
    target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
    # -runs=0: each input once, no fuzzing.
    add_test(NAME ${name}_fuzz COMMAND ${name}_fuzz -runs=0 ${inputs})
  else()
    target_sources(${name}_fuzz PRIVATE replay_main.cpp)
    add_test(NAME ${name}_fuzz COMMAND ${name}_fuzz ${inputs})
  endif()
  set_tests_properties(${name}_fuzz PROPERTIES LABELS "cpu;fuzz")
endfunction()

facsimile_fuzz_target(regions_json facsimile_motion)
facsimile_fuzz_target(pts facsimile_fit)
facsimile_fuzz_target(flo facsimile_flow)
facsimile_fuzz_target(glb facsimile_export)
facsimile_fuzz_target(image facsimile_io)
facsimile_fuzz_target(video facsimile_io)
