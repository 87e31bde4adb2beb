#include "dtmpc/ocp/weighted_cost.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dtmpc {

std::vector<double> normalized_maneuver_weights(const std::vector<ManeuverBranch>& maneuvers) {
  double weight_sum = 0.0;
  for (const ManeuverBranch& b : maneuvers) {
    if (!(b.weight > 0.0) || !std::isfinite(b.weight)) {
      throw std::invalid_argument("maneuver '" + b.name + "' has weight " +
                                  std::to_string(b.weight) +
                                  "; drop branches with zero weight before building the OCP");
    }
    weight_sum += b.weight;
  }
  std::vector<double> w;
  w.reserve(maneuvers.size());
  for (const ManeuverBranch& b : maneuvers) w.push_back(b.weight / weight_sum);
  return w;
}

WeightedCost::WeightedCost(const OcpProblem& problem, Terms terms) : problem_(&problem) {
  entries_.reserve(problem.costs.size());
  for (int t = 0; t < static_cast<int>(problem.costs.size()); ++t) {
    const CostTerm& c = problem.costs[t];
    bool free = false;
    for (int src : c.sources) free = free || problem.variable_id[src] >= 0;
    if (terms != Terms::kAll && (terms == Terms::kWithFreeLocal) != free) continue;
    entries_.push_back(
        {c.block.get(), c.sources, c.weight, t, static_cast<int>(variables_.size())});
    for (int src : c.sources) variables_.push_back(problem.variable_id[src]);
  }
}

}  // namespace dtmpc
