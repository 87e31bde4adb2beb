# runlog: the run log, the JSON of a run (dtmpc run/sim --out, the dashboard's events).
dtmpc_area_library(runlog run_log.cc)
target_link_libraries(dtmpc_runlog
  PUBLIC dtmpc_planner dtmpc_scenario dtmpc_sim nlohmann_json::nlohmann_json
  PRIVATE dtmpc_safety dtmpc_uncertainty)
