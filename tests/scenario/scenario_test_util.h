#pragma once
// Shared helpers of the scenario loader tests: comparison of configurations
// and scenarios, a configuration with every field changed, a per-test
// temporary directory, and small documents.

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

// Configurations and scenarios compare with their defaulted operator==
// (every field, fields added later included); on a difference the message
// lists the differing fields as a JSON patch from the first document to the
// second (config_to_json / scenario_to_json).
inline void expect_config_eq(const RunConfig& a, const RunConfig& b) {
  EXPECT_TRUE(a == b) << "configurations differ; JSON patch from the first to the second:\n"
                      << json::diff(config_to_json(a), config_to_json(b)).dump(1);
}

inline void expect_scenario_eq(const Scenario& a, const Scenario& b) {
  EXPECT_TRUE(a == b) << "scenarios differ; JSON patch from the first to the second:\n"
                      << json::diff(scenario_to_json(a), scenario_to_json(b)).dump(1);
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
  // iterations_per_s is no key of "solver" (the backends' sections have it): its default.
  c.solver = {
      0.1, BudgetMode::kIterations, SolverOptions{}.iterations_per_s, 150, 1e-6, 1e-5, false, 5};
  c.ipopt.iterations_per_s = 300.0;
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
  c.slsqp = {120.0, 1e-7, 3e-9, 50.0, 4};
  c.ceres = {130.0, false, 500.0, 4.5, 2e8, 0.3, 9, false, "dense_qr", 1e-9, 2e-9, 3e-9};
  c.riccati_ipm.iterations_per_s = 900.0;
  c.riccati_ipm.cold_mu_init = 0.2;
  c.riccati_ipm.warm_mu_init = 2e-3;
  c.riccati_ipm.warm_start = false;
  c.riccati_ipm.warm_bound_push = 2e-6;
  c.riccati_ipm.acceptable_tolerance = 2e-3;
  c.riccati_ipm.acceptable_iterations = 7;
  c.riccati_ipm.acceptable_constraint_tolerance = 3e-3;
  c.riccati_ipm.complementarity_tolerance = 2e-2;
  c.riccati_ipm.nlp_scaling_method = "none";
  c.riccati_ipm.max_soc = 3;
  c.riccati_ipm.max_refinement_steps = 6;
  c.sensor = {80.0, 0.3, 0.25, 0.07, 0.06, 0.25, std::numeric_limits<std::uint64_t>::max()};
  c.prediction = {0.4, 9.5};
  c.decision = {0.03, 0.02, 2.5, 1.5, 0.1};
  c.loop.planner = PlannerKind::kConventional;
  c.loop.planner_model = VehicleModelKind::kDynamic;
  c.loop.sim_model = VehicleModelKind::kLinearKinematic;
  c.loop.solver = "slsqp";
  c.loop.duration_s = 12.5;
  c.loop.initial_time_budget_s = 3.5;
  c.loop.dynamic_substeps = 7;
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
