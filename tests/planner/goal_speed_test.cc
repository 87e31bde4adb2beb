// planner/goal_speed.h: the goal's states along the route and v_des before a
// goal region, against closed forms.

#include "dtmpc/planner/goal_speed.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace dtmpc {
namespace {

constexpr double kLimit = 13.89;
constexpr double kCruise = 0.9 * kLimit;
constexpr double kComfort = 2.0;

// A goal region from s = 100 m to s = 110 m.
GoalApproach region(std::optional<std::array<double, 2>> time_s,
                    std::optional<std::array<double, 2>> speed_mps) {
  GoalApproach g;
  g.s_begin_m = 100.0;
  g.s_end_m = 110.0;
  g.time_s = time_s;
  g.speed_mps = speed_mps;
  return g;
}

TEST(GoalApproaches, ProjectTheRegionsOnTheRoute) {
  const Route route = RouteBuilder(0.0, 0.0, 0.0, 1.0).straight(150.0).build();
  GoalSpec goal;
  GoalState box;
  box.polygons.push_back({{40.0, -1.0}, {50.0, -1.0}, {50.0, 1.0}, {40.0, 1.0}});
  box.time_s = std::array<double, 2>{2.0, 5.0};
  GoalState circle;
  circle.circles.push_back({Eigen::Vector2d(120.0, 0.5), 2.0});
  circle.speed_mps = std::array<double, 2>{1.0, 3.0};
  GoalState anywhere;
  anywhere.speed_mps = std::array<double, 2>{0.0, 1.0};
  goal.states = {box, circle, anywhere};
  const std::vector<GoalApproach> a = goal_approaches(goal, route);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_NEAR(a[0].s_begin_m, 40.0, 1e-6);
  EXPECT_NEAR(a[0].s_end_m, 50.0, 1e-6);
  EXPECT_EQ(a[0].time_s, box.time_s);
  EXPECT_NEAR(a[1].s_begin_m, 118.0, 1e-6);
  EXPECT_NEAR(a[1].s_end_m, 122.0, 1e-6);
  EXPECT_EQ(a[1].speed_mps, circle.speed_mps);
  EXPECT_TRUE(std::isinf(a[2].s_begin_m) && a[2].s_begin_m < 0.0);
  EXPECT_TRUE(std::isinf(a[2].s_end_m) && a[2].s_end_m > 0.0);
}

TEST(GoalDesiredSpeed, WithoutAGoalAheadIsTheCruiseSpeed) {
  EXPECT_DOUBLE_EQ(goal_desired_speed({}, 0.0, 0.0, kCruise, kLimit, kComfort), kCruise);
  // Past the region (s > s_end): nothing left to aim at.
  const std::vector<GoalApproach> g = {region(std::array<double, 2>{20.0, 30.0}, std::nullopt)};
  EXPECT_DOUBLE_EQ(goal_desired_speed(g, 111.0, 0.0, kCruise, kLimit, kComfort), kCruise);
}

TEST(GoalDesiredSpeed, BrakesTowardsTheSpeedIntervalAtTheComfortableDeceleration) {
  // [0.6, 6.6] m/s: the upper quarter point 5.1 m/s at the entry s = 100 m.
  const std::vector<GoalApproach> g = {region(std::nullopt, std::array<double, 2>{0.6, 6.6})};
  // 50 m before it: sqrt(5.1^2 + 2 * 2 * 50) = 15.03 > cruise.
  EXPECT_DOUBLE_EQ(goal_desired_speed(g, 50.0, 0.0, kCruise, kLimit, kComfort), kCruise);
  EXPECT_NEAR(goal_desired_speed(g, 95.0, 0.0, kCruise, kLimit, kComfort),
              std::sqrt(5.1 * 5.1 + 2.0 * kComfort * 5.0), 1e-12);
  EXPECT_NEAR(goal_desired_speed(g, 104.0, 0.0, kCruise, kLimit, kComfort), 5.1, 1e-12);
  // A lower bound above the cruise speed: its lower quarter point, never above the limit.
  const std::vector<GoalApproach> fast = {region(std::nullopt, std::array<double, 2>{14.0, 18.0})};
  EXPECT_DOUBLE_EQ(goal_desired_speed(fast, 50.0, 0.0, kCruise, kLimit, kComfort), kLimit);
  const std::vector<GoalApproach> brisk = {region(std::nullopt, std::array<double, 2>{12.0, 16.0})};
  EXPECT_DOUBLE_EQ(goal_desired_speed(brisk, 50.0, 0.0, kCruise, kLimit, kComfort), 13.0);
}

TEST(GoalDesiredSpeed, ReachesTheRegionInsideItsTimeWindow) {
  // Window [10, 20] s; the region's middle s = 105 m.
  const std::vector<GoalApproach> g = {region(std::array<double, 2>{10.0, 20.0}, std::nullopt)};
  // Early: at t = 0 from s = 55 m no faster than 50 m / 10 s.
  EXPECT_DOUBLE_EQ(goal_desired_speed(g, 55.0, 0.0, kCruise, kLimit, kComfort), 5.0);
  // Open window, on time at cruise speed: the cruise speed.
  EXPECT_DOUBLE_EQ(goal_desired_speed(g, 55.0, 12.0, kCruise, kLimit, kComfort), kCruise);
  // Late: 95 m to the middle in 8 s needs 11.875 m/s, above a cruise speed of 10 m/s.
  EXPECT_DOUBLE_EQ(goal_desired_speed(g, 10.0, 12.0, 10.0, kLimit, kComfort), 95.0 / 8.0);
  // Too late even at the limit: the limit, never above.
  EXPECT_DOUBLE_EQ(goal_desired_speed(g, 0.0, 15.0, 10.0, kLimit, kComfort), kLimit);
}

TEST(GoalDesiredSpeed, AnEarlyArrivalWaitsBeforeTheSpeedIntervalsLowerBoundHolds) {
  // Window [10, 20] s, speeds [4, 8] m/s: the lower quarter point 5 m/s.
  const std::vector<GoalApproach> g = {
      region(std::array<double, 2>{10.0, 20.0}, std::array<double, 2>{4.0, 8.0})};
  // From s = 85 m at t = 0: 20 m to the middle at 5 m/s arrive at t = 4 s, early: 20 m / 10 s.
  EXPECT_DOUBLE_EQ(goal_desired_speed(g, 85.0, 0.0, kCruise, kLimit, kComfort), 2.0);
  // At t = 7 s the same 20 m at 5 m/s arrive at t = 11 s, in the window: at least 5 m/s
  // (the early bound 20 / 3 = 6.67 m/s lies above it, below the interval's cap
  // sqrt(7^2 + 2 * 2 * 15)).
  EXPECT_DOUBLE_EQ(goal_desired_speed(g, 85.0, 7.0, kCruise, kLimit, kComfort), 20.0 / 3.0);
  EXPECT_DOUBLE_EQ(goal_desired_speed(g, 85.0, 9.0, 3.0, kLimit, kComfort), 5.0);
}

}  // namespace
}  // namespace dtmpc
