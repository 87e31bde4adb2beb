#include "dtmpc/planner/plan_verdict.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <utility>
#include <vector>

#include "dtmpc/ocp/block.h"
#include "dtmpc/safety/collision_ellipse.h"
#include "dtmpc/uncertainty/quantile.h"

namespace dtmpc {
namespace {

/// Violation of output r of term t at z-values `out`: >= 0, +inf when not finite.
double row_violation(const ConstraintTerm& t, const double* out, int r) {
  if (!std::isfinite(out[r])) return std::numeric_limits<double>::infinity();
  return std::max({0.0, out[r] - t.upper[r], t.lower[r] - out[r]});
}

/// The largest violation of the rows of term t for the plan in `store`.
double term_violation(const ConstraintTerm& t, const OcpProblem::Storage& store) {
  double z[kMaxBlockVars], out[kMaxBlockOutputs];
  gather_locals(t.sources, store.data(), z);
  t.block->value(z, out);
  double worst = 0.0;
  for (int r = 0; r < t.block->num_outputs(); ++r)
    worst = std::max(worst, row_violation(t, out, r));
  return worst;
}

std::string describe(const ConstraintTerm& t, double value) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s at support point %d violated by %.3g", t.label.c_str(),
                t.stage, value);
  return buf;
}

/// One safety row at one support point: how much the plan and the braking reference violate it.
struct RowValue {
  const ConstraintTerm* term = nullptr;
  double plan = 0.0, reference = 0.0;
};

}  // namespace

PlanVerdict judge_plan(const OcpProblem& problem, const OcpScene& scene, const Plan& plan,
                       const Plan& braking_reference) {
  const int k = problem.layout.pinned_steps;
  const int end = problem.layout.safety_end();
  const OcpOptions& o = problem.options;
  const OcpProblem::Storage plan_store = problem.storage_from_plan(plan);
  const OcpProblem::Storage ref_store = problem.storage_from_plan(braking_reference);
  const EgoCircles circles = EgoCircles::covering(o.vehicle.length_m, o.vehicle.width_m);
  const double quantile = chance_quantile(o.risk_alpha);
  std::map<std::string, const ObjectPrediction*> crc_object;
  for (int idx : scene.safety_objects) {
    crc_object["crc:" + scene.objects.at(idx).id] = &scene.objects.at(idx);
  }
  // How deep the capsule of the plan `p` is inside the enlarged ellipse of `ob` at support point
  // i when a circle row is violated (`rows` > 0), else 0.
  auto crc_depth = [&](const ObjectPrediction& ob, const Plan& p, int i, double rows) {
    if (!(rows > 0.0)) return 0.0;
    const double* x = p.state(0, i);
    const EllipseObstacle e = occupancy_ellipse(ob, ob.samples.at(i), quantile);
    const double d = capsule_ellipse_distance(x[StateIndex::kX], x[StateIndex::kY],
                                              x[StateIndex::kPsi], circles, e, o.ellipse_epsilon_m);
    return std::max(rows, 1.0 - d);
  };
  PlanVerdict v;
  // Per safety row (a chance row by its label, g_crc per object), support points k..2k.
  std::map<std::string, std::vector<RowValue>> rows;
  for (const ConstraintTerm& t : problem.constraints) {
    if (t.family == ConstraintFamily::kDynamics) {
      if (const double viol = term_violation(t, plan_store); !(viol <= kDynamicsTolerance)) {
        v.reason = "dynamics " + describe(t, viol);
        return v;
      }
      continue;
    }
    if (t.family == ConstraintFamily::kAcceleration) {
      // g_acc of the committed inputs u_k..u_{2k-1} (the pinned ones are not the plan's).
      if (t.stage < k || t.stage >= end) continue;
      if (const double viol = term_violation(t, plan_store); !(viol <= kHardRowTolerance)) {
        v.reason = "lateral acceleration " + describe(t, viol);
        return v;
      }
      continue;
    }
    const bool safety =
        t.family == ConstraintFamily::kCollision || t.family == ConstraintFamily::kChance;
    if (!safety || t.stage < k || t.stage > end) continue;
    RowValue row{&t, term_violation(t, plan_store), term_violation(t, ref_store)};
    if (t.family == ConstraintFamily::kCollision) {
      const auto it = crc_object.find(t.label);
      if (it != crc_object.end()) {
        row.plan = crc_depth(*it->second, plan, t.stage, row.plan);
        row.reference = crc_depth(*it->second, braking_reference, t.stage, row.reference);
      }
    }
    rows[t.label].push_back(row);
  }
  for (auto& [label, values] : rows) {
    std::stable_sort(values.begin(), values.end(), [](const RowValue& a, const RowValue& b) {
      return a.term->stage < b.term->stage;
    });
    // The smallest violation of this row on k..i-1; support point k is the start of what the
    // plan controls (the same for every plan of this replan).
    double best_so_far = std::numeric_limits<double>::infinity();
    for (const RowValue& r : values) {
      if (r.term->stage == k) {
        best_so_far = r.plan;
        continue;
      }
      if (r.plan > kSafetyRowTolerance) {
        if (!(r.plan <= std::max(r.reference, best_so_far) + kSafetyRowTolerance)) {
          char buf[120];
          std::snprintf(buf, sizeof buf, " (braking reference %.3g, the plan earlier %.3g)",
                        r.reference, best_so_far);
          v.reason = describe(*r.term, r.plan) + buf;
          return v;
        }
        v.inherited_violation = std::max(v.inherited_violation, r.plan);
      }
      best_so_far = std::min(best_so_far, r.plan);
    }
  }
  v.accepted = true;
  return v;
}

}  // namespace dtmpc
