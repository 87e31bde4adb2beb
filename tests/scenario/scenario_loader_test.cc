// Scenario documents and files (dtmpc/scenario/scenario_loader.h): scene
// objects, references, layering of the configuration, overrides, file-level
// errors and the scenario directory.

#include "dtmpc/scenario/scenario_loader.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scenario/scenario_test_util.h"

namespace dtmpc {
namespace {

using nlohmann::json;
using testing::defaults_document;
using testing::expect_config_eq;
using testing::expect_scenario_eq;
using testing::expect_scenario_error;
using testing::minimal_scenario;
using testing::TempDirTest;

Scenario load(const json& doc) { return scenario_from_json(doc, defaults_document(), "s.json"); }

ScenarioError load_error(const json& doc) {
  return expect_scenario_error([&] { load(doc); });
}

// A scenario with every kind of object and every optional key.
json full_scenario() {
  return json::parse(R"({
    "$comment": "a test scenario",
    "name": "full",
    "description": "every feature",
    "routes": [
      {"id": "main", "speed_limit_mps": 13.89, "lane_half_width_m": 2.0,
       "start": {"x_m": 0, "y_m": 0, "heading_deg": 0}, "spacing_m": 1.0,
       "segments": [{"straight_m": 10}, {"arc": {"radius_m": 10, "angle_deg": 90}},
                    {"straight_m": 30.5}]},
      {"id": "cross", "speed_limit_mps": 8.33, "points": [[15, -40], [15, -10], [15, 40]]}
    ],
    "ego": {"route": "main", "s_m": 2.5, "d_m": 0.3, "speed_mps": 8},
    "agents": [
      {"id": "lead", "route": "main", "s_m": 30, "speed_mps": 7,
       "behavior": {"type": "brake_at_time", "time_s": 2, "decel_mps2": 5}},
      {"id": "parked", "route": "main", "s_m": 45, "d_m": -2.2, "speed_mps": 0,
       "length_m": 6, "width_m": 2.2, "behavior": {"type": "static"}},
      {"id": "crossing", "route": "cross", "s_m": 5, "speed_mps": 8,
       "behavior": {"type": "brake_at_last_moment", "stop_s_m": 28, "decel_mps2": 6,
                    "resume_after_ego_s_m": 25, "resume_accel_mps2": 1.5},
       "real": false, "existence_probability": 0.4, "resolved_at_s": 3.5, "group": "a"},
      {"id": "ghost", "route": "cross", "s_m": 0, "speed_mps": 8, "real": false,
       "existence_probability": 0.4, "group": "a"}
    ],
    "occluders": [{"id": "house", "polygon": [[17, -20], [30, -20], [30, -5], [17, -5]]}],
    "intersections": [
      {"id": "x1", "type": "right_of_way", "crossing_route": "cross", "ego_merge_s_m": 20,
       "crossing_merge_s_m": 30, "crossing_stop_s_m": 26, "crossing_speed_mps": 9}
    ],
    "config": {"costs": {"drive": {"weight": 2.5}}, "loop": {"sim_model": "dynamic"}}
  })");
}

TEST(ScenarioFromJson, MinimalScenarioTakesTheDocumentedDefaults) {
  const Scenario s = load(minimal_scenario());
  EXPECT_EQ(s.name, "minimal");
  EXPECT_EQ(s.description, "");
  EXPECT_EQ(s.source, "s.json");
  ASSERT_EQ(s.routes.size(), 1u);
  EXPECT_EQ(s.routes[0].lane_half_width_m, 1.75);
  EXPECT_DOUBLE_EQ(s.routes[0].route->length(), 100.0);
  EXPECT_EQ(s.ego.d_m, 0.0);
  EXPECT_TRUE(s.agents.empty());
  EXPECT_TRUE(s.occluders.empty());
  EXPECT_TRUE(s.intersections.empty());
  expect_config_eq(s.config, RunConfig{});
}

TEST(ScenarioFromJson, FullScenario) {
  const Scenario s = load(full_scenario());
  ASSERT_EQ(s.routes.size(), 2u);
  // 10 m straight, a 90 degree left arc of radius 10 m, 30.5 m straight north.
  const Route& main = *s.route("main").route;
  EXPECT_NEAR(main.vertices().back().x(), 20.0, 1e-9);
  EXPECT_NEAR(main.vertices().back().y(), 40.5, 1e-9);
  EXPECT_NEAR(main.length(), 10.0 + 5.0 * std::numbers::pi + 30.5, 0.01);
  EXPECT_EQ(s.route("main").lane_half_width_m, 2.0);
  EXPECT_EQ(s.route("cross").speed_limit_mps, 8.33);
  EXPECT_THROW(s.route("nope"), std::out_of_range);

  EXPECT_EQ(s.ego.route, "main");
  EXPECT_EQ(s.ego.s_m, 2.5);
  EXPECT_EQ(s.ego.d_m, 0.3);
  ASSERT_EQ(s.agents.size(), 4u);
  EXPECT_EQ(s.agents[0].behavior.kind, AgentBehavior::Kind::kBrakeAtTime);
  EXPECT_EQ(s.agents[0].behavior.time_s, 2.0);
  EXPECT_EQ(s.agents[0].behavior.decel_mps2, 5.0);
  EXPECT_EQ(s.agents[0].length_m, 4.5);
  EXPECT_TRUE(s.agents[0].real);
  EXPECT_EQ(s.agents[0].existence_probability, 1.0);
  EXPECT_EQ(s.agents[0].resolved_at_s, std::nullopt);
  EXPECT_EQ(s.agents[1].behavior.kind, AgentBehavior::Kind::kStatic);
  EXPECT_EQ(s.agents[1].width_m, 2.2);
  const AgentSpec& crossing = s.agents[2];
  EXPECT_EQ(crossing.behavior.kind, AgentBehavior::Kind::kBrakeAtLastMoment);
  EXPECT_EQ(crossing.behavior.stop_s_m, 28.0);
  EXPECT_EQ(crossing.behavior.resume_after_ego_s_m, 25.0);
  EXPECT_EQ(crossing.behavior.resume_accel_mps2, 1.5);
  EXPECT_FALSE(crossing.real);
  EXPECT_EQ(crossing.existence_probability, 0.4);
  EXPECT_EQ(crossing.resolved_at_s, 3.5);
  EXPECT_EQ(crossing.group, "a");
  EXPECT_EQ(s.agents[3].behavior.kind, AgentBehavior::Kind::kConstantSpeed);
  ASSERT_EQ(s.occluders.size(), 1u);
  EXPECT_EQ(s.occluders[0].polygon.size(), 4u);
  ASSERT_EQ(s.intersections.size(), 1u);
  EXPECT_EQ(s.intersections[0].kind, IntersectionSpec::Kind::kRightOfWay);
  EXPECT_EQ(s.intersections[0].crossing_stop_s_m, 26.0);
  EXPECT_EQ(s.intersections[0].crossing_speed_mps, 9.0);
  EXPECT_EQ(s.config.ocp.drive.weight, 2.5);
  EXPECT_EQ(s.config.loop.sim_model, VehicleModelKind::kDynamic);
}

TEST(ScenarioEquality, ComparesRoutesByGeometryAndEveryOtherField) {
  const Scenario s = load(full_scenario());
  Scenario copy = s;
  // Another Route object through the same vertices is the same route.
  copy.routes[0].route = std::make_shared<const Route>(s.routes[0].route->vertices());
  EXPECT_TRUE(copy == s);
  std::vector<Eigen::Vector2d> moved = s.routes[0].route->vertices();
  moved.back().y() += 0.5;
  copy.routes[0].route = std::make_shared<const Route>(moved);
  EXPECT_FALSE(copy == s);
  copy = s;
  copy.agents.back().behavior.resume_after_ego_s_m = 3.0;
  EXPECT_FALSE(copy == s);
  copy = s;
  copy.occluders[0].polygon[1].x() += 1e-9;
  EXPECT_FALSE(copy == s);
  copy = s;
  copy.config.decision.time_headway_s += 1.0;
  EXPECT_FALSE(copy == s);
}

TEST(ScenarioFromJson, RoundTripThroughJsonIsExact) {
  const Scenario s = load(full_scenario());
  const json written = scenario_to_json(s);
  // The written document carries the full configuration, so any defaults do.
  json other_defaults = defaults_document();
  other_defaults["config"]["costs"]["drive"]["weight"] = 7.0;
  other_defaults["config"]["sensor"]["seed"] = 99;
  expect_scenario_eq(scenario_from_json(written, other_defaults, "s.json"), s);
  expect_scenario_eq(scenario_from_json(json::parse(written.dump()), other_defaults, "s.json"), s);
  // Routes are written as their vertices.
  EXPECT_EQ(written["routes"][0]["points"].size(), s.routes[0].route->vertices().size());
  EXPECT_FALSE(written["routes"][0].contains("segments"));
}

// A scenario built in code in which every field the file format carries
// differs from its C++ default: one agent per behaviour type, one
// intersection per type, every optional value set, and the configuration of
// non_default_config(). (A behaviour's fields that its type does not take
// keep their defaults: the format has no place for them.)
Scenario every_field_scenario() {
  Scenario s;
  s.name = "every_field";
  s.description = "every field set";
  s.source = "s.json";
  RouteSpec main;
  main.id = "main";
  main.route = std::make_shared<const Route>(
      std::vector<Eigen::Vector2d>{{0.0, 0.0}, {40.0, 0.5}, {80.0, 3.25}, {120.0, 3.5}});
  main.speed_limit_mps = 12.5;
  main.lane_half_width_m = 2.25;
  RouteSpec cross;
  cross.id = "cross";
  cross.route = std::make_shared<const Route>(
      std::vector<Eigen::Vector2d>{{60.0, -40.0}, {60.5, 0.0}, {61.0, 40.0}});
  cross.speed_limit_mps = 8.5;
  cross.lane_half_width_m = 1.5;
  s.routes = {main, cross};
  s.ego = {.route = "main", .s_m = 2.5, .d_m = 0.25, .speed_mps = 9.5, .heading_rad = 0.125};

  AgentSpec agent;
  agent.route = "main";
  agent.d_m = -0.75;
  agent.length_m = 5.5;
  agent.width_m = 2.1;
  agent.real = false;
  agent.existence_probability = 0.4;
  agent.resolved_at_s = 3.5;
  agent.group = "group_a";
  AgentSpec constant = agent;
  constant.id = "constant";
  constant.s_m = 30.0;
  constant.speed_mps = 7.5;
  AgentSpec parked = agent;
  parked.id = "parked";
  parked.s_m = 45.0;
  parked.behavior.kind = AgentBehavior::Kind::kStatic;
  parked.behavior.heading_rad = 0.5;
  AgentSpec braking = agent;
  braking.id = "braking";
  braking.s_m = 50.0;
  braking.speed_mps = 6.5;
  braking.behavior.kind = AgentBehavior::Kind::kBrakeAtTime;
  braking.behavior.decel_mps2 = 3.5;
  braking.behavior.time_s = 1.5;
  AgentSpec crossing = agent;
  crossing.id = "crossing";
  crossing.route = "cross";
  crossing.s_m = 5.0;
  crossing.speed_mps = 8.0;
  crossing.behavior = {.kind = AgentBehavior::Kind::kBrakeAtLastMoment,
                       .decel_mps2 = 6.5,
                       .stop_s_m = 33.0,
                       .resume_after_ego_s_m = 70.0,
                       .resume_accel_mps2 = 1.25,
                       .heading_rad = std::nullopt,
                       .trajectory = {}};
  // Position and speed follow from the first state (projected on the route).
  AgentSpec replay = agent;
  replay.id = "replay";
  replay.behavior.kind = AgentBehavior::Kind::kRecordedTrajectory;
  replay.behavior.trajectory = {{0.5, 20.0, 0.25, 0.0125, 4.5}, {0.75, 21.0, 0.3, 0.0135, 4.25}};
  const FrenetPoint f = main.route->cartesian_to_frenet(20.0, 0.25);
  replay.s_m = f.s;
  replay.d_m = f.d;
  replay.speed_mps = 4.5;
  s.agents = {constant, parked, braking, crossing, replay};
  GoalState goal;
  goal.polygons = {{{100.0, 0.0}, {110.0, 0.0}, {110.0, 5.0}}};
  goal.circles = {{.centre = {105.0, 2.0}, .radius_m = 2.5}};
  goal.time_s = std::array<double, 2>{4.5, 6.5};
  goal.speed_mps = std::array<double, 2>{1.5, 9.0};
  goal.heading_rad = std::array<double, 2>{-0.25, 0.75};
  s.goal = GoalSpec{{goal}};
  s.commonroad = CommonRoadOrigin{.benchmark_id = "ZAM_Every-1_1_T-1",
                                  .version = "2020a",
                                  .planning_problem_id = "12",
                                  .time_step_s = 0.05,
                                  .initial_time_step = 3,
                                  .import_warnings = {}};

  s.occluders = {{.id = "house", .polygon = {{63.0, -20.0}, {75.0, -20.0}, {75.0, -5.0}}}};
  IntersectionSpec yield;
  yield.id = "yield_junction";
  yield.kind = IntersectionSpec::Kind::kYield;
  yield.crossing_route = "cross";
  yield.ego_merge_s_m = 60.5;
  yield.crossing_merge_s_m = 40.5;
  yield.crossing_speed_mps = 9.5;
  IntersectionSpec priority = yield;
  priority.id = "priority_junction";
  priority.kind = IntersectionSpec::Kind::kRightOfWay;
  priority.crossing_stop_s_m = 35.5;
  s.intersections = {yield, priority};
  s.config = testing::non_default_config();
  return s;
}

// The same structure (ids, routes, references, types) with every other field
// at its C++ default, to show that every_field_scenario() changes them all.
Scenario default_twin(const Scenario& s) {
  Scenario t;
  for (const RouteSpec& r : s.routes) t.routes.push_back({.id = r.id, .route = r.route});
  t.ego.route = s.ego.route;
  for (const AgentSpec& a : s.agents) {
    AgentSpec d;
    d.id = a.id;
    d.route = a.route;
    d.behavior.kind = a.behavior.kind;
    t.agents.push_back(d);
  }
  for (const OccluderSpec& o : s.occluders) t.occluders.push_back({.id = o.id, .polygon = {}});
  for (const IntersectionSpec& x : s.intersections) {
    IntersectionSpec d;
    d.id = x.id;
    d.kind = x.kind;
    d.crossing_route = x.crossing_route;
    t.intersections.push_back(d);
  }
  return t;
}

TEST(ScenarioToJson, LoadWriteLoadKeepsEveryField) {
  const Scenario s = every_field_scenario();
  const json written = scenario_to_json(s);
  // Other defaults: the written document carries the whole configuration.
  json other_defaults = defaults_document();
  other_defaults["config"]["costs"]["drive"]["weight"] = 7.0;
  other_defaults["config"]["sensor"]["seed"] = 99;
  const Scenario loaded = scenario_from_json(written, other_defaults, "s.json");
  expect_scenario_eq(loaded, s);
  expect_scenario_eq(scenario_from_json(json::parse(written.dump()), other_defaults, "s.json"), s);
  // Written again, the loaded scenario gives the same document.
  EXPECT_EQ(scenario_to_json(loaded), written);

  // Every written value differs from the one a default-valued scenario of the
  // same structure writes, so a field that is not written, or read into the
  // wrong place, changes the loaded scenario and fails the comparison above.
  const json flat = written.flatten();
  const json twin = scenario_to_json(default_twin(s)).flatten();
  const std::regex structure(R"(.*/(id|route|crossing_route|type)$|^/routes/\d+/points/.*)");
  int compared = 0;
  for (const auto& [pointer, value] : flat.items()) {
    if (std::regex_match(pointer, structure)) continue;
    if (pointer == "/agents/1/speed_mps") continue;  // a static agent's speed is 0 by its type
    ++compared;
    if (twin.contains(pointer)) {
      EXPECT_NE(value, twin.at(pointer)) << pointer;
    }
  }
  EXPECT_GT(compared, 150);
  // Every key a scene object's type takes is written.
  EXPECT_TRUE(written.at("agents").at(2).at("behavior").contains("time_s"));
  EXPECT_TRUE(written.at("agents").at(3).at("behavior").contains("resume_after_ego_s_m"));
  EXPECT_TRUE(written.at("intersections").at(1).contains("crossing_stop_s_m"));
  EXPECT_FALSE(written.at("intersections").at(0).contains("crossing_stop_s_m"));
}

TEST(ScenarioFromJson, CommentKeysAreIgnoredEverywhere) {
  json doc = full_scenario();
  const json comment = "documentation";
  doc["routes"][0]["$comment"] = comment;
  doc["routes"][0]["start"]["$comment"] = comment;
  doc["routes"][0]["segments"][1]["$comment"] = comment;
  doc["routes"][0]["segments"][1]["arc"]["$comment"] = comment;
  doc["ego"]["$comment"] = comment;
  doc["agents"][2]["$comment"] = comment;
  doc["agents"][2]["behavior"]["$comment"] = {{"nested", "object"}};
  doc["occluders"][0]["$comment"] = comment;
  doc["intersections"][0]["$comment"] = comment;
  doc["config"]["$comment"] = comment;
  doc["config"]["costs"]["$comment"] = comment;
  expect_scenario_eq(load(doc), load(full_scenario()));
}

TEST(ScenarioFromJson, UnknownKeysNameTheirPath) {
  json doc = full_scenario();
  doc["agents"][2]["behavior"]["decel"] = 3;
  ScenarioError e = load_error(doc);
  EXPECT_EQ(e.path, "/agents/2/behavior/decel");
  EXPECT_EQ(e.reason,
            "unknown key \"decel\"; accepted keys: decel_mps2, heading_rad, resume_accel_mps2, "
            "resume_after_ego_s_m, stop_s_m, time_s, trajectory, type");

  doc = minimal_scenario();
  doc["ego"]["sped_mps"] = 3;
  e = load_error(doc);
  EXPECT_STREQ(e.what(),
               "s.json: /ego/sped_mps: unknown key \"sped_mps\" (did you mean \"speed_mps\"?); "
               "accepted keys: d_m, heading_rad, route, s_m, speed_mps");

  doc = minimal_scenario();
  doc["agent"] = json::array();
  e = load_error(doc);
  EXPECT_EQ(e.path, "/agent");
  EXPECT_NE(e.reason.find("did you mean \"agents\"?"), std::string::npos) << e.reason;

  doc = minimal_scenario();
  doc["config"] = {{"sensor", {{"range", 30}}}};
  e = load_error(doc);
  EXPECT_EQ(e.path, "/config/sensor/range");
  EXPECT_EQ(e.file, "s.json");
}

TEST(ScenarioFromJson, MissingRequiredKeys) {
  json doc = minimal_scenario();
  doc.erase("name");
  EXPECT_STREQ(load_error(doc).what(), "s.json: missing required key \"name\"");
  doc = minimal_scenario();
  doc["ego"].erase("speed_mps");
  EXPECT_STREQ(load_error(doc).what(), "s.json: /ego: missing required key \"speed_mps\"");
  doc = minimal_scenario();
  doc["routes"][0].erase("speed_limit_mps");
  EXPECT_EQ(load_error(doc).path, "/routes/0");
  doc = minimal_scenario();
  doc["routes"] = json::array();
  EXPECT_EQ(load_error(doc).reason, "needs at least one element");
  doc = minimal_scenario();
  doc["agents"] = {{{"id", "a"},
                    {"route", "main"},
                    {"s_m", 3},
                    {"speed_mps", 1},
                    {"behavior", {{"type", "brake_at_time"}, {"decel_mps2", 3}}}}};
  EXPECT_STREQ(load_error(doc).what(),
               "s.json: /agents/0/behavior: missing required key \"time_s\"");
}

TEST(ScenarioFromJson, WrongTypesAndValues) {
  json doc = minimal_scenario();
  doc["ego"]["speed_mps"] = "fast";
  EXPECT_STREQ(load_error(doc).what(), "s.json: /ego/speed_mps: expected a number, got string");
  doc = minimal_scenario();
  doc["name"] = 3;
  EXPECT_EQ(load_error(doc).reason, "expected a string, got number");
  doc = minimal_scenario();
  doc["agents"] = json::object();
  EXPECT_EQ(load_error(doc).reason, "expected an array, got object");
  doc = minimal_scenario();
  doc["ego"]["speed_mps"] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(load_error(doc).reason, "must be finite, got inf");
  doc = minimal_scenario();
  doc["routes"][0]["points"][1][0] = std::nan("");
  EXPECT_EQ(load_error(doc).path, "/routes/0/points/1/0");
  doc = minimal_scenario();
  doc["agents"] = {{{"id", "a"},
                    {"route", "main"},
                    {"s_m", 3},
                    {"speed_mps", 1},
                    {"existence_probability", 1.2}}};
  EXPECT_EQ(load_error(doc).reason, "must be a probability in [0, 1], got 1.2");
  doc["agents"][0]["existence_probability"] = 0.5;
  doc["agents"][0]["length_m"] = 0;
  EXPECT_EQ(load_error(doc).reason, "must be > 0, got 0");
  doc["agents"][0]["length_m"] = 4;
  doc["agents"][0]["behavior"] = {{"type", "teleport"}};
  EXPECT_EQ(load_error(doc).reason,
            "unknown value \"teleport\" (expected one of: constant_speed, static, brake_at_time, "
            "brake_at_last_moment, recorded_trajectory)");
  doc["agents"][0]["behavior"] = {{"type", "static"}};
  EXPECT_EQ(load_error(doc).reason, "a static agent needs speed_mps 0, got 1");
  doc["agents"][0]["behavior"] = {{"type", "constant_speed"}, {"decel_mps2", 2}};
  EXPECT_EQ(load_error(doc).reason,
            "\"decel_mps2\" does not apply to behavior \"constant_speed\" (it takes no "
            "parameters)");
  doc["agents"][0]["behavior"] = {{"type", "brake_at_time"}, {"time_s", 1}, {"decel_mps2", -4}};
  EXPECT_STREQ(load_error(doc).what(),
               "s.json: /agents/0/behavior/decel_mps2: must be > 0, got -4");
  doc["agents"][0]["behavior"] = {
      {"type", "brake_at_time"}, {"time_s", 1}, {"decel_mps2", 4}, {"stop_s_m", 9}};
  EXPECT_EQ(load_error(doc).reason,
            "\"stop_s_m\" does not apply to behavior \"brake_at_time\" (its keys: time_s, "
            "decel_mps2)");
  doc["agents"][0]["behavior"] = {
      {"type", "brake_at_last_moment"}, {"stop_s_m", 2}, {"decel_mps2", 4}};
  EXPECT_EQ(load_error(doc).reason, "must lie within [3, 100] on route \"main\", got 2");
}

TEST(ScenarioFromJson, PositionsMustLieOnTheRoute) {
  json doc = minimal_scenario();
  doc["ego"]["s_m"] = 100.5;
  EXPECT_STREQ(load_error(doc).what(),
               "s.json: /ego/s_m: must lie within [0, 100] on route \"main\", got 100.5");
  doc["ego"]["s_m"] = -1;
  EXPECT_EQ(load_error(doc).path, "/ego/s_m");
  doc["ego"]["s_m"] = 100;
  EXPECT_NO_THROW(load(doc));
  doc["agents"] = {{{"id", "a"}, {"route", "main"}, {"s_m", 120}, {"speed_mps", 1}}};
  EXPECT_EQ(load_error(doc).path, "/agents/0/s_m");
}

TEST(ScenarioFromJson, ReferencesMustNameAnExistingRoute) {
  json doc = full_scenario();
  doc["agents"][1]["route"] = "mian";
  EXPECT_STREQ(load_error(doc).what(),
               "s.json: /agents/1/route: unknown route \"mian\" (routes: main, cross)");
  doc = full_scenario();
  doc["ego"]["route"] = "side";
  EXPECT_EQ(load_error(doc).path, "/ego/route");
  doc = full_scenario();
  doc["intersections"][0]["crossing_route"] = "crossing";
  EXPECT_EQ(load_error(doc).path, "/intersections/0/crossing_route");
  doc = full_scenario();
  doc["intersections"][0]["crossing_route"] = "main";
  EXPECT_EQ(load_error(doc).reason, "must differ from the ego route \"main\"");
}

TEST(ScenarioFromJson, IdsAreUniqueWithinEachList) {
  json doc = full_scenario();
  doc["agents"][3]["id"] = "lead";
  EXPECT_STREQ(load_error(doc).what(),
               "s.json: /agents/3/id: duplicate id \"lead\" (also /agents/0/id)");
  doc = full_scenario();
  doc["routes"][1]["id"] = "main";
  EXPECT_EQ(load_error(doc).path, "/routes/1/id");
  doc = full_scenario();
  doc["occluders"].push_back(doc["occluders"][0]);
  EXPECT_EQ(load_error(doc).path, "/occluders/1/id");
  doc = full_scenario();
  doc["intersections"].push_back(doc["intersections"][0]);
  EXPECT_EQ(load_error(doc).path, "/intersections/1/id");
  doc = full_scenario();
  doc["agents"][0]["id"] = "";
  EXPECT_EQ(load_error(doc).reason, "must not be empty");
  // Lists are separate namespaces.
  doc = full_scenario();
  doc["occluders"][0]["id"] = "main";
  EXPECT_NO_THROW(load(doc));
}

TEST(ScenarioFromJson, RouteGeometry) {
  json doc = minimal_scenario();
  doc["routes"][0]["points"] = {{0, 0}};
  EXPECT_EQ(load_error(doc).reason, "needs at least 2 [x, y] points, got 1");
  doc["routes"][0]["points"] = {{0, 0}, {1, 2, 3}};
  EXPECT_STREQ(load_error(doc).what(),
               "s.json: /routes/0/points/1: expected an [x, y] pair, got an array of 3");
  doc["routes"][0]["points"] = {{0, 0}, {0, 0}};
  EXPECT_EQ(load_error(doc).path, "/routes/0/points");
  doc["routes"][0]["points"] = {{0, 0}, {100, 0}};
  doc["routes"][0]["segments"] = {{{"straight_m", 10}}};
  EXPECT_EQ(load_error(doc).reason, "give either \"points\" or \"start\" + \"segments\", not both");
  doc["routes"][0].erase("segments");
  doc["routes"][0]["spacing_m"] = 0.5;
  EXPECT_EQ(load_error(doc).reason, "applies only to \"start\" + \"segments\" routes");
  doc["routes"][0].erase("spacing_m");
  doc["routes"][0].erase("points");
  EXPECT_EQ(load_error(doc).reason, "needs \"points\" or \"start\" + \"segments\"");
  doc["routes"][0]["segments"] = {{{"straight_m", 100}}};
  EXPECT_EQ(load_error(doc).reason, "missing required key \"start\"");
  doc["routes"][0]["start"] = {{"x_m", 0}, {"y_m", 0}, {"heading_deg", 90}};
  const Scenario s = load(doc);
  EXPECT_NEAR(s.routes[0].route->vertices().back().x(), 0.0, 1e-12);
  EXPECT_NEAR(s.routes[0].route->vertices().back().y(), 100.0, 1e-12);
  doc["routes"][0]["segments"] = json::array();
  EXPECT_EQ(load_error(doc).reason, "needs at least one segment");
  doc["routes"][0]["segments"] = {
      {{"straight_m", 10}, {"arc", {{"radius_m", 5}, {"angle_deg", 9}}}}};
  EXPECT_EQ(load_error(doc).reason, "needs exactly one of \"straight_m\" and \"arc\"");
  doc["routes"][0]["segments"] = {{{"arc", {{"radius_m", -5}, {"angle_deg", 9}}}}};
  EXPECT_EQ(load_error(doc).path, "/routes/0/segments/0/arc/radius_m");
  doc["routes"][0]["segments"] = {{{"arc", {{"radius_m", 5}, {"angle_deg", 0}}}}};
  EXPECT_EQ(load_error(doc).reason, "must not be 0 (left turns > 0, right turns < 0)");
  // A right turn ends to the right (y < 0) of a route heading along +x.
  doc["routes"][0]["start"]["heading_deg"] = 0;
  doc["routes"][0]["segments"] = {{{"arc", {{"radius_m", 20}, {"angle_deg", -90}}}}};
  EXPECT_NEAR(load(doc).routes[0].route->vertices().back().y(), -20.0, 1e-9);
}

TEST(ScenarioFromJson, OccludersAndIntersections) {
  json doc = full_scenario();
  doc["occluders"][0]["polygon"] = {{0, 0}, {1, 0}};
  EXPECT_EQ(load_error(doc).reason, "needs at least 3 [x, y] points, got 2");
  doc["occluders"][0]["polygon"] = {{0, 0}, {1, 0}, {2, 0}};
  EXPECT_EQ(load_error(doc).reason, "polygon has zero area");
  doc["occluders"][0]["polygon"] = {{0, 0}, {1, 0}, {1, std::numeric_limits<double>::infinity()}};
  EXPECT_EQ(load_error(doc).path, "/occluders/0/polygon/2/1");

  doc = full_scenario();
  doc["intersections"][0]["type"] = "yield";
  EXPECT_STREQ(load_error(doc).what(),
               "s.json: /intersections/0/crossing_stop_s_m: applies only to right_of_way "
               "intersections");
  doc["intersections"][0].erase("crossing_stop_s_m");
  EXPECT_EQ(load(doc).intersections[0].kind, IntersectionSpec::Kind::kYield);
  doc["intersections"][0]["type"] = "right_of_way";
  EXPECT_EQ(load_error(doc).reason, "missing required key \"crossing_stop_s_m\"");
  doc["intersections"][0]["crossing_stop_s_m"] = 31;
  EXPECT_EQ(load_error(doc).reason,
            "the stop line must not lie beyond the merge point (crossing_merge_s_m 30), got 31");
  doc["intersections"][0]["crossing_stop_s_m"] = 26;
  doc["intersections"][0]["crossing_speed_mps"] = nullptr;  // null = the speed limit
  EXPECT_EQ(load(doc).intersections[0].crossing_speed_mps, std::nullopt);
  doc["intersections"][0]["ego_merge_s_m"] = 1000;
  EXPECT_EQ(load_error(doc).path, "/intersections/0/ego_merge_s_m");
}

TEST(ScenarioFromJson, GroupsAreRealOrNotTogether) {
  json doc = full_scenario();
  doc["agents"][3]["real"] = true;
  EXPECT_STREQ(load_error(doc).what(),
               "s.json: /agents/3/real: agents of group \"a\" are real or not together, but "
               "/agents/2 has real false");
}

TEST(ScenarioFromJson, ConfigIsDeepMergedOverTheDefaults) {
  json defaults = defaults_document();
  defaults["config"]["costs"]["drive"]["desired_speed_fraction"] = 0.8;
  defaults["config"]["costs"]["comfort"]["accel_range_mps2"] = {-4.0, 2.5};
  defaults["config"]["loop"]["sim_model"] = "dynamic";
  json doc = minimal_scenario();
  doc["config"] = json::parse(R"({
    "costs": {"drive": {"weight": 2.5}, "comfort": {"accel_range_mps2": [-2, 1]}},
    "loop": {"sim_model": null}
  })");
  const Scenario s = scenario_from_json(doc, defaults, "s.json");
  EXPECT_EQ(s.config.ocp.drive.weight, 2.5);                  // from the scenario
  EXPECT_EQ(s.config.ocp.drive.desired_speed_fraction, 0.8);  // sibling kept from the defaults
  EXPECT_EQ(s.config.ocp.comfort.accel_range_mps2[0], -2.0);  // arrays replace
  EXPECT_EQ(s.config.ocp.comfort.accel_range_mps2[1], 1.0);
  EXPECT_EQ(s.config.loop.sim_model, std::nullopt);  // null replaces too
  EXPECT_EQ(s.config.ocp.comfort.weight_range, ComfortCost{}.weight_range);

  doc["config"] = {{"costs", 3}};  // a scalar replaces an object and fails its type check
  EXPECT_STREQ(expect_scenario_error([&] { scenario_from_json(doc, defaults, "s.json"); }).what(),
               "s.json: /config/costs: expected an object, got number");
}

TEST(ScenarioFromJson, TopLevelDurationSetsTheLoopDuration) {
  json doc = minimal_scenario();
  doc["duration_s"] = 7.5;
  EXPECT_EQ(load(doc).config.loop.duration_s, 7.5);
  doc["duration_s"] = -1;
  EXPECT_STREQ(load_error(doc).what(), "s.json: /duration_s: must be > 0, got -1");
  doc["duration_s"] = 7.5;
  doc["config"] = {{"loop", {{"duration_s", 3}}}};
  EXPECT_EQ(load_error(doc).reason, "also set as /config/loop/duration_s; give it once");
}

TEST(ScenarioFromJson, DefaultsMustBeCompleteAndValid) {
  json defaults = defaults_document();
  defaults["config"]["sensor"].erase("seed");
  ScenarioError e = expect_scenario_error(
      [&] { scenario_from_json(minimal_scenario(), defaults, "s.json", "d.json"); });
  EXPECT_STREQ(e.what(),
               "d.json: /config/sensor: missing key \"seed\" (the defaults must set every key)");
  defaults = defaults_document();
  defaults["config"]["sensor"]["range_m"] = -5;
  e = expect_scenario_error(
      [&] { scenario_from_json(minimal_scenario(), defaults, "s.json", "d.json"); });
  EXPECT_EQ(e.file, "d.json");
  EXPECT_EQ(e.path, "/config/sensor/range_m");
  e = expect_scenario_error(
      [&] { scenario_from_json(minimal_scenario(), json::object(), "s.json", "d.json"); });
  EXPECT_STREQ(e.what(), "d.json: missing required key \"config\"");
}

// ---------------------------------------------------------------------------
// Files.

using ReadJsonFile = TempDirTest;

TEST_F(ReadJsonFile, ReadsAValidFile) {
  const std::string p = write("a.json", std::string("{\"a\": [1, 2.5, \"x\", null, true]}"));
  EXPECT_EQ(read_json_file(p), json::parse(R"({"a": [1, 2.5, "x", null, true]})"));
}

TEST_F(ReadJsonFile, MissingFileAndDirectory) {
  const std::string missing = path("missing.json");
  EXPECT_EQ(std::string(expect_scenario_error([&] { read_json_file(missing); }).what()),
            missing + ": no such file");
  EXPECT_EQ(expect_scenario_error([&] { read_json_file(dir_.string()); }).reason,
            "is a directory, not a file");
}

TEST_F(ReadJsonFile, RejectsOversizedFiles) {
  std::string text = "{}";
  text.resize(kMaxJsonFileBytes, ' ');
  EXPECT_EQ(read_json_file(write("limit.json", text)), json::object());  // exactly 4 MiB
  text.push_back(' ');
  const std::string p = write("big.json", text);
  const ScenarioError e = expect_scenario_error([&] { read_json_file(p); });
  EXPECT_EQ(e.file, p);
  EXPECT_EQ(e.path, "");
  EXPECT_EQ(e.reason, "oversized: 4194305 bytes (the limit is 4194304 bytes)");
}

TEST_F(ReadJsonFile, SyntaxErrorsGiveLineAndColumn) {
  const std::string p = write("bad.json", std::string("{\n  \"a\": 1,\n  \"b\": ]\n}\n"));
  const ScenarioError e = expect_scenario_error([&] { read_json_file(p); });
  EXPECT_EQ(e.path, "");
  EXPECT_EQ(e.reason,
            "parse error at line 3, column 8: syntax error while parsing value - unexpected ']'; "
            "expected '[', '{', or a literal");
  EXPECT_NE(expect_scenario_error([&] {
              read_json_file(write("e.json", std::string("")));
            }).reason.find("line 1, column 1"),
            std::string::npos);
  // Comments and trailing commas are not JSON.
  const std::string comment = expect_scenario_error([&] {
                                read_json_file(write("c.json", std::string("{\"a\": 1} // no")));
                              }).reason;
  EXPECT_EQ(comment.rfind("parse error at line 1, column 10: ", 0), 0u) << comment;
  EXPECT_NE(comment.find("expected end of input"), std::string::npos) << comment;
  EXPECT_NE(expect_scenario_error([&] {
              read_json_file(write("t.json", std::string("{\"a\": [1, 2,]}")));
            }).reason.find("parse error at line 1"),
            std::string::npos);
}

TEST_F(ReadJsonFile, BinaryFilesAreNamedAsNotText) {
  // Binary garbage starting with a NUL byte is named as not text, not
  // reported as "unexpected end of input" at line 1, column 1.
  const std::string garbage(
      "\0\x7f"
      "ELF\x02\x01\xff\xfe",
      9);
  const ScenarioError e =
      expect_scenario_error([&] { read_json_file(write("bin.json", garbage)); });
  EXPECT_EQ(e.path, "");
  EXPECT_EQ(e.reason,
            "not a text file: NUL byte at line 1, column 1 (byte 0); a scenario is UTF-8 JSON "
            "text");
  // A NUL later in otherwise valid text (e.g. UTF-16) is named where it is.
  const std::string late("{\n  \"a\": 1\0}", 12);
  EXPECT_EQ(expect_scenario_error([&] { read_json_file(write("late.json", late)); }).reason,
            "not a text file: NUL byte at line 2, column 9 (byte 10); a scenario is UTF-8 JSON "
            "text");
}

TEST_F(ReadJsonFile, NumberOverflowIsRejectedWithItsPosition) {
  const std::string p = write("inf.json", std::string("{\n  \"a\": [0, 1e400]\n}"));
  const ScenarioError e = expect_scenario_error([&] { read_json_file(p); });
  EXPECT_EQ(e.path, "/a/1");
  EXPECT_EQ(e.reason,
            "number 1e400 at line 2, column 12 overflows a double (numbers must be finite)");
}

TEST_F(ReadJsonFile, DuplicateKeysAreRejected) {
  const std::string p = write("dup.json", std::string(R"({"x": {"a": 1, "b": 2, "a": 3}})"));
  const ScenarioError e = expect_scenario_error([&] { read_json_file(p); });
  EXPECT_EQ(e.path, "/x/a");
  EXPECT_EQ(e.reason, "duplicate key \"a\"");
  // Equal keys in different objects are fine.
  EXPECT_NO_THROW(read_json_file(write("ok.json", std::string(R"([{"a": 1}, {"a": 2}])"))));
}

TEST_F(ReadJsonFile, DeepNestingIsRejected) {
  const std::string p = write("deep.json", std::string(100, '[') + std::string(100, ']'));
  EXPECT_EQ(expect_scenario_error([&] { read_json_file(p); }).reason,
            "nesting deeper than 64 levels");
  EXPECT_NO_THROW(read_json_file(write("ok.json", std::string(64, '[') + std::string(64, ']'))));
}

class LoadScenario : public TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    write("defaults.json", defaults_document());
    file_ = write("s.json", minimal_scenario());
  }

  Scenario load_with(const std::vector<std::string>& overrides) {
    return load_scenario(file_, overrides);
  }
  ScenarioError override_error(const std::string& o) {
    return expect_scenario_error([&] { load_with({o}); });
  }

  std::string file_;
};

TEST_F(LoadScenario, ByPathWithTheDefaultsNextToIt) {
  const Scenario s = load_scenario(file_);
  EXPECT_EQ(s.name, "minimal");
  EXPECT_EQ(s.source, file_);
  expect_config_eq(s.config, RunConfig{});
}

TEST_F(LoadScenario, WithoutDefaultsBesideItTheBuiltInDefaultsApply) {
  // A scenario in a user's own folder needs no defaults.json beside it.
  std::filesystem::remove(path("defaults.json"));
  json doc = minimal_scenario();
  doc["config"] = {{"costs", {{"drive", {{"weight", 2.5}}}}}};
  const std::string own = write("own/my.json", doc);
  const Scenario s = load_scenario(own, {"sensor.range_m=30"});
  RunConfig expected;
  expected.ocp.drive.weight = 2.5;
  expected.sensor.range_m = 30.0;
  expect_config_eq(s.config, expected);
  EXPECT_EQ(s.source, own);
  // Overrides of unknown keys are still refused, naming the scenario file.
  const ScenarioError e = expect_scenario_error([&] { load_scenario(own, {"sensor.rnage_m=1"}); });
  EXPECT_EQ(e.file, own);
  // A defaults.json beside the scenario still overrides the built-in ones,
  // and an incomplete one is still an error naming it.
  json defaults = defaults_document();
  defaults["config"]["sensor"]["seed"] = 42;
  write("own/defaults.json", defaults);
  EXPECT_EQ(load_scenario(own).config.sensor.seed, 42u);
  defaults["config"]["sensor"].erase("seed");
  write("own/defaults.json", defaults);
  EXPECT_EQ(expect_scenario_error([&] { load_scenario(own); }).file, path("own/defaults.json"));
}

TEST_F(LoadScenario, ErrorsInTheScenarioFileNameIt) {
  json doc = minimal_scenario();
  doc["ego"]["s_m"] = "start";
  write("s.json", doc);
  EXPECT_EQ(std::string(expect_scenario_error([&] { load_scenario(file_); }).what()),
            file_ + ": /ego/s_m: expected a number, got string");
}

TEST_F(LoadScenario, ByNameFromTheScenarioDirectory) {
  write("other.json", minimal_scenario());
  ::setenv("DTMPC_SCENARIO_DIR", dir_.c_str(), 1);
  EXPECT_EQ(scenario_directory(), dir_.string());
  EXPECT_EQ(load_scenario("other").source, path("other.json"));
  const ScenarioError e = expect_scenario_error([] { load_scenario("nothere"); });
  EXPECT_EQ(e.file, path("nothere.json"));
  EXPECT_EQ(e.reason,
            "no scenario named \"nothere\" in " + dir_.string() + " (available: other, s)");
  // A whole-file error has no JSON pointer: "<file>: <reason>", never "<file>: : <reason>".
  EXPECT_EQ(std::string(e.what()), path("nothere.json") + ": " + e.reason);
  ::unsetenv("DTMPC_SCENARIO_DIR");
  EXPECT_EQ(scenario_directory(), testing::source_path("scenarios"));
}

TEST_F(LoadScenario, OverridesSetValuesOfEveryType) {
  const Scenario s =
      load_with({"costs.drive.weight=2.5", "sensor.range_m=30", "loop.planner=conventional",
                 "loop.sim_model=dynamic", "loop.solver=\"slsqp\"", "solver.exact_hessian=false",
                 "horizon.num_steps=40", "sensor.seed=18446744073709551615",
                 "costs.comfort.accel_range_mps2=[-2, 1]", "costs.comfort.jerk_range_mps3.1=4.5"});
  const RunConfig& c = s.config;
  EXPECT_EQ(c.ocp.drive.weight, 2.5);
  EXPECT_EQ(c.sensor.range_m, 30.0);
  EXPECT_EQ(c.loop.planner, PlannerKind::kConventional);
  EXPECT_EQ(c.loop.sim_model, VehicleModelKind::kDynamic);
  EXPECT_EQ(c.loop.solver, "slsqp");
  EXPECT_FALSE(c.solver.exact_hessian);
  EXPECT_EQ(c.ocp.num_steps, 40);
  EXPECT_EQ(c.sensor.seed, std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(c.ocp.comfort.accel_range_mps2[0], -2.0);
  EXPECT_EQ(c.ocp.comfort.accel_range_mps2[1], 1.0);
  EXPECT_EQ(c.ocp.comfort.jerk_range_mps3[0], -3.0);
  EXPECT_EQ(c.ocp.comfort.jerk_range_mps3[1], 4.5);
  EXPECT_EQ(load_with({"loop.sim_model=dynamic", "loop.sim_model=null"}).config.loop.sim_model,
            std::nullopt);
}

TEST_F(LoadScenario, OverridesApplyAfterTheScenarioConfigAndDuration) {
  json doc = minimal_scenario();
  doc["duration_s"] = 4;
  doc["config"] = {{"costs", {{"drive", {{"weight", 3.0}}}}}};
  write("s.json", doc);
  EXPECT_EQ(load_with({}).config.ocp.drive.weight, 3.0);
  EXPECT_EQ(load_with({}).config.loop.duration_s, 4.0);
  EXPECT_EQ(load_with({"costs.drive.weight=1.5"}).config.ocp.drive.weight, 1.5);
  EXPECT_EQ(load_with({"loop.duration_s=9"}).config.loop.duration_s, 9.0);
}

TEST_F(LoadScenario, OverridesCannotAddKeys) {
  ScenarioError e = override_error("costs.drive.wieght=2.5");
  EXPECT_EQ(e.file, file_);
  EXPECT_EQ(e.path, "/config/costs/drive/wieght");
  EXPECT_EQ(e.reason,
            "override \"costs.drive.wieght=2.5\": unknown key \"wieght\"; accepted keys: "
            "desired_speed_fraction, weight");
  EXPECT_EQ(override_error("planner=dt").path, "/config/planner");
  EXPECT_EQ(override_error("costs.drive.weight.x=1").reason,
            "override \"costs.drive.weight.x=1\": cannot descend into number with \"x\"");
  EXPECT_EQ(override_error("costs.drive=3").reason,
            "override \"costs.drive=3\": is an object; set its keys one by one "
            "(costs.drive.<key>=...)");
  EXPECT_EQ(override_error("costs.comfort.accel_range_mps2.2=1").reason,
            "override \"costs.comfort.accel_range_mps2.2=1\": no element \"2\" in an array of 2");
  EXPECT_EQ(override_error("sensor.range_m").reason,
            "override \"sensor.range_m\": expected dotted.path=value");
  EXPECT_EQ(override_error("sensor..range_m=3").reason,
            "override \"sensor..range_m=3\": empty path component");
}

TEST_F(LoadScenario, OverrideValuesAreTypeChecked) {
  ScenarioError e = override_error("sensor.range_m=far");
  EXPECT_EQ(std::string(e.what()),
            file_ +
                ": /config/sensor/range_m: expected a number, got string (set by override "
                "\"sensor.range_m=far\")");
  EXPECT_EQ(override_error("solver.exact_hessian=yes").reason,
            "expected a boolean, got string (set by override \"solver.exact_hessian=yes\")");
  EXPECT_EQ(override_error("horizon.num_steps=2.5").reason,
            "expected an integer, got number 2.5 (set by override \"horizon.num_steps=2.5\")");
  EXPECT_EQ(override_error("sensor.sigma_position_m=-1").reason,
            "negative sigma -1 (must be >= 0) (set by override \"sensor.sigma_position_m=-1\")");
  EXPECT_EQ(override_error("loop.planner=smart").reason,
            "unknown planner 'smart' (expected dt or conventional) (set by override "
            "\"loop.planner=smart\")");
  EXPECT_EQ(override_error("costs.comfort.accel_range_mps2=[1, -1]").path,
            "/config/costs/comfort/accel_range_mps2");
  // A number given as a quoted string stays a string.
  EXPECT_EQ(override_error("sensor.range_m=\"30\"").reason,
            "expected a number, got string (set by override \"sensor.range_m=\\\"30\\\"\")");
}

TEST(ListScenarios, ListsScenarioFilesOnly) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("dtmpc_list_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "sub.json");  // a directory, not a scenario
  for (const char* name :
       {"b.json", "a.json", "defaults.json", "schema.json", "notes.txt", "c.json.bak"}) {
    std::ofstream(dir / name) << "{}";
  }
  EXPECT_EQ(list_scenarios(dir.string()), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(expect_scenario_error([&] { list_scenarios((dir / "a.json").string()); }).reason,
            "not a directory");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace dtmpc
