// RunConfig <-> JSON (dtmpc/scenario/scenario_loader.h): the defaults file
// equals the C++ defaults, exact round trips, and the strict checks with
// their messages.

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/scenario/config.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/solvers/backend_registry.h"
#include "dtmpc/vehicle/integrators.h"
#include "dtmpc/vehicle/models.h"

#include "scenario/scenario_test_util.h"

namespace dtmpc {
namespace {

using nlohmann::json;
using testing::defaults_document;
using testing::expect_config_eq;
using testing::expect_scenario_error;
using testing::non_default_config;

// The structure (keys, recursively) of a config document, without "$comment".
json key_structure(const json& j) {
  if (!j.is_object()) return nullptr;
  json out = json::object();
  for (const auto& [key, value] : j.items()) {
    if (key != "$comment") out[key] = key_structure(value);
  }
  return out;
}

ScenarioError config_error(const json& config) {
  return expect_scenario_error([&] { config_from_json(config, "c.json"); });
}

TEST(ConfigJson, DefaultsFileEqualsTheCxxDefaults) {
  const RunConfig loaded = config_from_json(defaults_document().at("config"), "defaults.json");
  expect_config_eq(loaded, RunConfig{});
}

TEST(ConfigEquality, SeesNestedFieldsArraysOptionalsAndMaps) {
  const RunConfig base;
  EXPECT_TRUE(base == RunConfig{});
  std::vector<RunConfig> changed(6);
  changed[0].ocp.comfort.jerk_range_mps3[1] = 4.0;
  changed[1].ocp.vehicle.dynamic_speed_floor_mps = 2.0;
  changed[2].loop.sim_model = VehicleModelKind::kDynamic;
  changed[3].ipopt.string_options["linear_solver"] = "mumps";
  changed[4].object_stop.sigma_v_mps = 0.3;
  changed[5].ocp.standstill_gap_m = std::nan("");  // NaN never compares equal
  for (size_t i = 0; i < changed.size(); ++i) EXPECT_FALSE(changed[i] == base) << i;
}

TEST(ConfigJson, DefaultsFileSetsEveryKeyAndNoOther) {
  EXPECT_EQ(key_structure(defaults_document().at("config")), key_structure(config_to_json({})));
}

TEST(ConfigJson, AbsentKeysKeepTheCxxDefaults) {
  expect_config_eq(config_from_json(json::object(), "c.json"), RunConfig{});
  const RunConfig c =
      config_from_json(json::parse(R"({"costs": {"drive": {"weight": 2.5}}})"), "c");
  EXPECT_EQ(c.ocp.drive.weight, 2.5);
  EXPECT_EQ(c.ocp.drive.desired_speed_fraction, DriveCost{}.desired_speed_fraction);
}

TEST(ConfigJson, RoundTripIsExact) {
  for (const RunConfig& c : {RunConfig{}, non_default_config()}) {
    const json j = config_to_json(c);
    expect_config_eq(config_from_json(j, "c.json"), c);
    // Also through text, as files store it.
    expect_config_eq(config_from_json(json::parse(j.dump()), "c.json"), c);
  }
  // Every field differs from its default, so the round trip would notice a
  // field that is not written.
  const json a = config_to_json(RunConfig{}).flatten();
  const json b = config_to_json(non_default_config()).flatten();
  for (const auto& [key, value] : a.items()) EXPECT_NE(value, b.at(key)) << key;
}

TEST(ConfigJson, WritesTheDocumentedNames) {
  const json j = config_to_json(non_default_config());
  EXPECT_EQ(j.at("safety").at("slack_weight"), 5e3);
  EXPECT_EQ(j.at("costs").at("collision").at("weight"), 33.3);
  EXPECT_EQ(j.at("costs").at("collision").at("sigma_floor_m"), 0.25);
  EXPECT_EQ(j.at("safety").at("object_stop").at("decel_mps2"), 6.5);
  EXPECT_EQ(j.at("integrator").at("method"), "euler");
  EXPECT_EQ(j.at("loop").at("planner"), "conventional");
  EXPECT_EQ(j.at("loop").at("planner_model"), "dynamic");
  EXPECT_EQ(j.at("loop").at("sim_model"), "linear_kinematic");
  EXPECT_TRUE(config_to_json(RunConfig{}).at("loop").at("sim_model").is_null());
  EXPECT_EQ(j.at("costs").at("comfort").at("accel_range_mps2"), json::array({-2.5, 1.5}));
  EXPECT_EQ(j.at("sensor").at("seed").get<std::uint64_t>(),
            std::numeric_limits<std::uint64_t>::max());
  EXPECT_FALSE(j.at("costs").at("drive").contains("speed_limit_mps"));
  EXPECT_FALSE(j.at("costs").at("mpcc").contains("desired_progress_mps"));
}

TEST(ConfigJson, UnknownKeyNamesItsPathAndTheAcceptedKeys) {
  const ScenarioError e = config_error(json::parse(R"({"costs": {"drive": {"wieght": 2}}})"));
  EXPECT_EQ(e.file, "c.json");
  EXPECT_EQ(e.path, "/config/costs/drive/wieght");
  EXPECT_EQ(e.reason,
            "unknown key \"wieght\" (did you mean \"weight\"?); accepted keys: "
            "desired_speed_fraction, weight");
  EXPECT_STREQ(e.what(),
               "c.json: /config/costs/drive/wieght: unknown key \"wieght\" (did you mean "
               "\"weight\"?); accepted keys: desired_speed_fraction, weight");

  const ScenarioError top = config_error(json::parse(R"({"horizon": {}, "planner": "dt"})"));
  EXPECT_EQ(top.path, "/config/planner");
  EXPECT_NE(top.reason.find("accepted keys: ceres, costs, decision, horizon, integrator, ipopt, "
                            "limits, loop, prediction, riccati_ipm, safety, sensor, slsqp, solver, "
                            "vehicle"),
            std::string::npos)
      << top.reason;
  // The raw Ipopt option maps are not part of the file.
  EXPECT_EQ(config_error(json::parse(R"({"ipopt": {"string_options": {}}})")).path,
            "/config/ipopt/string_options");
}

TEST(ConfigJson, CommentKeysAreIgnoredEverywhere) {
  const json j = json::parse(R"({
    "$comment": "top",
    "costs": {"$comment": ["any", "value"], "drive": {"$comment": 3, "weight": 2.0}},
    "safety": {"ego_stop": {"$comment": null, "sigma_s_m": 0.4}}
  })");
  const RunConfig c = config_from_json(j, "c.json");
  EXPECT_EQ(c.ocp.drive.weight, 2.0);
  EXPECT_EQ(c.ocp.ego_stop.sigma_s_m, 0.4);
}

TEST(ConfigJson, WrongTypesAreRejectedWithTheirNames) {
  ScenarioError e = config_error(json::parse(R"({"sensor": {"range_m": "far"}})"));
  EXPECT_STREQ(e.what(), "c.json: /config/sensor/range_m: expected a number, got string");
  e = config_error(json::parse(R"({"horizon": {"num_steps": 60.5}})"));
  EXPECT_EQ(e.reason, "expected an integer, got number 60.5");
  e = config_error(json::parse(R"({"horizon": {"num_steps": 60.0}})"));
  EXPECT_EQ(e.reason, "expected an integer, got number 60.0");
  e = config_error(json::parse(R"({"horizon": {"num_steps": 1e12}})"));
  EXPECT_EQ(e.path, "/config/horizon/num_steps");
  e = config_error(json::parse(R"({"horizon": {"num_steps": 10000000000}})"));
  EXPECT_EQ(e.reason, "integer 10000000000 is out of range");
  e = config_error(json::parse(R"({"solver": {"exact_hessian": 1}})"));
  EXPECT_EQ(e.reason, "expected a boolean, got number");
  e = config_error(json::parse(R"({"loop": {"planner": true}})"));
  EXPECT_EQ(e.reason, "expected a string, got boolean");
  e = config_error(json::parse(R"({"vehicle": [1, 2]})"));
  EXPECT_STREQ(e.what(), "c.json: /config/vehicle: expected an object, got array");
  e = config_error(json::parse(R"([1])"));
  EXPECT_EQ(e.path, "/config");
  e = config_error(json::parse(R"({"sensor": {"seed": -1}})"));
  EXPECT_EQ(e.reason, "must be >= 0, got -1");
  e = config_error(json::parse(R"({"sensor": {"seed": null}})"));
  EXPECT_EQ(e.reason, "expected an integer, got null");
  e = config_error(json::parse(R"({"costs": {"comfort": {"accel_range_mps2": [-3, 2, 4]}}})"));
  EXPECT_EQ(e.reason, "expected a [lo, hi] pair, got an array of 3");
  e = config_error(json::parse(R"({"costs": {"comfort": {"jerk_range_mps3": [-3, "x"]}}})"));
  EXPECT_EQ(e.path, "/config/costs/comfort/jerk_range_mps3/1");
}

TEST(ConfigJson, NegativeSigmasAreRejected) {
  ScenarioError e = config_error(json::parse(R"({"sensor": {"sigma_position_m": -0.1}})"));
  EXPECT_STREQ(e.what(),
               "c.json: /config/sensor/sigma_position_m: negative sigma -0.1 (must be >= 0)");
  e = config_error(json::parse(R"({"safety": {"object_stop": {"sigma_v_mps": -1}}})"));
  EXPECT_EQ(e.path, "/config/safety/object_stop/sigma_v_mps");
  EXPECT_EQ(e.reason, "negative sigma -1 (must be >= 0)");
  e = config_error(json::parse(R"({"prediction": {"sigma_growth_mps": -0.3}})"));
  EXPECT_EQ(e.reason, "negative sigma -0.3 (must be >= 0)");
  // Zero is a valid sigma (a noise-free sensor).
  EXPECT_EQ(config_from_json(json::parse(R"({"sensor": {"sigma_speed_mps": 0}})"), "c")
                .sensor.sigma_speed_mps,
            0.0);
}

TEST(ConfigJson, NonFiniteNumbersAreRejected) {
  json j = json::object();
  j["sensor"]["range_m"] = std::numeric_limits<double>::infinity();  // what 1e400 would be
  EXPECT_EQ(config_error(j).reason, "must be finite, got inf");
  j["sensor"]["range_m"] = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(config_error(j).reason, "must be finite, got -inf");
  j["sensor"]["range_m"] = std::nan("");
  EXPECT_EQ(config_error(j).reason, "must be finite, got nan");
  j = json::object();
  j["costs"]["comfort"]["accel_range_mps2"] = {-3.0, std::numeric_limits<double>::infinity()};
  EXPECT_EQ(config_error(j).path, "/config/costs/comfort/accel_range_mps2/1");
}

TEST(ConfigJson, RangesAreChecked) {
  const auto reason = [](const char* text) { return config_error(json::parse(text)).reason; };
  const auto path = [](const char* text) { return config_error(json::parse(text)).path; };
  EXPECT_EQ(reason(R"({"safety": {"risk_alpha": 0.5}})"), "must lie in (0, 0.5), got 0.5");
  EXPECT_EQ(reason(R"({"safety": {"risk_alpha": 0}})"), "must lie in (0, 0.5), got 0");
  EXPECT_EQ(reason(R"({"horizon": {"num_steps": 2}})"), "must be >= 3, got 2");
  EXPECT_EQ(reason(R"({"horizon": {"pinned_steps": 0}})"), "must be >= 1, got 0");
  EXPECT_EQ(path(R"({"horizon": {"num_steps": 6, "pinned_steps": 3}})"),
            "/config/horizon/pinned_steps");
  EXPECT_EQ(reason(R"({"horizon": {"num_steps": 6, "pinned_steps": 3}})"),
            "needs 2 * pinned_steps < num_steps, got pinned_steps 3 and num_steps 6");
  EXPECT_NO_THROW(
      config_from_json(json::parse(R"({"horizon": {"num_steps": 7, "pinned_steps": 3}})"), "c"));
  EXPECT_EQ(reason(R"({"horizon": {"sample_time_s": 0}})"), "must be > 0, got 0");
  EXPECT_EQ(reason(R"({"vehicle": {"length_m": -4.5}})"), "must be > 0, got -4.5");
  EXPECT_EQ(reason(R"({"vehicle": {"max_steer_rad": 1.6}})"), "must lie in (0, 1.5), got 1.6");
  EXPECT_EQ(reason(R"({"safety": {"ego_stop": {"decel_mps2": 0}}})"), "must be > 0, got 0");
  EXPECT_EQ(reason(R"({"decision": {"existence_threshold": 1.5}})"),
            "must be a probability in [0, 1], got 1.5");
  EXPECT_EQ(reason(R"({"decision": {"crossing_stop_threshold": -0.1}})"),
            "must be a probability in [0, 1], got -0.1");
  EXPECT_EQ(reason(R"({"solver": {"time_budget_s": -1}})"), "must be >= 0, got -1");
  EXPECT_NO_THROW(config_from_json(json::parse(R"({"solver": {"time_budget_s": 0}})"), "c"));
  EXPECT_EQ(reason(R"({"solver": {"max_iterations": 0}})"), "must be >= 1, got 0");
  EXPECT_EQ(reason(R"({"limits": {"accel_min_mps2": 1}})"), "must be < 0, got 1");
  EXPECT_EQ(reason(R"({"costs": {"comfort": {"accel_range_mps2": [2, -3]}}})"),
            "needs lo < hi, got [2, -3]");
  EXPECT_EQ(reason(R"({"costs": {"drive": {"desired_speed_fraction": 1.2}}})"),
            "must lie in (0, 1], got 1.2");
  EXPECT_EQ(reason(R"({"costs": {"collision": {"weight": -1}}})"), "must be >= 0, got -1");
  EXPECT_EQ(reason(R"({"ipopt": {"mumps_pivot_order": 8}})"), "must lie in [0, 7], got 8");
  EXPECT_EQ(reason(R"({"loop": {"dynamic_substeps": 0}})"), "must be >= 1, got 0");
  EXPECT_EQ(reason(R"({"loop": {"duration_s": 0}})"), "must be > 0, got 0");
}

// With a dynamic model the substeps must keep RK4 (or Euler) stable for the
// dynamic bicycle's stiffest lateral mode (~157 1/s with the default vehicle).
TEST(ConfigJson, DynamicModelNeedsStableSubsteps) {
  const auto read = [](const char* text) { return config_from_json(json::parse(text), "c"); };
  const auto path = [](const char* text) { return config_error(json::parse(text)).path; };
  const auto reason = [](const char* text) { return config_error(json::parse(text)).reason; };
  const RunConfig defaults = read("{}");
  EXPECT_NO_THROW(read(R"({"loop": {"planner_model": "dynamic"}})"));
  EXPECT_NO_THROW(read(R"({"loop": {"sim_model": "dynamic"}})"));
  EXPECT_GE(defaults.loop.dynamic_substeps,
            stable_substeps(defaults.ocp.integrator, defaults.ocp.sample_time_s,
                            DynamicBicycle{defaults.ocp.vehicle}.stiffest_lateral_rate_per_s()));
  const char* four = R"({"loop": {"planner_model": "dynamic", "dynamic_substeps": 4}})";
  EXPECT_EQ(path(four), "/config/loop/dynamic_substeps");
  EXPECT_EQ(reason(four),
            "needs >= 6 substeps of rk4 per sample_time_s 0.1 s with the dynamic model: its "
            "lateral dynamics at standstill have the rate 157.1 1/s, and a step h with h * rate "
            "> 2.785 makes the discrete dynamics expansive; got 4");
  EXPECT_EQ(path(R"({"loop": {"sim_model": "dynamic", "dynamic_substeps": 5}})"),
            "/config/loop/dynamic_substeps");
  EXPECT_EQ(path(R"({"loop": {"planner_model": "dynamic"}, "integrator": {"method": "euler"}})"),
            "/config/loop/dynamic_substeps");
  EXPECT_NO_THROW(read(
      R"({"loop": {"planner_model": "dynamic"}, "integrator": {"method": "euler", "substeps": 8}})"));
  EXPECT_EQ(path(R"({"loop": {"planner_model": "dynamic"}, "horizon": {"sample_time_s": 0.2}})"),
            "/config/loop/dynamic_substeps");
  // The kinematic models are not stiff: any substep count is accepted.
  EXPECT_NO_THROW(read(R"({"loop": {"dynamic_substeps": 1}})"));
}

TEST(ConfigJson, NamesAndEnumerations) {
  const auto read = [](const char* text) { return config_from_json(json::parse(text), "c"); };
  const auto reason = [](const char* text) { return config_error(json::parse(text)).reason; };
  EXPECT_EQ(read(R"({"integrator": {"method": "euler"}})").ocp.integrator, Integrator::kEuler);
  EXPECT_EQ(reason(R"({"integrator": {"method": "rk5"}})"),
            "unknown integrator 'rk5' (expected rk4 or euler)");
  EXPECT_EQ(read(R"({"loop": {"planner": "conventional"}})").loop.planner,
            PlannerKind::kConventional);
  EXPECT_EQ(reason(R"({"loop": {"planner": "smart"}})"),
            "unknown planner 'smart' (expected dt or conventional)");
  EXPECT_EQ(read(R"({"loop": {"sim_model": "dynamic"}})").loop.sim_model,
            VehicleModelKind::kDynamic);
  EXPECT_EQ(read(R"({"loop": {"sim_model": null}})").loop.sim_model, std::nullopt);
  EXPECT_NE(reason(R"({"loop": {"planner_model": "bicycle"}})").find("'bicycle'"),
            std::string::npos);
  // loop.solver accepts exactly the registered backends
  // (tests/solvers/backend_registry_test.cc pins the registry down).
  std::string names;
  for (const std::string& solver : solver_backend_names()) {
    EXPECT_EQ(read(("{\"loop\": {\"solver\": \"" + solver + "\"}}").c_str()).loop.solver, solver);
    names += (names.empty() ? "" : ", ") + solver;
  }
  EXPECT_EQ(reason(R"({"loop": {"solver": "osqp"}})"),
            "unknown value \"osqp\" (expected one of: " + names + ")");
  EXPECT_EQ(reason(R"({"ipopt": {"mu_strategy": "probing"}})"),
            "unknown value \"probing\" (expected one of: monotone, adaptive)");
}

TEST(ConfigJson, IpoptMumpsTuningAndOptionsFile) {
  const auto reason = [](const json& j) { return config_error(j).reason; };
  EXPECT_EQ(RunConfig{}.ipopt.mumps_node_amalgamation, 20);
  EXPECT_EQ(config_from_json(json::parse(R"({"ipopt": {"mumps_node_amalgamation": 0}})"), "c")
                .ipopt.mumps_node_amalgamation,
            0);
  const ScenarioError negative =
      config_error(json::parse(R"({"ipopt": {"mumps_node_amalgamation": -1}})"));
  EXPECT_EQ(negative.path, "/config/ipopt/mumps_node_amalgamation");
  const std::string missing = testing::source_path("tests/scenario/no_such_file.opt");
  const ScenarioError e = config_error({{"ipopt", {{"options_file", missing}}}});
  EXPECT_EQ(e.path, "/config/ipopt/options_file");
  EXPECT_NE(e.reason.find("cannot read the file '" + missing + "'"), std::string::npos) << e.reason;
  EXPECT_NE(reason({{"ipopt", {{"options_file", 3}}}}), "");
  const std::string present = testing::source_path("tests/scenario/empty_ipopt.opt");
  EXPECT_EQ(config_from_json({{"ipopt", {{"options_file", present}}}}, "c").ipopt.options_file,
            present);
}

TEST(ConfigJson, SlsqpAndCeresSectionsAreChecked) {
  const auto error = [](const char* text) { return config_error(json::parse(text)); };
  EXPECT_EQ(error(R"({"slsqp": {"ftol_rel": -1e-9}})").path, "/config/slsqp/ftol_rel");
  EXPECT_EQ(error(R"({"slsqp": {"evaluations_per_iteration": 0}})").path,
            "/config/slsqp/evaluations_per_iteration");
  EXPECT_EQ(error(R"({"ceres": {"penalty_growth": 1.0}})").reason, "must be > 1, got 1");
  EXPECT_EQ(error(R"({"ceres": {"violation_decrease": 1.0}})").path,
            "/config/ceres/violation_decrease");
  const ScenarioError order = error(R"({"ceres": {"initial_penalty": 1e3, "max_penalty": 10}})");
  EXPECT_EQ(order.path, "/config/ceres/max_penalty");
  EXPECT_EQ(order.reason, "needs max_penalty >= initial_penalty, got 10 and 1000");
  EXPECT_EQ(error(R"({"ceres": {"linear_solver": "cgnr"}})").reason,
            "unknown value \"cgnr\" (expected one of: auto, dense_qr, sparse_normal_cholesky)");
  EXPECT_NE(error(R"({"ceres": {"max_outer_iterations": 2.5}})").reason, "");
  const RunConfig c = config_from_json(
      json::parse(R"({"slsqp": {"slack_scale": 10}, "ceres": {"linear_solver": "dense_qr"}})"),
      "c");
  EXPECT_EQ(c.slsqp.slack_scale, 10.0);
  EXPECT_EQ(c.ceres.linear_solver, "dense_qr");
  EXPECT_EQ(c.ceres.max_outer_iterations, CeresOptions{}.max_outer_iterations);
}

TEST(ConfigJson, BasePathPrefixesEveryErrorPath) {
  const ScenarioError e = expect_scenario_error(
      [] { config_from_json(json::parse(R"({"sensor": {"range_m": -1}})"), "run.json", ""); });
  EXPECT_STREQ(e.what(), "run.json: /sensor/range_m: must be > 0, got -1");
}

TEST(PlannerKind, ParsesAndPrints) {
  for (const PlannerKind k : {PlannerKind::kDecisionTheoretic, PlannerKind::kConventional}) {
    EXPECT_EQ(parse_planner(to_string(k)), k);
  }
  EXPECT_EQ(to_string(PlannerKind::kDecisionTheoretic), "dt");
  EXPECT_EQ(to_string(PlannerKind::kConventional), "conventional");
  try {
    parse_planner("DT");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'DT'"), std::string::npos);
  }
}

}  // namespace
}  // namespace dtmpc
