// Vehicle models of Section V-B (dtmpc/vehicle/models.h): closed-form values,
// Jet derivatives, and the kNonlinear structure claim.

#include "dtmpc/vehicle/models.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>

#include <gtest/gtest.h>

#include "dtmpc/vehicle/integrators.h"

#include "test_util/finite_difference.h"

namespace dtmpc {
namespace {

using test::JetMatchesCentralDifferences;

template <class Model>
constexpr std::size_t kZDim = Model::kStateDim + Model::kInputDim;

template <class Model>
using ZVector = std::array<double, kZDim<Model>>;

// ---------------------------------------------------------------------------
// Closed-form values.

TEST(PointMass, DerivativeMatchesClosedForm) {
  const PointMass m;
  const double x[4] = {1.0, 2.0, 0.3, 8.0}, u[2] = {0.1, 0.5};
  double xdot[4];
  m(x, u, xdot);
  const double L = 2.7;
  EXPECT_DOUBLE_EQ(xdot[0], 8.0 * std::cos(0.3));
  EXPECT_DOUBLE_EQ(xdot[1], 8.0 * std::sin(0.3));
  EXPECT_DOUBLE_EQ(xdot[2], 8.0 * 0.1 / L);
  EXPECT_DOUBLE_EQ(xdot[3], 0.5);
  EXPECT_DOUBLE_EQ(m.lateral_acceleration(x, u), 64.0 * 0.1 / L);
}

TEST(KinematicBicycle, DerivativeMatchesClosedFormWithSlipAngle) {
  const KinematicBicycle m;
  const double x[4] = {1.0, 2.0, 0.3, 8.0}, u[2] = {0.1, 0.5};
  double xdot[4];
  m(x, u, xdot);
  const double beta = std::atan(1.5 / 2.7 * std::tan(0.1));
  EXPECT_DOUBLE_EQ(m.slip_angle(0.1), beta);
  EXPECT_DOUBLE_EQ(xdot[0], 8.0 * std::cos(0.3 + beta));
  EXPECT_DOUBLE_EQ(xdot[1], 8.0 * std::sin(0.3 + beta));
  EXPECT_DOUBLE_EQ(xdot[2], 8.0 * std::sin(beta) / 1.5);
  EXPECT_DOUBLE_EQ(xdot[3], 0.5);
  // a_lat = v psi'.
  EXPECT_NEAR(m.lateral_acceleration(x, u), 8.0 * xdot[2], 1e-14);
}

TEST(KinematicBicycle, EqualsPointMassWhenSteeringStraight) {
  const KinematicBicycle k;
  const PointMass p;
  const double x[4] = {-3.0, 7.0, -1.2, 11.0}, u[2] = {0.0, -2.0};
  double a[4], b[4];
  k(x, u, a);
  p(x, u, b);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(a[i], b[i], 1e-15);
  EXPECT_EQ(k.lateral_acceleration(x, u), 0.0);
}

TEST(DynamicBicycle, StraightDrivingHasNoLateralDynamics) {
  const DynamicBicycle m;
  const double x[6] = {1.0, 2.0, 0.4, 10.0, 0.0, 0.0}, u[2] = {0.0, 1.5};
  double xdot[6];
  m(x, u, xdot);
  EXPECT_DOUBLE_EQ(xdot[0], 10.0 * std::cos(0.4));
  EXPECT_DOUBLE_EQ(xdot[1], 10.0 * std::sin(0.4));
  EXPECT_EQ(xdot[2], 0.0);
  EXPECT_DOUBLE_EQ(xdot[3], 1.5);
  EXPECT_EQ(xdot[4], 0.0);
  EXPECT_EQ(xdot[5], 0.0);
  EXPECT_EQ(m.lateral_acceleration(x, u), 0.0);
}

TEST(DynamicBicycle, SteeringLeftFromStraightGivesLinearTyreForces) {
  const DynamicBicycle m;
  const double delta = 0.05;
  const double x[6] = {0.0, 0.0, 0.0, 10.0, 0.0, 0.0}, u[2] = {delta, 0.0};
  double ff, fr;
  m.tyre_forces(x, u, &ff, &fr);
  EXPECT_DOUBLE_EQ(ff, 8.0e4 * delta);  // alpha_f = delta, alpha_r = 0
  EXPECT_EQ(fr, 0.0);
  double xdot[6];
  m(x, u, xdot);
  EXPECT_NEAR(xdot[3], -ff * std::sin(delta) / 1500.0, 1e-14);
  EXPECT_NEAR(xdot[4], ff * std::cos(delta) / 1500.0, 1e-14);
  EXPECT_NEAR(xdot[5], 1.2 * ff * std::cos(delta) / 2500.0, 1e-14);
  EXPECT_GT(xdot[5], 0.0);  // yaw to the left
  EXPECT_NEAR(m.lateral_acceleration(x, u), ff * std::cos(delta) / 1500.0, 1e-14);
}

TEST(DynamicBicycle, MirroredStateGivesMirroredDerivative) {
  // Reflecting y, psi, v_y, r and delta flips the sign of their derivatives.
  const DynamicBicycle m;
  const double x[6] = {1.0, 2.0, 0.3, 7.0, 0.4, -0.2}, u[2] = {0.08, 0.5};
  const double xm[6] = {1.0, -2.0, -0.3, 7.0, -0.4, 0.2}, um[2] = {-0.08, 0.5};
  double a[6], b[6];
  m(x, u, a);
  m(xm, um, b);
  const double sign[6] = {1.0, -1.0, -1.0, 1.0, -1.0, -1.0};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(b[i], sign[i] * a[i], 1e-12) << i;
  EXPECT_NEAR(m.lateral_acceleration(xm, um), -m.lateral_acceleration(x, u), 1e-12);
}

TEST(Mpcc, AppendsProgressStateDrivenByTheLastInput) {
  const Mpcc<KinematicBicycle> m;
  static_assert(Mpcc<KinematicBicycle>::kStateDim == 5 && Mpcc<KinematicBicycle>::kInputDim == 3);
  static_assert(Mpcc<KinematicBicycle>::kS == 4 && Mpcc<KinematicBicycle>::kSDot == 2);
  const double x[5] = {1.0, 2.0, 0.3, 8.0, 42.0}, u[3] = {0.1, 0.5, 7.5};
  double xdot[5], base[4];
  m(x, u, xdot);
  m.base(x, u, base);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(xdot[i], base[i]);
  EXPECT_EQ(xdot[4], 7.5);
  EXPECT_EQ(m.lateral_acceleration(x, u), m.base.lateral_acceleration(x, u));
}

TEST(Mpcc, ShiftsNonlinearInputIndicesPastTheProgressState) {
  constexpr std::array<int, 4> kKin = {2, 3, 5, 6};
  constexpr std::array<int, 6> kDyn = {2, 3, 4, 5, 7, 8};
  EXPECT_EQ(Mpcc<KinematicBicycle>::kNonlinear, kKin);
  EXPECT_EQ(Mpcc<DynamicBicycle>::kNonlinear, kDyn);
  EXPECT_EQ(Mpcc<PointMass>::kNonlinear, kKin);
}

// ---------------------------------------------------------------------------
// Jet derivatives of every model's operator() and lateral_acceleration().

template <class Model>
void ExpectModelJetsMatchCentralDifferences(const Model& m, const ZVector<Model>& z,
                                            const std::string& name) {
  constexpr int n = Model::kStateDim;
  const auto dynamics = [&]<typename T>(const T* in, T* out) { m(in, in + n, out); };
  const auto lateral = [&]<typename T>(const T* in, T* out) {
    out[0] = m.lateral_acceleration(in, in + n);
  };
  EXPECT_TRUE(JetMatchesCentralDifferences<n>(dynamics, z)) << name << " operator()";
  EXPECT_TRUE(JetMatchesCentralDifferences<1>(lateral, z)) << name << " lateral_acceleration";
}

TEST(VehicleModels, JetDerivativesMatchCentralDifferences) {
  for (const auto& z :
       {std::array{1.0, 2.0, 0.3, 8.0, 0.1, 0.5}, std::array{-5.0, 3.0, -2.4, 1.5, -0.4, -3.0}}) {
    ExpectModelJetsMatchCentralDifferences(PointMass{}, z, "PointMass");
    ExpectModelJetsMatchCentralDifferences(KinematicBicycle{}, z, "KinematicBicycle");
    LinearKinematicBicycle lin;
    const double x_r[4] = {0.5, 1.0, 0.2, 6.0}, u_r[2] = {0.05, 0.2};
    lin.linearize(x_r, u_r);
    ExpectModelJetsMatchCentralDifferences(lin, z, "LinearKinematicBicycle");
  }
  for (const auto& z : {std::array{1.0, 2.0, 0.3, 8.0, 0.4, -0.2, 0.08, 0.5},
                        std::array{0.0, -1.0, 2.0, 0.3, -0.1, 0.5, -0.3, -2.0}}) {
    ExpectModelJetsMatchCentralDifferences(DynamicBicycle{}, z, "DynamicBicycle");
  }
  ExpectModelJetsMatchCentralDifferences(Mpcc<KinematicBicycle>{},
                                         std::array{1.0, 2.0, 0.3, 8.0, 42.0, 0.1, 0.5, 7.5},
                                         "Mpcc<KinematicBicycle>");
  ExpectModelJetsMatchCentralDifferences(
      Mpcc<DynamicBicycle>{}, std::array{1.0, 2.0, 0.3, 8.0, 0.4, -0.2, 42.0, 0.08, 0.5, 7.5},
      "Mpcc<DynamicBicycle>");
}

TEST(VehicleModels, SlipAngleAndTyreForceJetDerivativesMatchCentralDifferences) {
  const KinematicBicycle kin;
  const auto slip = [&]<typename T>(const T* in, T* out) { out[0] = kin.slip_angle(in[0]); };
  for (double delta : {-0.5, 0.0, 0.1, 0.45}) {
    EXPECT_TRUE(JetMatchesCentralDifferences<1>(slip, std::array{delta})) << delta;
  }
  // The lifted Jet path equals direct evaluation to second order.
  const auto slip_direct = [&]<typename T>(const T* in, T* out) {
    out[0] = kin.slip_angle_direct(in[0] * in[1]);
  };
  const auto slip_lifted = [&]<typename T>(const T* in, T* out) {
    out[0] = kin.slip_angle(in[0] * in[1]);
  };
  for (const auto& z : {std::array{0.2, 1.5}, std::array{-0.4, 0.9}}) {
    EXPECT_TRUE(test::NestedJetMatchesFiniteDifferences<1>(slip_lifted, z));
    std::array<test::Matrix<2, 2>, 1> h_lifted{}, h_direct{};
    test::nested_jet_derivatives<1>(slip_lifted, z, nullptr, &h_lifted);
    test::nested_jet_derivatives<1>(slip_direct, z, nullptr, &h_direct);
    for (int j = 0; j < 2; ++j) {
      for (int k = 0; k < 2; ++k) EXPECT_NEAR(h_lifted[0][j][k], h_direct[0][j][k], 1e-13);
    }
  }
  // d beta / d delta at 0 is lr / L.
  EXPECT_NEAR(test::jet_jacobian<1>(slip, std::array{0.0})[0][0], 1.5 / 2.7, 1e-15);
  const DynamicBicycle dyn;
  const auto tyres = [&]<typename T>(const T* in, T* out) {
    dyn.tyre_forces(in, in + 6, &out[0], &out[1]);
  };
  for (const auto& z : {std::array{1.0, 2.0, 0.3, 8.0, 0.4, -0.2, 0.08, 0.5},
                        std::array{0.0, -1.0, 2.0, 0.3, -0.1, 0.5, -0.3, -2.0}}) {
    EXPECT_TRUE(JetMatchesCentralDifferences<2>(tyres, z));
  }
}

// ---------------------------------------------------------------------------
// The kNonlinear claim: every output of the discretised map z = [x; u] ->
// x_next has zero Hessian entries (i, j) unless both i and j are listed.

constexpr double kDt = 0.1;
constexpr double kZeroHessian = 1e-9;

template <std::size_t N>
bool contains(const std::array<int, N>& list, std::size_t i) {
  return std::find(list.begin(), list.end(), static_cast<int>(i)) != list.end();
}

template <class Model>
std::array<test::Matrix<kZDim<Model>, kZDim<Model>>, Model::kStateDim> step_hessians(
    const Model& m, const ZVector<Model>& z, Integrator integrator) {
  constexpr int n = Model::kStateDim;
  const auto step = [&]<typename T>(const T* in, T* out) {
    if (integrator == Integrator::kRk4) {
      rk4_step(m, in, in + n, kDt, out);
    } else {
      euler_step(m, in, in + n, kDt, out);
    }
  };
  std::array<test::Matrix<kZDim<Model>, kZDim<Model>>, n> hess{};
  test::nested_jet_derivatives<n>(step, z, nullptr, &hess);
  return hess;
}

// Asserts the structure at z; returns, per z index in kNonlinear, the largest
// |H| seen in the nonlinear block involving that index.
template <class Model>
std::array<double, kZDim<Model>> ExpectHessianVanishesOutsideNonlinear(const Model& m,
                                                                       const ZVector<Model>& z,
                                                                       Integrator integrator,
                                                                       const std::string& name) {
  constexpr std::size_t nz = kZDim<Model>;
  const auto hess = step_hessians(m, z, integrator);
  std::array<double, nz> largest{};
  for (std::size_t out = 0; out < hess.size(); ++out) {
    for (std::size_t i = 0; i < nz; ++i) {
      for (std::size_t j = 0; j < nz; ++j) {
        const double h = hess[out][i][j];
        if (contains(Model::kNonlinear, i) && contains(Model::kNonlinear, j)) {
          largest[i] = std::max(largest[i], std::abs(h));
        } else {
          EXPECT_LT(std::abs(h), kZeroHessian)
              << name << " (" << to_string(integrator) << "): d^2 x_next[" << out << "] / dz_" << i
              << " dz_" << j << " = " << h;
        }
      }
    }
  }
  return largest;
}

template <class Model>
void ExpectNonlinearClaim(const Model& m, const std::array<ZVector<Model>, 3>& points,
                          const std::string& name) {
  std::array<double, kZDim<Model>> largest{};
  for (const ZVector<Model>& z : points) {
    ExpectHessianVanishesOutsideNonlinear(m, z, Integrator::kEuler, name);
    const auto l = ExpectHessianVanishesOutsideNonlinear(m, z, Integrator::kRk4, name);
    for (std::size_t i = 0; i < l.size(); ++i) largest[i] = std::max(largest[i], l[i]);
  }
  // With RK4 every listed index really enters nonlinearly (the list is tight).
  for (int i : Model::kNonlinear) {
    EXPECT_GT(largest[i], 1e-6) << name << ": z_" << i << " is listed but enters affinely";
  }
}

TEST(VehicleModels, DiscretisedMapIsAffineOutsideTheNonlinearIndices) {
  ExpectNonlinearClaim(
      PointMass{},
      {std::array{1.0, 2.0, 0.3, 8.0, 0.1, 0.5}, std::array{-5.0, 3.0, -2.4, 1.5, -0.4, -3.0},
       std::array{0.0, 0.0, 1.0, 14.0, 0.02, 1.0}},
      "PointMass");
  ExpectNonlinearClaim(
      KinematicBicycle{},
      {std::array{1.0, 2.0, 0.3, 8.0, 0.1, 0.5}, std::array{-5.0, 3.0, -2.4, 1.5, -0.4, -3.0},
       std::array{0.0, 0.0, 1.0, 14.0, 0.02, 1.0}},
      "KinematicBicycle");
  ExpectNonlinearClaim(DynamicBicycle{},
                       {std::array{1.0, 2.0, 0.3, 8.0, 0.4, -0.2, 0.08, 0.5},
                        std::array{0.0, -1.0, 2.0, 3.0, -0.1, 0.5, -0.3, -2.0},
                        std::array{4.0, 4.0, -0.7, 15.0, 0.05, 0.1, 0.02, 1.0}},
                       "DynamicBicycle");
  ExpectNonlinearClaim(Mpcc<KinematicBicycle>{},
                       {std::array{1.0, 2.0, 0.3, 8.0, 42.0, 0.1, 0.5, 7.5},
                        std::array{-5.0, 3.0, -2.4, 1.5, 0.0, -0.4, -3.0, 1.0},
                        std::array{0.0, 0.0, 1.0, 14.0, 100.0, 0.02, 1.0, 14.0}},
                       "Mpcc<KinematicBicycle>");
  ExpectNonlinearClaim(Mpcc<DynamicBicycle>{},
                       {std::array{1.0, 2.0, 0.3, 8.0, 0.4, -0.2, 42.0, 0.08, 0.5, 7.5},
                        std::array{0.0, -1.0, 2.0, 3.0, -0.1, 0.5, 0.0, -0.3, -2.0, 3.0},
                        std::array{4.0, 4.0, -0.7, 15.0, 0.05, 0.1, 9.0, 0.02, 1.0, 15.0}},
                       "Mpcc<DynamicBicycle>");
}

// kLateralNonlinear: lateral_acceleration() is affine in every other entry of z.
template <class Model>
void ExpectLateralClaim(const Model& m, const std::array<ZVector<Model>, 2>& points,
                        const std::string& name) {
  constexpr int n = Model::kStateDim;
  constexpr std::size_t nz = kZDim<Model>;
  const auto lateral = [&]<typename T>(const T* in, T* out) {
    out[0] = m.lateral_acceleration(in, in + n);
  };
  std::array<double, nz> largest{};
  for (const ZVector<Model>& z : points) {
    std::array<test::Matrix<nz, nz>, 1> hess{};
    test::nested_jet_derivatives<1>(lateral, z, nullptr, &hess);
    for (std::size_t i = 0; i < nz; ++i) {
      for (std::size_t j = 0; j < nz; ++j) {
        if (contains(Model::kLateralNonlinear, i) && contains(Model::kLateralNonlinear, j)) {
          largest[i] = std::max(largest[i], std::abs(hess[0][i][j]));
        } else {
          EXPECT_LT(std::abs(hess[0][i][j]), kZeroHessian)
              << name << ": d^2 a_lat / dz_" << i << " dz_" << j;
        }
      }
    }
  }
  for (int i : Model::kLateralNonlinear) {
    EXPECT_GT(largest[i], 1e-6) << name << ": z_" << i << " is listed but enters affinely";
  }
  // kLateralSupport: a_lat is constant in every other entry, and the
  // nonlinear entries are part of the support.
  for (int i : Model::kLateralNonlinear) EXPECT_TRUE(contains(Model::kLateralSupport, i)) << i;
  for (const ZVector<Model>& z : points) {
    const auto jac = test::jet_jacobian<1>(lateral, z);
    for (std::size_t i = 0; i < nz; ++i) {
      if (contains(Model::kLateralSupport, i)) continue;
      EXPECT_EQ(jac[0][i], 0.0) << name << ": d a_lat / dz_" << i << " outside kLateralSupport";
    }
  }
}

TEST(VehicleModels, LateralAccelerationIsAffineOutsideTheLateralNonlinearIndices) {
  const std::array<std::array<double, 6>, 2> z4 = {std::array{1.0, 2.0, 0.3, 8.0, 0.1, 0.5},
                                                   std::array{-5.0, 3.0, -2.4, 1.5, -0.4, -3.0}};
  ExpectLateralClaim(PointMass{}, z4, "PointMass");
  ExpectLateralClaim(KinematicBicycle{}, z4, "KinematicBicycle");
  LinearKinematicBicycle lin;
  const double x_r[4] = {0.5, 1.0, 0.2, 6.0}, u_r[2] = {0.05, 0.2};
  lin.linearize(x_r, u_r);
  ExpectLateralClaim(lin, z4, "LinearKinematicBicycle");
  ExpectLateralClaim(DynamicBicycle{},
                     {std::array{1.0, 2.0, 0.3, 8.0, 0.4, -0.2, 0.08, 0.5},
                      std::array{0.0, -1.0, 2.0, 3.0, -0.1, 0.5, -0.3, -2.0}},
                     "DynamicBicycle");
  ExpectLateralClaim(Mpcc<KinematicBicycle>{},
                     {std::array{1.0, 2.0, 0.3, 8.0, 42.0, 0.1, 0.5, 7.5},
                      std::array{-5.0, 3.0, -2.4, 1.5, 0.0, -0.4, -3.0, 1.0}},
                     "Mpcc<KinematicBicycle>");
  ExpectLateralClaim(Mpcc<DynamicBicycle>{},
                     {std::array{1.0, 2.0, 0.3, 8.0, 0.4, -0.2, 42.0, 0.08, 0.5, 7.5},
                      std::array{0.0, -1.0, 2.0, 3.0, -0.1, 0.5, 0.0, -0.3, -2.0, 3.0}},
                     "Mpcc<DynamicBicycle>");
}

TEST(LinearKinematicBicycle, DiscretisedMapHasZeroHessian) {
  LinearKinematicBicycle m;
  const double x_r[4] = {0.5, 1.0, 0.2, 6.0}, u_r[2] = {0.05, 0.2};
  m.linearize(x_r, u_r);
  for (const auto& z :
       {std::array{1.0, 2.0, 0.3, 8.0, 0.1, 0.5}, std::array{-5.0, 3.0, -2.4, 1.5, -0.4, -3.0}}) {
    for (Integrator integrator : {Integrator::kRk4, Integrator::kEuler}) {
      const auto hess = step_hessians(m, z, integrator);
      for (const auto& h_out : hess) {
        for (const auto& row : h_out) {
          for (double h : row) EXPECT_LT(std::abs(h), kZeroHessian);
        }
      }
    }
  }
}

TEST(LinearKinematicBicycle, LinearizeReproducesKinematicValueAndJacobianAtTheReference) {
  KinematicBicycle kin;
  kin.params.lf_m = 1.1;  // non-default parameters must be used
  kin.params.lr_m = 1.7;
  LinearKinematicBicycle lin;
  lin.params = kin.params;
  const std::array z_r = {3.0, -1.0, 0.7, 9.0, 0.12, -0.8};
  lin.linearize(z_r.data(), z_r.data() + 4);
  const auto kin_f = [&]<typename T>(const T* in, T* out) {
    kin(in, in + 4, out);
    out[4] = kin.lateral_acceleration(in, in + 4);
  };
  const auto lin_f = [&]<typename T>(const T* in, T* out) {
    lin(in, in + 4, out);
    out[4] = lin.lateral_acceleration(in, in + 4);
  };
  std::array<double, 5> kin_value{}, lin_value{};
  const auto kin_jac = test::jet_jacobian<5>(kin_f, z_r, &kin_value);
  const auto lin_jac = test::jet_jacobian<5>(lin_f, z_r, &lin_value);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(lin_value[i], kin_value[i], 1e-14) << "output " << i;
    for (int j = 0; j < 6; ++j) {
      EXPECT_NEAR(lin_jac[i][j], kin_jac[i][j], 1e-14) << "d out_" << i << " / dz_" << j;
    }
  }
  // Away from the reference the error is second order: it drops 4x per halving.
  double previous = 0.0;
  for (double eps : {0.02, 0.01, 0.005}) {
    std::array<double, 6> z = z_r;
    const double dz[6] = {1.0, -2.0, 0.5, 1.5, 0.2, 1.0};
    for (int j = 0; j < 6; ++j) z[j] += eps * dz[j];
    const auto a = test::evaluate<5>(kin_f, z);
    const auto b = test::evaluate<5>(lin_f, z);
    double err = 0.0;
    for (int i = 0; i < 5; ++i) err = std::max(err, std::abs(a[i] - b[i]));
    if (previous > 0.0) {
      EXPECT_NEAR(previous / err, 4.0, 0.2) << "eps " << eps;
    }
    previous = err;
  }
}

}  // namespace
}  // namespace dtmpc
