#pragma once
// The audit of one closed-loop run against the simulator's ground truth: the
// quantities a risk campaign aggregates (campaign/summary.h). It needs
// nothing from the loop but its RunResult: the scripted world is replayed
// tick by tick (World::step with the logged ego positions reproduces the
// loop's world exactly, which the tests check against the loop's own
// collision flags and gaps).
//
// Contacts. A contact is the first tick of an overlap between the ego's box
// and an agent's box: a real agent, or a phantom while the perception still
// reports it (before its resolved_at_s; a phantom has no body, so such a
// contact means the ego drove through where a possible object was reported).
// The ego is at fault when it was moving (> 0.1 m/s) and the other box's
// centre lay ahead of the ego's centre along its heading; a standing ego, or
// one hit from behind or the side-rear, is not.
//
// Stop checks (the Z-plan's chance constraints, paper Section IV-C). For
// every accepted replan whose support point 2k lies within the run, each of
// its Z-plan stop constraints is evaluated deterministically at the truth:
// the ego's true stop position is Lemma 2 (stop_position) from the true
// state at support point 2k — the state the executed inputs of that plan led
// to — with the true bumper; the limit is
//   visibility  (eq:chance_constraints_braking): the planner's visible-until
//               position moved from the measured to the true ego position
//               (the visible distance itself is exact geometry);
//   yield       (eq:chance_constraints_braking_MP_general): the stop position
//               before the merge point (map data, exact);
//   follow      (eq:chance_constraints_braking_delta): the lead's stop
//               position from its true rear and speed along the ego route at
//               the replan (a phantom lead, which has no truth: from the
//               measurement the planner used; counted as kind follow_phantom);
// each with the standstill gap s_min. A check is violated when the true stop
// plus s_min passes the limit. The chance constraint claims P(violation) <=
// alpha for each check; checks within one run are correlated.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dtmpc/scenario/scenario.h"
#include "dtmpc/sim/closed_loop.h"

namespace dtmpc {

struct ContactEvent {
  std::string agent;  ///< AgentSpec::id
  bool real = true;
  bool ego_at_fault = true;
  double time_s = 0.0;
  double ego_speed_mps = 0.0;
};

/// Stop checks of one constraint kind ("visibility", "yield", "follow",
/// "follow_phantom").
struct StopCheckCount {
  int checks = 0;
  int violations = 0;
  /// Largest true excess s_stop + s_min - limit [m] over the checks (negative:
  /// every check held with that margin); -inf without checks.
  double worst_excess_m = 0.0;
};

struct EpisodeAudit {
  int ticks = 0;
  int replans = 0;
  int solver_failures = 0;  ///< replans not accepted (failed, rejected, late)
  int fallback_ticks = 0;   ///< ticks executed from the Z-plan
  /// Accepted replans whose own evaluation has a violated Z-plan chance row
  /// (soft rows: the solver may accept a slack).
  int accepted_with_z_plan_slack = 0;
  std::vector<ContactEvent> contacts;
  std::vector<std::pair<std::string, StopCheckCount>> stop_checks;  ///< by kind, fixed order
  double max_decel_mps2 = 0.0;  ///< max of -a over the ticks (0 without braking)
  double rms_decel_mps2 = 0.0;  ///< RMS of max(-a, 0) over the ticks
  double max_abs_jerk_mps3 = 0.0;
  double rms_jerk_mps3 = 0.0;
  std::vector<double> solve_ms;  ///< wall time of every replan's solve [ms]
  double distance_m = 0.0;
  /// Largest difference between the replayed and the logged true gap to the
  /// nearest real agent (Tick::min_gap_m) [m]: 0 unless the replay diverged
  /// from the loop's world, which would make the audit meaningless.
  double replay_gap_mismatch_m = 0.0;

  int total_checks() const;
  int total_violations() const;
};

/// The audit of `run`, which must come from run_closed_loop(`scenario`).
EpisodeAudit audit_run(const Scenario& scenario, const RunResult& run);

nlohmann::json audit_to_json(const EpisodeAudit& audit);
/// Inverse of audit_to_json; throws std::runtime_error naming `label` and the
/// field on a malformed document.
EpisodeAudit audit_from_json(const nlohmann::json& j, const std::string& label);

}  // namespace dtmpc
