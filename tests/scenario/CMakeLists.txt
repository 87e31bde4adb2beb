dtmpc_test(scenario_loader_test config_json_test.cc fuzz_findings_test.cc limits_test.cc scenario_loader_test.cc
           schema_test.cc)
# The tests read scenarios/defaults.json, scenarios/schema.json and the example in docs/scenarios.md.
target_compile_definitions(scenario_loader_test PRIVATE DTMPC_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The configuration tests check loop.solver against the solver registry.
target_link_libraries(scenario_loader_test PRIVATE dtmpc_solvers)
