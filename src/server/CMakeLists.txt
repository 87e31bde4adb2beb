# server: the dashboard server (cpp-httplib); see include/dtmpc/server/dashboard_server.h.
dtmpc_area_library(server
  api_util.cc
  connection_gate.cc
  connections.cc
  dashboard_server.cc
  event_stream.cc
  gated_http_server.cc
  http_security.cc
  planner_lanes.cc
  replan_event.cc
  run_manager.cc
  run_routes.cc
  scenario_routes.cc
  scenario_store.cc
  sse_broadcaster.cc
  static_files.cc
  static_routes.cc
)
target_link_libraries(dtmpc_server
  PUBLIC dtmpc_eval dtmpc_scenario PkgConfig::HTTPLIB Threads::Threads
  PRIVATE dtmpc_commonroad dtmpc_core dtmpc_io dtmpc_runlog dtmpc_sim dtmpc_solvers)
