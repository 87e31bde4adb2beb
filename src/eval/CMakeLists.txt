# eval: the benchmark cases of dtmpc bench and the report, the CommonRoad benchmark, the backend
# race and comparison, the seed sweep and the sensitivity study.
dtmpc_area_library(eval
  bench.cc
  commonroad_benchmark.cc
  compare.cc
  compare_json.cc
  compare_tables.cc
  sensitivity.cc
  solution_race.cc
  sweep.cc
)
target_link_libraries(dtmpc_eval
  PUBLIC dtmpc_planner dtmpc_scenario dtmpc_sim nlohmann_json::nlohmann_json
  PRIVATE dtmpc_campaign dtmpc_commonroad dtmpc_core dtmpc_environment dtmpc_io dtmpc_ocp dtmpc_plot
          dtmpc_route dtmpc_runlog dtmpc_solvers)
