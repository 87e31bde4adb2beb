// F_DT, the decision function (planner/decision.h, paper Section V-E): the maneuver weights of
// ExistenceDecision are the existence probabilities (p and 1 - p for one uncertain group), and
// CrossingDecision's weights are the crossing probability P = Phi((mu_stop - s_conflict) /
// sigma_stop) of the oncoming vehicle's Gaussian stop position (Lemma 1, Lemma 2), worked out
// here by hand from the scenario's numbers.

#include "dtmpc/planner/decision.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/scenario/scenario_loader.h"

namespace dtmpc {
namespace {

PerceivedObject object(const std::string& id, const std::string& group, double existence) {
  PerceivedObject o;
  o.id = id;
  o.group = group;
  o.route = "road";
  o.existence_probability = existence;
  o.covariance = Eigen::Matrix2d::Identity() * 0.04;
  return o;
}

DecisionResult decide(const DecisionFunction& f, const Scenario& sc,
                      const std::vector<PerceivedObject>& objects,
                      PlannerKind planner = PlannerKind::kDecisionTheoretic) {
  DecisionInput in;
  in.scenario = &sc;
  in.planner = planner;
  in.objects = &objects;
  return f.decide(in);
}

const ManeuverBranch& branch(const DecisionResult& r, const std::string& name) {
  for (const ManeuverBranch& b : r.maneuvers) {
    if (b.name == name) return b;
  }
  throw std::runtime_error("no branch " + name);
}

TEST(ExistenceDecision, OneUncertainObjectOfExistencePGivesWeightsPAndOneMinusP) {
  const Scenario sc = load_scenario("phantom_cleared");
  const std::vector<PerceivedObject> objects = {object("phantom", "phantom", 0.3)};
  const DecisionResult r = decide(ExistenceDecision(), sc, objects);
  ASSERT_EQ(r.maneuvers.size(), 2u);
  EXPECT_DOUBLE_EQ(branch(r, "phantom").weight, 0.3);
  EXPECT_DOUBLE_EQ(branch(r, "no_phantom").weight, 0.7);
  // The branch that considers the object sees it; its complement does not.
  EXPECT_EQ(branch(r, "phantom").cost_objects, std::vector<int>({0}));
  EXPECT_TRUE(branch(r, "no_phantom").cost_objects.empty());
  EXPECT_FALSE(r.stop_before_s_m.has_value());
}

TEST(ExistenceDecision, CertainObjectsAreInEveryBranch) {
  const Scenario sc = load_scenario("phantom_cleared");
  const std::vector<PerceivedObject> objects = {object("truck", "truck", 1.0),
                                                object("phantom", "phantom", 0.8)};
  const DecisionResult r = decide(ExistenceDecision(), sc, objects);
  ASSERT_EQ(r.maneuvers.size(), 2u);
  EXPECT_DOUBLE_EQ(branch(r, "phantom").weight, 0.8);
  EXPECT_NEAR(branch(r, "no_phantom").weight, 0.2, 1e-15);
  EXPECT_EQ(branch(r, "phantom").cost_objects, std::vector<int>({0, 1}));
  EXPECT_EQ(branch(r, "no_phantom").cost_objects, std::vector<int>({0}));
}

TEST(ExistenceDecision, GroupsTakeTheLargestExistenceOfTheirMembers) {
  const Scenario sc = load_scenario("phantom_cleared");
  const std::vector<PerceivedObject> objects = {object("a1", "a", 0.2), object("a2", "a", 0.6)};
  const DecisionResult r = decide(ExistenceDecision(), sc, objects);
  EXPECT_DOUBLE_EQ(branch(r, "a").weight, 0.6);
  EXPECT_DOUBLE_EQ(branch(r, "no_a").weight, 1.0 - 0.6);
  EXPECT_EQ(branch(r, "a").cost_objects, std::vector<int>({0, 1}));
}

TEST(ExistenceDecision, TwoGroupsAreExclusiveHypothesesWeightedByTheirExistence) {
  const Scenario sc = load_scenario("phantom_cleared");
  const std::vector<PerceivedObject> objects = {object("left", "left", 0.6),
                                                object("right", "right", 0.2)};
  const DecisionResult r = decide(ExistenceDecision(), sc, objects);
  ASSERT_EQ(r.maneuvers.size(), 2u);
  EXPECT_DOUBLE_EQ(branch(r, "left").weight, 0.75);  // 0.6 / (0.6 + 0.2)
  EXPECT_DOUBLE_EQ(branch(r, "right").weight, 0.25);
  EXPECT_EQ(branch(r, "left").cost_objects, std::vector<int>({0}));
  EXPECT_EQ(branch(r, "right").cost_objects, std::vector<int>({1}));
}

TEST(ExistenceDecision, ABranchBelowTheMinimumWeightIsDroppedAndTheRestRenormalised) {
  const Scenario sc = load_scenario("phantom_cleared");
  ASSERT_DOUBLE_EQ(sc.config.decision.min_branch_weight, 0.01);
  const std::vector<PerceivedObject> objects = {object("phantom", "phantom", 0.005)};
  const DecisionResult r = decide(ExistenceDecision(), sc, objects);
  ASSERT_EQ(r.maneuvers.size(), 1u);
  EXPECT_EQ(r.maneuvers[0].name, "no_phantom");
  EXPECT_DOUBLE_EQ(r.maneuvers[0].weight, 1.0);
}

TEST(ExistenceDecision, TheConventionalPlannerConsidersEveryObjectInOneBranch) {
  const Scenario sc = load_scenario("phantom_cleared");
  const std::vector<PerceivedObject> objects = {object("phantom", "phantom", 0.3)};
  const DecisionResult r = decide(ExistenceDecision(), sc, objects, PlannerKind::kConventional);
  ASSERT_EQ(r.maneuvers.size(), 1u);
  EXPECT_EQ(r.maneuvers[0].name, "all_objects");
  EXPECT_DOUBLE_EQ(r.maneuvers[0].weight, 1.0);
  EXPECT_EQ(r.maneuvers[0].cost_objects, std::vector<int>({0}));
}

TEST(ExistenceDecision, NoUncertainObjectGivesOneNominalBranch) {
  const Scenario sc = load_scenario("phantom_cleared");
  const DecisionResult r = decide(ExistenceDecision(), sc, {object("car", "car", 1.0)});
  ASSERT_EQ(r.maneuvers.size(), 1u);
  EXPECT_EQ(r.maneuvers[0].name, "nominal");
  EXPECT_DOUBLE_EQ(r.maneuvers[0].weight, 1.0);
}

// scenarios/t_intersection_rule_violation.json: the side road's stop line at s = 64 m, its merge
// point at s = 70 m; the ego (length 4.5 m, width 1.8 m) at s = 0 on the main road.
// An oncoming car of length 4 m at s = 40 m, v = 12 m/s, not decelerating: a = max(0, a_cft =
// 3 m/s^2) = 3 m/s^2. Lemma 2: mu = 40 + 12^2 / (2 * 3) = 64 m. Lemma 1 with sigma_s =
// sqrt((0.09 + 0.09) / 2) = 0.3 m, sigma_v = 0.4 m/s and object_stop's sigma_a = 0.5 m/s^2:
//   sigma^2 = 0.09 + (12 / 3)^2 0.16 + (144 / 18)^2 0.25 = 0.09 + 2.56 + 16 = 18.65 m^2.
// The conflict zone starts half an ego width plus 0.5 m, and half the car's length, before the
// merge point: 70 - 0.9 - 0.5 - 2 = 66.6 m. P = Phi((64 - 66.6) / sqrt(18.65)).
constexpr double kCrossingP = 0.27357;  // Phi(-0.602058...) to 5 digits

PerceivedObject oncoming(double s_m, double speed_mps) {
  PerceivedObject o;
  o.id = "oncoming";
  o.group = "oncoming";
  o.route = "side";
  o.x_m = 0.0;
  o.y_m = -70.0 + s_m;
  o.heading_rad = M_PI / 2;
  o.s_on_route_m = s_m;
  o.speed_mps = speed_mps;
  o.covariance = Eigen::Matrix2d::Identity() * 0.09;
  o.sigma_speed_mps = 0.4;
  o.length_m = 4.0;
  return o;
}

TEST(CrossingDecision, TheCrossingProbabilityIsTheGaussianStopPositionBeyondTheConflictZone) {
  const Scenario sc = load_scenario("t_intersection_rule_violation");
  ASSERT_DOUBLE_EQ(sc.config.decision.comfort_decel_mps2, 3.0);
  ASSERT_DOUBLE_EQ(sc.config.object_stop.sigma_decel_mps2, 0.5);
  ASSERT_DOUBLE_EQ(sc.config.ocp.vehicle.width_m, 1.8);
  const double p = 0.5 * std::erfc((66.6 - 64.0) / std::sqrt(18.65) / std::sqrt(2.0));
  EXPECT_NEAR(p, kCrossingP, 1e-5);

  const DecisionResult r = decide(CrossingDecision(), sc, {oncoming(40.0, 12.0)});
  ASSERT_EQ(r.crossing_probability.size(), 1u);
  EXPECT_NEAR(r.crossing_probability[0], p, 1e-12);
  ASSERT_EQ(r.maneuvers.size(), 2u);
  EXPECT_NEAR(branch(r, "yield").weight, p, 1e-12);
  EXPECT_NEAR(branch(r, "go").weight, 1.0 - p, 1e-12);
  // Yielding considers the oncoming car and stops before the merge point; going ignores it.
  EXPECT_EQ(branch(r, "yield").cost_objects, std::vector<int>({0}));
  EXPECT_EQ(branch(r, "yield").stop_before_s_m, std::optional<double>(70.0));
  EXPECT_TRUE(branch(r, "go").cost_objects.empty());
  // P = 0.27 > crossing_stop_threshold = 0.05: the stop constraint stays.
  EXPECT_EQ(r.stop_before_s_m, std::optional<double>(70.0));
}

TEST(CrossingDecision, AnObservedDecelerationAboveComfortIsTheOneAssumed) {
  const Scenario sc = load_scenario("t_intersection_rule_violation");
  // Observed -6 m/s^2: mu = 40 + 144 / 12 = 52 m; sigma^2 = 0.09 + (12 / 6)^2 0.16 + (144 / 72)^2
  // 0.25 = 0.09 + 0.64 + 1 = 1.73 m^2: P = Phi(-14.6 / 1.315) ~ 6e-29.
  const std::vector<double> accel = {-6.0};
  const std::vector<PerceivedObject> objects = {oncoming(40.0, 12.0)};
  DecisionInput in;
  in.scenario = &sc;
  in.objects = &objects;
  in.object_accel_mps2 = &accel;
  const DecisionResult r = CrossingDecision().decide(in);
  const double p = 0.5 * std::erfc((66.6 - 52.0) / std::sqrt(1.73) / std::sqrt(2.0));
  ASSERT_EQ(r.crossing_probability.size(), 1u);
  EXPECT_NEAR(r.crossing_probability[0] / p, 1.0, 1e-9) << r.crossing_probability[0];
  // P < min_branch_weight: only "go" remains, and the stop constraint is released.
  ASSERT_EQ(r.maneuvers.size(), 1u);
  EXPECT_EQ(r.maneuvers[0].name, "go");
  EXPECT_DOUBLE_EQ(r.maneuvers[0].weight, 1.0);
  EXPECT_FALSE(r.stop_before_s_m.has_value());
}

TEST(CrossingDecision, TheConventionalPlannerAssumesTheVehicleCrosses) {
  const Scenario sc = load_scenario("t_intersection_rule_violation");
  const DecisionResult r =
      decide(CrossingDecision(), sc, {oncoming(40.0, 12.0)}, PlannerKind::kConventional);
  ASSERT_EQ(r.maneuvers.size(), 1u);
  EXPECT_EQ(r.maneuvers[0].name, "yield");
  EXPECT_DOUBLE_EQ(r.maneuvers[0].weight, 1.0);
  EXPECT_EQ(r.stop_before_s_m, std::optional<double>(70.0));
}

TEST(CrossingDecision, AVehicleBeyondItsStopLineIsNoCrossingCandidate) {
  const Scenario sc = load_scenario("t_intersection_rule_violation");
  // Its front is past s = 64 + 0.5 * 4 m: CrossingDecision falls back on the existence weights.
  const DecisionResult r = decide(CrossingDecision(), sc, {oncoming(66.5, 12.0)});
  ASSERT_EQ(r.maneuvers.size(), 1u);
  EXPECT_EQ(r.maneuvers[0].name, "nominal");
}

}  // namespace
}  // namespace dtmpc
