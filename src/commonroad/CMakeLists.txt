# commonroad: CommonRoad files: the import, the judge of a run and the solution file.
dtmpc_area_library(commonroad document.cc import.cc judge.cc lanelet_network.cc solution.cc)
target_link_libraries(dtmpc_commonroad
  PUBLIC dtmpc_scenario dtmpc_sim
  PRIVATE dtmpc_core dtmpc_route tinyxml2::tinyxml2)
