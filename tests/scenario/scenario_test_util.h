#pragma once
// Shared helpers of the scenario loader tests: field-by-field comparison of
// configurations and scenarios, a configuration with every field changed, a
// per-test temporary directory, and small documents.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dtmpc/scenario/scenario_loader.h"

#include <unistd.h>

namespace dtmpc::testing {

using nlohmann::json;

inline std::string source_path(const std::string& relative) {
  return std::string(DTMPC_TEST_SOURCE_DIR) + "/" + relative;
}

inline const json& defaults_document() {
  static const json defaults = read_json_file(source_path("scenarios/defaults.json"));
  return defaults;
}

/// Runs `f`, which must throw ScenarioError, and returns the error.
template <class F>
ScenarioError expect_scenario_error(F f) {
  try {
    f();
  } catch (const ScenarioError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a ScenarioError";
  return ScenarioError("", "", "no error");
}

// Field by field: RunConfig has no operator==. A field added to a config
// struct must be added here (schema_test.cc guards the sizes).
inline void expect_stop_eq(const StopUncertainty& a, const StopUncertainty& b,
                           const std::string& where) {
  SCOPED_TRACE(where);
  EXPECT_EQ(a.decel_mps2, b.decel_mps2);
  EXPECT_EQ(a.sigma_decel_mps2, b.sigma_decel_mps2);
  EXPECT_EQ(a.sigma_s_m, b.sigma_s_m);
  EXPECT_EQ(a.sigma_v_mps, b.sigma_v_mps);
}

inline void expect_config_eq(const RunConfig& a, const RunConfig& b) {
  const OcpOptions& x = a.ocp;
  const OcpOptions& y = b.ocp;
  EXPECT_EQ(x.sample_time_s, y.sample_time_s);
  EXPECT_EQ(x.num_steps, y.num_steps);
  EXPECT_EQ(x.pinned_steps, y.pinned_steps);
  EXPECT_EQ(x.integrator, y.integrator);
  EXPECT_EQ(x.substeps, y.substeps);
  EXPECT_EQ(x.vehicle.length_m, y.vehicle.length_m);
  EXPECT_EQ(x.vehicle.width_m, y.vehicle.width_m);
  EXPECT_EQ(x.vehicle.lf_m, y.vehicle.lf_m);
  EXPECT_EQ(x.vehicle.lr_m, y.vehicle.lr_m);
  EXPECT_EQ(x.vehicle.mass_kg, y.vehicle.mass_kg);
  EXPECT_EQ(x.vehicle.yaw_inertia_kgm2, y.vehicle.yaw_inertia_kgm2);
  EXPECT_EQ(x.vehicle.cornering_stiffness_front_npr, y.vehicle.cornering_stiffness_front_npr);
  EXPECT_EQ(x.vehicle.cornering_stiffness_rear_npr, y.vehicle.cornering_stiffness_rear_npr);
  EXPECT_EQ(x.vehicle.max_steer_rad, y.vehicle.max_steer_rad);
  EXPECT_EQ(x.vehicle.dynamic_speed_floor_mps, y.vehicle.dynamic_speed_floor_mps);
  EXPECT_EQ(x.drive.speed_limit_mps, y.drive.speed_limit_mps);
  EXPECT_EQ(x.drive.desired_speed_fraction, y.drive.desired_speed_fraction);
  EXPECT_EQ(x.drive.weight, y.drive.weight);
  EXPECT_EQ(x.comfort.weight_accel, y.comfort.weight_accel);
  EXPECT_EQ(x.comfort.weight_lat_accel, y.comfort.weight_lat_accel);
  EXPECT_EQ(x.comfort.weight_jerk, y.comfort.weight_jerk);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(x.comfort.accel_range_mps2[i], y.comfort.accel_range_mps2[i]);
    EXPECT_EQ(x.comfort.lat_accel_range_mps2[i], y.comfort.lat_accel_range_mps2[i]);
    EXPECT_EQ(x.comfort.jerk_range_mps3[i], y.comfort.jerk_range_mps3[i]);
  }
  EXPECT_EQ(x.comfort.weight_range, y.comfort.weight_range);
  EXPECT_EQ(x.mpcc.weight_e_lon, y.mpcc.weight_e_lon);
  EXPECT_EQ(x.mpcc.weight_e_lat, y.mpcc.weight_e_lat);
  EXPECT_EQ(x.mpcc.weight_progress, y.mpcc.weight_progress);
  EXPECT_EQ(x.mpcc.desired_progress_mps, y.mpcc.desired_progress_mps);
  EXPECT_EQ(x.collision_weight, y.collision_weight);
  EXPECT_EQ(x.collision_sigma_floor_m, y.collision_sigma_floor_m);
  EXPECT_EQ(x.steering_rate_weight, y.steering_rate_weight);
  EXPECT_EQ(x.accel_min_mps2, y.accel_min_mps2);
  EXPECT_EQ(x.accel_max_mps2, y.accel_max_mps2);
  EXPECT_EQ(x.lat_accel_max_mps2, y.lat_accel_max_mps2);
  EXPECT_EQ(x.max_progress_mps, y.max_progress_mps);
  EXPECT_EQ(x.corridor_half_width_m, y.corridor_half_width_m);
  EXPECT_EQ(x.max_lag_m, y.max_lag_m);
  EXPECT_EQ(x.risk_alpha, y.risk_alpha);
  EXPECT_EQ(x.standstill_gap_m, y.standstill_gap_m);
  expect_stop_eq(x.ego_stop, y.ego_stop, "ocp.ego_stop");
  EXPECT_EQ(x.ellipse_epsilon_m, y.ellipse_epsilon_m);
  EXPECT_EQ(x.safety_slack_weight, y.safety_slack_weight);

  EXPECT_EQ(a.solver.time_budget_s, b.solver.time_budget_s);
  EXPECT_EQ(a.solver.budget_mode, b.solver.budget_mode);
  EXPECT_EQ(a.solver.iterations_per_s, b.solver.iterations_per_s);
  EXPECT_EQ(a.solver.max_iterations, b.solver.max_iterations);
  EXPECT_EQ(a.solver.tolerance, b.solver.tolerance);
  EXPECT_EQ(a.solver.constraint_tolerance, b.solver.constraint_tolerance);
  EXPECT_EQ(a.solver.exact_hessian, b.solver.exact_hessian);
  EXPECT_EQ(a.solver.print_level, b.solver.print_level);

  const IpoptOptions& p = a.ipopt;
  const IpoptOptions& q = b.ipopt;
  EXPECT_EQ(p.mu_strategy, q.mu_strategy);
  EXPECT_EQ(p.cold_mu_init, q.cold_mu_init);
  EXPECT_EQ(p.warm_mu_init, q.warm_mu_init);
  EXPECT_EQ(p.warm_start, q.warm_start);
  EXPECT_EQ(p.warm_bound_push, q.warm_bound_push);
  EXPECT_EQ(p.constr_mult_init_max, q.constr_mult_init_max);
  EXPECT_EQ(p.acceptable_tolerance, q.acceptable_tolerance);
  EXPECT_EQ(p.acceptable_iterations, q.acceptable_iterations);
  EXPECT_EQ(p.acceptable_constraint_tolerance, q.acceptable_constraint_tolerance);
  EXPECT_EQ(p.complementarity_tolerance, q.complementarity_tolerance);
  EXPECT_EQ(p.nlp_scaling_method, q.nlp_scaling_method);
  EXPECT_EQ(p.mumps_mem_percent, q.mumps_mem_percent);
  EXPECT_EQ(p.max_soc, q.max_soc);
  EXPECT_EQ(p.min_refinement_steps, q.min_refinement_steps);
  EXPECT_EQ(p.mumps_scaling, q.mumps_scaling);
  EXPECT_EQ(p.mumps_pivot_order, q.mumps_pivot_order);
  EXPECT_EQ(p.mumps_node_amalgamation, q.mumps_node_amalgamation);
  EXPECT_EQ(p.mumps_trace, q.mumps_trace);
  EXPECT_EQ(p.options_file, q.options_file);
  EXPECT_EQ(p.string_options, q.string_options);
  EXPECT_EQ(p.numeric_options, q.numeric_options);
  EXPECT_EQ(p.integer_options, q.integer_options);

  EXPECT_EQ(a.slsqp.ftol_rel, b.slsqp.ftol_rel);
  EXPECT_EQ(a.slsqp.xtol_rel, b.slsqp.xtol_rel);
  EXPECT_EQ(a.slsqp.slack_scale, b.slsqp.slack_scale);
  EXPECT_EQ(a.slsqp.evaluations_per_iteration, b.slsqp.evaluations_per_iteration);

  EXPECT_EQ(a.ceres.curvature_residuals, b.ceres.curvature_residuals);
  EXPECT_EQ(a.ceres.initial_penalty, b.ceres.initial_penalty);
  EXPECT_EQ(a.ceres.penalty_growth, b.ceres.penalty_growth);
  EXPECT_EQ(a.ceres.max_penalty, b.ceres.max_penalty);
  EXPECT_EQ(a.ceres.violation_decrease, b.ceres.violation_decrease);
  EXPECT_EQ(a.ceres.max_outer_iterations, b.ceres.max_outer_iterations);
  EXPECT_EQ(a.ceres.bounds_as_constraints, b.ceres.bounds_as_constraints);
  EXPECT_EQ(a.ceres.linear_solver, b.ceres.linear_solver);
  EXPECT_EQ(a.ceres.function_tolerance, b.ceres.function_tolerance);
  EXPECT_EQ(a.ceres.gradient_tolerance, b.ceres.gradient_tolerance);
  EXPECT_EQ(a.ceres.parameter_tolerance, b.ceres.parameter_tolerance);

  EXPECT_EQ(a.sensor.range_m, b.sensor.range_m);
  EXPECT_EQ(a.sensor.sigma_position_m, b.sensor.sigma_position_m);
  EXPECT_EQ(a.sensor.sigma_speed_mps, b.sensor.sigma_speed_mps);
  EXPECT_EQ(a.sensor.ego_sigma_position_m, b.sensor.ego_sigma_position_m);
  EXPECT_EQ(a.sensor.ego_sigma_speed_mps, b.sensor.ego_sigma_speed_mps);
  EXPECT_EQ(a.sensor.visibility_step_m, b.sensor.visibility_step_m);
  EXPECT_EQ(a.sensor.seed, b.sensor.seed);

  EXPECT_EQ(a.prediction.sigma_growth_mps, b.prediction.sigma_growth_mps);
  EXPECT_EQ(a.prediction.near_route_m, b.prediction.near_route_m);

  EXPECT_EQ(a.decision.existence_threshold, b.decision.existence_threshold);
  EXPECT_EQ(a.decision.min_branch_weight, b.decision.min_branch_weight);
  EXPECT_EQ(a.decision.comfort_decel_mps2, b.decision.comfort_decel_mps2);
  EXPECT_EQ(a.decision.time_headway_s, b.decision.time_headway_s);
  EXPECT_EQ(a.decision.crossing_stop_threshold, b.decision.crossing_stop_threshold);

  EXPECT_EQ(a.loop.planner, b.loop.planner);
  EXPECT_EQ(a.loop.planner_model, b.loop.planner_model);
  EXPECT_EQ(a.loop.sim_model, b.loop.sim_model);
  EXPECT_EQ(a.loop.solver, b.loop.solver);
  EXPECT_EQ(a.loop.duration_s, b.loop.duration_s);
  EXPECT_EQ(a.loop.initial_time_budget_s, b.loop.initial_time_budget_s);
  EXPECT_EQ(a.loop.dynamic_substeps, b.loop.dynamic_substeps);

  expect_stop_eq(a.object_stop, b.object_stop, "object_stop");
}

inline void expect_scenario_eq(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  EXPECT_EQ(a.source, b.source);
  ASSERT_EQ(a.routes.size(), b.routes.size());
  for (std::size_t i = 0; i < a.routes.size(); ++i) {
    SCOPED_TRACE("route " + a.routes[i].id);
    EXPECT_EQ(a.routes[i].id, b.routes[i].id);
    EXPECT_EQ(a.routes[i].speed_limit_mps, b.routes[i].speed_limit_mps);
    EXPECT_EQ(a.routes[i].lane_half_width_m, b.routes[i].lane_half_width_m);
    ASSERT_TRUE(a.routes[i].route && b.routes[i].route);
    EXPECT_EQ(a.routes[i].route->vertices(), b.routes[i].route->vertices());
  }
  EXPECT_EQ(a.ego.route, b.ego.route);
  EXPECT_EQ(a.ego.s_m, b.ego.s_m);
  EXPECT_EQ(a.ego.d_m, b.ego.d_m);
  EXPECT_EQ(a.ego.speed_mps, b.ego.speed_mps);
  EXPECT_EQ(a.ego.heading_rad, b.ego.heading_rad);
  ASSERT_EQ(a.agents.size(), b.agents.size());
  for (std::size_t i = 0; i < a.agents.size(); ++i) {
    const AgentSpec& x = a.agents[i];
    const AgentSpec& y = b.agents[i];
    SCOPED_TRACE("agent " + x.id);
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.route, y.route);
    EXPECT_EQ(x.s_m, y.s_m);
    EXPECT_EQ(x.d_m, y.d_m);
    EXPECT_EQ(x.speed_mps, y.speed_mps);
    EXPECT_EQ(x.length_m, y.length_m);
    EXPECT_EQ(x.width_m, y.width_m);
    EXPECT_EQ(x.behavior.kind, y.behavior.kind);
    EXPECT_EQ(x.behavior.decel_mps2, y.behavior.decel_mps2);
    EXPECT_EQ(x.behavior.time_s, y.behavior.time_s);
    EXPECT_EQ(x.behavior.stop_s_m, y.behavior.stop_s_m);
    EXPECT_EQ(x.behavior.resume_after_ego_s_m, y.behavior.resume_after_ego_s_m);
    EXPECT_EQ(x.behavior.resume_accel_mps2, y.behavior.resume_accel_mps2);
    EXPECT_EQ(x.behavior.heading_rad, y.behavior.heading_rad);
    ASSERT_EQ(x.behavior.trajectory.size(), y.behavior.trajectory.size());
    for (std::size_t k = 0; k < x.behavior.trajectory.size(); ++k) {
      const RecordedState& p = x.behavior.trajectory[k];
      const RecordedState& q = y.behavior.trajectory[k];
      EXPECT_EQ(p.t_s, q.t_s);
      EXPECT_EQ(p.x_m, q.x_m);
      EXPECT_EQ(p.y_m, q.y_m);
      EXPECT_EQ(p.heading_rad, q.heading_rad);
      EXPECT_EQ(p.speed_mps, q.speed_mps);
    }
    EXPECT_EQ(x.real, y.real);
    EXPECT_EQ(x.existence_probability, y.existence_probability);
    EXPECT_EQ(x.resolved_at_s, y.resolved_at_s);
    EXPECT_EQ(x.group, y.group);
  }
  ASSERT_EQ(a.occluders.size(), b.occluders.size());
  for (std::size_t i = 0; i < a.occluders.size(); ++i) {
    EXPECT_EQ(a.occluders[i].id, b.occluders[i].id);
    EXPECT_EQ(a.occluders[i].polygon, b.occluders[i].polygon);
  }
  ASSERT_EQ(a.intersections.size(), b.intersections.size());
  for (std::size_t i = 0; i < a.intersections.size(); ++i) {
    const IntersectionSpec& x = a.intersections[i];
    const IntersectionSpec& y = b.intersections[i];
    SCOPED_TRACE("intersection " + x.id);
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.kind, y.kind);
    EXPECT_EQ(x.crossing_route, y.crossing_route);
    EXPECT_EQ(x.ego_merge_s_m, y.ego_merge_s_m);
    EXPECT_EQ(x.crossing_merge_s_m, y.crossing_merge_s_m);
    EXPECT_EQ(x.crossing_stop_s_m, y.crossing_stop_s_m);
    EXPECT_EQ(x.crossing_speed_mps, y.crossing_speed_mps);
  }
  ASSERT_EQ(a.goal.has_value(), b.goal.has_value());
  if (a.goal) {
    ASSERT_EQ(a.goal->states.size(), b.goal->states.size());
    for (std::size_t i = 0; i < a.goal->states.size(); ++i) {
      const GoalState& x = a.goal->states[i];
      const GoalState& y = b.goal->states[i];
      EXPECT_EQ(x.polygons, y.polygons);
      ASSERT_EQ(x.circles.size(), y.circles.size());
      for (std::size_t k = 0; k < x.circles.size(); ++k) {
        EXPECT_EQ(x.circles[k].centre, y.circles[k].centre);
        EXPECT_EQ(x.circles[k].radius_m, y.circles[k].radius_m);
      }
      EXPECT_EQ(x.time_s, y.time_s);
      EXPECT_EQ(x.speed_mps, y.speed_mps);
      EXPECT_EQ(x.heading_rad, y.heading_rad);
    }
  }
  ASSERT_EQ(a.commonroad.has_value(), b.commonroad.has_value());
  if (a.commonroad) {
    EXPECT_EQ(a.commonroad->benchmark_id, b.commonroad->benchmark_id);
    EXPECT_EQ(a.commonroad->version, b.commonroad->version);
    EXPECT_EQ(a.commonroad->planning_problem_id, b.commonroad->planning_problem_id);
    EXPECT_EQ(a.commonroad->time_step_s, b.commonroad->time_step_s);
    EXPECT_EQ(a.commonroad->initial_time_step, b.commonroad->initial_time_step);
  }
  expect_config_eq(a.config, b.config);
}

// Every configurable field changed from its default, to values that do not
// print exactly in decimal.
inline RunConfig non_default_config() {
  RunConfig c;
  OcpOptions& o = c.ocp;
  o.sample_time_s = 0.05;
  o.num_steps = 41;
  o.pinned_steps = 3;
  o.integrator = Integrator::kEuler;
  o.substeps = 3;
  o.vehicle = {4.1, 1.7, 1.1, 1.4, 1234.5, 2222.2, 7.5e4, 9.1e4, 0.55, 0.7};
  o.drive.weight = 1.0 / 3.0;
  o.drive.desired_speed_fraction = 0.8;
  o.comfort = {0.3, 0.7, 0.11, {-2.5, 1.5}, {-2.0, 2.5}, {-4.0, 4.5}, 12.0};
  o.mpcc.weight_e_lon = 2.0 / 3.0;
  o.mpcc.weight_e_lat = 7.0;
  o.mpcc.weight_progress = 0.2;
  o.collision_weight = 33.3;
  o.collision_sigma_floor_m = 0.25;
  o.steering_rate_weight = 0.1 + 0.2;  // 0.30000000000000004
  o.accel_min_mps2 = -7.5;
  o.accel_max_mps2 = 2.5;
  o.lat_accel_max_mps2 = 4.5;
  o.max_progress_mps = 30.0;
  o.corridor_half_width_m = 2.5;
  o.max_lag_m = 1.5;
  o.risk_alpha = 0.01;
  o.standstill_gap_m = 3.0;
  o.ego_stop = {7.0, 0.4, 0.25, 0.15};
  o.ellipse_epsilon_m = 0.3;
  o.safety_slack_weight = 5e3;
  c.solver = {0.1, BudgetMode::kIterations, 125.0, 150, 1e-6, 1e-5, false, 5};
  c.ipopt.mu_strategy = "adaptive";
  c.ipopt.cold_mu_init = 0.2;
  c.ipopt.warm_mu_init = 1e-5;
  c.ipopt.warm_start = false;
  c.ipopt.warm_bound_push = 1e-7;
  c.ipopt.constr_mult_init_max = 1e3;
  c.ipopt.acceptable_tolerance = 1e-2;
  c.ipopt.acceptable_iterations = 7;
  c.ipopt.acceptable_constraint_tolerance = 1e-2;
  c.ipopt.complementarity_tolerance = 3e-3;
  c.ipopt.nlp_scaling_method = "none";
  c.ipopt.mumps_mem_percent = 500;
  c.ipopt.max_soc = 2;
  c.ipopt.min_refinement_steps = 1;
  c.ipopt.mumps_scaling = 77;
  c.ipopt.mumps_pivot_order = 5;
  c.ipopt.mumps_node_amalgamation = 12;
  c.ipopt.mumps_trace = true;
  c.ipopt.options_file = testing::source_path("tests/scenario/empty_ipopt.opt");
  c.slsqp = {1e-7, 3e-9, 50.0, 4};
  c.ceres = {false, 500.0, 4.5, 2e8, 0.3, 9, false, "dense_qr", 1e-9, 2e-9, 3e-9};
  c.sensor = {80.0, 0.3, 0.25, 0.07, 0.06, 0.25, std::numeric_limits<std::uint64_t>::max()};
  c.prediction = {0.4, 9.5};
  c.decision = {0.03, 0.02, 2.5, 1.5, 0.1};
  c.loop.planner = PlannerKind::kConventional;
  c.loop.planner_model = VehicleModelKind::kDynamic;
  c.loop.sim_model = VehicleModelKind::kLinearKinematic;
  c.loop.solver = "slsqp";
  c.loop.duration_s = 12.5;
  c.loop.initial_time_budget_s = 3.5;
  c.loop.dynamic_substeps = 6;
  c.object_stop = {6.5, 0.6, 0.35, 0.25};
  return c;
}

/// A fresh directory per test, removed afterwards.
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("dtmpc_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
            std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) const {
    const std::filesystem::path p = dir_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  std::string write(const std::string& name, const json& doc) const {
    return write(name, doc.dump(2));
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  std::filesystem::path dir_;
};

/// The smallest valid scenario: one straight 100 m route and the ego on it.
inline json minimal_scenario() {
  return json::parse(R"({
    "name": "minimal",
    "routes": [{"id": "main", "speed_limit_mps": 13.89, "points": [[0, 0], [100, 0]]}],
    "ego": {"route": "main", "s_m": 0, "speed_mps": 10}
  })");
}

}  // namespace dtmpc::testing
