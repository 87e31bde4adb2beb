dtmpc_test(solvers_backend_test backend_test.cc)
dtmpc_test(solvers_backend_registry_test backend_registry_test.cc)
# The registry tests read the run configuration's sections (scenario/).
target_link_libraries(solvers_backend_registry_test PRIVATE dtmpc_scenario)
target_link_libraries(solvers_backend_test PRIVATE dtmpc_scenario)
