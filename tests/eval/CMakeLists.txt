# The backend race (eval/solution_race.h): closed loops on scenarios/, seconds each.
dtmpc_test(eval_solution_race_test solution_race_test.cc)
