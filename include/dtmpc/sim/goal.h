#pragma once
// The goal region of a scenario (Scenario::goal), checked as CommonRoad's
// GoalRegion does: the ego has reached the goal at the first sample whose
// state meets every condition of one goal state — position inside one of its
// polygons or circles (boundary included), time, speed and heading within
// their closed intervals. Reaching it ends a closed-loop run.

#include <string>
#include <vector>

#include "dtmpc/scenario/scenario.h"

namespace dtmpc {

/// The executed ego motion at one time: the centre of its footprint, heading
/// and speed. Units SI.
struct EgoSample {
  double t_s = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
  double speed_mps = 0.0;
};

/// A sample of a true ego state [x, y, psi, v, ...] (sim/sensor.h EgoTruth)
/// at time `t_s`.
EgoSample ego_sample(double t_s, const std::vector<double>& state);

/// Whether `sample` meets every condition of `goal`.
bool goal_state_met(const GoalState& goal, const EgoSample& sample);

/// Whether `sample` meets one of the goal states of `goal`.
bool goal_met(const GoalSpec& goal, const EgoSample& sample);

/// Whether `heading_rad` lies in the closed angle interval [lo, hi]
/// (hi - lo <= 2 pi) up to a multiple of 2 pi.
bool angle_in_interval(double heading_rad, const std::array<double, 2>& interval);

struct GoalVerdict {
  bool reached = false;
  double time_s = 0.0;  ///< the first sample that reached it (when reached)
  /// How it was reached ("reached at t = 3.50 s (goal state 1)") or why not,
  /// naming the conditions that failed at the sample that came closest, e.g.
  /// "not reached: the closest sample in the time window, t = 9.00 s, has
  /// speed 4.20 m/s outside [0, 3] m/s".
  std::string note;
};

/// Judges the samples (in time order) against the goal.
GoalVerdict judge_goal(const GoalSpec& goal, const std::vector<EgoSample>& samples);

}  // namespace dtmpc
