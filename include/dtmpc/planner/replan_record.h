#pragma once
// The replan record: what every serialized form of one replan — the run log's step record and
// the dashboard's SSE `replan` event (runlog/run_log.h), dtmpc_msgs/Plan (dds/adapter.h) and the ROS
// views (dds/ros_views.h) — derives from a PlannerStep, computed once by make_replan_record():
// the verdict of the shared evaluator, the predicted objects' projected standard deviations and
// occupancy ellipses, and g_crc per support point. The serializers write these fields and the
// PlannerStep's own fields as they are; a receiver of a Plan reads them from the wire (they
// were judged with the sender's tolerance and risk, not the receiver's).

#include <array>
#include <string>
#include <vector>

#include "dtmpc/planner/planner.h"
#include "dtmpc/scenario/config.h"

namespace dtmpc {

/// The shared evaluator's judgement of a replan (evaluate_plan, the same for every backend).
struct ReplanVerdict {
  /// The plan was accepted and its largest constraint violation is within the tolerance.
  bool ok = false;
  /// "ok"; "rejected: <note, or the solve status without a note>"; or "violation <v> above the
  /// tolerance <tol>" (both %.1e).
  std::string label;
  double total_cost = 0.0;                                ///< OcpEvaluation::total_cost
  std::array<double, kNumCostFamilies> cost_by_family{};  ///< weighted, CostFamily order
  double max_violation = 0.0;           ///< OcpEvaluation::max_violation_overall() (natural units)
  double tolerance = 0.0;               ///< solver.constraint_tolerance judged against
  bool within_tolerance = false;        ///< max_violation <= tolerance
  double min_collision_distance = 0.0;  ///< OcpEvaluation::min_collision_distance

  bool operator==(const ReplanVerdict&) const = default;
};

/// What the record adds to a predicted object (PlannerStep::scene.objects[i]), one entry per
/// support point 0..N.
struct PredictionRecord {
  /// sqrt of Sample::variance_lon_m2 and variance_lat_m2 (eq:projection), negatives as 0 [m].
  std::vector<double> sigma_lon_m, sigma_lat_m;
  /// Semi-axes {major along the heading, minor} of the occupancy ellipse of g_crc
  /// (occupancy_ellipse() at the quantile of ocp.risk_alpha), without the epsilon of
  /// eq:collision_ellipse [m].
  std::vector<std::array<double, 2>> ellipse_m;

  bool operator==(const PredictionRecord&) const = default;
};

/// g_crc at one support point: the smallest normalised distance D of eq:collision_ellipse over
/// the ego's circles and the objects (> 1 clear).
struct CollisionDistanceRecord {
  int index = 0;
  double min_distance = 0.0;

  bool operator==(const CollisionDistanceRecord&) const = default;
};

struct ReplanRecord {
  int index = 0;  ///< 0-based replan number of the run (or of the node that planned it)
  ReplanVerdict verdict;
  std::vector<PredictionRecord> predictions;  ///< same order as PlannerStep::scene.objects
  std::vector<CollisionDistanceRecord> collision_distance;  ///< by support point, ascending

  bool operator==(const ReplanRecord&) const = default;
};

/// The shared evaluator's judgement of `step` against `tolerance` (the verdict of
/// make_replan_record; for callers that judge a step without a record, e.g. a backend race).
ReplanVerdict judge_replan(const PlannerStep& step, double tolerance);

/// The record of replan `index`: the verdict against config.solver.constraint_tolerance, the
/// ellipses at chance_quantile(config.ocp.risk_alpha), the collision distances from the
/// evaluation's g_crc rows (D = 1 - g).
ReplanRecord make_replan_record(const PlannerStep& step, int index, const RunConfig& config);

}  // namespace dtmpc
