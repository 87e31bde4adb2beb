#include "dtmpc/planner/object_tracking.h"

#include <cmath>

namespace dtmpc {

PerceivedObject ObjectTracker::smooth_position(const PerceivedObject& measured, double time_s) {
  // Exponential smoothing of the position along the constant-speed motion
  // the object is measured to have: x <- x + v dt (predict), x <- x + a (z - x)
  // (correct). For independent measurements of standard deviation sigma the
  // estimate's steady-state deviation is sigma sqrt(a / (2 - a)) = 0.42 sigma
  // at a = 0.3, so a replan no longer sees a static obstacle jump by the full
  // measurement noise next to a path that was planned (and pinned) against
  // the previous estimate. The covariance handed on is the measurement's
  // (conservative).
  constexpr double kGain = 0.3;
  PositionTrack& t = position_tracks_[measured.id];
  PerceivedObject p = measured;
  const double dt = time_s - t.time_s;
  if (!t.valid || dt <= 0.0 || dt > 1.0) {
    t = {true, time_s, measured.x_m, measured.y_m, measured.s_on_route_m};
    return p;
  }
  const double step = measured.speed_mps * dt;
  t.x_m += step * std::cos(measured.heading_rad);
  t.y_m += step * std::sin(measured.heading_rad);
  t.s_m += step;
  t.x_m += kGain * (measured.x_m - t.x_m);
  t.y_m += kGain * (measured.y_m - t.y_m);
  t.s_m += kGain * (measured.s_on_route_m - t.s_m);
  t.time_s = time_s;
  p.x_m = t.x_m;
  p.y_m = t.y_m;
  p.s_on_route_m = t.s_m;
  return p;
}

double ObjectTracker::acceleration(const std::string& id, double time_s, double speed_mps) {
  // Least-squares slope of the measured speed over the last second: the
  // noise of differenced speed measurements (sigma_v sqrt(2) / t_pin) would
  // swamp the deceleration a crossing decision depends on.
  std::deque<std::pair<double, double>>& h = tracks_[id];
  if (!h.empty() && time_s <= h.back().first) h.clear();
  h.emplace_back(time_s, speed_mps);
  while (h.size() > 1 && time_s - h.front().first > 1.0 + 1e-9) h.pop_front();
  if (h.size() < 3) return 0.0;
  double tm = 0.0, vm = 0.0;
  for (const auto& [t, v] : h) {
    tm += t;
    vm += v;
  }
  tm /= h.size();
  vm /= h.size();
  double num = 0.0, den = 0.0;
  for (const auto& [t, v] : h) {
    num += (t - tm) * (v - vm);
    den += (t - tm) * (t - tm);
  }
  return den > 0.0 ? num / den : 0.0;
}

void ObjectTracker::forget(const std::string& id) {
  tracks_.erase(id);
  position_tracks_.erase(id);
}

}  // namespace dtmpc
