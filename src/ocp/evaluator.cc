#include "dtmpc/ocp/evaluator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dtmpc/ocp/weighted_cost.h"

namespace dtmpc {

double OcpEvaluation::max_violation_overall() const {
  return *std::max_element(max_violation.begin(), max_violation.end());
}

OcpEvaluation evaluate_plan(const OcpProblem& problem, const Plan& plan) {
  OcpProblem::Storage store = problem.storage_from_plan(plan);
  OcpEvaluation e;
  const double inf = std::numeric_limits<double>::infinity();
  e.min_chance_margin_m = inf;
  e.z_plan_margin_m = inf;
  e.min_collision_distance = inf;
  WeightedCost::for_each_value(problem, store.data(), [&](int t, double c) {
    e.total_cost += c;
    e.cost_by_family[static_cast<int>(problem.costs[t].family)] += c;
  });
  const int k = problem.layout.pinned_steps;
  double z[kMaxBlockVars], out[kMaxBlockOutputs];
  for (const ConstraintTerm& t : problem.constraints) {
    gather_locals(t.sources, store.data(), z);
    t.block->value(z, out);
    for (int r = 0; r < t.block->num_outputs(); ++r) {
      double viol = 0.0;
      if (!std::isfinite(out[r])) {
        viol = inf;
      } else {
        viol = std::max({0.0, out[r] - t.upper[r], t.lower[r] - out[r]});
      }
      double& fam = e.max_violation[static_cast<int>(t.family)];
      fam = std::max(fam, viol);
      if (t.family == ConstraintFamily::kChance) {
        e.safety_rows.push_back({t.family, t.label, t.stage, out[r]});
        e.min_chance_margin_m = std::min(e.min_chance_margin_m, -out[r]);
        if (t.stage > k) e.z_plan_margin_m = std::min(e.z_plan_margin_m, -out[r]);
      } else if (t.family == ConstraintFamily::kCollision) {
        e.safety_rows.push_back({t.family, t.label, t.stage, out[r]});
        e.min_collision_distance = std::min(e.min_collision_distance, 1.0 - out[r]);
      }
    }
  }
  return e;
}

}  // namespace dtmpc
