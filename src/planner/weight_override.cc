#include "dtmpc/planner/weight_override.h"

#include <cstdio>

namespace dtmpc {

WeightOverride::WeightOverride(std::unique_ptr<DecisionFunction> inner,
                               std::shared_ptr<const std::map<std::string, double>> weights)
    : inner_(std::move(inner)), weights_(std::move(weights)) {}

DecisionResult WeightOverride::decide(const DecisionInput& input) const {
  DecisionResult r = inner_->decide(input);
  if (!weights_ || weights_->empty()) return r;
  std::string unknown;
  for (const auto& [name, w] : *weights_) {
    bool found = false;
    for (const ManeuverBranch& b : r.maneuvers) found = found || b.name == name;
    if (!found) unknown += (unknown.empty() ? "" : ", ") + name;
  }
  std::vector<ManeuverBranch> branches = r.maneuvers;
  double total = 0.0;
  for (ManeuverBranch& b : branches) {
    if (const auto it = weights_->find(b.name); it != weights_->end()) b.weight = it->second;
    total += b.weight;
  }
  std::string note = "; weights overridden";
  if (total > 0.0) {
    const double floor =
        input.scenario != nullptr ? input.scenario->config.decision.min_branch_weight : 0.0;
    std::vector<ManeuverBranch> kept;
    double kept_total = 0.0;
    for (ManeuverBranch& b : branches) {
      b.weight /= total;
      if (b.weight >= floor) {
        kept_total += b.weight;
        kept.push_back(b);
      }
    }
    for (ManeuverBranch& b : kept) b.weight /= kept_total;
    r.maneuvers = std::move(kept);
    for (const ManeuverBranch& b : r.maneuvers) {
      char buf[96];
      std::snprintf(buf, sizeof buf, " %s=%.3g", b.name.c_str(), b.weight);
      note += buf;
    }
  } else {
    note += " ignored: it leaves no weight";
  }
  if (!unknown.empty()) note += " (not produced by F_DT: " + unknown + ")";
  r.summary += note;
  return r;
}

}  // namespace dtmpc
