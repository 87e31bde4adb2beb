// A CommonRoad solution judged as commonroad_dc judges it (commonroad/judge.h).

#include "dtmpc/commonroad/judge.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "dtmpc/commonroad/occupancy.h"

namespace dtmpc::commonroad {
namespace {

using Vec = Eigen::Vector2d;

std::string fixed(double v, int digits = 2) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

double angle_diff(double a, double b) { return std::remainder(a - b, 2.0 * std::numbers::pi); }

Region ego_region(const SolutionState& s, const VehicleParameters& p) {
  Region r;
  r.vertices = rectangle_corners(p.length_m, p.width_m, Vec(s.x_m, s.y_m), s.orientation_rad);
  return r;
}

double cross(const Vec& a, const Vec& b) { return a.x() * b.y() - a.y() * b.x(); }

double signed_area(const std::vector<Vec>& p) {
  double a2 = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) a2 += cross(p[i], p[(i + 1) % p.size()]);
  return 0.5 * a2;
}

bool convex(const std::vector<Vec>& p) {
  int sign = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double c =
        cross(p[(i + 1) % p.size()] - p[i], p[(i + 2) % p.size()] - p[(i + 1) % p.size()]);
    if (std::abs(c) < 1e-12) continue;
    const int s = c > 0 ? 1 : -1;
    if (sign != 0 && s != sign) return false;
    sign = s;
  }
  return true;
}

// The lanelets as convex pieces: the quadrilateral between bound points i
// and i + 1, or its two triangles when it is not convex.
std::vector<std::vector<Vec>> road_pieces(const Document& doc) {
  std::vector<std::vector<Vec>> out;
  for (const auto& [id, l] : doc.lanelets) {
    for (std::size_t i = 0; i + 1 < l.left.size(); ++i) {
      const std::vector<Vec> quad = {l.left[i], l.left[i + 1], l.right[i + 1], l.right[i]};
      if (convex(quad)) {
        if (std::abs(signed_area(quad)) > 1e-12) out.push_back(quad);
        continue;
      }
      const double sign = signed_area(quad) >= 0.0 ? 1.0 : -1.0;
      std::array<std::vector<Vec>, 2> a = {std::vector<Vec>{quad[0], quad[1], quad[2]},
                                           std::vector<Vec>{quad[0], quad[2], quad[3]}};
      std::array<std::vector<Vec>, 2> b = {std::vector<Vec>{quad[0], quad[1], quad[3]},
                                           std::vector<Vec>{quad[1], quad[2], quad[3]}};
      const bool a_ok = sign * signed_area(a[0]) >= 0.0 && sign * signed_area(a[1]) >= 0.0;
      for (const std::vector<Vec>& t : a_ok ? a : b) {
        if (std::abs(signed_area(t)) > 1e-12) out.push_back(t);
      }
    }
  }
  return out;
}

double steering_constrained(double delta, double v_delta, const VehicleParameters& p) {
  if ((delta <= p.steering_min_rad && v_delta <= 0.0) ||
      (delta >= p.steering_max_rad && v_delta >= 0.0)) {
    return 0.0;
  }
  return std::clamp(v_delta, p.steering_rate_min_radps, p.steering_rate_max_radps);
}

double acceleration_constrained(double v, double a, const VehicleParameters& p) {
  const double pos_limit = v > p.v_switch_mps ? p.a_max_mps2 * p.v_switch_mps / v : p.a_max_mps2;
  if ((v <= p.v_min_mps && a <= 0.0) || (v >= p.v_max_mps && a >= 0.0)) return 0.0;
  if (a <= -p.a_max_mps2) return -p.a_max_mps2;
  if (a >= pos_limit) return pos_limit;
  return a;
}

std::array<double, 5> ks_rhs(const std::array<double, 5>& x, double v_delta, double a,
                             const VehicleParameters& p) {
  const double u0 = steering_constrained(x[2], v_delta, p);
  const double u1 = acceleration_constrained(x[3], a, p);
  return {x[3] * std::cos(x[4]), x[3] * std::sin(x[4]), u0, u1,
          x[3] / p.wheelbase_m() * std::tan(x[2])};
}

// KS state [x_rear, y_rear, delta, v, psi] of a solution state.
std::vector<double> ks_state(const SolutionState& s, const VehicleParameters& p) {
  return {s.x_m - p.b_m * std::cos(s.orientation_rad), s.y_m - p.b_m * std::sin(s.orientation_rad),
          s.steering_angle_rad, s.velocity_mps, s.orientation_rad};
}

constexpr double kTolXY = 2e-2, kTolPsi = 3e-2;

struct Transition {
  bool feasible = false;
  double v_delta = 0.0, a = 0.0;
  double dx = 0.0, dy = 0.0, dpsi = 0.0;
  std::string why;  // when no input is allowed at all
};

// Residual of input u for x0 -> x1 (weighted as the tolerances).
std::array<double, 4> residual(const std::vector<double>& x0, const std::vector<double>& x1,
                               double vd, double a, double dt, const VehicleParameters& p) {
  const std::vector<double> y = ks_step(x0, vd, a, dt, p);
  return {(y[0] - x1[0]) / kTolXY, (y[1] - x1[1]) / kTolXY, angle_diff(y[4], x1[4]) / kTolPsi,
          0.1 * (y[3] - x1[3]) / kTolXY};
}

double norm2(const std::array<double, 4>& r) {
  return r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3];
}

// Whether some input within the bounds takes x0 to x1 (see judge.h).
Transition transition(const std::vector<double>& x0, const std::vector<double>& x1, double dt,
                      const VehicleParameters& p) {
  Transition t;
  const double lat = x0[3] * x0[3] / p.wheelbase_m() * std::tan(x0[2]);
  if (std::abs(lat) > p.a_max_mps2) {
    t.why = "its lateral acceleration " + fixed(std::abs(lat)) +
            " m/s^2 exceeds the friction "
            "circle's " +
            fixed(p.a_max_mps2) + " m/s^2";
    return t;
  }
  const double a_bound = std::sqrt(p.a_max_mps2 * p.a_max_mps2 - lat * lat);
  const double lo[2] = {p.steering_rate_min_radps, -a_bound};
  const double hi[2] = {p.steering_rate_max_radps, a_bound};
  auto clampu = [&](std::array<double, 2> u) {
    for (int i = 0; i < 2; ++i) u[i] = std::clamp(u[i], lo[i], hi[i]);
    return u;
  };
  // Projected Gauss-Newton (Levenberg-Marquardt damping) from a start.
  auto solve = [&](std::array<double, 2> u) {
    u = clampu(u);
    std::array<double, 4> r = residual(x0, x1, u[0], u[1], dt, p);
    double f = norm2(r);
    double lambda = 1e-3;
    for (int it = 0; it < 40 && f > 1e-12; ++it) {
      const double h[2] = {1e-6, 1e-5};
      std::array<std::array<double, 4>, 2> J;
      for (int i = 0; i < 2; ++i) {
        std::array<double, 2> v = u;
        v[i] += (v[i] + h[i] <= hi[i]) ? h[i] : -h[i];
        const std::array<double, 4> rv = residual(x0, x1, v[0], v[1], dt, p);
        for (int k = 0; k < 4; ++k) J[i][k] = (rv[k] - r[k]) / (v[i] - u[i]);
      }
      double A00 = 0, A01 = 0, A11 = 0, g0 = 0, g1 = 0;
      for (int k = 0; k < 4; ++k) {
        A00 += J[0][k] * J[0][k];
        A01 += J[0][k] * J[1][k];
        A11 += J[1][k] * J[1][k];
        g0 += J[0][k] * r[k];
        g1 += J[1][k] * r[k];
      }
      bool improved = false;
      for (int tries = 0; tries < 12 && !improved; ++tries) {
        const double B00 = A00 * (1 + lambda) + 1e-12, B11 = A11 * (1 + lambda) + 1e-12;
        const double det = B00 * B11 - A01 * A01;
        if (std::abs(det) < 1e-300) break;
        const std::array<double, 2> step = {-(B11 * g0 - A01 * g1) / det,
                                            -(-A01 * g0 + B00 * g1) / det};
        const std::array<double, 2> cand = clampu({u[0] + step[0], u[1] + step[1]});
        const std::array<double, 4> rc = residual(x0, x1, cand[0], cand[1], dt, p);
        const double fc = norm2(rc);
        if (fc < f) {
          u = cand;
          r = rc;
          f = fc;
          lambda = std::max(1e-9, lambda * 0.3);
          improved = true;
        } else {
          lambda *= 10.0;
        }
      }
      if (!improved) break;
    }
    return std::make_pair(u, f);
  };
  // Starts: no input, and the input that matches speed and heading change.
  const double a_guess = (x1[3] - x0[3]) / dt;
  const double curv = angle_diff(x1[4], x0[4]) / dt / std::max(0.1, 0.5 * (x0[3] + x1[3]));
  const double delta_needed = std::atan(curv * p.wheelbase_m());
  const double vd_guess = 2.0 * (delta_needed - x0[2]) / dt;
  std::pair<std::array<double, 2>, double> best = solve({0.0, 0.0});
  for (const std::array<double, 2>& start :
       {std::array<double, 2>{vd_guess, a_guess}, std::array<double, 2>{0.0, a_guess}}) {
    const auto c = solve(start);
    if (c.second < best.second) best = c;
  }
  if (best.second > 1.0) {  // a coarse grid over the bounds, then refine its best point
    std::array<double, 2> g = best.first;
    double gf = best.second;
    for (int i = 0; i <= 8; ++i) {
      for (int j = 0; j <= 8; ++j) {
        const std::array<double, 2> u = {lo[0] + (hi[0] - lo[0]) * i / 8.0,
                                         lo[1] + (hi[1] - lo[1]) * j / 8.0};
        const double f = norm2(residual(x0, x1, u[0], u[1], dt, p));
        if (f < gf) {
          gf = f;
          g = u;
        }
      }
    }
    const auto c = solve(g);
    if (c.second < best.second) best = c;
  }
  t.v_delta = best.first[0];
  t.a = best.first[1];
  const std::vector<double> y = ks_step(x0, t.v_delta, t.a, dt, p);
  t.dx = y[0] - x1[0];
  t.dy = y[1] - x1[1];
  t.dpsi = angle_diff(y[4], x1[4]);
  // CommonRoad rounds the differences to 4 decimals before comparing.
  auto r4 = [](double v) { return std::round(std::abs(v) * 1e4) / 1e4; };
  t.feasible = r4(t.dx) < kTolXY && r4(t.dy) < kTolXY && r4(t.dpsi) < kTolPsi;
  return t;
}

}  // namespace

std::vector<double> ks_step(const std::vector<double>& x, double v_delta, double a, double dt,
                            const VehicleParameters& p) {
  std::array<double, 5> s = {x[0], x[1], x[2], x[3], x[4]};
  const int n = 20;
  const double h = dt / n;
  for (int i = 0; i < n; ++i) {
    const auto k1 = ks_rhs(s, v_delta, a, p);
    std::array<double, 5> t;
    for (int j = 0; j < 5; ++j) t[j] = s[j] + 0.5 * h * k1[j];
    const auto k2 = ks_rhs(t, v_delta, a, p);
    for (int j = 0; j < 5; ++j) t[j] = s[j] + 0.5 * h * k2[j];
    const auto k3 = ks_rhs(t, v_delta, a, p);
    for (int j = 0; j < 5; ++j) t[j] = s[j] + h * k3[j];
    const auto k4 = ks_rhs(t, v_delta, a, p);
    for (int j = 0; j < 5; ++j) s[j] += h / 6.0 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
  }
  return {s[0], s[1], s[2], s[3], s[4]};
}

ObstacleVerdict judge_obstacles(const Document& doc, const std::vector<SolutionState>& states,
                                const VehicleParameters& vehicle) {
  ObstacleVerdict v;
  v.min_gap_m = std::numeric_limits<double>::infinity();
  for (const SolutionState& s : states) {
    const Region ego = ego_region(s, vehicle);
    for (const Obstacle& o : doc.obstacles) {
      const std::optional<Regions> occ = occupancy_at(o, s.time_step);
      if (!occ) continue;
      const double gap = region_distance({ego}, *occ);
      v.min_gap_m = std::min(v.min_gap_m, gap);
      if (v.collision_free && regions_overlap({ego}, *occ)) {
        v.collision_free = false;
        v.obstacle = o.id;
        v.time_step = s.time_step;
        Vec c = Vec::Zero();
        int n = 0;
        for (const Region& r : *occ) {
          if (r.kind == Region::Kind::kCircle) {
            c += r.center;
            ++n;
          } else {
            for (const Vec& q : r.vertices) {
              c += q;
              ++n;
            }
          }
        }
        c /= std::max(1, n);
        const Vec heading(std::cos(s.orientation_rad), std::sin(s.orientation_rad));
        v.from_behind = (c - Vec(s.x_m, s.y_m)).dot(heading) < 0.0;
        v.note = "overlaps obstacle " + o.id + " (" + o.type + ") at time step " +
                 std::to_string(s.time_step) + (v.from_behind ? ", from behind" : ", ahead");
      }
    }
  }
  if (v.collision_free) {
    v.note = "no overlap in " + std::to_string(states.size()) + " time steps with " +
             std::to_string(doc.obstacles.size()) + " obstacle" +
             (doc.obstacles.size() == 1 ? "" : "s");
  }
  return v;
}

RoadVerdict judge_road(const Document& doc, const std::vector<SolutionState>& states,
                       const VehicleParameters& vehicle) {
  RoadVerdict v;
  const std::vector<std::vector<Vec>> pieces = road_pieces(doc);
  for (const SolutionState& s : states) {
    const double outside = uncovered_area(ego_region(s, vehicle).vertices, pieces);
    if (outside > v.max_outside_m2) v.max_outside_m2 = outside;
    if (v.on_road && outside > kOffRoadToleranceM2) {
      v.on_road = false;
      v.time_step = s.time_step;
      v.note = "leaves the lanelets at time step " + std::to_string(s.time_step) + ": " +
               fixed(outside, 3) + " m^2 of the vehicle outside";
    }
  }
  if (v.on_road) {
    v.note = "inside the lanelets at all " + std::to_string(states.size()) + " time steps";
  } else {
    v.note += " (at most " + fixed(v.max_outside_m2, 3) + " m^2)";
  }
  return v;
}

KsVerdict judge_ks(const std::vector<SolutionState>& states, double dt,
                   const VehicleParameters& p) {
  KsVerdict v;
  for (std::size_t k = 0; k < states.size(); ++k) {
    const SolutionState& s = states[k];
    v.max_abs_steering_rad = std::max(v.max_abs_steering_rad, std::abs(s.steering_angle_rad));
    v.max_speed_mps = std::max(v.max_speed_mps, s.velocity_mps);
    if (k + 1 < states.size()) {
      const SolutionState& n = states[k + 1];
      v.max_abs_steering_rate_radps =
          std::max(v.max_abs_steering_rate_radps,
                   std::abs(n.steering_angle_rad - s.steering_angle_rad) / dt);
      const double acc = (n.velocity_mps - s.velocity_mps) / dt;
      v.max_accel_mps2 = std::max(v.max_accel_mps2, acc);
      v.max_decel_mps2 = std::max(v.max_decel_mps2, -acc);
    }
  }
  for (std::size_t k = 0; k < states.size(); ++k) {
    const SolutionState& s = states[k];
    std::string why;
    if (s.steering_angle_rad < p.steering_min_rad - 1e-9 ||
        s.steering_angle_rad > p.steering_max_rad + 1e-9) {
      why = "steering angle " + fixed(s.steering_angle_rad, 3) + " rad outside [" +
            fixed(p.steering_min_rad, 3) + ", " + fixed(p.steering_max_rad, 3) + "] rad";
    } else if (s.velocity_mps < p.v_min_mps - 1e-9 || s.velocity_mps > p.v_max_mps + 1e-9) {
      why = "speed " + fixed(s.velocity_mps) + " m/s outside [" + fixed(p.v_min_mps) + ", " +
            fixed(p.v_max_mps) + "] m/s";
    } else if (k + 1 < states.size()) {
      const Transition t = transition(ks_state(s, p), ks_state(states[k + 1], p), dt, p);
      if (!t.why.empty()) {
        why = t.why;
      } else if (!t.feasible) {
        why = "no input within the KS limits reaches the next state: the best (steering rate " +
              fixed(t.v_delta, 3) + " rad/s of at most " + fixed(p.steering_rate_max_radps, 1) +
              ", acceleration " + fixed(t.a) + " m/s^2) misses it by (" + fixed(t.dx, 3) + ", " +
              fixed(t.dy, 3) + ") m and " + fixed(t.dpsi, 3) + " rad (tolerances 0.02 m, 0.03 rad)";
      }
    }
    if (!why.empty()) {
      v.feasible = false;
      v.time_step = s.time_step;
      v.note = "time step " + std::to_string(s.time_step) + ": " + why;
      return v;
    }
  }
  v.note = std::to_string(states.size() > 0 ? states.size() - 1 : 0) +
           " transitions within the KS limits of vehicle type " + std::to_string(p.type);
  return v;
}

}  // namespace dtmpc::commonroad
