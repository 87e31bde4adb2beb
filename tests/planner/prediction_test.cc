// predict_object (planner/prediction.h): which samples carry the follow-drive
// constraint (eq:chance_constraints_braking_delta). Closed forms on the
// straight road of scenarios/follow_drive.json (route "road" along +x).

#include "dtmpc/planner/prediction.h"

#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dtmpc/scenario/scenario_loader.h"

namespace dtmpc {
namespace {

PerceivedObject on_road(double s_m, double speed_mps) {
  PerceivedObject o;
  o.id = "car";
  o.route = "road";
  o.group = "car";
  o.x_m = s_m;
  o.s_on_route_m = s_m;
  o.speed_mps = speed_mps;
  o.covariance = Eigen::Matrix2d::Identity() * 0.04;
  return o;
}

constexpr double kEgoS = 10.0;  // the ego of follow_drive.json
constexpr int kSteps = 60;
constexpr double kDt = 0.1;

TEST(PredictObject, AVehicleAheadInTheEgoLaneIsFollowedOnEverySample) {
  const Scenario sc = load_scenario("follow_drive");
  const ObjectPrediction p = predict_object(on_road(45.0, 9.0), sc, kEgoS, kSteps, kDt);
  ASSERT_EQ(p.samples.size(), kSteps + 1u);
  for (int i = 0; i <= kSteps; ++i) {
    EXPECT_NEAR(p.samples[i].s_m, 45.0 + 9.0 * i * kDt, 1e-6) << i;
    EXPECT_TRUE(p.samples[i].follow) << i;
  }
}

// A faster vehicle 10 m behind the ego is predicted (constant speed) to pass
// the ego's current position at t = 10 / 5 = 2 s. It is not a lead: the
// follow constraint would make the ego stop behind where the follower will
// be, i.e. brake hard in front of it (what made dtmpc stop on the CommonRoad
// samples FRA_Anglet and USA_US101 and be rear-ended). It stays near the
// route (collision cost and g_crc still see it).
TEST(PredictObject, AFasterVehicleBehindTheEgoIsNeverALead) {
  const Scenario sc = load_scenario("follow_drive");
  const ObjectPrediction p = predict_object(on_road(0.0, 5.0), sc, kEgoS, kSteps, kDt);
  int ahead_of_ego_now = 0;
  for (int i = 0; i <= kSteps; ++i) {
    EXPECT_FALSE(p.samples[i].follow) << i;
    EXPECT_TRUE(p.samples[i].near_route) << i;
    if (p.samples[i].s_m > kEgoS) ++ahead_of_ego_now;
  }
  EXPECT_EQ(ahead_of_ego_now, 40);  // samples 21..60 lie past s = 10 m
}

// A ramp 6 m to the right of the road that joins it between x = 20 m and
// x = 50 m (a cosine blend) and runs on it afterwards.
Scenario merge_scenario() {
  nlohmann::json road = nlohmann::json::array(), ramp = nlohmann::json::array();
  for (double x = 0.0; x <= 300.0; x += 2.0) {
    road.push_back({x, 0.0});
    const double u = std::clamp((x - 20.0) / 30.0, 0.0, 1.0);
    ramp.push_back({x, -6.0 * 0.5 * (1.0 + std::cos(M_PI * u))});
  }
  const nlohmann::json doc = {
      {"name", "merge"},
      {"duration_s", 6.0},
      {"routes",
       {{{"id", "road"}, {"speed_limit_mps", 13.89}, {"lane_half_width_m", 1.75}, {"points", road}},
        {{"id", "ramp"},
         {"speed_limit_mps", 13.89},
         {"lane_half_width_m", 1.75},
         {"points", ramp}}}},
      {"ego", {{"route", "road"}, {"s_m", kEgoS}, {"speed_mps", 5.0}}},
      {"agents", nlohmann::json::array()}};
  return scenario_from_json(doc, builtin_defaults(), "merge.json");
}

PerceivedObject on_ramp(double x_m, double speed_mps) {
  PerceivedObject o = on_road(x_m, speed_mps);
  o.route = "ramp";
  o.y_m = -6.0;
  return o;
}

// A vehicle on the ramp beside and behind the ego (5 m/s) is outside the ego
// lane now; it enters the lane at about x = 45 m at t = 4 s, ahead of the
// ego's 10 + 5 t = 30 m: a merge in front of the ego. Once its prediction
// lies in the ego lane ahead of the ego it is a lead.
TEST(PredictObject, AVehicleMergingInFrontOfTheEgoBecomesALead) {
  const Scenario sc = merge_scenario();
  const PerceivedObject o = on_ramp(5.0, 10.0);
  const ObjectPrediction p = predict_object(o, sc, kEgoS, kSteps, kDt, 0.0, 5.0);
  EXPECT_FALSE(p.samples[0].follow);
  EXPECT_LT(p.samples[0].s_m, kEgoS);
  EXPECT_NEAR(p.samples[0].d_m, -6.0, 1e-3);
  // From x = 60 m on (t >= 5.5 s) it drives on the road, 50 m ahead of the ego's s.
  for (int i = 55; i <= kSteps; ++i) {
    EXPECT_NEAR(p.samples[i].d_m, 0.0, 0.05) << i;
    EXPECT_TRUE(p.samples[i].follow) << i;
  }
}

// The same merge with the ego at 12 m/s: the vehicle enters the lane behind
// where the ego will be (10 + 12 t = 58 m at t = 4 s). It merges in as a
// follower, never a lead, although its prediction lies ahead of the ego's
// current position: the follow constraint would otherwise make the ego brake
// for a vehicle that ends up behind it (ZAM_Tutorial-1_1 of the CommonRoad
// samples: the recorded car 42 then ran into the braking ego).
TEST(PredictObject, AVehicleMergingBehindTheEgoIsNeverALead) {
  const Scenario sc = merge_scenario();
  const ObjectPrediction p = predict_object(on_ramp(5.0, 10.0), sc, kEgoS, kSteps, kDt, 0.0, 12.0);
  int in_lane_ahead_of_ego_now = 0;
  for (int i = 0; i <= kSteps; ++i) {
    EXPECT_FALSE(p.samples[i].follow) << i;
    if (std::abs(p.samples[i].d_m) < 1.75 && p.samples[i].s_m > kEgoS) ++in_lane_ahead_of_ego_now;
  }
  EXPECT_GT(in_lane_ahead_of_ego_now, 10) << "the rule must be what decides";
}

}  // namespace
}  // namespace dtmpc
