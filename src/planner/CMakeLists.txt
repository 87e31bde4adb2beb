# planner: the DT-MPC planner (decision, prediction, Z-plan, warm start, command queue).
dtmpc_area_library(planner
  braking_reference.cc
  command_queue.cc
  decision.cc
  goal_speed.cc
  object_tracking.cc
  plan_verdict.cc
  planner.cc
  planning_scene.cc
  prediction.cc
  replan_record.cc
  warm_start.cc
  weight_override.cc
  z_plan.cc
)
target_link_libraries(dtmpc_planner
  PUBLIC dtmpc_environment dtmpc_ocp dtmpc_route dtmpc_scenario dtmpc_solvers
  PRIVATE dtmpc_safety dtmpc_uncertainty)
