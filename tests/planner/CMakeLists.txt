# Parts of the planner with closed-form behaviour; the planner as a whole is
# tested in closed loop (tests/sim).
dtmpc_test(planner_object_tracking_test object_tracking_test.cc)
dtmpc_test(planner_prediction_test prediction_test.cc)
dtmpc_test(planner_decision_test decision_test.cc)
dtmpc_test(planner_z_plan_test z_plan_test.cc)
dtmpc_test(planner_warm_start_test warm_start_test.cc)
dtmpc_test(planner_command_queue_test command_queue_test.cc)
dtmpc_test(planner_goal_speed_test goal_speed_test.cc)
