// The Z-plan of a plan (planner/z_plan.h, paper Section IV-A/B): full braking from support point
// 2k with the stop position of Lemma 2 and its standard deviation from Lemma 1 and Lemma 2,
// checked against numbers worked out by hand, and its path on the route's centre line. The
// straight road of scenarios/follow_drive.json runs along +x from x = 0, so s = x there.

#include "dtmpc/planner/z_plan.h"

#include <cmath>

#include <gtest/gtest.h>

#include "dtmpc/ocp/ocp_problem.h"
#include "dtmpc/safety/chance_constraints.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/uncertainty/quantile.h"

namespace dtmpc {
namespace {

constexpr int kNx = 5;  // kinematic MPCC state x, y, psi, v, s
constexpr int kN = 60;
constexpr int kK = 2;

/// A two-branch plan whose branch 0 stands at s = 20 m with speed v at support point 2k (branch 1
/// elsewhere: the Z-plan starts from branch 0).
Plan plan_at(double v_mps) {
  Plan plan;
  plan.layout = HorizonLayout{kN, kK, 2};
  plan.sample_time_s = 0.1;
  for (int m = 0; m < 2; ++m) {
    BranchTrajectory b(kN, kNx, kMpccInputDim);
    double* x = b.state(2 * kK);
    x[StateIndex::kX] = 20.0;
    x[StateIndex::kV] = m == 0 ? v_mps : 3.0;
    x[StateIndex::s(kNx)] = m == 0 ? 20.0 : 50.0;
    plan.branches.push_back(b);
    plan.maneuver_names.push_back(m == 0 ? "a" : "b");
    plan.weights.push_back(0.5);
  }
  return plan;
}

class ZPlanTest : public ::testing::Test {
 protected:
  void SetUp() override {
    o_ = scenario_.config.ocp;
    o_.vehicle.length_m = 4.0;
    o_.sample_time_s = 0.1;
    o_.ego_stop = StopUncertainty{8.0, 0.5, 0.3, 0.2};  // a, sigma_a, sigma_s, sigma_v
  }
  const Scenario scenario_ = load_scenario("follow_drive");
  const Route& route_ = *scenario_.route("road").route;
  OcpOptions o_;
};

// v = 10 m/s, a = 8 m/s^2: braking distance 100 / 16 = 6.25 m; the front starts 2 m ahead of
// s = 20 m: stop at 28.25 m. Variance 0.3^2 + (10 / 8)^2 0.2^2 + (100 / 128)^2 0.5^2
// = 0.09 + 0.0625 + 0.152587890625 = 0.305087890625 m^2.
TEST_F(ZPlanTest, StopPositionAndSigmaAreLemmaTwoFromSupportPointTwoK) {
  const ZPlan z = make_z_plan(plan_at(10.0), kNx, o_, route_);
  EXPECT_EQ(z.start_index, 2 * kK);
  EXPECT_DOUBLE_EQ(z.start_s_m, 20.0);
  EXPECT_DOUBLE_EQ(z.start_speed_mps, 10.0);
  EXPECT_DOUBLE_EQ(z.stop_s_m, 28.25);
  EXPECT_NEAR(z.stop_sigma_m, std::sqrt(0.305087890625), 1e-15);
}

TEST_F(ZPlanTest, ItsStopQuantileIsTheChanceConstraintsLeftHandSide) {
  // eq:cumulative_distribution_func with alpha = 0.05: the Z-plan stops before theta with
  // probability 0.95 iff stop + 1.6448536 sigma <= theta. visibility_chance_constraint is that
  // row for the plan's state at 2k.
  const ZPlan z = make_z_plan(plan_at(10.0), kNx, o_, route_);
  const double q = chance_quantile(0.05);
  EXPECT_NEAR(q, 1.6448536269514722, 1e-12);
  const double s_vis = 40.0, s_min = 1.0;
  const double g = visibility_chance_constraint(20.0 + 2.0, 10.0, o_.ego_stop, s_vis, s_min, q);
  EXPECT_NEAR(g, z.stop_s_m + q * z.stop_sigma_m + s_min - s_vis, 1e-12);
  EXPECT_NEAR(-g, 40.0 - 1.0 - 28.25 - 1.6448536269514722 * std::sqrt(0.305087890625), 1e-12);
}

TEST_F(ZPlanTest, ThePathBrakesAlongTheRouteEveryTsUntilStandstill) {
  const ZPlan z = make_z_plan(plan_at(10.0), kNx, o_, route_);
  // t_stop = 10 / 8 = 1.25 s: samples at t = 0, 0.1, ..., 1.2 and the standstill point.
  ASSERT_EQ(z.path.size(), 14u);
  for (size_t i = 0; i + 1 < z.path.size(); ++i) {
    const double t = 0.1 * static_cast<double>(i);
    EXPECT_NEAR(z.path[i].x(), 20.0 + 10.0 * t - 4.0 * t * t, 1e-9) << i;
    EXPECT_NEAR(z.path[i].y(), 0.0, 1e-9) << i;
  }
  EXPECT_NEAR(z.path.back().x(), 26.25, 1e-9);  // s_0 + v^2 / (2 a) (the reference point)
}

TEST_F(ZPlanTest, AStandingPlanStopsWhereItIsWithThePositionUncertaintyOnly) {
  const ZPlan z = make_z_plan(plan_at(-0.5), kNx, o_, route_);  // a negative speed counts as 0
  EXPECT_DOUBLE_EQ(z.start_speed_mps, 0.0);
  EXPECT_DOUBLE_EQ(z.stop_s_m, 22.0);
  EXPECT_DOUBLE_EQ(z.stop_sigma_m, 0.3);
  ASSERT_EQ(z.path.size(), 1u);
  EXPECT_NEAR(z.path[0].x(), 20.0, 1e-9);
}

}  // namespace
}  // namespace dtmpc
