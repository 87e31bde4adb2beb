// The CommonRoad judge's rules (commonroad/judge.h) on hand-made trajectories
// with known answers: collision by occupancy (touching counts, obstacles only
// within their recording, from behind or ahead), on the road (the union of
// the lanelets), KS feasibility (steering rate, acceleration, speed).

#include <cmath>

#include <gtest/gtest.h>

#include "dtmpc/commonroad/judge.h"
#include "dtmpc/commonroad/occupancy.h"

#include "commonroad_test_util.h"

namespace dtmpc::commonroad {
namespace {

using testing::two_lane_document;

const VehicleParameters& P = kFordEscort;

SolutionState at(int step, double x, double y, double psi = 0.0, double v = 10.0,
                 double delta = 0.0) {
  SolutionState s;
  s.time_step = step;
  s.x_m = x;
  s.y_m = y;
  s.orientation_rad = psi;
  s.velocity_mps = v;
  s.steering_angle_rad = delta;
  return s;
}

// A static 2 m x 2 m box at x in [60, 62] in the right lane and a dynamic
// 4 m x 2 m car at x = 30 + t in the left lane, recorded for time steps 0..3.
Document obstacles_document() {
  const std::string obstacles =
      "<staticObstacle id=\"1\"><type>parkedVehicle</type><shape><polygon>"
      "<point><x>60</x><y>-2.75</y></point><point><x>62</x><y>-2.75</y></point>"
      "<point><x>62</x><y>-0.75</y></point><point><x>60</x><y>-0.75</y></point></polygon>"
      "</shape><initialState><position><point><x>0</x><y>0</y></point></position>"
      "<orientation><exact>0</exact></orientation><time><exact>0</exact></time></initialState>"
      "</staticObstacle>\n"
      "<dynamicObstacle id=\"2\"><type>car</type><shape><rectangle><length>4</length><width>2"
      "</width></rectangle></shape><initialState><position><point><x>30</x><y>1.75</y></point>"
      "</position><orientation><exact>0</exact></orientation><time><exact>0</exact></time>"
      "<velocity><exact>10</exact></velocity></initialState><trajectory>"
      "<state><position><point><x>31</x><y>1.75</y></point></position><orientation><exact>0"
      "</exact></orientation><time><exact>1</exact></time><velocity><exact>10</exact></velocity>"
      "</state><state><position><point><x>32</x><y>1.75</y></point></position><orientation>"
      "<exact>0</exact></orientation><time><exact>2</exact></time><velocity><exact>10</exact>"
      "</velocity></state><state><position><point><x>33</x><y>1.75</y></point></position>"
      "<orientation><exact>0</exact></orientation><time><exact>3</exact></time><velocity>"
      "<exact>10</exact></velocity></state></trajectory></dynamicObstacle>\n";
  return read_document_text(two_lane_document(obstacles, "<time><exact>5</exact></time>"),
                            "judge.xml");
}

TEST(JudgeObstacles, TouchingIsACollisionAndAGapIsMeasured) {
  const Document d = obstacles_document();
  const double half = 0.5 * P.length_m;
  // The ego's front edge exactly on the box's rear edge (x = 60): a collision.
  ObstacleVerdict v = judge_obstacles(d, {at(0, 60 - half, -1.75)}, P);
  EXPECT_FALSE(v.collision_free);
  EXPECT_EQ(v.obstacle, "1");
  EXPECT_EQ(v.time_step, 0);
  EXPECT_FALSE(v.from_behind);
  EXPECT_DOUBLE_EQ(v.min_gap_m, 0.0);
  // 0.5 m short of it: free, the gap 0.5 m.
  v = judge_obstacles(d, {at(0, 59.5 - half, -1.75)}, P);
  EXPECT_TRUE(v.collision_free) << v.note;
  EXPECT_NEAR(v.min_gap_m, 0.5, 1e-9);
}

TEST(JudgeObstacles, ADynamicObstacleIsOnlyWhereAndWhenItIsRecorded) {
  const Document d = obstacles_document();
  // The car is at x = 32 at time step 2: an ego there overlaps it, from
  // behind (the car's centre is behind the ego's).
  ObstacleVerdict v = judge_obstacles(d, {at(2, 33.0, 1.75)}, P);
  EXPECT_FALSE(v.collision_free);
  EXPECT_EQ(v.obstacle, "2");
  EXPECT_TRUE(v.from_behind);
  EXPECT_NE(v.note.find("overlaps obstacle 2 (car) at time step 2, from behind"), std::string::npos)
      << v.note;
  // At time step 5 its recording has ended: nothing there.
  v = judge_obstacles(d, {at(5, 33.0, 1.75)}, P);
  EXPECT_TRUE(v.collision_free) << v.note;
}

TEST(JudgeRoad, TheEgoMustStayInsideTheUnionOfTheLanelets) {
  const Document d =
      read_document_text(two_lane_document("", "<time><exact>5</exact></time>"), "road.xml");
  // Straddling the border of the two lanelets (y = 0): on the road.
  RoadVerdict v = judge_road(d, {at(0, 50, 0)}, P);
  EXPECT_TRUE(v.on_road) << v.note;
  EXPECT_NEAR(v.max_outside_m2, 0.0, 1e-9);
  // 0.337 m over the left edge (y = 3.5) along the whole length.
  v = judge_road(d, {at(0, 50, 0), at(1, 50, 3.0)}, P);
  EXPECT_FALSE(v.on_road);
  EXPECT_EQ(v.time_step, 1);
  EXPECT_NEAR(v.max_outside_m2, (3.0 + 0.5 * P.width_m - 3.5) * P.length_m, 1e-9);
  // Beyond the end of the lanelets (x = 100).
  v = judge_road(d, {at(3, 99.0, -1.75)}, P);
  EXPECT_FALSE(v.on_road);
  EXPECT_NEAR(v.max_outside_m2, (99.0 + 0.5 * P.length_m - 100.0) * P.width_m, 1e-9);
}

TEST(JudgeRoad, ARepeatedVertexOfALaneletPieceCountsItsAreaOnce) {
  // The unit square, covered by its left half given with a repeated vertex
  // (as lanelets whose bound points repeat give them): 0.5 m^2 remain.
  const std::vector<Eigen::Vector2d> square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const std::vector<Eigen::Vector2d> half = {{0, 0}, {0.5, 0}, {0.5, 0}, {0.5, 1}, {0, 1}};
  EXPECT_NEAR(uncovered_area(square, {half}), 0.5, 1e-12);
  EXPECT_NEAR(uncovered_area(square, {half, {{0.5, 0}, {1, 0}, {1, 1}, {0.5, 1}}}), 0.0, 1e-12);
}

// KS states of the model itself from the initial state under the inputs
// (v_delta, a), positions back at the centre of gravity.
std::vector<SolutionState> simulated(double v0, const std::vector<std::pair<double, double>>& u) {
  std::vector<double> x = {0.0, 0.0, 0.0, v0, 0.0};
  std::vector<SolutionState> out;
  auto push = [&](int k) {
    out.push_back(
        at(k, x[0] + P.b_m * std::cos(x[4]), x[1] + P.b_m * std::sin(x[4]), x[4], x[3], x[2]));
  };
  push(0);
  for (std::size_t k = 0; k < u.size(); ++k) {
    x = ks_step(x, u[k].first, u[k].second, 0.1, P);
    push(static_cast<int>(k) + 1);
  }
  return out;
}

TEST(JudgeKs, TheModelsOwnMotionIsFeasible) {
  std::vector<std::pair<double, double>> u;
  // Steering in at 0.1 rad/s while accelerating, then out while braking at
  // 9.5 m/s^2 (inside the friction circle: 9.5^2 + 3.4^2 < 11.5^2).
  for (int k = 0; k < 20; ++k) u.push_back({k < 10 ? 0.1 : -0.1, k < 10 ? 1.0 : -9.5});
  const KsVerdict v = judge_ks(simulated(8.0, u), 0.1, P);
  EXPECT_TRUE(v.feasible) << v.note;
  EXPECT_NEAR(v.max_abs_steering_rate_radps, 0.1, 1e-9);
  EXPECT_GT(v.max_decel_mps2, 9.0);
}

TEST(JudgeKs, ASteeringJumpFasterThanTheRateLimitIsInfeasible) {
  // 10 m/s on a circle of steering 0.2 rad from the first step on, while the
  // states say the steering was 0: 0.4 rad/s reaches 0.04 rad in a step.
  const double v = 10.0, L = P.wheelbase_m();
  const double yaw = v / L * std::tan(0.2) * 0.1;
  std::vector<SolutionState> s = {at(0, P.b_m, 0, 0, v, 0.0)};
  // The rear axle on the arc, the centre of gravity b ahead of it.
  const double R = L / std::tan(0.2);
  const Eigen::Vector2d rear(R * std::sin(yaw), R * (1 - std::cos(yaw)));
  s.push_back(
      at(1, rear.x() + P.b_m * std::cos(yaw), rear.y() + P.b_m * std::sin(yaw), yaw, v, 0.2));
  const KsVerdict k = judge_ks(s, 0.1, P);
  EXPECT_FALSE(k.feasible);
  EXPECT_EQ(k.time_step, 0);
  EXPECT_NE(k.note.find("no input within the KS limits reaches the next state"), std::string::npos)
      << k.note;
  // With the steering rate allowed (a vehicle of 5 rad/s) it is feasible.
  VehicleParameters fast = P;
  fast.steering_rate_min_radps = -5.0;
  fast.steering_rate_max_radps = 5.0;
  EXPECT_TRUE(judge_ks(s, 0.1, fast).feasible) << judge_ks(s, 0.1, fast).note;
}

TEST(JudgeKs, AnAccelerationBeyondTheLimitAndASpeedBeyondVmaxAreInfeasible) {
  // 20 m/s^2 at 10 m/s, where the Ford Escort's positive limit is
  // 11.5 * 4.755 / 10 = 5.5 m/s^2.
  const double a = 20.0, dt = 0.1;
  std::vector<SolutionState> s = {at(0, 0, 0, 0, 10.0),
                                  at(1, 10.0 * dt + 0.5 * a * dt * dt, 0, 0, 12.0)};
  KsVerdict k = judge_ks(s, dt, P);
  EXPECT_FALSE(k.feasible);
  EXPECT_NEAR(k.max_accel_mps2, 20.0, 1e-9);
  // The same at 5 m/s^2 is within it.
  s[1] = at(1, 10.0 * dt + 0.5 * 5.0 * dt * dt, 0, 0, 10.5);
  EXPECT_TRUE(judge_ks(s, dt, P).feasible) << judge_ks(s, dt, P).note;
  // 50 m/s is above v_max = 45.8 m/s.
  s = {at(0, 0, 0, 0, 50.0), at(1, 5.0, 0, 0, 50.0)};
  k = judge_ks(s, dt, P);
  EXPECT_FALSE(k.feasible);
  EXPECT_NE(k.note.find("speed 50.00 m/s outside"), std::string::npos) << k.note;
}

TEST(JudgeKs, TheSteeringAngleLimitHolds) {
  const std::vector<SolutionState> s = {at(0, 0, 0, 0, 1.0, 1.0), at(1, 0.1, 0, 0, 1.0, 1.0)};
  const KsVerdict k = judge_ks(s, 0.1, P);
  EXPECT_FALSE(k.feasible);
  EXPECT_NE(k.note.find("steering angle 1.000 rad outside [-0.910, 0.910] rad"), std::string::npos)
      << k.note;
}

}  // namespace
}  // namespace dtmpc::commonroad
