// RK4 and explicit Euler discretisation (dtmpc/vehicle/integrators.h).

#include "dtmpc/vehicle/integrators.h"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "dtmpc/vehicle/models.h"

#include "test_util/finite_difference.h"

namespace dtmpc {
namespace {

using test::JetMatchesCentralDifferences;
using test::NestedJetMatchesFiniteDifferences;

// Constant-turn motion: with constant steering and a = 0 the speed is
// constant and the heading turns at omega; the velocity direction is
// psi + beta (beta = 0 for the point mass), so the position moves on a circle
// of radius v / omega:
//   x(t) = x0 + v/omega (sin(psi0 + beta + omega t) - sin(psi0 + beta)),
//   y(t) = y0 - v/omega (cos(psi0 + beta + omega t) - cos(psi0 + beta)).
struct ConstantTurn {
  double v, omega, beta;
  std::array<double, 4> at(const double* x0, double t) const {
    const double c0 = x0[2] + beta;
    return {x0[0] + v / omega * (std::sin(c0 + omega * t) - std::sin(c0)),
            x0[1] - v / omega * (std::cos(c0 + omega * t) - std::cos(c0)), x0[2] + omega * t, v};
  }
};

constexpr double kX0[4] = {2.0, -1.0, 0.4, 10.0};
constexpr double kDelta = 0.3;
constexpr double kHorizon = 3.0;  // [s]; ~3.4 rad of turning for the bicycle

// Position error at kHorizon after `steps` equal steps of `integrator`.
template <class Model>
double end_error(const Model& m, const ConstantTurn& exact, Integrator integrator, int steps) {
  const double u[2] = {kDelta, 0.0};
  double x_end[4];
  integrate(m, integrator, steps, kX0, u, kHorizon, x_end);
  const std::array<double, 4> e = exact.at(kX0, kHorizon);
  EXPECT_NEAR(x_end[3], 10.0, 1e-12);  // a = 0: the speed is integrated exactly
  return std::hypot(x_end[0] - e[0], x_end[1] - e[1]);
}

ConstantTurn kinematic_turn(const KinematicBicycle& m) {
  const double beta = m.slip_angle(kDelta);
  return {10.0, 10.0 * std::sin(beta) / m.params.lr_m, beta};
}

TEST(Rk4, ConstantTurnErrorShrinksSixteenfoldPerStepHalving) {
  const KinematicBicycle kin;
  const PointMass pm;
  const ConstantTurn kin_exact = kinematic_turn(kin);
  const ConstantTurn pm_exact{10.0, 10.0 * kDelta / pm.params.wheelbase_m(), 0.0};
  // Steps of 0.1 s, 0.05 s, 0.025 s: omega dt <= 0.11, the asymptotic regime
  // (measured ratios 16.0), while the errors (1e-6 ... 4e-9 m) stay far above
  // round-off (the ratio degrades below ~1e-10 m, from ~300 steps on).
  for (int steps : {30, 60}) {
    const double r_kin = end_error(kin, kin_exact, Integrator::kRk4, steps) /
                         end_error(kin, kin_exact, Integrator::kRk4, 2 * steps);
    EXPECT_GE(r_kin, 12.0) << steps;
    EXPECT_LE(r_kin, 20.0) << steps;
    const double r_pm = end_error(pm, pm_exact, Integrator::kRk4, steps) /
                        end_error(pm, pm_exact, Integrator::kRk4, 2 * steps);
    EXPECT_GE(r_pm, 12.0) << steps;
    EXPECT_LE(r_pm, 20.0) << steps;
  }
  // And the error itself is small: RK4 at dt = 0.1 s on the bicycle.
  EXPECT_LT(end_error(kin, kin_exact, Integrator::kRk4, 30), 2e-6);
}

TEST(Euler, ConstantTurnErrorHalvesPerStepHalving) {
  const KinematicBicycle kin;
  const ConstantTurn exact = kinematic_turn(kin);
  // Steps of 0.01 s and 0.005 s (errors ~0.1 m and 0.05 m, ratio 2.00).
  for (int steps : {300, 600}) {
    const double r = end_error(kin, exact, Integrator::kEuler, steps) /
                     end_error(kin, exact, Integrator::kEuler, 2 * steps);
    EXPECT_GE(r, 1.7) << steps;
    EXPECT_LE(r, 2.3) << steps;
  }
}

TEST(Rk4, StaysOnTheTurningCircle) {
  // Radius of the kinematic bicycle's turn: v / omega = lr / sin(beta).
  const KinematicBicycle kin;
  const ConstantTurn exact = kinematic_turn(kin);
  const double radius = kin.params.lr_m / std::sin(exact.beta);
  EXPECT_NEAR(exact.v / exact.omega, radius, 1e-12);
  const double c0 = kX0[2] + exact.beta;
  const double cx = kX0[0] - radius * std::sin(c0), cy = kX0[1] + radius * std::cos(c0);
  const double u[2] = {kDelta, 0.0};
  double x[4] = {kX0[0], kX0[1], kX0[2], kX0[3]};
  for (int k = 0; k < 50; ++k) {
    double next[4];
    rk4_step(kin, x, u, 0.05, next);
    for (int i = 0; i < 4; ++i) x[i] = next[i];
    EXPECT_NEAR(std::hypot(x[0] - cx, x[1] - cy), radius, 1e-6) << "step " << k;
  }
}

TEST(Rk4, IsExactForConstantAccelerationOnAStraightLine) {
  // Position is quadratic in t; RK4 integrates polynomials of degree <= 4 exactly.
  const PointMass m;
  const double x0[4] = {1.0, 2.0, 0.0, 3.0}, u[2] = {0.0, 2.0};
  double x[4];
  rk4_step(m, x0, u, 1.5, x);
  EXPECT_NEAR(x[0], 1.0 + 3.0 * 1.5 + 0.5 * 2.0 * 1.5 * 1.5, 1e-13);
  EXPECT_NEAR(x[1], 2.0, 1e-15);
  EXPECT_NEAR(x[3], 3.0 + 2.0 * 1.5, 1e-15);
  // Euler is first order: x + dt v only.
  euler_step(m, x0, u, 1.5, x);
  EXPECT_NEAR(x[0], 1.0 + 3.0 * 1.5, 1e-15);
}

TEST(Integrate, OneSubstepEqualsOneStepAndSubstepsChainSteps) {
  const KinematicBicycle m;
  const double u[2] = {0.2, -1.0};
  double a[4], b[4], c[4], mid[4];
  integrate(m, Integrator::kRk4, 1, kX0, u, 0.2, a);
  rk4_step(m, kX0, u, 0.2, b);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(a[i], b[i]);
  integrate(m, Integrator::kEuler, 1, kX0, u, 0.2, a);
  euler_step(m, kX0, u, 0.2, b);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(a[i], b[i]);
  integrate(m, Integrator::kRk4, 2, kX0, u, 0.2, a);
  rk4_step(m, kX0, u, 0.1, mid);
  rk4_step(m, mid, u, 0.1, c);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(a[i], c[i]);
}

TEST(Integrate, RejectsFewerThanOneSubstep) {
  const PointMass m;
  const double u[2] = {0.0, 0.0};
  double x[4];
  EXPECT_THROW(integrate(m, Integrator::kRk4, 0, kX0, u, 0.1, x), std::invalid_argument);
  EXPECT_THROW(integrate(m, Integrator::kEuler, -2, kX0, u, 0.1, x), std::invalid_argument);
}

TEST(Integrate, AdvancesMpccProgressBySDotTimesDt) {
  const Mpcc<KinematicBicycle> m;
  const double x0[5] = {0.0, 0.0, 0.1, 8.0, 12.0}, u[3] = {0.1, 0.5, 7.5};
  double x[5];
  integrate(m, Integrator::kRk4, 4, x0, u, 0.4, x);
  EXPECT_NEAR(x[4], 12.0 + 7.5 * 0.4, 1e-13);
}

TEST(ParseIntegrator, RoundTripsKnownNames) {
  EXPECT_EQ(parse_integrator("rk4"), Integrator::kRk4);
  EXPECT_EQ(parse_integrator("euler"), Integrator::kEuler);
  for (Integrator i : {Integrator::kRk4, Integrator::kEuler}) {
    EXPECT_EQ(parse_integrator(to_string(i)), i);
  }
}

TEST(ParseIntegrator, RejectsUnknownNamesAndNamesThem) {
  for (const char* name : {"", "RK4", "rk45", "Euler", "midpoint", " rk4"}) {
    try {
      parse_integrator(name);
      ADD_FAILURE() << "no exception for '" << name << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("'" + std::string(name) + "'"), std::string::npos)
          << e.what();
    }
  }
}

// ---------------------------------------------------------------------------
// Derivatives of the discretised maps z = [x; u] -> x_next.

template <class Model, std::size_t kZ>
void ExpectStepJetsMatchCentralDifferences(const Model& m, const std::array<double, kZ>& z,
                                           const std::string& name) {
  constexpr int n = Model::kStateDim;
  static_assert(kZ == n + Model::kInputDim);
  const auto rk4 = [&]<typename T>(const T* in, T* out) { rk4_step(m, in, in + n, 0.1, out); };
  const auto euler = [&]<typename T>(const T* in, T* out) { euler_step(m, in, in + n, 0.1, out); };
  EXPECT_TRUE(JetMatchesCentralDifferences<n>(rk4, z)) << name << " rk4_step";
  EXPECT_TRUE(JetMatchesCentralDifferences<n>(euler, z)) << name << " euler_step";
}

TEST(Integrators, StepJetDerivativesMatchCentralDifferences) {
  ExpectStepJetsMatchCentralDifferences(PointMass{}, std::array{1.0, 2.0, 0.3, 8.0, 0.1, 0.5},
                                        "PointMass");
  ExpectStepJetsMatchCentralDifferences(KinematicBicycle{},
                                        std::array{1.0, 2.0, 0.3, 8.0, 0.1, 0.5}, "Kinematic");
  ExpectStepJetsMatchCentralDifferences(
      DynamicBicycle{}, std::array{1.0, 2.0, 0.3, 8.0, 0.4, -0.2, 0.08, 0.5}, "Dynamic");
  ExpectStepJetsMatchCentralDifferences(Mpcc<KinematicBicycle>{},
                                        std::array{1.0, 2.0, 0.3, 8.0, 42.0, 0.1, 0.5, 7.5},
                                        "Mpcc<KinematicBicycle>");
}

TEST(Integrate, JetDerivativesThroughSubstepsMatchCentralDifferences) {
  const DynamicBicycle m;
  for (Integrator integrator : {Integrator::kRk4, Integrator::kEuler}) {
    const auto f = [&]<typename T>(const T* in, T* out) {
      integrate(m, integrator, 3, in, in + 6, 0.1, out);
    };
    EXPECT_TRUE(
        JetMatchesCentralDifferences<6>(f, std::array{1.0, 2.0, 0.3, 8.0, 0.4, -0.2, 0.08, 0.5}))
        << to_string(integrator);
  }
}

TEST(Rk4, MpccKinematicSecondDerivativesMatchFiniteDifferencesOfJacobian) {
  const Mpcc<KinematicBicycle> m;
  const auto rk4 = [&]<typename T>(const T* in, T* out) { rk4_step(m, in, in + 5, 0.1, out); };
  for (const auto& z : {std::array{1.0, 2.0, 0.3, 8.0, 42.0, 0.1, 0.5, 7.5},
                        std::array{-5.0, 3.0, -2.4, 1.5, 0.0, -0.4, -3.0, 1.0}}) {
    EXPECT_TRUE(NestedJetMatchesFiniteDifferences<5>(rk4, z));
  }
}

}  // namespace
}  // namespace dtmpc
