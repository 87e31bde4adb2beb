#pragma once
// F_DT with maneuver weights set from outside (the node's /dtmpc/weights_override topic, a user
// steering the planner): the wrapped decision function decides the branches and safety
// indicators as usual; every branch named in the override then gets the given weight, the
// weights are normalised to sum to 1, and branches below DecisionConfig::min_branch_weight are
// dropped (as F_DT drops them). Names the override gives but F_DT did not produce are reported in
// the summary and otherwise ignored; an override that would leave no weight keeps F_DT's.

#include <map>
#include <memory>
#include <string>

#include "dtmpc/planner/decision.h"

namespace dtmpc {

class WeightOverride final : public DecisionFunction {
 public:
  /// `weights` (maneuver name -> weight >= 0; empty = no override) is read at every decide(), so
  /// its owner may change it between replans.
  WeightOverride(std::unique_ptr<DecisionFunction> inner,
                 std::shared_ptr<const std::map<std::string, double>> weights);
  std::string name() const override { return inner_->name(); }
  DecisionResult decide(const DecisionInput& input) const override;

 private:
  std::unique_ptr<DecisionFunction> inner_;
  std::shared_ptr<const std::map<std::string, double>> weights_;
};

}  // namespace dtmpc
