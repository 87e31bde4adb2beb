# eval: the benchmark cases of dtmpc bench and the report, the CommonRoad benchmark, the backend
# race.
dtmpc_area_library(eval bench.cc commonroad_benchmark.cc solution_race.cc)
target_link_libraries(dtmpc_eval
  PUBLIC dtmpc_planner dtmpc_scenario dtmpc_sim nlohmann_json::nlohmann_json
  PRIVATE dtmpc_campaign dtmpc_commonroad dtmpc_core dtmpc_io dtmpc_ocp dtmpc_plot dtmpc_runlog
          dtmpc_solvers)
