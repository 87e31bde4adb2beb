# The planner library (everything but the CLI) and the dtmpc executable.

add_library(dtmpc_lib
  campaign/audit.cc
  campaign/local_executor.cc
  campaign/slurm.cc
  campaign/spec.cc
  campaign/statistics.cc
  campaign/store.cc
  campaign/summary.cc
  campaign/worker_pool.cc
  commonroad/covering.cc
  commonroad/document.cc
  commonroad/import.cc
  commonroad/judge.cc
  commonroad/lanelet_network.cc
  commonroad/occupancy.cc
  commonroad/solution.cc
  core/version.cc
  eval/bench.cc
  eval/commonroad_benchmark.cc
  eval/solution_race.cc
  environment/perception.cc
  io/atomic_file.cc
  io/run_log.cc
  ocp/evaluator.cc
  ocp/plan_distance.cc
  ocp/weighted_cost.cc
  ocp/scene.cc
  planner/braking_reference.cc
  planner/command_queue.cc
  planner/decision.cc
  planner/object_tracking.cc
  planner/plan_verdict.cc
  planner/planner.cc
  planner/planning_scene.cc
  planner/prediction.cc
  planner/weight_override.cc
  planner/warm_start.cc
  planner/z_plan.cc
  sim/closed_loop.cc
  sim/faults.cc
  sim/commonroad_judge.cc
  sim/goal.cc
  sim/geometry.cc
  sim/sensor.cc
  sim/world.cc
  ocp/least_squares_form.cc
  ocp/least_squares_ocp.cc
  ocp/multiple_shooting.cc
  ocp/single_shooting.cc
  ocp/ocp_builder_dynamic.cc
  ocp/ocp_builder_kinematic.cc
  ocp/ocp_builder_linear_kinematic.cc
  ocp/ocp_builder_point_mass.cc
  ocp/ocp_problem.cc
  solvers/backend_registry.cc
  solvers/ceres_solver.cc
  solvers/ipopt_solver.cc
  solvers/mumps_interposer.cc
  solvers/nlopt_solver.cc
  solvers/solver.cc
  solver_options/solver_options.cc
  plot/axis.cc
  plot/clip.cc
  plot/figure.cc
  plot/figure_layout.cc
  plot/figure_svg.cc
  plot/format.cc
  plot/palette.cc
  plot/svg_text.cc
  plot/table.cc
  results/bench_section.cc
  results/bench_tables.cc
  results/claims.cc
  results/cpp_declarations.cc
  results/equation_map.cc
  results/fov_section.cc
  results/generate_report.cc
  results/map_drawing.cc
  results/obstacle_section.cc
  results/phantom_section.cc
  results/run_record.cc
  results/t_intersection_section.cc
  route/route.cc
  safety/collision_ellipse.cc
  scenario/config_json.cc
  scenario/config_layering.cc
  scenario/scenario_loader.cc
  scenario/benchmark_json.cc
  scenario/scene_reader.cc
  scenario/scene_writer.cc
  scenario/strict_json.cc
  vehicle/integrators.cc
  vehicle/model_kind.cc
  vehicle/models.cc
  vehicle/vehicle_params.cc
)
target_include_directories(dtmpc_lib PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_definitions(dtmpc_lib PRIVATE DTMPC_IPOPT_VERSION="${IPOPT_VERSION}")
set_source_files_properties(scenario/scenario_loader.cc PROPERTIES COMPILE_DEFINITIONS DTMPC_SOURCE_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
target_link_libraries(dtmpc_lib
  PUBLIC Eigen3::Eigen Ceres::ceres nlohmann_json::nlohmann_json
  PRIVATE dtmpc_warnings tinyxml2::tinyxml2 PkgConfig::IPOPT NLopt::nlopt_cxx Threads::Threads ${CMAKE_DL_LIBS})

# The dashboard server (cpp-httplib); see include/dtmpc/server/dashboard_server.h.
add_library(dtmpc_server
  server/api_util.cc
  server/connections.cc
  server/dashboard_server.cc
  server/event_stream.cc
  server/http_security.cc
  server/planner_lanes.cc
  server/replan_event.cc
  server/run_manager.cc
  server/run_routes.cc
  server/scenario_routes.cc
  server/scenario_store.cc
  server/sse_broadcaster.cc
  server/static_files.cc
  server/static_routes.cc
)
target_include_directories(dtmpc_server PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(dtmpc_server
  PUBLIC dtmpc_lib PkgConfig::HTTPLIB Threads::Threads
  PRIVATE dtmpc_warnings)

add_subdirectory(dds)

add_executable(dtmpc
  cli/main.cc
  cli/allocator.cc
  cli/args.cc
  cli/bench.cc
  cli/campaign.cc
  cli/commonroad_benchmark.cc
  cli/build_info.cc
  cli/compare.cc
  cli/compare_json.cc
  cli/compare_request.cc
  cli/compare_run.cc
  cli/compare_tables.cc
  cli/dds_options.cc
  cli/node.cc
  cli/import_commonroad.cc
  cli/report.cc
  cli/run.cc
  cli/run_options.cc
  cli/serve.cc
  cli/serve_dds.cc
  cli/sim.cc
  cli/sensitivity.cc
  cli/sweep.cc
)
# Cyclone DDS: the DDS node and simulator (src/dds) and the version report (cli/build_info.cc).
target_link_libraries(dtmpc PRIVATE dtmpc_lib dtmpc_server dtmpc_dds dtmpc_warnings CycloneDDS::ddsc)
# The built page that `dtmpc serve` offers unless --web-dir says otherwise.
set(DTMPC_WEB_DIST_DIR "${PROJECT_SOURCE_DIR}/web/dist" CACHE PATH
    "Directory of the built dashboard page served by dtmpc serve")
set_source_files_properties(cli/serve.cc PROPERTIES COMPILE_DEFINITIONS
                            DTMPC_WEB_DIST_DIR="${DTMPC_WEB_DIST_DIR}")
set_source_files_properties(cli/report.cc PROPERTIES COMPILE_DEFINITIONS DTMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
