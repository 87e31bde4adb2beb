dtmpc_test(solvers_backend_test backend_test.cc)
dtmpc_test(solvers_backend_registry_test backend_registry_test.cc)
# The registry tests read the run configuration's sections (scenario/).
target_link_libraries(solvers_backend_registry_test PRIVATE dtmpc_scenario)
target_link_libraries(solvers_backend_test PRIVATE dtmpc_scenario)

# riccati_ipm: the tree recursion against dense KKT solves, the OCP view against the sparse
# transcription, a warm solve that allocates nothing; replans harvested from closed loops and the
# closed loops themselves (scenarios and the simulator).
dtmpc_test(solvers_tree_riccati_test riccati_ipm/tree_riccati_test.cc)
dtmpc_test(solvers_ocp_tree_view_test riccati_ipm/ocp_tree_view_test.cc)
dtmpc_test(solvers_riccati_ipm_allocation_test riccati_ipm/allocation_test.cc)
dtmpc_test(solvers_riccati_ipm_harvest_test riccati_ipm/harvest_test.cc)
dtmpc_test(solvers_riccati_ipm_closed_loop_test riccati_ipm/closed_loop_test.cc)
target_link_libraries(solvers_riccati_ipm_harvest_test PRIVATE dtmpc_scenario dtmpc_sim)
target_link_libraries(solvers_riccati_ipm_closed_loop_test PRIVATE dtmpc_scenario dtmpc_sim)
