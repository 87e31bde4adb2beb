# sim: the closed-loop simulator (world, sensor, faults, goal verdict).
dtmpc_area_library(sim closed_loop.cc closed_loop_run.cc faults.cc goal.cc replay.cc scenario_edit.cc
  sensor.cc world.cc)
target_link_libraries(dtmpc_sim
  PUBLIC dtmpc_core dtmpc_environment dtmpc_planner dtmpc_scenario dtmpc_solvers
  PRIVATE dtmpc_vehicle)
