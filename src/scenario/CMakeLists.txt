# scenario: scenario files and run configurations (the strict loader).
dtmpc_area_library(scenario
  benchmark_json.cc
  config_json.cc
  config_layering.cc
  scenario_loader.cc
  scene_reader.cc
  scene_writer.cc
)
set_source_files_properties(scenario_loader.cc PROPERTIES COMPILE_DEFINITIONS
                            DTMPC_SOURCE_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
target_link_libraries(dtmpc_scenario
  PUBLIC dtmpc_io dtmpc_ocp dtmpc_route dtmpc_safety dtmpc_solver_options dtmpc_vehicle)
