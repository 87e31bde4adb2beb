// The weighted objective (dtmpc/ocp/weighted_cost.h): the maneuver weights,
// the paper's weighted sum eq:parameters_homotopy_free_planning_cost computed
// branch by branch, and its derivatives against finite differences.

#include "dtmpc/ocp/weighted_cost.h"

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/costs/cost_terms.h"
#include "dtmpc/ocp/evaluator.h"

#include "ocp/ocp_test_util.h"

namespace dtmpc {
namespace {

using Terms = WeightedCost::Terms;

ManeuverBranch branch(const std::string& name, double weight) {
  ManeuverBranch b;
  b.name = name;
  b.weight = weight;
  return b;
}

TEST(ManeuverWeights, AreTheDecisionWeightsNormalisedToOne) {
  const std::vector<double> w = normalized_maneuver_weights({branch("a", 3.0), branch("b", 1.0)});
  ASSERT_EQ(w.size(), 2u);
  EXPECT_DOUBLE_EQ(w[0], 0.75);
  EXPECT_DOUBLE_EQ(w[1], 0.25);
  EXPECT_EQ(normalized_maneuver_weights({branch("only", 0.2)}), std::vector<double>{1.0});
  // A shared support point stands for every branch: weight sum_m w_m = 1.
  EXPECT_EQ(maneuver_weight(w, -1), 1.0);
  EXPECT_EQ(maneuver_weight(w, 1), 0.25);
}

TEST(ManeuverWeights, RejectAZeroOrNonFiniteWeightNamingTheBranch) {
  for (const double bad : {0.0, -0.5, std::nan("")}) {
    try {
      normalized_maneuver_weights({branch("keep", 1.0), branch("yield", bad)});
      ADD_FAILURE() << "no error for weight " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("maneuver 'yield'"), std::string::npos) << e.what();
    }
  }
}

/// Two branches with F_DT weights 3 : 1 on a straight road (no spline knots,
/// so second differences are accurate), a static obstacle in the costs of
/// branch 0, and a plan perturbed so that speeds lie on both sides of v_des.
struct TwoBranches {
  OcpOptions options;
  OcpScene scene;
  OcpProblem problem;
  std::vector<double> store;
  TwoBranches() {
    options.num_steps = 12;
    scene.route = testing::straight_route();
    scene.speed_limit_mps = 13.89;
    scene.maneuvers = {branch("a", 3.0), branch("b", 1.0)};
    scene.objects.push_back(testing::static_object(*scene.route, "obs", 25.0, 1.5, 12));
    scene.maneuvers[0].cost_objects = {0};
    const Plan guess = testing::straight_guess(options, 2, 12.0);
    problem = build_ocp_problem(VehicleModelKind::kKinematic, options, scene,
                                testing::initial_state_of(guess), guess);
    store = problem.storage;
    for (size_t i = 0; i < store.size(); ++i) store[i] += 0.3 * std::sin(1.3 * i + 0.4);
  }
};

/// J_t(z_t) of one term, unweighted.
double term_value(const CostTerm& t, const std::vector<double>& store) {
  double z[kMaxBlockVars], out[1];
  gather_locals(t.sources, store.data(), z);
  t.block->value(z, out);
  return out[0];
}

TEST(WeightedCost, IsTheManeuverWeightedSumOfTheBranchCosts) {
  const TwoBranches c;
  const OcpProblem& p = c.problem;
  ASSERT_EQ(p.weights, (std::vector<double>{0.75, 0.25}));
  // J_total(p*_m): every term that lies on branch m's parameter vector (its
  // own stages and the shared ones), unweighted.
  double J[2] = {0.0, 0.0};
  for (const CostTerm& t : p.costs) {
    for (int m = 0; m < 2; ++m) {
      if (t.branch < 0 || t.branch == m) J[m] += term_value(t, c.store);
    }
  }
  const double expected = 0.75 * J[0] + 0.25 * J[1];
  const double all = WeightedCost(p, Terms::kAll).value(c.store.data());
  EXPECT_NEAR(all, expected, 1e-12 * expected);
  // The transcriptions' part and the constant part add up to it.
  EXPECT_NEAR(WeightedCost(p, Terms::kWithFreeLocal).value(c.store.data()) +
                  WeightedCost(p, Terms::kFixed).value(c.store.data()),
              all, 1e-12 * all);
  EXPECT_GT(WeightedCost(p, Terms::kFixed).size(), 0);
  // The evaluator reports the same objective.
  EXPECT_NEAR(evaluate_plan(p, p.to_plan(c.store)).total_cost, all, 1e-12 * all);
}

TEST(WeightedCost, SelectionsSplitTheTermsByFreeLocals) {
  const TwoBranches c;
  const OcpProblem& p = c.problem;
  const WeightedCost free(p, Terms::kWithFreeLocal), fixed(p, Terms::kFixed);
  EXPECT_EQ(free.size() + fixed.size(), static_cast<int>(p.costs.size()));
  for (int t = 0; t < fixed.size(); ++t) {
    for (int src : fixed.term(t).sources) EXPECT_LT(p.variable_id[src], 0);
  }
  for (int t = 0; t < free.size(); ++t) {
    bool any = false;
    for (int src : free.term(t).sources) any = any || p.variable_id[src] >= 0;
    EXPECT_TRUE(any) << free.term_index(t);
  }
}

TEST(WeightedCost, GradientAndHessianMatchFiniteDifferences) {
  const TwoBranches c;
  const WeightedCost cost(c.problem, Terms::kAll);
  const int n = static_cast<int>(c.store.size());
  // Derivatives in plan-storage coordinates.
  auto gradient = [&](const std::vector<double>& store) {
    std::vector<double> g(n, 0.0);
    cost.for_each_gradient(store.data(), [&](int t, const double* v) {
      const std::vector<int>& src = cost.term(t).sources;
      for (size_t j = 0; j < src.size(); ++j) g[src[j]] += v[j];
    });
    return g;
  };
  const double sigma = 2.0;
  std::map<std::pair<int, int>, double> hessian;
  cost.for_each_hessian(c.store.data(), sigma, [&](int t, const double* h) {
    const CostTerm& term = cost.term(t);
    const int knl = term.block->num_nonlinear();
    for (int a = 0; a < knl; ++a) {
      for (int b = 0; b < knl; ++b) {
        hessian[{term.sources[term.block->nonlinear()[a]],
                 term.sources[term.block->nonlinear()[b]]}] += h[a * knl + b];
      }
    }
  });
  const std::vector<double> g = gradient(c.store);
  // add_gradient: the same gradient in the OcpProblem's decision variables
  // (a shared variable collects the entries of every branch that hold it).
  std::vector<double> in_variables(c.problem.num_variables, 0.0), expected = in_variables;
  WeightedCost(c.problem, Terms::kWithFreeLocal).add_gradient(c.store.data(), in_variables.data());
  for (int i = 0; i < n; ++i) {
    if (c.problem.variable_id[i] >= 0) expected[c.problem.variable_id[i]] += g[i];
  }
  for (int v = 0; v < c.problem.num_variables; ++v) {
    EXPECT_NEAR(in_variables[v], expected[v], 1e-12 * (1.0 + std::abs(expected[v]))) << v;
  }
  int checked = 0;
  for (int j = 0; j < n; j += 3) {
    const double h = 1e-6 * std::max(1.0, std::abs(c.store[j]));
    std::vector<double> plus = c.store, minus = c.store;
    plus[j] += h;
    minus[j] -= h;
    const double fd = (cost.value(plus.data()) - cost.value(minus.data())) / (2 * h);
    EXPECT_NEAR(g[j], fd, 1e-5 * (1.0 + std::abs(fd))) << "dJ/dstore" << j;
    const std::vector<double> gp = gradient(plus), gm = gradient(minus);
    for (int i = 0; i < n; ++i) {
      const double d = sigma * (gp[i] - gm[i]) / (2 * h);
      const auto it = hessian.find({i, j});
      const double H = it == hessian.end() ? 0.0 : it->second;
      EXPECT_NEAR(H, d, 1e-4 * (1.0 + std::abs(d))) << "d2J/dstore" << i << "dstore" << j;
    }
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

TEST(ComfortCost, TheJerkIntoTheFirstFreeInputIsChargedOnlyAfterAPlansPinnedInputs) {
  // The pinned inputs end in full braking (-9.5 m/s^2), the first free input releases it
  // (a_k = 0). After a plan's pinned inputs J_comf charges that jerk (95 m/s^3, far beyond its
  // range); after the fallback's (OcpInitialState::pinned_from_plan = false) it does not.
  OcpOptions o;
  o.num_steps = 12;
  OcpScene scene;
  scene.route = testing::straight_route();
  scene.speed_limit_mps = 13.89;
  scene.maneuvers = {branch("only", 1.0)};
  Plan guess = testing::straight_guess(o, 1, 12.0);
  const int k = o.pinned_steps;
  for (int i = 0; i < k; ++i) guess.branches[0].input(i)[InputIndex::kAccel] = -9.5;
  const double dt = o.sample_time_s;
  for (const bool from_plan : {true, false}) {
    OcpInitialState initial = testing::initial_state_of(guess);
    initial.pinned_from_plan = from_plan;
    const OcpProblem p = build_ocp_problem(VehicleModelKind::kKinematic, o, scene, initial, guess);
    int found = 0;
    for (const CostTerm& t : p.costs) {
      if (t.family != CostFamily::kComfort) continue;
      const double a = p.storage[p.input_offset(0, t.stage) + InputIndex::kAccel];
      const double a_prev =
          t.stage == 0 ? a : p.storage[p.input_offset(0, t.stage - 1) + InputIndex::kAccel];
      // a_lat = 0 on the straight without steering.
      const bool charged = t.stage > 0 && (t.stage != k || from_plan);
      const double expected = comfort_cost(a, 0.0, charged ? jerk(a, a_prev, dt) : 0.0, o.comfort);
      EXPECT_NEAR(term_value(t, p.storage), expected, 1e-9 * (1.0 + expected))
          << "stage " << t.stage << (from_plan ? " after a plan" : " after the fallback");
      if (t.stage == k) {
        ++found;
        EXPECT_EQ(term_value(t, p.storage) > 1e4, from_plan);
      }
    }
    EXPECT_EQ(found, 1);
  }
}

}  // namespace
}  // namespace dtmpc
