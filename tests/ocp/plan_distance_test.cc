// plan_position_distance_m (dtmpc/ocp/plan_distance.h) on plans whose
// distance is known in closed form.

#include "dtmpc/ocp/plan_distance.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace dtmpc {
namespace {

/// A plan of N = 4 steps, kinematic layout (x, y, psi, v, s), one branch per
/// name, branch m at x_i = i, y_i = offsets[m] * i.
Plan plan_of(const std::vector<std::string>& names, const std::vector<double>& offsets, int N = 4) {
  Plan p;
  for (size_t m = 0; m < names.size(); ++m) {
    BranchTrajectory b(N, 5, 3);
    for (int i = 0; i <= N; ++i) {
      b.state(i)[0] = i;
      b.state(i)[1] = offsets[m] * i;
    }
    p.branches.push_back(b);
    p.maneuver_names.push_back(names[m]);
    p.weights.push_back(1.0 / names.size());
  }
  return p;
}

TEST(PlanDistance, IdenticalPlansAreZeroApart) {
  const Plan a = plan_of({"brake", "go"}, {0.0, 0.5});
  EXPECT_EQ(plan_position_distance_m(a, a), 0.0);
}

TEST(PlanDistance, LargestPositionGapOverSharedManeuversAndSupportPoints) {
  // "go" diverges by 0.3 m per step: 1.2 m at i = 4; "brake" by 0.1 m per step.
  const Plan a = plan_of({"brake", "go"}, {0.0, 0.5});
  const Plan b = plan_of({"go", "brake"}, {0.8, 0.1});  // matched by name, not by index
  EXPECT_NEAR(plan_position_distance_m(a, b), 1.2, 1e-12);
  EXPECT_NEAR(plan_position_distance_m(b, a), 1.2, 1e-12);
}

TEST(PlanDistance, OnlyTheSharedHorizonAndManeuversCount) {
  // b is longer (N = 8) and has a maneuver a lacks: neither counts.
  const Plan a = plan_of({"go"}, {0.0}, 4);
  const Plan b = plan_of({"go", "yield"}, {0.25, 100.0}, 8);
  EXPECT_NEAR(plan_position_distance_m(a, b), 1.0, 1e-12);  // 0.25 * 4
}

TEST(PlanDistance, NothingToCompareIsNaN) {
  EXPECT_TRUE(
      std::isnan(plan_position_distance_m(plan_of({"go"}, {0.0}), plan_of({"brake"}, {0.0}))));
  EXPECT_TRUE(std::isnan(plan_position_distance_m(Plan{}, plan_of({"go"}, {0.0}))));
  Plan bad = plan_of({"go"}, {0.0});
  bad.branches[0].state(2)[1] = std::nan("");
  EXPECT_TRUE(std::isnan(plan_position_distance_m(bad, plan_of({"go"}, {0.0}))));
}

}  // namespace
}  // namespace dtmpc
