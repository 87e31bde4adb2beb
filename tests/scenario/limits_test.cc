// The loader's limits (dtmpc/scenario/limits.h): what cannot be planned in
// reasonable time and memory is refused with the limit and its reason, and
// scenarios/schema.json states the same numbers. Before the limits,
// duration_s 1e12 ran until killed and horizon.num_steps 100000 took 46 s
// and 2.1 GB for a 4 s scenario.

#include "dtmpc/scenario/limits.h"

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/scenario/scenario_loader.h"

#include "scenario/scenario_test_util.h"

namespace dtmpc {
namespace {

using nlohmann::json;
using testing::defaults_document;
using testing::expect_scenario_error;
using testing::minimal_scenario;
using testing::source_path;

/// The error of `doc` with `override` applied through a scenario file and
/// the built-in defaults (as `dtmpc run my.json --set ...`).
class Limits : public testing::TempDirTest {
 protected:
  ScenarioError override_error(const std::string& o, const json& doc = minimal_scenario()) {
    const std::string file = write("s.json", doc);
    return expect_scenario_error([&] { load_scenario(file, {o}); });
  }
  void expect_loads(const std::string& o) {
    const std::string file = write("s.json", minimal_scenario());
    EXPECT_NO_THROW(load_scenario(file, {o})) << o;
  }
};

std::string limit_text(const char* relation, double value, const limits::Limit& l) {
  std::ostringstream out;
  out << "must be " << relation << " " << value << " (limit: " << l.reason << ")";
  return out.str();
}

struct ConfigLimit {
  const char* key;       // dotted path under config
  const char* too_far;   // a value beyond the limit
  const char* at_limit;  // the limit itself, accepted
  const char* relation;  // "<=" or ">="
  limits::Limit limit;
};

const std::vector<ConfigLimit>& config_limits() {
  static const std::vector<ConfigLimit> kLimits = {
      {"loop.duration_s", "1e12", "600", "<=", limits::kMaxDurationS},
      {"horizon.num_steps", "100000", "1000", "<=", limits::kMaxNumSteps},
      {"horizon.sample_time_s", "0.001", "0.01", ">=", limits::kMinSampleTimeS},
      {"integrator.substeps", "1000", "20", "<=", limits::kMaxSubsteps},
      {"loop.dynamic_substeps", "1000", "20", "<=", limits::kMaxSubsteps},
      {"solver.time_budget_s", "1e9", "60", "<=", limits::kMaxTimeBudgetS},
      {"loop.initial_time_budget_s", "1e9", "60", "<=", limits::kMaxTimeBudgetS},
      {"solver.max_iterations", "1000000", "3000", "<=", limits::kMaxIterations},
      {"sensor.visibility_step_m", "1e-6", "0.05", ">=", limits::kMinVisibilityStepM},
      {"sensor.range_m", "1e308", "10000", "<=", limits::kMaxSensorRangeM},
  };
  return kLimits;
}

TEST_F(Limits, ConfigValuesBeyondALimitAreRefusedWithTheLimitAndItsReason) {
  for (const ConfigLimit& c : config_limits()) {
    SCOPED_TRACE(c.key);
    const std::string o = std::string(c.key) + "=" + c.too_far;
    const ScenarioError e = override_error(o);
    std::string pointer = "/config/" + std::string(c.key);
    for (char& ch : pointer) {
      if (ch == '.') ch = '/';
    }
    EXPECT_EQ(e.path, pointer);
    EXPECT_EQ(e.reason.rfind(limit_text(c.relation, c.limit.value, c.limit), 0), 0u) << e.reason;
    EXPECT_NE(e.reason.find("(set by override \"" + o + "\")"), std::string::npos) << e.reason;
    expect_loads(std::string(c.key) + "=" + c.at_limit);
  }
}

TEST_F(Limits, AHugeDurationAndHorizonAreRefusedWithTheirLimit) {
  json doc = minimal_scenario();
  doc["duration_s"] = 1e12;
  const ScenarioError d = override_error("sensor.seed=1", doc);
  EXPECT_EQ(d.path, "/duration_s");
  EXPECT_EQ(d.reason,
            "must be <= 600 (limit: a run keeps every replan for its log: 600 s are 3000 replans "
            "at the default interval, minutes of CPU and tens of MB), got 1000000000000");
  EXPECT_EQ(override_error("horizon.num_steps=100000").reason,
            "must be <= 1000 (limit: the NLP grows linearly with N: 1000 steps take ~0.6 s of CPU "
            "and ~70 MB per replan (100000 took 46 s and 2.1 GB)), got 100000 (set by override "
            "\"horizon.num_steps=100000\")");
}

TEST(LimitsSchema, StatesTheSameNumbers) {
  const json schema = read_json_file(source_path("scenarios/schema.json"));
  const json& defs = schema.at("$defs");
  for (const ConfigLimit& c : config_limits()) {
    SCOPED_TRACE(c.key);
    const std::string key(c.key);
    const std::string section = key.substr(0, key.find('.'));
    const json& property =
        defs.at("config_" + section).at("properties").at(key.substr(key.find('.') + 1));
    const char* bound = std::string(c.relation) == "<=" ? "maximum" : "minimum";
    ASSERT_TRUE(property.contains(bound)) << property.dump();
    EXPECT_EQ(property.at(bound).get<double>(), c.limit.value);
    EXPECT_NE(property.at("description").get<std::string>().find("limit"), std::string::npos);
  }
  EXPECT_EQ(schema.at("properties").at("duration_s").at("maximum").get<double>(),
            limits::kMaxDurationS.value);
  const json& props = schema.at("properties");
  EXPECT_EQ(props.at("routes").at("maxItems").get<double>(), limits::kMaxRoutes.value);
  EXPECT_EQ(props.at("agents").at("maxItems").get<double>(), limits::kMaxAgents.value);
  EXPECT_EQ(props.at("occluders").at("maxItems").get<double>(), limits::kMaxOccluders.value);
  EXPECT_EQ(props.at("intersections").at("maxItems").get<double>(),
            limits::kMaxIntersections.value);
  EXPECT_EQ(defs.at("route").at("properties").at("points").at("maxItems").get<double>(),
            limits::kMaxRouteVertices.value);
}

// A scenario with `n` copies of `element` in the list `key`, ids made unique.
json with_list(const std::string& key, const json& element, int n) {
  json doc = minimal_scenario();
  doc[key] = json::array();
  for (int i = 0; i < n; ++i) {
    json e = element;
    e["id"] = "e" + std::to_string(i);
    doc[key].push_back(e);
  }
  return doc;
}

TEST(LimitsScenario, ListsAreBounded) {
  const json agent = {
      {"route", "main"}, {"s_m", 50}, {"speed_mps", 0}, {"behavior", {{"type", "static"}}}};
  EXPECT_NO_THROW(scenario_from_json(with_list("agents", agent, 256), defaults_document(), "s"));
  const ScenarioError a = expect_scenario_error(
      [&] { scenario_from_json(with_list("agents", agent, 257), defaults_document(), "s"); });
  EXPECT_EQ(a.path, "/agents");
  EXPECT_EQ(a.reason.rfind("at most 256 agents (limit: each agent is predicted", 0), 0u)
      << a.reason;
  EXPECT_NE(a.reason.find("got 257"), std::string::npos);

  const json wall = {{"polygon", {{60, 5}, {61, 5}, {61, 6}, {60, 6}}}};
  const ScenarioError o = expect_scenario_error(
      [&] { scenario_from_json(with_list("occluders", wall, 257), defaults_document(), "s"); });
  EXPECT_EQ(o.path, "/occluders");
  // 4096 vertices in all polygons together: 200 squares and a 3300-gon are 4100.
  json many = with_list("occluders", wall, 200);
  json big = {{"id", "big"}, {"polygon", json::array()}};
  for (int i = 0; i < 3300; ++i) {
    const double phi = 6.283185307179586 * i / 3300;
    big["polygon"].push_back({200 + 10 * std::cos(phi), 50 + 10 * std::sin(phi)});
  }
  many["occluders"].push_back(big);
  const ScenarioError v =
      expect_scenario_error([&] { scenario_from_json(many, defaults_document(), "s"); });
  EXPECT_EQ(v.path, "/occluders/200/polygon");
  EXPECT_EQ(v.reason.rfind("at most 4096 occluder vertices in all polygons together", 0), 0u)
      << v.reason;
}

TEST(LimitsScenario, HypothesisGroupsAreBounded) {
  // Each group of uncertain agents is a maneuver branch of the OCP.
  json agent = {{"route", "main"},
                {"s_m", 50},
                {"speed_mps", 0},
                {"behavior", {{"type", "static"}}},
                {"existence_probability", 0.5}};
  EXPECT_NO_THROW(scenario_from_json(with_list("agents", agent, 8), defaults_document(), "s"));
  const ScenarioError e = expect_scenario_error(
      [&] { scenario_from_json(with_list("agents", agent, 9), defaults_document(), "s"); });
  EXPECT_EQ(e.path, "/agents/8/existence_probability");
  EXPECT_EQ(e.reason.rfind("at most 8 hypothesis groups of uncertain agents", 0), 0u) << e.reason;
  // In one group, any number of uncertain agents is one branch.
  agent["group"] = "g";
  EXPECT_NO_THROW(scenario_from_json(with_list("agents", agent, 20), defaults_document(), "s"));
}

TEST(LimitsScenario, RouteGeometryIsBoundedBeforeItIsBuilt) {
  json doc = minimal_scenario();
  doc["routes"][0] = {{"id", "main"},
                      {"speed_limit_mps", 10},
                      {"start", {{"x_m", 0}, {"y_m", 0}, {"heading_deg", 0}}},
                      {"segments", {{{"straight_m", 100}}, {{"straight_m", 1e12}}}}};
  const ScenarioError l =
      expect_scenario_error([&] { scenario_from_json(doc, defaults_document(), "s"); });
  EXPECT_EQ(l.path, "/routes/0/segments/1/straight_m");
  EXPECT_EQ(l.reason.rfind("the route must be at most 10000 m long (limit: ", 0), 0u) << l.reason;
  doc["routes"][0]["segments"] = {{{"straight_m", 100}}};
  doc["routes"][0]["spacing_m"] = 1e-4;
  const ScenarioError n =
      expect_scenario_error([&] { scenario_from_json(doc, defaults_document(), "s"); });
  EXPECT_EQ(n.path, "/routes/0/segments/0/straight_m");
  EXPECT_EQ(n.reason.rfind("at most 100000 route vertices (limit: ", 0), 0u) << n.reason;
  doc["routes"][0]["segments"] = {{{"arc", {{"radius_m", 10}, {"angle_deg", 1e9}}}}};
  doc["routes"][0].erase("spacing_m");
  EXPECT_EQ(expect_scenario_error([&] { scenario_from_json(doc, defaults_document(), "s"); }).path,
            "/routes/0/segments/0/arc");
  // Given as points, the same limits apply.
  doc["routes"][0] = {{"id", "main"}, {"speed_limit_mps", 10}, {"points", {{0, 0}, {20000, 0}}}};
  EXPECT_EQ(expect_scenario_error([&] { scenario_from_json(doc, defaults_document(), "s"); }).path,
            "/routes/0/points");
}

}  // namespace
}  // namespace dtmpc
