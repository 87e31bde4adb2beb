# libFuzzer targets (DTMPC_FUZZ, clang; the sanitize preset): every target is linked with
# -fsanitize=fuzzer (libFuzzer's main) over the instrumented libraries. Run them with
# scripts/fuzz.sh (seed corpora from make_seeds, a bounded time per target); docs/robustness.md.

add_library(dtmpc_fuzz_cdr STATIC cdr.cc)
target_link_libraries(dtmpc_fuzz_cdr PUBLIC CycloneDDS::ddsc PRIVATE dtmpc_warnings)

function(dtmpc_fuzz_target name)
  add_executable(${name} ${name}.cc)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE dtmpc_warnings ${ARGN})
endfunction()

dtmpc_fuzz_target(fuzz_scenario_loader dtmpc_scenario)
dtmpc_fuzz_target(fuzz_server_requests dtmpc_server PkgConfig::HTTPLIB Threads::Threads)
target_compile_definitions(fuzz_server_requests PRIVATE DTMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
dtmpc_fuzz_target(fuzz_dds_samples dtmpc_dds dtmpc_fuzz_cdr)

# The seed corpora from scenarios/ (an ordinary program).
add_executable(make_seeds make_seeds.cc)
target_link_libraries(make_seeds PRIVATE dtmpc_dds dtmpc_fuzz_cdr dtmpc_warnings)

# A brief run of every target (10 s each from the seed corpora) as part of the sanitize suite.
# Not in scripts/test.sh: the ci preset builds with g++ and no instrumentation.
add_test(NAME fuzz.smoke
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh --build ${CMAKE_BINARY_DIR}
                 --seconds 10 --out ${CMAKE_BINARY_DIR}/fuzz-smoke)
set_tests_properties(fuzz.smoke PROPERTIES LABELS fuzz TIMEOUT 300)
