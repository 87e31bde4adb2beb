// The shared evaluator (dtmpc/ocp/evaluator.h) on constructed plans whose
// costs, chance margins and violations are known in closed form.
//
// Setting: a straight route along the x axis, the kinematic model, two
// branches of weight 1/2, the ego at v = 10 m/s with delta = a = 0 and
// s_dot = v, so x_i = s_i = v t_s i, y = psi = 0 and every contouring error
// vanishes. On this route the projected position is (x, y), so the chance
// row of eq:chance_constraints_braking is, in closed form,
//   g_i = x_i + L/2 + v^2 / (2 a) + s_min
//         + q sqrt(sigma_s^2 + (v / a)^2 sigma_v^2 + (v^2 / (2 a^2))^2 sigma_a^2) - s_vis
// with q = phi^-1(1 - alpha) (Lemma 1, Lemma 2).

#include "dtmpc/ocp/evaluator.h"

#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/ocp/ocp_problem.h"
#include "dtmpc/uncertainty/quantile.h"

#include "ocp/ocp_test_util.h"

namespace dtmpc {
namespace {

constexpr double kSpeed = 10.0;
constexpr double kTight = 1e-9;  // closed forms of O(10) m evaluated in double

int family(ConstraintFamily f) { return static_cast<int>(f); }

OcpOptions straight_options() {
  OcpOptions o;
  o.num_steps = 20;
  o.pinned_steps = 2;
  return o;
}

/// Stop position plus gap plus quantile term of the ego at speed v, measured
/// from its centre: everything in g_i but x_i and s_vis.
double stop_reach(const OcpOptions& o, double v) {
  const StopUncertainty& u = o.ego_stop;
  const double a = u.decel_mps2;
  const double var = u.sigma_s_m * u.sigma_s_m + (v / a) * (v / a) * u.sigma_v_mps * u.sigma_v_mps +
                     std::pow(v * v / (2.0 * a * a), 2) * u.sigma_decel_mps2 * u.sigma_decel_mps2;
  return 0.5 * o.vehicle.length_m + v * v / (2.0 * a) + o.standstill_gap_m +
         chance_quantile(o.risk_alpha) * std::sqrt(var);
}

struct StraightCase {
  OcpOptions options = straight_options();
  OcpScene scene;
  Plan plan;  ///< dynamically consistent constant-speed plan
  OcpProblem problem;
};

/// `visible_margin_at_2k` places s_vis so that the chance margin at support
/// point 2k is exactly that value; `stop_violation_at_N` places the yield
/// stop of branch 1 (ManeuverBranch::stop_before_s_m, the same chance row on
/// the branch's support points) so that its row at x_N is violated by that much.
StraightCase make_straight_case(std::optional<double> visible_margin_at_2k,
                                std::optional<double> stop_violation_at_N) {
  StraightCase c;
  const OcpOptions& o = c.options;
  const int N = o.num_steps;
  const int k = o.pinned_steps;
  c.scene.route = testing::straight_route();
  c.scene.maneuvers = {{"a", 0.5, {}, std::nullopt}, {"b", 0.5, {}, std::nullopt}};
  c.plan = testing::straight_guess(o, 2, kSpeed);
  rollout_plan(VehicleModelKind::kKinematic, o, &c.plan);
  const double x_2k = c.plan.state(0, 2 * k)[StateIndex::kX];
  const double x_N = c.plan.state(1, N)[StateIndex::kX];
  if (visible_margin_at_2k) {
    c.scene.visible_until_s = x_2k + stop_reach(o, kSpeed) + *visible_margin_at_2k;
  }
  if (stop_violation_at_N) {
    c.scene.maneuvers[1].stop_before_s_m = x_N + stop_reach(o, kSpeed) - *stop_violation_at_N;
  }
  c.problem = build_ocp_problem(VehicleModelKind::kKinematic, o, c.scene,
                                testing::initial_state_of(c.plan), c.plan);
  return c;
}

TEST(EvaluatorTest, ConstantSpeedPlanHasClosedFormCostsAndMargins) {
  const StraightCase c = make_straight_case(1.0, std::nullopt);
  const OcpOptions& o = c.options;
  const int N = o.num_steps;
  const int k = o.pinned_steps;
  const OcpEvaluation e = evaluate_plan(c.problem, c.plan);

  // The plan satisfies every constraint.
  for (int f = 0; f < kNumConstraintFamilies; ++f) {
    EXPECT_LT(e.max_violation[f], 1e-12) << to_string(static_cast<ConstraintFamily>(f));
  }
  EXPECT_LT(e.max_violation_overall(), 1e-12);
  // The chance margin shrinks by v t_s per support point and is 1 m at 2k.
  EXPECT_NEAR(e.min_chance_margin_m, 1.0, kTight);
  EXPECT_NEAR(e.z_plan_margin_m, 1.0, kTight);
  int rows = 0;
  for (const SafetyRow& r : e.safety_rows) {
    ASSERT_EQ(r.family, ConstraintFamily::kChance);
    EXPECT_EQ(r.label, "visibility");
    ++rows;
    EXPECT_NEAR(r.value, -(1.0 + kSpeed * o.sample_time_s * (2 * k - r.stage)), kTight)
        << "stage " << r.stage;
  }
  EXPECT_EQ(rows, 2 * k + 1);  // stages 0..2k, shared
  EXPECT_EQ(e.min_collision_distance, std::numeric_limits<double>::infinity());

  // Costs: on every stage 1..N the weights sum to 1 (shared stages weight 1,
  // branch stages w_m = 1/2 each), so each family is N times its stage cost.
  const double v_des = o.drive.desired_speed_fraction * c.scene.speed_limit_mps;
  const double drive = N * o.drive.weight * std::log1p((kSpeed - v_des) * (kSpeed - v_des));
  const double mpcc = N * o.mpcc.weight_progress * (v_des - kSpeed) * (v_des - kSpeed);
  EXPECT_NEAR(e.cost_by_family[static_cast<int>(CostFamily::kDrive)], drive, 1e-9 * drive);
  EXPECT_NEAR(e.cost_by_family[static_cast<int>(CostFamily::kMpcc)], mpcc, 1e-9 * mpcc);
  EXPECT_EQ(e.cost_by_family[static_cast<int>(CostFamily::kComfort)], 0.0);
  EXPECT_EQ(e.cost_by_family[static_cast<int>(CostFamily::kRegularization)], 0.0);
  EXPECT_EQ(e.cost_by_family[static_cast<int>(CostFamily::kCollision)], 0.0);
  EXPECT_NEAR(e.total_cost, drive + mpcc, 1e-9 * (drive + mpcc));
}

TEST(EvaluatorTest, MovedPinnedPointGivesItsDynamicsDefectAndLeavesTheZPlanMargin) {
  const StraightCase c = make_straight_case(1.0, std::nullopt);
  const int k = c.options.pinned_steps;
  const double step = kSpeed * c.options.sample_time_s;
  // Move x_k (pinned, shared) forward by delta along the road: x and s both,
  // so the contouring errors stay 0. The dynamics rows into and out of x_k
  // then have defects of exactly delta (x and s enter Phi with coefficient 1).
  const double delta = 3.5;
  Plan moved = c.plan;
  for (int m = 0; m < moved.num_branches(); ++m) {
    moved.state(m, k)[StateIndex::kX] += delta;
    moved.state(m, k)[4] += delta;
  }
  const OcpEvaluation e = evaluate_plan(c.problem, moved);
  EXPECT_NEAR(e.max_violation[family(ConstraintFamily::kDynamics)], delta, kTight);
  EXPECT_LT(e.max_violation[family(ConstraintFamily::kContouring)], 1e-12);
  EXPECT_LT(e.max_violation[family(ConstraintFamily::kAcceleration)], 1e-12);
  // Margin at k: 1 + (2k - k) v t_s - delta = -0.5 m (for k = 2, v t_s = 1 m).
  const double margin_k = 1.0 + k * step - delta;
  EXPECT_NEAR(e.min_chance_margin_m, margin_k, kTight);
  EXPECT_NEAR(e.max_violation[family(ConstraintFamily::kChance)], std::max(0.0, -margin_k), kTight);
  // The Z-plan margin covers k+1..2k only: still 1 m at 2k.
  EXPECT_NEAR(e.z_plan_margin_m, 1.0, kTight);
  EXPECT_NEAR(e.max_violation_overall(), delta, kTight);
}

TEST(EvaluatorTest, BranchSpeedDefectAndYieldStopViolationAreReported) {
  const StraightCase c = make_straight_case(std::nullopt, 0.8);
  const int N = c.options.num_steps;
  const OcpEvaluation base = evaluate_plan(c.problem, c.plan);
  // The yield stop of branch 1 is violated by 0.8 m at x_N, less before.
  EXPECT_NEAR(base.max_violation[family(ConstraintFamily::kManeuver)], 0.8, kTight);
  EXPECT_LT(base.max_violation[family(ConstraintFamily::kDynamics)], 1e-12);
  // No chance rows: margins are +inf.
  EXPECT_EQ(base.min_chance_margin_m, std::numeric_limits<double>::infinity());
  EXPECT_EQ(base.z_plan_margin_m, std::numeric_limits<double>::infinity());
  EXPECT_TRUE(base.safety_rows.empty());

  // A speed defect on branch 1 only, at a branch support point j: the rows
  // into and out of x_j have v-defects of exactly dv (v enters its own row
  // of Phi with coefficient 1), the position rows only dv t_s.
  const double dv = 0.7;
  Plan moved = c.plan;
  moved.state(1, N - 3)[StateIndex::kV] += dv;
  const OcpEvaluation e = evaluate_plan(c.problem, moved);
  EXPECT_NEAR(e.max_violation[family(ConstraintFamily::kDynamics)], dv, kTight);
  EXPECT_NEAR(e.max_violation[family(ConstraintFamily::kManeuver)], 0.8, kTight);
  // The same defect on branch 0 (no yield stop there) is reported alike.
  Plan moved0 = c.plan;
  moved0.state(0, N - 3)[StateIndex::kV] -= dv;
  EXPECT_NEAR(evaluate_plan(c.problem, moved0).max_violation[family(ConstraintFamily::kDynamics)],
              dv, kTight);
}

}  // namespace
}  // namespace dtmpc
