#pragma once
// The inputs committed to the vehicle in the receding-horizon loop (paper Section V-A): at each
// replan the next k inputs are pinned (they execute while the solve runs); a committed plan
// (accepted, or the previous plan's continuation, PlannerStep::committed()) appends its C segment,
// the inputs k..2k-1 of branch 0, which is all its safety constraints cover (support points up to
// 2k); whatever is missing when the queue runs short is the Z-plan, full braking along the route
// from the state the queue leads to.
//
// The simulated vehicle keeps one (sim/closed_loop.h); `dtmpc node` keeps one as its picture of
// the vehicle when the vehicle does not report what it executes (nav_msgs/Odometry inputs).

#include <deque>
#include <vector>

#include "dtmpc/planner/planner.h"

namespace dtmpc {

/// The pinned inputs as the planner executes them from measured speed v0 [m/s]: decelerations
/// past standstill are clipped (the vehicle does not reverse; the simulator and the vehicle stop
/// there too), a_i >= -v_i / t_s, so the pinned rollout never reaches the negative speeds the
/// OCP's bound v >= 0 excludes. `pinned` holds k * {delta, a, s_dot}; only the a entries change.
/// Planner::replan applies it, and `dtmpc sim --dds` to check that a plan answers its request.
void clip_pinned_at_standstill(double v0, double sample_time_s, std::vector<double>* pinned);

class CommandQueue {
 public:
  /// Uses `planner`'s route-following helpers (hold, prediction, Z-plan inputs), which must
  /// outlive the queue; k = the planner's pinned steps.
  explicit CommandQueue(const Planner& planner);

  /// Uses `planner`'s helpers from now on, keeping the committed inputs (a planner rebuilt for an
  /// edited scenario with the same t_s and k: sim/scenario_edit.h). Throws std::invalid_argument
  /// if its k differs.
  void rebind(const Planner& planner);
  /// Replaces the contents with k steady inputs holding MPCC state x (as if a previous plan had
  /// pinned them: the state before the first replan).
  void hold(const std::vector<double>& x);
  /// The k pinned inputs from measured MPCC state x0, concatenated k * {delta, a, s_dot}. When
  /// fewer than k are committed, Z-plan inputs from the state the committed ones lead to are
  /// appended first (and marked as Z-plan).
  std::vector<double> pinned(const std::vector<double>& x0);
  /// After the replan: keeps the pinned k and appends the C segment of `step` when it was
  /// committed (PlannerStep::committed()); otherwise nothing (the queue runs out into the Z-plan).
  void commit(const PlannerStep& step);

  struct Command {
    std::vector<double> input;  ///< {delta, a, s_dot}
    bool z_plan = false;        ///< from the fallback (full braking), not from a committed plan
  };
  /// Removes and returns the next input to execute. Precondition: !empty().
  Command pop();
  bool empty() const { return inputs_.empty(); }
  int size() const { return static_cast<int>(inputs_.size()); }

 private:
  const Planner* planner_;
  int k_ = 0;
  std::deque<Command> inputs_;
};

}  // namespace dtmpc
