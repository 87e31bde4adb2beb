# sim: the closed-loop simulator (world, sensor, faults, goal verdict).
dtmpc_area_library(sim closed_loop.cc faults.cc goal.cc sensor.cc world.cc)
target_link_libraries(dtmpc_sim
  PUBLIC dtmpc_core dtmpc_environment dtmpc_planner dtmpc_scenario dtmpc_solvers
  PRIVATE dtmpc_vehicle)
