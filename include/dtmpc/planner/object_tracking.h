#pragma once
// Filters the planner runs over the perceived objects of successive replans,
// keyed by PerceivedObject::id: a smoothed position (so a static obstacle does
// not jump by the full measurement noise from one replan to the next) and an
// acceleration estimate from the measured speeds (for the crossing decision
// of F_DT). Times are replan times [s]; a time that does not advance restarts
// an object's filter.

#include <deque>
#include <map>
#include <string>
#include <utility>

#include "dtmpc/environment/perception.h"

namespace dtmpc {

class ObjectTracker {
 public:
  /// `measured` with its position (x, y and s along its route) replaced by
  /// the exponentially smoothed estimate (gain 0.3, see the definition); the
  /// first measurement of an object, and one more than 1 s after the previous
  /// one, is returned unchanged and restarts the filter.
  PerceivedObject smooth_position(const PerceivedObject& measured, double time_s);
  /// Least-squares slope [m/s^2] of the speeds measured for object `id` over
  /// the last second, `speed_mps` at `time_s` included; 0 until three
  /// measurements are in the window.
  double acceleration(const std::string& id, double time_s, double speed_mps);
  /// Drops the filters of object `id`: its next measurement starts them anew,
  /// as a new detection's does (an object moved by a scenario edit must not
  /// be smoothed towards where it was).
  void forget(const std::string& id);

 private:
  /// Speed history (time [s], speed [m/s]) per object id.
  std::map<std::string, std::deque<std::pair<double, double>>> tracks_;
  struct PositionTrack {
    bool valid = false;
    double time_s = 0.0;
    double x_m = 0.0, y_m = 0.0, s_m = 0.0;
  };
  std::map<std::string, PositionTrack> position_tracks_;
};

}  // namespace dtmpc
