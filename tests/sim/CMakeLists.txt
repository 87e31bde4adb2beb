# Closed-loop behaviour tests (paper Section VII). Each runs scenarios from
# scenarios/ through the simulator; they take seconds, not milliseconds.
dtmpc_test(sim_phantom_test phantom_test.cc)
dtmpc_test(sim_two_groups_test two_groups_test.cc)
dtmpc_test(sim_intersection_test intersection_test.cc)
dtmpc_test(sim_fallback_test fallback_test.cc)
dtmpc_test(sim_sensor_test sensor_test.cc)
dtmpc_test(sim_visibility_test visibility_test.cc)
dtmpc_test(sim_budget_test budget_test.cc)
target_link_libraries(sim_budget_test PRIVATE dtmpc_runlog)  # the run log of a budget run
dtmpc_test(sim_standstill_test standstill_test.cc)
dtmpc_test(sim_fault_injection_test fault_injection_test.cc)
dtmpc_test(sim_continuation_test continuation_test.cc)
dtmpc_test(sim_inherited_violation_test inherited_violation_test.cc)
dtmpc_test(sim_mid_run_edit_test mid_run_edit_test.cc)
target_link_libraries(sim_mid_run_edit_test PRIVATE dtmpc_runlog)  # edit records in the run log
