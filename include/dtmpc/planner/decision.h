#pragma once
// F_DT, the decision function of Section V-E: turns the perceived scene into
// maneuver branches with preference weights, and the safety indicators of
// Section IV-C. dtmpc ships two, as used in the paper's evaluation:
//   ExistenceDecision — existence probabilities of (groups of) objects
//                       (phantom detections, obstacle groups of which one is real);
//   CrossingDecision  — the probability that a vehicle crosses a right-of-way
//                       intersection instead of yielding.
// Custom decision functions implement DecisionFunction.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dtmpc/environment/perception.h"
#include "dtmpc/ocp/scene.h"
#include "dtmpc/scenario/scenario.h"

namespace dtmpc {

struct DecisionInput {
  const Scenario* scenario = nullptr;
  PlannerKind planner = PlannerKind::kDecisionTheoretic;
  const std::vector<PerceivedObject>* objects = nullptr;       ///< perceived, existence > threshold
  const std::vector<ObjectPrediction>* predictions = nullptr;  ///< same indexing
  /// Estimated longitudinal acceleration of each object [m/s^2] (tracker).
  const std::vector<double>* object_accel_mps2 = nullptr;
  double ego_s_m = 0.0;
  double ego_speed_mps = 0.0;
};

struct DecisionResult {
  std::vector<ManeuverBranch> maneuvers;
  /// Extra stop constraint before a merge point (right-of-way rule), [m] along the ego route.
  std::optional<double> stop_before_s_m;
  /// Per object: probability that it crosses (CrossingDecision), else empty.
  std::vector<double> crossing_probability;
  std::string summary;  ///< one line for logs
};

class DecisionFunction {
 public:
  virtual ~DecisionFunction() = default;
  virtual std::string name() const = 0;
  virtual DecisionResult decide(const DecisionInput& input) const = 0;
};

/// Existence probabilities as maneuver weights (Section VII-C/D). Objects with
/// existence >= 0.999 are certain and appear in every branch. Uncertain
/// objects are grouped by PerceivedObject::group. One uncertain group G with
/// existence p gives the branches "G" (w = p, G considered) and "no_G"
/// (w = 1 - p); two or more groups are mutually exclusive hypotheses (exactly
/// one is real, as in the paper's two-group scenarios) with weights
/// proportional to their existence. The conventional planner gets one branch
/// that considers every object (the defensive choice).
class ExistenceDecision final : public DecisionFunction {
 public:
  std::string name() const override { return "existence"; }
  DecisionResult decide(const DecisionInput& input) const override;
};

/// Crossing probabilities at right-of-way intersections (Section VII-D). For a
/// perceived vehicle on the crossing route upstream of its stop line, its
/// stop position under deceleration a = max(observed deceleration, a_cft) is a
/// Gaussian (Lemma 1-2); the probability that it lies beyond the stop line is
/// the crossing probability P. The branches are "yield" (w = P, the vehicle
/// is considered in J_coll) and "go" (w = 1 - P, it is not); while P exceeds
/// DecisionConfig::crossing_stop_threshold the ego keeps the stop constraint
/// before the merge point. Falls back to ExistenceDecision without such a
/// vehicle. The conventional planner assumes it crosses (one "yield" branch,
/// stop constraint kept while P > threshold).
class CrossingDecision final : public DecisionFunction {
 public:
  std::string name() const override { return "crossing"; }
  DecisionResult decide(const DecisionInput& input) const override;
};

/// The decision function a scenario uses by default: CrossingDecision when it
/// has a right-of-way intersection, ExistenceDecision otherwise.
std::unique_ptr<DecisionFunction> default_decision_function(const Scenario& scenario);

}  // namespace dtmpc
