# Sanitizer and fuzzing instrumentation of the whole build (the "sanitize" preset,
# docs/testing-robustness.md):
#   DTMPC_SANITIZE  a -fsanitize= list, e.g. "address,undefined": every target is
#                   compiled and linked with it; UBSan aborts on the first finding.
#   DTMPC_FUZZ      clang only: every target also gets libFuzzer's coverage
#                   instrumentation (-fsanitize=fuzzer-no-link) and tests/fuzz/ adds
#                   the libFuzzer targets (linked with -fsanitize=fuzzer).
set(DTMPC_SANITIZE "" CACHE STRING "Sanitizers for every target (-fsanitize=LIST), empty: none")
option(DTMPC_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)

if(DTMPC_SANITIZE)
  add_compile_options(-fsanitize=${DTMPC_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${DTMPC_SANITIZE})
endif()
if(DTMPC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DTMPC_FUZZ needs clang (libFuzzer): configure with the sanitize preset "
                        "or -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
