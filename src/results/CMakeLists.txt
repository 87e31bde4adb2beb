# results: the report generator behind dtmpc report (docs/results.md).
dtmpc_area_library(results
  bench_section.cc
  bench_tables.cc
  claims.cc
  cpp_declarations.cc
  equation_map.cc
  fov_section.cc
  generate_report.cc
  iteration_rates.cc
  map_drawing.cc
  obstacle_section.cc
  phantom_section.cc
  run_record.cc
  t_intersection_section.cc
)
target_link_libraries(dtmpc_results
  PUBLIC dtmpc_eval dtmpc_scenario dtmpc_sim
  PRIVATE dtmpc_commonroad dtmpc_core dtmpc_io dtmpc_ocp dtmpc_plot dtmpc_solvers)
