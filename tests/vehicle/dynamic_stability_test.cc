// The dynamic bicycle's discretization at low speed (models.h,
// DynamicBicycle::stiffest_lateral_rate_per_s; integrators.h, stability_limit
// and stable_substeps): the closed-form stiffest lateral rate against the
// eigenvalues of the model's Jet Jacobian, the integrators' stability
// intervals against their actual step, and the linearised discrete map
// (A = d x_next / d x, by Jets through integrate()) not expansive at low speed
// with stable_substeps() substeps, while one substep fewer amplifies by orders
// of magnitude.

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "dtmpc/vehicle/integrators.h"
#include "dtmpc/vehicle/models.h"

namespace dtmpc {
namespace {

using Jet6 = ceres::Jet<double, 6>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

constexpr double kSampleTime = 0.1;  // [s], t_s of the paper's scenarios

// d xdot / d x of the continuous model at (x, u).
Mat6 continuous_jacobian(const DynamicBicycle& m, const double* x, const double* u) {
  Jet6 xj[6], uj[2], f[6];
  for (int i = 0; i < 6; ++i) xj[i] = Jet6(x[i], i);
  for (int i = 0; i < 2; ++i) uj[i] = Jet6(u[i]);
  m(xj, uj, f);
  Mat6 j;
  for (int r = 0; r < 6; ++r) j.row(r) = f[r].v.transpose();
  return j;
}

// A = d x_next / d x of `substeps` steps of `integrator` over kSampleTime.
Mat6 discrete_jacobian(const DynamicBicycle& m, Integrator integrator, int substeps,
                       const double* x, const double* u) {
  Jet6 xj[6], uj[2], next[6];
  for (int i = 0; i < 6; ++i) xj[i] = Jet6(x[i], i);
  for (int i = 0; i < 2; ++i) uj[i] = Jet6(u[i]);
  integrate(m, integrator, substeps, xj, uj, kSampleTime, next);
  Mat6 a;
  for (int r = 0; r < 6; ++r) a.row(r) = next[r].v.transpose();
  return a;
}

double spectral_radius(const Mat6& a) { return a.eigenvalues().cwiseAbs().maxCoeff(); }

TEST(DynamicBicycle, StiffestLateralRateIsTheLargestLateralEigenvalueAtStandstill) {
  const DynamicBicycle m;
  const double x[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}, u[2] = {0.0, 0.0};
  const Eigen::Matrix2d lateral = continuous_jacobian(m, x, u).block<2, 2>(4, 4);
  const Eigen::Vector2cd eig = lateral.eigenvalues();
  EXPECT_NEAR(eig.cwiseAbs().maxCoeff(), m.stiffest_lateral_rate_per_s(), 1e-9);
  EXPECT_NEAR(m.stiffest_lateral_rate_per_s(), 157.06, 0.01);  // default vehicle
  EXPECT_LT(eig.real().maxCoeff(), 0.0);                       // a stable mode

  // It bounds every eigenvalue of the continuous Jacobian over low and high
  // speeds, slips, yaw rates and steering angles.
  for (double vx : {0.0, 0.3, 1.0, 3.0, 10.0, 30.0}) {
    for (double vy : {-2.0, 0.0, 1.0}) {
      for (double r : {-1.0, 0.0, 0.5}) {
        for (double delta : {-0.6, 0.0, 0.3}) {
          const double xs[6] = {1.0, 2.0, 0.4, vx, vy, r}, us[2] = {delta, -3.0};
          EXPECT_LE(spectral_radius(continuous_jacobian(m, xs, us)),
                    m.stiffest_lateral_rate_per_s() * (1.0 + 1e-9))
              << vx << " " << vy << " " << r << " " << delta;
        }
      }
    }
  }
  // The rate scales with 1 / v_floor.
  DynamicBicycle faster_floor;
  faster_floor.params.dynamic_speed_floor_mps = 2.0;
  EXPECT_NEAR(faster_floor.stiffest_lateral_rate_per_s(), 0.5 * m.stiffest_lateral_rate_per_s(),
              1e-9);
}

// x' = -x: one step of length h is x_next = R(-h) x.
struct Decay {
  static constexpr int kStateDim = 1;
  template <typename T>
  void operator()(const T* x, const T*, T* xdot) const {
    xdot[0] = -x[0];
  }
};

double amplification(Integrator integrator, double h) {
  const double x = 1.0, u = 0.0;
  double next;
  integrate(Decay{}, integrator, 1, &x, &u, h, &next);
  return next;
}

TEST(Integrators, StabilityLimitIsTheEdgeOfTheRealStabilityInterval) {
  for (Integrator integrator : {Integrator::kRk4, Integrator::kEuler}) {
    const double c = stability_limit(integrator);
    EXPECT_NEAR(std::abs(amplification(integrator, c)), 1.0, 1e-12) << to_string(integrator);
    EXPECT_LT(std::abs(amplification(integrator, 0.99 * c)), 1.0) << to_string(integrator);
    EXPECT_LT(std::abs(amplification(integrator, 0.5 * c)), 1.0) << to_string(integrator);
    EXPECT_GT(std::abs(amplification(integrator, 1.01 * c)), 1.0) << to_string(integrator);
  }
}

TEST(Integrators, StableSubstepsIsTheFewestInsideTheInterval) {
  EXPECT_EQ(stable_substeps(Integrator::kRk4, 0.1, 157.06), 6);  // 0.1 * 157.06 / 2.785 = 5.64
  EXPECT_EQ(stable_substeps(Integrator::kEuler, 0.1, 157.06), 8);
  EXPECT_EQ(stable_substeps(Integrator::kRk4, 0.1, 0.0), 1);
  EXPECT_EQ(stable_substeps(Integrator::kRk4, 0.1, 27.8), 1);
  for (Integrator integrator : {Integrator::kRk4, Integrator::kEuler}) {
    for (double rate : {10.0, 57.0, 157.06, 400.0}) {
      const int n = stable_substeps(integrator, 0.1, rate);
      EXPECT_LE(0.1 / n * rate, stability_limit(integrator));
      if (n > 1) {
        EXPECT_GT(0.1 / (n - 1) * rate, stability_limit(integrator));
      }
    }
  }
  EXPECT_THROW(stable_substeps(Integrator::kRk4, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(stable_substeps(Integrator::kRk4, 0.1, -1.0), std::invalid_argument);
  EXPECT_THROW(stable_substeps(Integrator::kRk4, 0.1, std::nan("")), std::invalid_argument);
}

// The linearised discrete map at low speed (braking or accelerating, straight
// or steered, from zero slip): with stable_substeps() substeps no eigenvalue
// leaves the unit circle (the position and heading modes sit on it), with one
// substep fewer the lateral mode at standstill is amplified per t_s (RK4 with
// 5 substeps: |R(-3.14)|^5 ~ 13; Euler with 7: |1 - 2.24|^7 ~ 4.6).
TEST(DynamicBicycle, DiscreteMapIsNotExpansiveAtLowSpeedWithStableSubsteps) {
  const DynamicBicycle m;
  for (Integrator integrator : {Integrator::kRk4, Integrator::kEuler}) {
    const int n = stable_substeps(integrator, kSampleTime, m.stiffest_lateral_rate_per_s());
    double worst = 0.0;
    for (double vx = 0.0; vx <= 5.0; vx += 0.25) {
      for (double delta : {-0.6, -0.2, 0.0, 0.1, 0.4}) {
        for (double a : {-9.5, 0.0, 3.0}) {
          const double x[6] = {0.0, 0.0, 0.3, vx, 0.0, 0.0}, u[2] = {delta, a};
          worst = std::max(worst, spectral_radius(discrete_jacobian(m, integrator, n, x, u)));
        }
      }
    }
    EXPECT_LE(worst, 1.0 + 1e-9) << to_string(integrator) << " with " << n << " substeps";
    const double x[6] = {0.0, 0.0, 0.3, 0.0, 0.0, 0.0}, u[2] = {0.0, -3.0};
    EXPECT_GT(spectral_radius(discrete_jacobian(m, integrator, n - 1, x, u)), 2.0)
        << to_string(integrator) << " with " << n - 1 << " substeps";
  }
}

}  // namespace
}  // namespace dtmpc
