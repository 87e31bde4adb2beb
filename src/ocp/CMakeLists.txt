# ocp: the optimal control problem, its cost and constraint blocks and its transcriptions.
dtmpc_area_library(ocp
  evaluator.cc
  least_squares_form.cc
  least_squares_ocp.cc
  multiple_shooting.cc
  ocp_builder_dynamic.cc
  ocp_builder_kinematic.cc
  ocp_builder_linear_kinematic.cc
  ocp_builder_point_mass.cc
  ocp_problem.cc
  plan_distance.cc
  scene.cc
  single_shooting.cc
  term_blocks_dynamic.cc
  term_blocks_kinematic.cc
  term_blocks_linear_kinematic.cc
  term_blocks_point_mass.cc
  term_blocks_shared.cc
  weighted_cost.cc
)
target_link_libraries(dtmpc_ocp
  PUBLIC dtmpc_core dtmpc_costs dtmpc_route dtmpc_safety dtmpc_vehicle
  PRIVATE dtmpc_uncertainty)
