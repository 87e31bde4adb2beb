// CommonRoad -> dtmpc scenario (commonroad/import.h): the mapping of
// docs/commonroad.md on the samples and on small documents.

#include "dtmpc/commonroad/import.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "dtmpc/commonroad/vehicle_parameters.h"
#include "dtmpc/route/route.h"
#include "dtmpc/scenario/scenario_loader.h"

#include "commonroad_test_util.h"

namespace dtmpc::commonroad {
namespace {

using nlohmann::json;
using testing::sample;
using testing::two_lane_document;

Scenario load(const std::string& name, const ImportOptions& options = {}) {
  return load_commonroad_scenario(sample(name), options, {});
}

bool any_contains(const std::vector<std::string>& lines, const std::string& text) {
  return std::any_of(lines.begin(), lines.end(),
                     [&](const std::string& l) { return l.find(text) != std::string::npos; });
}

TEST(ImportCommonRoad, TutorialEgoStartsAtThePlanningProblemsInitialState) {
  const Scenario s = load("ZAM_Tutorial-1_1_T-1");
  const Route& route = *s.route(s.ego.route).route;
  const Eigen::Vector2d p = route.frenet_to_cartesian(s.ego.s_m, s.ego.d_m);
  // The file's initial state: (15, 0), orientation 0, 22 m/s, time step 0.
  EXPECT_NEAR(p.x(), 15.0, 1e-6);
  EXPECT_NEAR(p.y(), 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(s.ego.speed_mps, 22.0);
  ASSERT_TRUE(s.ego.heading_rad);
  EXPECT_DOUBLE_EQ(*s.ego.heading_rad, 0.0);
  ASSERT_TRUE(s.commonroad);
  EXPECT_EQ(s.commonroad->benchmark_id, "ZAM_Tutorial-1_1_T-1");
  EXPECT_EQ(s.commonroad->planning_problem_id, "100");
  EXPECT_EQ(s.commonroad->initial_time_step, 0);
  // The time step becomes the sample time; the ego is CommonRoad's vehicle 1.
  EXPECT_DOUBLE_EQ(s.config.ocp.sample_time_s, 0.1);
  EXPECT_DOUBLE_EQ(s.config.ocp.vehicle.length_m, kFordEscort.length_m);
  EXPECT_DOUBLE_EQ(s.config.ocp.vehicle.width_m, kFordEscort.width_m);
  EXPECT_DOUBLE_EQ(s.config.ocp.vehicle.lr_m, kFordEscort.b_m);
}

TEST(ImportCommonRoad, TutorialGoalRegionAndDuration) {
  const Scenario s = load("ZAM_Tutorial-1_1_T-1");
  ASSERT_TRUE(s.goal);
  ASSERT_EQ(s.goal->states.size(), 1u);
  const dtmpc::GoalState& g = s.goal->states.front();
  // goalState: time steps 35..40, orientation [-1.0491, 0.95091], lanelet 1.
  ASSERT_TRUE(g.time_s);
  EXPECT_NEAR((*g.time_s)[0], 3.5, 1e-12);
  EXPECT_NEAR((*g.time_s)[1], 4.0, 1e-12);
  ASSERT_TRUE(g.heading_rad);
  EXPECT_DOUBLE_EQ((*g.heading_rad)[0], -1.0491);
  EXPECT_EQ(g.polygons.size(), 1u);
  EXPECT_DOUBLE_EQ(s.config.loop.duration_s, 4.0);
}

TEST(ImportCommonRoad, DynamicObstaclesReplayTheirRecordedTrajectory) {
  const Document d = read_document(sample("ZAM_Tutorial-1_2_T-1"));
  const Scenario s = load("ZAM_Tutorial-1_2_T-1");
  ASSERT_EQ(s.agents.size(), d.obstacles.size());
  for (std::size_t i = 0; i < d.obstacles.size(); ++i) {
    const Obstacle& o = d.obstacles[i];
    const AgentSpec& a = s.agents[i];
    SCOPED_TRACE(o.id);
    EXPECT_EQ(a.id, o.id);
    ASSERT_EQ(o.shape.size(), 1u);
    EXPECT_NEAR(a.length_m, o.shape.front().length_m, 1e-9);
    EXPECT_NEAR(a.width_m, o.shape.front().width_m, 1e-9);
    EXPECT_TRUE(a.real);
    if (!o.dynamic) {
      EXPECT_EQ(a.behavior.kind, AgentBehavior::Kind::kStatic);
      const Eigen::Vector2d p = s.route(a.route).route->frenet_to_cartesian(a.s_m, a.d_m);
      EXPECT_NEAR((p - o.initial.position).norm(), 0.0, 1e-6);
      ASSERT_TRUE(a.behavior.heading_rad);
      EXPECT_NEAR(std::remainder(*a.behavior.heading_rad - o.initial.orientation_rad, 2 * M_PI),
                  0.0, 1e-9);
      continue;
    }
    ASSERT_EQ(a.behavior.kind, AgentBehavior::Kind::kRecordedTrajectory);
    const auto& t = a.behavior.trajectory;
    ASSERT_EQ(t.size(), o.trajectory.size() + 1);
    EXPECT_DOUBLE_EQ(t.front().x_m, o.initial.position.x());
    EXPECT_DOUBLE_EQ(t.back().y_m, o.trajectory.back().position.y());
    EXPECT_NEAR(t.back().t_s, o.trajectory.back().time_step * 0.1, 1e-12);
    EXPECT_DOUBLE_EQ(a.speed_mps, o.initial.velocity_mps);
    // The agent's route passes its recorded positions.
    const Route& route = *s.route(a.route).route;
    for (const RecordedState& r : t) {
      EXPECT_LT(std::abs(route.cartesian_to_frenet(r.x_m, r.y_m).d), 2.0);
    }
  }
}

TEST(ImportCommonRoad, ExistenceProbabilityIsConfigurable) {
  ImportOptions o;
  o.existence_probability = 0.4;
  const Scenario s = load("ZAM_Tutorial-1_2_T-1", o);
  for (const AgentSpec& a : s.agents) EXPECT_DOUBLE_EQ(a.existence_probability, 0.4);
  o.existence_probability = 1.5;
  EXPECT_THROW(load("ZAM_Tutorial-1_2_T-1", o), ImportError);
}

TEST(ImportCommonRoad, SpeedSignsSetTheRouteLimit) {
  const Scenario s = load("FRA_Anglet-1_1_T-1");
  // The ego's lanelets carry sign 274 with 13.888 m/s (50 km/h).
  EXPECT_NEAR(s.route(s.ego.route).speed_limit_mps, 50.0 / 3.6, 1e-9);
}

TEST(ImportCommonRoad, WhatIsNotModelledIsAWarningWithTheLine) {
  const Scenario s = load("FRA_Anglet-1_1_T-1");
  const auto& w = s.commonroad->import_warnings;
  EXPECT_TRUE(any_contains(w, "FRA_Anglet-1_1_T-1.xml:1691: intersection 88248: right-of-way"));
  EXPECT_TRUE(any_contains(w, "FRA_Anglet-1_1_T-1.xml:7269: the goal has no position"));
}

TEST(ImportCommonRoad, HighwayTimeWindowAndAllObstacles) {
  const Scenario s = load("USA_US101-4_1_T-1");
  EXPECT_EQ(s.agents.size(), 22u);
  ASSERT_TRUE(s.goal && s.goal->states.front().time_s);
  EXPECT_NEAR((*s.goal->states.front().time_s)[1], s.config.loop.duration_s, 1e-12);
  // Nothing read over; the one warning: the route moves towards the goal
  // region's centre (the recorded vehicle's place in its lane).
  ASSERT_EQ(s.commonroad->import_warnings.size(), 1u);
  EXPECT_NE(s.commonroad->import_warnings[0].find("the goal region's centre lies"),
            std::string::npos)
      << s.commonroad->import_warnings[0];
}

TEST(ImportCommonRoad, TheDocumentRoundTripsThroughTheLoader) {
  const Scenario s = load("ZAM_Tutorial-1_2_T-1");
  const Scenario t = scenario_from_json(scenario_to_json(s), builtin_defaults(), "again.json");
  ASSERT_EQ(t.agents.size(), s.agents.size());
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    EXPECT_EQ(t.agents[i].behavior.kind, s.agents[i].behavior.kind);
    EXPECT_EQ(t.agents[i].behavior.trajectory.size(), s.agents[i].behavior.trajectory.size());
    EXPECT_DOUBLE_EQ(t.agents[i].s_m, s.agents[i].s_m);
  }
  ASSERT_TRUE(t.goal && t.commonroad);
  EXPECT_EQ(t.commonroad->benchmark_id, s.commonroad->benchmark_id);
  EXPECT_EQ(t.goal->states.front().polygons.size(), s.goal->states.front().polygons.size());
}

TEST(ImportCommonRoad, ARecordedAgentTakesNoPositionOfItsOwn) {
  json doc = import_commonroad(sample("ZAM_Tutorial-1_1_T-1")).scenario;
  doc["agents"][0]["s_m"] = 3.0;
  try {
    scenario_from_json(doc, builtin_defaults(), "edited.json");
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.path, "/agents/0/s_m");
    EXPECT_NE(e.reason.find("given by the recorded trajectory"), std::string::npos);
  }
}

TEST(ImportCommonRoad, AGoalOnTheNeighbourLaneGivesALaneChange) {
  const std::string goal =
      "<position><lanelet ref=\"2\"/></position><time><intervalStart>20</intervalStart>"
      "<intervalEnd>60</intervalEnd></time>";
  const ImportResult r = import_document(read_document_text(two_lane_document("", goal), "lc.xml"));
  const Scenario s = scenario_from_json(r.scenario, builtin_defaults(), "lc.xml");
  const Route& route = *s.route(s.ego.route).route;
  // Starts in lanelet 1 (y = -1.75) and ends on lanelet 2's centre (y = 1.75).
  EXPECT_NEAR(route.frenet_to_cartesian(s.ego.s_m, 0.0).y(), -1.75, 1e-6);
  EXPECT_NEAR(route.vertices().back().y(), 1.75, 1e-6);
  EXPECT_NEAR(route.vertices().back().x(), 100.0, 1e-6);
  // The goal is lanelet 2's polygon; the run lasts to the end of the window.
  EXPECT_EQ(s.goal->states.front().polygons.front().size(), 4u);
  EXPECT_DOUBLE_EQ(s.config.loop.duration_s, 6.0);
}

TEST(ImportCommonRoad, TheRouteMovesTowardsAGoalRegionOffTheLanesCentre) {
  // A goal rectangle centred 0.75 m left of the ego lane's centre (y = -1.75)
  // at x = 80: the route ends 0.75 m left, capped at the corridor
  // (1.75 - 1.674 / 2 - 0.25 = 0.663 m), and is the centerline before the
  // 30 m blend.
  const std::string goal =
      "<position><rectangle><length>4</length><width>2</width><orientation>0</orientation>"
      "<center><x>80</x><y>-1.0</y></center></rectangle></position><time><intervalStart>0"
      "</intervalStart><intervalEnd>60</intervalEnd></time>";
  const ImportResult r =
      import_document(read_document_text(two_lane_document("", goal), "offset.xml"));
  const Scenario s = scenario_from_json(r.scenario, builtin_defaults(), "offset.xml");
  const Route& route = *s.route(s.ego.route).route;
  const double corridor = 1.75 - 0.5 * kFordEscort.width_m - kCorridorMarginM;
  EXPECT_NEAR(route.vertices().back().y(), -1.75 + corridor, 1e-6);
  EXPECT_NEAR(route.frenet_to_cartesian(route.cartesian_to_frenet(40, -1.75).s, 0.0).y(), -1.75,
              1e-6);
  const FrenetPoint at_goal = route.cartesian_to_frenet(80, -1.0);
  EXPECT_NEAR(route.frenet_to_cartesian(at_goal.s, 0.0).y(), -1.75 + corridor, 1e-3);
  EXPECT_TRUE(any_contains(r.warnings,
                           "the goal region's centre lies 0.75 m left of the lanes' "
                           "centre: the ego route moves 0.66 m towards it"));
}

TEST(ImportCommonRoad, AGoalLaneletNoPathReachesIsAnErrorWithTheLine) {
  // Lanelet 3 is not connected to the ego's lanelets.
  const std::string extra =
      "<lanelet id=\"3\"><leftBound><point><x>0</x><y>50</y></point><point><x>10</x><y>50</y>"
      "</point></leftBound><rightBound><point><x>0</x><y>47</y></point><point><x>10</x>"
      "<y>47</y></point></rightBound></lanelet>\n";
  const std::string goal = "<position><lanelet ref=\"3\"/></position>";
  try {
    import_document(read_document_text(two_lane_document("", goal, extra), "far.xml"));
    FAIL() << "expected an ImportError";
  } catch (const ImportError& e) {
    EXPECT_EQ(e.line, 7);  // the goal's <position>
    EXPECT_NE(e.reason.find("no lanelet path"), std::string::npos) << e.what();
  }
}

TEST(ImportCommonRoad, SeveralPlanningProblemsSolveTheFirstUnlessOneIsChosen) {
  std::string doc = two_lane_document("", "<time><exact>5</exact></time>");
  const std::size_t at = doc.find("<planningProblem");
  std::string second = doc.substr(at, doc.find("</planningProblem>") + 18 - at);
  second.replace(second.find("id=\"7\""), 6, "id=\"8\"");
  doc.insert(doc.find("</commonRoad>"), second + "\n");
  const Document d = read_document_text(doc, "two.xml");
  const ImportResult first = import_document(d);
  EXPECT_EQ(first.scenario["commonroad"]["planning_problem_id"], "7");
  EXPECT_TRUE(any_contains(first.warnings,
                           "two.xml:5: the file has 2 planning problems (7, 8): solving the "
                           "first, 7 (choose another with --planning-problem)"));
  ImportOptions o;
  o.planning_problem_id = "8";
  EXPECT_EQ(import_document(d, o).scenario["commonroad"]["planning_problem_id"], "8");
  o.planning_problem_id = "9";
  EXPECT_THROW(import_document(d, o), ImportError);
}

TEST(ImportCommonRoad, LoadAnyScenarioTakesTheXmlDirectly) {
  const Scenario s =
      load_any_scenario(sample("ZAM_Tutorial-1_1_T-1"), {"loop.planner=conventional"});
  EXPECT_TRUE(s.commonroad);
  EXPECT_EQ(s.source, sample("ZAM_Tutorial-1_1_T-1"));
  EXPECT_EQ(to_string(s.config.loop.planner), "conventional");
  // Any other name goes to the JSON loader.
  const Scenario json = load_any_scenario("phantom_cleared", {"loop.planner=conventional"});
  EXPECT_FALSE(json.commonroad);
  EXPECT_EQ(json.name, "phantom_cleared");
  EXPECT_EQ(to_string(json.config.loop.planner), "conventional");
}

}  // namespace
}  // namespace dtmpc::commonroad
