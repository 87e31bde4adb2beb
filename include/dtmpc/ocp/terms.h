#pragma once
// The functors behind every cost and constraint block of the OCP
// (equ:decision_theoretic_opt_probl). Each documents its local variables z;
// each calls the paper's formula from the model library, so that a formula
// exists exactly once. See block.h for the functor contract.
//
// Ego position along the route: the MPCC state s is the reference point; the
// projected position of the centre of gravity is s - e_lat and its lateral
// offset d = -e_lon (route/mpcc.h), both to first order in the errors.

#include <array>
#include <cmath>
#include <vector>

#include "dtmpc/costs/cost_terms.h"
#include "dtmpc/ocp/block.h"
#include "dtmpc/route/mpcc.h"
#include "dtmpc/safety/chance_constraints.h"
#include "dtmpc/safety/collision_ellipse.h"
#include "dtmpc/vehicle/integrators.h"

namespace dtmpc::terms {

/// Concatenates ascending index lists at compile time.
template <size_t A, size_t B>
constexpr std::array<int, A + B> concat(const std::array<int, A>& a, const std::array<int, B>& b) {
  std::array<int, A + B> out{};
  for (size_t i = 0; i < A; ++i) out[i] = a[i];
  for (size_t i = 0; i < B; ++i) out[A + i] = b[i];
  return out;
}

/// Position of the projected centre of gravity on the route: (s - e_lat, -e_lon).
template <typename T>
void projected_position(const Route& route, const T& x, const T& y, const T& s, T* s_proj,
                        T* d_proj) {
  const ContouringErrors<T> e = mpcc_errors(x, y, route.reference_point(s));
  *s_proj = s - e.e_lat;
  *d_proj = -e.e_lon;
}

/// h_dyn: z = [x_i (nx), u_i (nu), x_{i+1} (nx)];  out = x_{i+1} - Phi(x_i, u_i),
/// Phi the integrator over t_s with piecewise-constant u_i (Section V-B).
template <class Model>
struct Dynamics {
  static constexpr int nx = Model::kStateDim;
  static constexpr int nu = Model::kInputDim;
  static constexpr int kNumVars = 2 * nx + nu;
  static constexpr int kNumOutputs = nx;
  static constexpr auto kNonlinear = Model::kNonlinear;
  Model model;
  Integrator integrator = Integrator::kRk4;
  int substeps = 1;
  double dt = 0.1;
  template <typename T>
  void operator()(const T* z, T* out) const {
    T next[nx];
    integrate(model, integrator, substeps, z, z + nx, dt, next);
    for (int i = 0; i < nx; ++i) out[i] = z[nx + nu + i] - next[i];
  }
};

/// J_drive (eq:cost_driving_terms): z = [v_i]. Below v_des it is a Cauchy
/// loss of v - v_des (block.h: LocalCauchyBranch).
struct Drive {
  static constexpr int kNumVars = 1;
  static constexpr int kNumOutputs = 1;
  static constexpr std::array<int, 1> kNonlinear = {0};
  DriveCost cost;
  template <typename T>
  void operator()(const T* z, T* out) const {
    out[0] = drive_cost(z[0], cost);
  }
  LocalCauchyBranch cauchy_branch() const { return {0, drive_cost_cauchy_branch(cost)}; }
};

/// J_comf (eq:cost_comfort_terms): z = [x_i (nx), u_i (nu), a_{i-1}], with
/// a_lat from the vehicle model and the jerk by finite differences. The cost
/// is quadratic in a_lat, hence nonlinear in every entry a_lat depends on
/// (Model::kLateralSupport), also where a_lat is affine.
template <class Model>
struct Comfort {
  static constexpr int nx = Model::kStateDim;
  static constexpr int nu = Model::kInputDim;
  static constexpr int kAccel = nx + 1;  ///< a is u[1] for every model
  static constexpr int kAccelPrev = nx + nu;
  static constexpr int kNumVars = nx + nu + 1;
  static constexpr int kNumOutputs = 1;
  static constexpr auto kNonlinear =
      concat(Model::kLateralSupport, std::array<int, 2>{kAccel, kAccelPrev});
  Model model;
  ComfortCost cost;
  double dt = 0.1;
  template <typename T>
  void operator()(const T* z, T* out) const {
    const T a_lat = model.lateral_acceleration(z, z + nx);
    out[0] = comfort_cost(z[kAccel], a_lat, jerk(z[kAccel], z[kAccelPrev], dt), cost);
  }
};

/// dtmpc regularisation: z = [delta_i, delta_{i-1}];
/// out = w ((delta_i - delta_{i-1}) / t_s)^2 (a value term on the steering rate).
struct SteeringRate {
  static constexpr int kNumVars = 2;
  static constexpr int kNumOutputs = 1;
  static constexpr std::array<int, 2> kNonlinear = {0, 1};
  double weight = 1.0;
  double dt = 0.1;
  template <typename T>
  void operator()(const T* z, T* out) const {
    out[0] = value_term((z[0] - z[1]) / dt, 0.0, weight);
  }
};

/// J_mpcc (eq:cost_mpcc_terms): z = [x_i, y_i, s_i, s_dot_{i-1}].
struct Mpcc {
  static constexpr int kNumVars = 4;
  static constexpr int kNumOutputs = 1;
  static constexpr std::array<int, 4> kNonlinear = {0, 1, 2, 3};
  const Route* route = nullptr;
  MpccCost cost;
  template <typename T>
  void operator()(const T* z, T* out) const {
    const ContouringErrors<T> e = mpcc_errors(z[0], z[1], route->reference_point(z[2]));
    out[0] = mpcc_cost(e.e_lon, e.e_lat, z[3], cost);
  }
};

/// J_coll (Section V-C): z = [x_i, y_i, s_i], objects predicted at t_i.
struct CollisionCost {
  static constexpr int kNumVars = 3;
  static constexpr int kNumOutputs = 1;
  static constexpr std::array<int, 3> kNonlinear = {0, 1, 2};
  const Route* route = nullptr;
  std::vector<CollisionCostObject> objects;
  double weight = 1.0;
  template <typename T>
  void operator()(const T* z, T* out) const {
    T s, d;
    projected_position(*route, z[0], z[1], z[2], &s, &d);
    out[0] = collision_cost(s, d, objects.data(), static_cast<int>(objects.size()), weight);
  }
};

/// g_acc, lateral part: z = [x_i (nx), u_i (nu)];  out = a_lat (bounded +-a_lat,max).
template <class Model>
struct LateralAcceleration {
  static constexpr int nx = Model::kStateDim;
  static constexpr int nu = Model::kInputDim;
  static constexpr int kNumVars = nx + nu;
  static constexpr int kNumOutputs = 1;
  static constexpr auto kNonlinear = Model::kLateralNonlinear;
  Model model;
  template <typename T>
  void operator()(const T* z, T* out) const {
    out[0] = model.lateral_acceleration(z, z + nx);
  }
};

/// g_cnt: z = [x_i, y_i, s_i];  out = [e_lon, e_lat] of eq:mpcc_error (bounded).
struct Contouring {
  static constexpr int kNumVars = 3;
  static constexpr int kNumOutputs = 2;
  static constexpr std::array<int, 3> kNonlinear = {0, 1, 2};
  const Route* route = nullptr;
  template <typename T>
  void operator()(const T* z, T* out) const {
    const ContouringErrors<T> e = mpcc_errors(z[0], z[1], route->reference_point(z[2]));
    out[0] = e.e_lon;
    out[1] = e.e_lat;
  }
};

/// g_crc (eq:collision_ellipse): z = [x_i, y_i, psi_i];  out[k] = 1 - D_k for
/// the three ego circles against one object ellipse (<= 0 when separated).
struct CircleEllipse {
  static constexpr int kNumVars = 3;
  static constexpr int kNumOutputs = 3;
  static constexpr std::array<int, 3> kNonlinear = {0, 1, 2};
  EgoCircles circles;
  EllipseObstacle ellipse;
  double epsilon = 0.2;
  template <typename T>
  void operator()(const T* z, T* out) const {
    for (int k = 0; k < 3; ++k) {
      T cx, cy;
      ego_circle_center(z[0], z[1], z[2], circles, k, &cx, &cy);
      out[k] = collision_ellipse_constraint(cx, cy, circles.radius_m, ellipse, epsilon);
    }
  }
};

/// g_chn components (eq:chance_constraints_braking_delta, eq:chance_constraints_braking,
/// eq:chance_constraints_braking_MP_general): z = [x_i, y_i, s_i, v_i]; out = g [m].
struct ChanceConstraint {
  enum class Kind { kFollow, kVisibility, kYield };
  static constexpr int kNumVars = 4;
  static constexpr int kNumOutputs = 1;
  static constexpr std::array<int, 4> kNonlinear = {0, 1, 2, 3};
  Kind kind = Kind::kVisibility;
  const Route* route = nullptr;
  StopUncertainty ego;
  double ego_half_length_m = 2.25;                   ///< from the centre to the front bumper
  double standstill_gap_m = kDefaultStandstillGapM;  ///< s_min
  double quantile = 1.645;                           ///< phi^-1(1 - alpha)
  double threshold_s_m = 0.0;                        ///< s_vis or s_MP; for kFollow the lead's rear
  double lead_speed_mps = 0.0;                       ///< kFollow only
  StopUncertainty lead;                              ///< kFollow only
  template <typename T>
  void operator()(const T* z, T* out) const {
    T s, d;
    projected_position(*route, z[0], z[1], z[2], &s, &d);
    const T front = s + ego_half_length_m;
    switch (kind) {
      case Kind::kFollow:
        out[0] = follow_drive_chance_constraint(front, z[3], ego, constant<T>(threshold_s_m),
                                                constant<T>(lead_speed_mps), lead, standstill_gap_m,
                                                quantile);
        break;
      case Kind::kVisibility:
        out[0] = visibility_chance_constraint(front, z[3], ego, threshold_s_m, standstill_gap_m,
                                              quantile);
        break;
      case Kind::kYield:
        out[0] =
            yield_chance_constraint(front, z[3], ego, threshold_s_m, standstill_gap_m, quantile);
        break;
    }
  }
};

}  // namespace dtmpc::terms
