#pragma once
// The shared evaluator: judges any plan, from any backend, with the OCP's own
// cost and constraint functions (never with a backend's self-report). A
// penalty solution that violates a constraint is reported as violating it.

#include <array>
#include <string>
#include <vector>

#include "dtmpc/ocp/ocp_problem.h"

namespace dtmpc {

/// One row of a safety constraint (g_chn or g_crc) at one support point.
struct SafetyRow {
  ConstraintFamily family = ConstraintFamily::kChance;
  std::string label;
  int stage = 0;
  double value = 0.0;  ///< g (<= 0 holds); for g_chn in metres
};

struct OcpEvaluation {
  /// sum_m w_m J_total(p*_m) over all support points (eq:parameters_homotopy_free_planning_cost).
  double total_cost = 0.0;
  std::array<double, kNumCostFamilies> cost_by_family{};       ///< weighted
  std::array<double, kNumConstraintFamilies> max_violation{};  ///< >= 0, natural units
  std::vector<SafetyRow> safety_rows;
  /// min over the chance rows on 0..2k of -g [m]; +inf without chance rows.
  double min_chance_margin_m = 0.0;
  /// The same on the support points the solve controls (k+1..2k): the
  /// margin of the Z-plan that starts at the end of the committed segment.
  double z_plan_margin_m = 0.0;
  /// min over the g_crc rows of the normalised distance D of eq:collision_ellipse
  /// (> 1 separated); +inf without objects.
  double min_collision_distance = 0.0;
  double max_violation_overall() const;
};

OcpEvaluation evaluate_plan(const OcpProblem& problem, const Plan& plan);

}  // namespace dtmpc
