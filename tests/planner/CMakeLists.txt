# Parts of the planner with closed-form behaviour; the planner as a whole is
# tested in closed loop (tests/sim).
dtmpc_test(planner_object_tracking_test object_tracking_test.cc)
dtmpc_test(planner_prediction_test prediction_test.cc)
