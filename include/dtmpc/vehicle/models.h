#pragma once
// Vehicle models of paper Section V-B: point mass, kinematic bicycle, linear
// kinematic bicycle and dynamic bicycle with a linear tyre model.
//
// Every model is a functor x_dot = g_veh(x, u) templated on the scalar type,
// with state x = [x, y, psi, v, ...] (position [m], heading [rad], speed
// [m/s], model-specific extra states) and input u = [delta, a] (steering angle
// [rad], longitudinal acceleration [m/s^2]). Each also yields its lateral
// acceleration [m/s^2] for J_comf and g_acc.
//
// kNonlinear lists the indices of z = [x; u] that enter the *discretised*
// model (RK4 or Euler, piecewise-constant input) nonlinearly; all other
// entries enter affinely with constant coefficients. Second derivatives are
// taken with respect to kNonlinear only (tests/vehicle verify the claim).
// kLateralNonlinear lists the entries of z that enter lateral_acceleration()
// nonlinearly (it is affine with constant coefficients in all others).
// kLateralSupport lists the entries lateral_acceleration() depends on at all
// (it is constant in all others): a cost c(a_lat) has the Hessian
// c'' grad a_lat grad a_lat^T + c' d^2 a_lat, nonlinear in every entry of
// the support even where a_lat itself is affine (the linear model).

#include <array>
#include <cmath>
#include <type_traits>

#include <Eigen/Core>

#include "dtmpc/core/scalar.h"
#include "dtmpc/vehicle/vehicle_params.h"

namespace dtmpc {

/// Point mass moving along its heading with a curvature command
/// kappa = delta / wheelbase:  x' = v cos psi, y' = v sin psi,
/// psi' = v delta / L, v' = a;  a_lat = v^2 delta / L.
struct PointMass {
  static constexpr const char* kName = "point_mass";
  static constexpr int kStateDim = 4;
  static constexpr int kInputDim = 2;
  static constexpr std::array<int, 4> kNonlinear = {2, 3, 4, 5};   // psi, v, delta, a
  static constexpr std::array<int, 2> kLateralNonlinear = {3, 4};  // v, delta
  static constexpr std::array<int, 2> kLateralSupport = {3, 4};
  VehicleParams params;

  template <typename T>
  void operator()(const T* x, const T* u, T* xdot) const {
    const double L = params.wheelbase_m();
    T s, c;
    sin_cos(x[2], &s, &c);
    xdot[0] = x[3] * c;
    xdot[1] = x[3] * s;
    xdot[2] = x[3] * u[0] / L;
    xdot[3] = u[1];
  }
  template <typename T>
  T lateral_acceleration(const T* x, const T* u) const {
    return x[3] * x[3] * u[0] / params.wheelbase_m();
  }
};

/// Kinematic bicycle referenced at the centre of gravity (Polack et al.):
///   beta = atan(lr / (lf + lr) tan delta),
///   x' = v cos(psi + beta), y' = v sin(psi + beta), psi' = v sin(beta) / lr,
///   v' = a;  a_lat = v psi' = v^2 sin(beta) / lr.
struct KinematicBicycle {
  static constexpr const char* kName = "kinematic";
  static constexpr int kStateDim = 4;
  static constexpr int kInputDim = 2;
  static constexpr std::array<int, 4> kNonlinear = {2, 3, 4, 5};   // psi, v, delta, a
  static constexpr std::array<int, 2> kLateralNonlinear = {3, 4};  // v, delta
  static constexpr std::array<int, 2> kLateralSupport = {3, 4};
  VehicleParams params;

  /// beta(delta); for Jets differentiated once in 1-D and lifted (exact to
  /// second order, see lift_second_order()).
  template <typename T>
  T slip_angle(const T& delta) const {
    if constexpr (std::is_same_v<T, double>) {
      return slip_angle_direct(delta);
    } else {
      double b0, b1, b2;
      second_order_coefficients(
          [&self = *this](const auto& d) { return self.slip_angle_direct(d); }, value_of(delta),
          &b0, &b1, &b2);
      return lift_second_order(delta, b0, b1, b2);
    }
  }
  template <typename T>
  T slip_angle_direct(const T& delta) const {
    using std::atan;
    using std::tan;
    return atan(params.lr_m / params.wheelbase_m() * tan(delta));
  }
  /// The right-hand side with the input bound: beta and sin(beta) / lr
  /// depend on delta only, so an integrator evaluates them once per step.
  template <typename T>
  struct Frozen {
    T beta;
    T sin_beta_over_lr;
    T accel;
    void operator()(const T* x, T* xdot) const {
      T s, c;
      sin_cos(T(x[2] + beta), &s, &c);
      xdot[0] = x[3] * c;
      xdot[1] = x[3] * s;
      xdot[2] = x[3] * sin_beta_over_lr;
      xdot[3] = accel;
    }
  };
  template <typename T>
  Frozen<T> freeze(const T* u) const {
    using std::sin;
    const T beta = slip_angle(u[0]);
    return {beta, sin(beta) / params.lr_m, u[1]};
  }
  template <typename T>
  void operator()(const T* x, const T* u, T* xdot) const {
    freeze(u)(x, xdot);
  }
  template <typename T>
  T lateral_acceleration(const T* x, const T* u) const {
    using std::sin;
    return x[3] * x[3] * sin(slip_angle(u[0])) / params.lr_m;
  }
};

/// The kinematic bicycle linearised about a reference (x_r, u_r):
///   x' = g(x_r, u_r) + A (x - x_r) + B (u - u_r),
///   a_lat = a_lat(x_r, u_r) + C (x - x_r) + D (u - u_r),
/// with A, B, C, D the Jacobians of the kinematic bicycle at the reference
/// (taken with Jets). The planner re-linearises every support point about
/// its warm start at each replan, so the quality of the model depends on the
/// initialisation (paper Section VII-E).
struct LinearKinematicBicycle {
  static constexpr const char* kName = "linear_kinematic";
  static constexpr int kStateDim = 4;
  static constexpr int kInputDim = 2;
  static constexpr std::array<int, 0> kNonlinear = {};
  static constexpr std::array<int, 0> kLateralNonlinear = {};
  /// v and delta: the kinematic a_lat does not depend on x, y, psi or a, so
  /// those entries of lat_jacobian are exactly zero.
  static constexpr std::array<int, 2> kLateralSupport = {3, 4};
  VehicleParams params;
  Eigen::Vector4d x_ref = Eigen::Vector4d::Zero();
  Eigen::Vector2d u_ref = Eigen::Vector2d::Zero();
  Eigen::Vector4d g_ref = Eigen::Vector4d::Zero();
  Eigen::Matrix<double, 4, 4> A = Eigen::Matrix<double, 4, 4>::Zero();
  Eigen::Matrix<double, 4, 2> B = Eigen::Matrix<double, 4, 2>::Zero();
  double lat_ref = 0.0;
  Eigen::Matrix<double, 1, 6> lat_jacobian = Eigen::Matrix<double, 1, 6>::Zero();

  /// Linearises the kinematic bicycle with `params` at (x_r, u_r).
  void linearize(const double* x_r, const double* u_r);

  template <typename T>
  void operator()(const T* x, const T* u, T* xdot) const {
    for (int r = 0; r < 4; ++r) {
      T acc = constant<T>(g_ref[r]);
      for (int c = 0; c < 4; ++c) acc += A(r, c) * (x[c] - x_ref[c]);
      for (int c = 0; c < 2; ++c) acc += B(r, c) * (u[c] - u_ref[c]);
      xdot[r] = acc;
    }
  }
  template <typename T>
  T lateral_acceleration(const T* x, const T* u) const {
    T acc = constant<T>(lat_ref);
    for (int c = 0; c < 4; ++c) acc += lat_jacobian[c] * (x[c] - x_ref[c]);
    for (int c = 0; c < 2; ++c) acc += lat_jacobian[4 + c] * (u[c] - u_ref[c]);
    return acc;
  }
};

/// Dynamic bicycle with a linear tyre model; state [x, y, psi, v_x, v_y, r]
/// (v = v_x is the longitudinal speed, v_y the lateral speed [m/s], r the yaw
/// rate [rad/s]):
///   alpha_f = delta - atan((v_y + lf r) / w),  alpha_r = -atan((v_y - lr r) / w),
///   w = sqrt(v_x^2 + v_floor^2),  F_f = C_f alpha_f,  F_r = C_r alpha_r,
///   x' = v_x cos psi - v_y sin psi,  y' = v_x sin psi + v_y cos psi,  psi' = r,
///   v_x' = a + r v_y - F_f sin(delta) / m,
///   v_y' = (F_f cos(delta) + F_r) / m - r v_x,
///   r'   = (lf F_f cos(delta) - lr F_r) / I_z;
///   a_lat = (F_f cos(delta) + F_r) / m.
/// The lateral dynamics (v_y, r) are stiff at low speed: their Jacobian
/// scales with 1 / w, see stiffest_lateral_rate_per_s(). An explicit
/// integrator is only stable with a step h inside its stability interval,
/// h * stiffest_lateral_rate_per_s() <= stability_limit(integrator)
/// (integrators.h); a longer step makes the discrete map expansive at low
/// speed (the linearised step amplifies v_y and r by orders of magnitude),
/// which is a defect of the discretization, not of the model. Hence
/// loop.dynamic_substeps >= stable_substeps(...), checked with the config.
struct DynamicBicycle {
  static constexpr const char* kName = "dynamic";
  static constexpr int kStateDim = 6;
  static constexpr int kInputDim = 2;
  static constexpr std::array<int, 6> kNonlinear = {2, 3, 4, 5, 6, 7};
  static constexpr std::array<int, 4> kLateralNonlinear = {3, 4, 5, 6};  // v_x, v_y, r, delta
  static constexpr std::array<int, 4> kLateralSupport = {3, 4, 5, 6};
  VehicleParams params;

  template <typename T>
  void tyre_forces(const T* x, const T* u, T* f_front, T* f_rear) const {
    using std::atan;
    using std::sqrt;
    const T w = sqrt(x[3] * x[3] + params.dynamic_speed_floor_mps * params.dynamic_speed_floor_mps);
    const T alpha_f = u[0] - atan((x[4] + params.lf_m * x[5]) / w);
    const T alpha_r = -atan((x[4] - params.lr_m * x[5]) / w);
    *f_front = params.cornering_stiffness_front_npr * alpha_f;
    *f_rear = params.cornering_stiffness_rear_npr * alpha_r;
  }
  template <typename T>
  void operator()(const T* x, const T* u, T* xdot) const {
    T ff, fr;
    tyre_forces(x, u, &ff, &fr);
    T s, c, sd, cd;
    sin_cos(x[2], &s, &c);
    sin_cos(u[0], &sd, &cd);
    xdot[0] = x[3] * c - x[4] * s;
    xdot[1] = x[3] * s + x[4] * c;
    xdot[2] = x[5];
    xdot[3] = u[1] + x[5] * x[4] - ff * sd / params.mass_kg;
    xdot[4] = (ff * cd + fr) / params.mass_kg - x[5] * x[3];
    xdot[5] = (params.lf_m * ff * cd - params.lr_m * fr) / params.yaw_inertia_kgm2;
  }
  /// The fastest rate [1/s] of the lateral dynamics: the largest eigenvalue
  /// magnitude of -d(v_y', r')/d(v_y, r) at standstill (v_x = 0, w = v_floor)
  /// with zero slip and delta = 0, where every tyre term is steepest
  /// (d atan(z)/dz = 1 / (1 + z^2) <= 1, cos(delta) <= 1, 1 / w <= 1 / v_floor):
  ///   K = [[(C_f + C_r) / m,             (l_f C_f - l_r C_r) / m],
  ///        [(l_f C_f - l_r C_r) / I_z,   (l_f^2 C_f + l_r^2 C_r) / I_z]] / v_floor,
  ///   rate = (tr K + sqrt((K_11 - K_22)^2 + 4 K_12 K_21)) / 2
  /// (K has real positive eigenvalues: it is diag(m, I_z)^-1 times a symmetric
  /// positive definite matrix). With the default parameters ~157 1/s, a time
  /// constant of ~6.4 ms. tests/vehicle check it against the eigenvalues of
  /// the Jacobian over a grid of states.
  double stiffest_lateral_rate_per_s() const {
    const double cf = params.cornering_stiffness_front_npr;
    const double cr = params.cornering_stiffness_rear_npr;
    const double lf = params.lf_m, lr = params.lr_m, w = params.dynamic_speed_floor_mps;
    const double k11 = (cf + cr) / (params.mass_kg * w);
    const double k12 = (lf * cf - lr * cr) / (params.mass_kg * w);
    const double k21 = (lf * cf - lr * cr) / (params.yaw_inertia_kgm2 * w);
    const double k22 = (lf * lf * cf + lr * lr * cr) / (params.yaw_inertia_kgm2 * w);
    return 0.5 * (k11 + k22 + std::sqrt((k11 - k22) * (k11 - k22) + 4.0 * k12 * k21));
  }
  template <typename T>
  T lateral_acceleration(const T* x, const T* u) const {
    using std::cos;
    T ff, fr;
    tyre_forces(x, u, &ff, &fr);
    return (ff * cos(u[0]) + fr) / params.mass_kg;
  }
};

/// MPCC augmentation (Section V-D): x_mpcc = [x, s], u_mpcc = [u, s_dot] with
/// s' = s_dot. `s` is the last state, `s_dot` the last input.
template <class Base>
struct Mpcc {
  static constexpr int kBaseStateDim = Base::kStateDim;
  static constexpr int kBaseInputDim = Base::kInputDim;
  static constexpr int kStateDim = Base::kStateDim + 1;
  static constexpr int kInputDim = Base::kInputDim + 1;
  static constexpr int kS = Base::kStateDim;     ///< index of s in the state
  static constexpr int kSDot = Base::kInputDim;  ///< index of s_dot in the input
  /// Base indices of z = [x; u] shifted past s: inputs move up by one.
  template <size_t N>
  static constexpr std::array<int, N> shifted(const std::array<int, N>& base) {
    std::array<int, N> out{};
    for (size_t i = 0; i < N; ++i) out[i] = base[i] < Base::kStateDim ? base[i] : base[i] + 1;
    return out;
  }
  static constexpr auto kNonlinear = shifted(Base::kNonlinear);
  static constexpr auto kLateralNonlinear = shifted(Base::kLateralNonlinear);
  static constexpr auto kLateralSupport = shifted(Base::kLateralSupport);
  Base base;

  template <typename T>
  void operator()(const T* x, const T* u, T* xdot) const {
    base(x, u, xdot);
    xdot[kS] = u[kSDot];
  }
  /// Base::freeze with s' = s_dot appended (see rk4_step).
  template <typename T>
  requires requires(const Base& b, const T* u) { b.freeze(u); }
  auto freeze(const T* u) const {
    return [f = base.freeze(u), s_dot = u[kSDot]](const T* x, T* xdot) {
      f(x, xdot);
      xdot[kS] = s_dot;
    };
  }
  template <typename T>
  T lateral_acceleration(const T* x, const T* u) const {
    return base.lateral_acceleration(x, u);
  }
};

}  // namespace dtmpc
