# eval: the benchmark cases of dtmpc bench and the report.
dtmpc_area_library(eval bench.cc)
target_link_libraries(dtmpc_eval
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE dtmpc_commonroad dtmpc_core dtmpc_plot dtmpc_scenario dtmpc_sim)
