# commonroad: CommonRoad files: the import, the judges of a run and of a solution file, the
# solution file.
dtmpc_area_library(commonroad
  covering.cc
  document.cc
  import.cc
  judge.cc
  lanelet_network.cc
  occupancy.cc
  run_judge.cc
  solution.cc
)
target_link_libraries(dtmpc_commonroad
  PUBLIC dtmpc_scenario dtmpc_sim
  PRIVATE dtmpc_core dtmpc_route tinyxml2::tinyxml2)
