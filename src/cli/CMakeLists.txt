# cli: the dtmpc command line. dtmpc_cli holds the commands (they parse arguments, call the
# libraries and print); the dtmpc executable is main.cc over it.
dtmpc_area_library(cli
  allocator.cc
  args.cc
  bench.cc
  build_info.cc
  campaign.cc
  commonroad_benchmark.cc
  compare.cc
  compare_request.cc
  dds_options.cc
  import_commonroad.cc
  node.cc
  report.cc
  run.cc
  run_options.cc
  sensitivity.cc
  serve.cc
  serve_dds.cc
  sim.cc
  sweep.cc
)
target_link_libraries(dtmpc_cli
  PRIVATE dtmpc_campaign dtmpc_commonroad dtmpc_core dtmpc_dds dtmpc_eval dtmpc_io dtmpc_plot
          dtmpc_results dtmpc_runlog dtmpc_scenario dtmpc_server dtmpc_sim dtmpc_solvers
          CycloneDDS::ddsc)
# The built page that `dtmpc serve` offers unless --web-dir says otherwise.
set(DTMPC_WEB_DIST_DIR "${PROJECT_SOURCE_DIR}/web/dist" CACHE PATH
    "Directory of the built dashboard page served by dtmpc serve")
set_source_files_properties(serve.cc PROPERTIES COMPILE_DEFINITIONS
                            DTMPC_WEB_DIST_DIR="${DTMPC_WEB_DIST_DIR}")
set_source_files_properties(report.cc PROPERTIES COMPILE_DEFINITIONS
                            DTMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(dtmpc main.cc)
target_link_libraries(dtmpc PRIVATE dtmpc_cli dtmpc_warnings)
dtmpc_precompiled_headers(dtmpc)
# The program is build/<preset>/src/dtmpc, where the README, docs and scripts run it.
set_target_properties(dtmpc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/src)
