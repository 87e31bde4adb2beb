dtmpc_test(ocp_block_test block_test.cc)
dtmpc_test(ocp_multiple_shooting_test multiple_shooting_test.cc)
dtmpc_test(ocp_evaluator_test evaluator_test.cc)
dtmpc_test(ocp_ipopt_test ipopt_ocp_test.cc)
dtmpc_test(ocp_ipopt_mumps_test ipopt_mumps_test.cc)
dtmpc_test(ocp_weighted_cost_test weighted_cost_test.cc)
# The Ipopt tests solve the OCP with the solver backends.
target_link_libraries(ocp_ipopt_test PRIVATE dtmpc_solvers)
target_link_libraries(ocp_ipopt_mumps_test PRIVATE dtmpc_solvers)
