// Goal region, recorded trajectories and the CommonRoad collision verdict
// (sim/goal.h, sim/world.h, commonroad/run_judge.h).

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "dtmpc/commonroad/import.h"
#include "dtmpc/commonroad/run_judge.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/goal.h"
#include "dtmpc/sim/world.h"

#include "commonroad_test_util.h"

namespace dtmpc {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Goal, EveryConditionOfAGoalStateMustHold) {
  GoalState g;
  g.polygons = {{{0, 0}, {10, 0}, {10, 4}, {0, 4}}};
  g.time_s = std::array<double, 2>{1.0, 2.0};
  g.speed_mps = std::array<double, 2>{0.0, 5.0};
  EXPECT_TRUE(goal_state_met(g, {1.5, 5, 2, 0, 4}));
  EXPECT_TRUE(goal_state_met(g, {1.0, 10, 4, 0, 5}));   // boundaries included
  EXPECT_FALSE(goal_state_met(g, {0.9, 5, 2, 0, 4}));   // too early
  EXPECT_FALSE(goal_state_met(g, {1.5, 11, 2, 0, 4}));  // outside
  EXPECT_FALSE(goal_state_met(g, {1.5, 5, 2, 0, 6}));   // too fast
}

TEST(Goal, HeadingIntervalsWrapAround) {
  EXPECT_TRUE(angle_in_interval(2 * kPi + 0.05, {-0.1, 0.1}));
  EXPECT_TRUE(angle_in_interval(-2 * kPi - 0.05, {-0.1, 0.1}));
  EXPECT_FALSE(angle_in_interval(0.2, {-0.1, 0.1}));
  EXPECT_TRUE(angle_in_interval(-kPi + 0.01, {3.0, 3.3}));
}

TEST(Goal, TheVerdictSaysWhenAndWhyNot) {
  GoalSpec goal;
  goal.states.push_back({});
  goal.states[0].circles.push_back({{20, 0}, 2.0});
  goal.states[0].time_s = std::array<double, 2>{2.0, 3.0};
  std::vector<EgoSample> samples;
  for (int k = 0; k <= 10; ++k) samples.push_back({0.1 * k, 10.0 * 0.1 * k, 0, 0, 10});
  GoalVerdict v = judge_goal(goal, samples);
  EXPECT_FALSE(v.reached);
  EXPECT_EQ(v.note,
            "not reached: the run ended at t = 1.00 s, before the goal's time window "
            "[2.00, 3.00] s");
  for (int k = 11; k <= 30; ++k) samples.push_back({0.1 * k, 10.0, 0, 0, 0});  // stops at x = 10
  v = judge_goal(goal, samples);
  EXPECT_FALSE(v.reached);
  EXPECT_NE(v.note.find("position (10.00, 0.00) m outside the goal position"), std::string::npos)
      << v.note;
  samples.back().x_m = 19.0;
  v = judge_goal(goal, samples);
  EXPECT_TRUE(v.reached);
  EXPECT_NEAR(v.time_s, 3.0, 1e-12);
}

TEST(RecordedPose, InterpolatesAndIsPresentOnlyWithinTheRecording) {
  const std::vector<RecordedState> t = {{1.0, 0, 0, 3.1, 2}, {2.0, 10, 0, -3.1, 4}};
  const AgentPose mid = recorded_pose(t, 1.5);
  EXPECT_TRUE(mid.present);
  EXPECT_NEAR(mid.position.x(), 5.0, 1e-12);
  EXPECT_NEAR(mid.speed_mps, 3.0, 1e-12);
  // Along the shorter arc through pi, not through 0.
  EXPECT_NEAR(std::cos(mid.heading_rad), -1.0, 1e-9);
  EXPECT_FALSE(recorded_pose(t, 0.9).present);
  EXPECT_FALSE(recorded_pose(t, 2.1).present);
  EXPECT_TRUE(recorded_pose(t, 2.0).present);
}

// One obstacle in the ego's lane at x = 30 m, recorded from time step 10 to 12.
Scenario scenario_with_late_obstacle() {
  const std::string obstacle =
      "<dynamicObstacle id=\"5\"><type>car</type><shape><rectangle><length>4</length>"
      "<width>2</width></rectangle></shape><initialState><position><point><x>30</x>"
      "<y>-1.75</y></point></position><orientation><exact>0</exact></orientation><time>"
      "<exact>10</exact></time><velocity><exact>0</exact></velocity></initialState>"
      "<trajectory><state><position><point><x>30</x><y>-1.75</y></point></position>"
      "<orientation><exact>0</exact></orientation><time><exact>12</exact></time><velocity>"
      "<exact>0</exact></velocity></state></trajectory></dynamicObstacle>\n";
  const std::string text =
      commonroad::testing::two_lane_document(obstacle, "<time><exact>30</exact></time>");
  const commonroad::ImportResult r =
      commonroad::import_document(commonroad::read_document_text(text, "late.xml"));
  return scenario_from_json(r.scenario, builtin_defaults(), "late.xml");
}

TEST(CommonRoadJudge, OverlapCountsOnlyWhileTheObstacleIsRecorded) {
  const Scenario s = scenario_with_late_obstacle();
  std::vector<EgoSample> samples;
  for (int k = 0; k <= 9; ++k) samples.push_back({0.1 * k, 30, -1.75, 0, 0});
  commonroad::CollisionVerdict v = commonroad::judge_collisions(s, samples, 0.1, 4.5, 1.8);
  ASSERT_TRUE(v.collision_free);
  EXPECT_TRUE(*v.collision_free) << v.note;
  EXPECT_EQ(v.note, "no overlap in 10 time steps with 1 obstacle");
  samples.push_back({1.0, 30, -1.75, 0, 0});
  v = commonroad::judge_collisions(s, samples, 0.1, 4.5, 1.8);
  ASSERT_TRUE(v.collision_free);
  EXPECT_FALSE(*v.collision_free);
  EXPECT_EQ(v.note, "overlaps obstacle 5 at time step 10 (t = 1.00 s)");
}

TEST(CommonRoadJudge, TheEgoRectangleIsTheVehiclesSize) {
  const Scenario s = scenario_with_late_obstacle();
  // Ego centre 4.4 m behind the obstacle's centre at t = 1.1 s: the boxes'
  // half lengths 2 + 2.25 = 4.25 m do not reach; 2.4 + 2 = 4.4 m touch.
  const std::vector<EgoSample> samples = {{1.1, 25.6, -1.75, 0, 0}};
  EXPECT_TRUE(*commonroad::judge_collisions(s, samples, 0.1, 4.5, 1.8).collision_free);
  EXPECT_FALSE(*commonroad::judge_collisions(s, samples, 0.1, 4.9, 1.8).collision_free);
}

TEST(CommonRoadJudge, SamplesOffTheTimeGridCannotBeJudged) {
  const Scenario s = scenario_with_late_obstacle();
  const commonroad::CollisionVerdict v =
      commonroad::judge_collisions(s, {{0.05, 0, -1.75, 0, 0}}, 0.1, 4.5, 1.8);
  EXPECT_FALSE(v.collision_free);
  EXPECT_NE(v.note.find("off the CommonRoad time grid"), std::string::npos) << v.note;
}

}  // namespace
}  // namespace dtmpc
