// Every functor of dtmpc/ocp/terms.h evaluated through FunctorBlock
// (dtmpc/ocp/block.h) at random but physical points near a curved route:
//   value     equals the double functor,
//   jacobian  equals central differences of the double functor,
//   hessian   (weighted by random w over the outputs) equals central
//             differences of the block's own Jacobian on the kNonlinear
//             block, and equals the nested-Jet Hessian over all locals,
// and the functor's kNonlinear claim holds: the full Hessian of every output,
// by nested Jets over all locals and by central differences of the full
// Jacobian, vanishes in every row and column not listed in kNonlinear.
//
// Route::reference_point() (and KinematicBicycle::slip_angle()) lift second
// derivatives by lift_second_order(); the finite differences of the
// Jacobian check those lifted derivatives against the double evaluation.
//
// Tolerances. Steps are the helper's h_j = cbrt(eps) max(|z_j|, 1)
// (tests/test_util/finite_difference.h). An entry passes when
//   |D_block - D_fd| <= 1e-6 |D_fd| + 1e-8 (1 + S),
// S = max(|f_r|, |z|_inf) for first derivatives (max(|J_r|, |z|_inf) for
// second). The floor covers round-off: the double evaluation works with
// positions and arc lengths of up to |z|_inf ~ 100 m, so it carries an
// absolute error of a few eps S; divided by the step width 2h >= 1.2e-5 that
// is <~ 1e-10 S, which the floor exceeds by ~100x. Truncation errors
// (h^2 |f'''| / 6 <~ 1e-7 |f'| here) are covered by the relative part. The
// route spline is only C^2 (its third derivative jumps at the knots), so
// points keep 2 cm from every knot (testing::away_from_knots) where a central
// difference of a second derivative would otherwise straddle a jump.

#include "dtmpc/ocp/block.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/ocp/term_blocks.h"
#include "dtmpc/ocp/terms.h"
#include "dtmpc/safety/collision_ellipse.h"
#include "dtmpc/vehicle/models.h"

#include "ocp/ocp_test_util.h"
#include "test_util/finite_difference.h"

namespace dtmpc {
namespace {

constexpr double kRelTol = 1e-6;
constexpr double kAbsFloor = 1e-8;
/// Nested-Jet Hessian entries outside kNonlinear: zero up to rounding of the
/// largest entry of the same output.
constexpr double kStructuralZero = 1e-12;
constexpr int kPointsPerCase = 6;

template <std::size_t N>
std::string format_point(const std::array<double, N>& z) {
  std::ostringstream os;
  os.precision(17);
  os << "(";
  for (std::size_t j = 0; j < N; ++j) os << (j ? ", " : "") << z[j];
  os << ")";
  return os.str();
}

template <std::size_t N>
double max_abs(const std::array<double, N>& z) {
  double m = 0.0;
  for (double v : z) m = std::max(m, std::abs(v));
  return m;
}

template <class F>
bool is_nonlinear(int i) {
  return std::find(F::kNonlinear.begin(), F::kNonlinear.end(), i) != F::kNonlinear.end();
}

bool within(double actual, double expected, double scale) {
  return std::isfinite(actual) &&
         std::abs(actual - expected) <= kRelTol * std::abs(expected) + kAbsFloor * (1.0 + scale);
}

/// All checks of the file header for one functor at one point z; w random.
template <class F>
void ExpectBlockMatchesFunctor(const F& f, const std::array<double, F::kNumVars>& z,
                               std::mt19937& rng) {
  constexpr int K = F::kNumVars;
  constexpr int R = F::kNumOutputs;
  constexpr int KNL = static_cast<int>(F::kNonlinear.size());
  SCOPED_TRACE("z = " + format_point(z));
  // The contract of block.h: ascending, distinct, in-range local indices.
  for (int a = 0; a < KNL; ++a) {
    ASSERT_GE(F::kNonlinear[a], 0);
    ASSERT_LT(F::kNonlinear[a], K);
    if (a > 0) {
      ASSERT_LT(F::kNonlinear[a - 1], F::kNonlinear[a]);
    }
  }
  const FunctorBlock<F> block(f);
  ASSERT_EQ(block.num_vars(), K);
  ASSERT_EQ(block.num_outputs(), R);
  ASSERT_EQ(block.num_nonlinear(), KNL);
  const double zmax = max_abs(z);

  // Value.
  std::array<double, R> expected{};
  f(z.data(), expected.data());
  std::array<double, R> value{};
  block.value(z.data(), value.data());
  for (int r = 0; r < R; ++r) {
    ASSERT_TRUE(std::isfinite(expected[r])) << "output " << r;
    EXPECT_EQ(value[r], expected[r]) << "output " << r;
  }

  // Jacobian against central differences of the double functor.
  std::array<double, R> jet_value{};
  std::array<double, R * K> jac{};
  block.jacobian(z.data(), jet_value.data(), jac.data());
  const test::Matrix<R, K> fd = test::central_difference_jacobian<R>(f, z);
  for (int r = 0; r < R; ++r) {
    EXPECT_NEAR(jet_value[r], expected[r], 1e-12 * (1.0 + std::abs(expected[r])))
        << "Jet value of output " << r;
    const double scale = std::max(std::abs(expected[r]), zmax);
    for (int c = 0; c < K; ++c) {
      EXPECT_PRED3(within, jac[r * K + c], fd[r][c], scale) << "d out_" << r << " / d z_" << c;
    }
  }
  // Later calls differentiate only kNonlinear and take the other columns from
  // the first call: they must give the same Jacobian.
  {
    std::array<double, R> again_value{};
    std::array<double, R * K> again{};
    block.jacobian(z.data(), again_value.data(), again.data());
    for (int r = 0; r < R; ++r) {
      EXPECT_EQ(again_value[r], jet_value[r]) << "output " << r;
      const double scale = std::max(std::abs(expected[r]), zmax);
      for (int c = 0; c < K; ++c) {
        EXPECT_NEAR(again[r * K + c], jac[r * K + c], 1e-14 * (1.0 + scale))
            << "cached d out_" << r << " / d z_" << c;
      }
    }
  }

  // Central differences of the block Jacobian along every local:
  // d2[r][i][c] = d^2 out_r / dz_i dz_c.
  std::array<test::Matrix<K, K>, R> d2{};
  for (int c = 0; c < K; ++c) {
    const double h = test::fd_step(z[c], test::FdOptions{});
    std::array<double, K> zp = z, zm = z;
    zp[c] += h;
    zm[c] -= h;
    std::array<double, R> op{}, om{};
    std::array<double, R * K> jp{}, jm{};
    block.jacobian(zp.data(), op.data(), jp.data());
    block.jacobian(zm.data(), om.data(), jm.data());
    for (int r = 0; r < R; ++r) {
      for (int i = 0; i < K; ++i) d2[r][i][c] = (jp[r * K + i] - jm[r * K + i]) / (zp[c] - zm[c]);
    }
  }
  // Nested Jets over all K locals.
  std::array<test::Matrix<K, K>, R> nested{};
  test::nested_jet_derivatives<R>(f, z, nullptr, &nested);

  // kNonlinear claim: outside the listed rows and columns both vanish.
  for (int r = 0; r < R; ++r) {
    double largest = 0.0;
    double jmax = 0.0;
    for (int i = 0; i < K; ++i) {
      jmax = std::max(jmax, std::abs(jac[r * K + i]));
      for (int c = 0; c < K; ++c) largest = std::max(largest, std::abs(nested[r][i][c]));
    }
    const double scale = std::max(jmax, zmax);
    for (int i = 0; i < K; ++i) {
      for (int c = 0; c < K; ++c) {
        if (is_nonlinear<F>(i) && is_nonlinear<F>(c)) continue;
        EXPECT_LE(std::abs(nested[r][i][c]), kStructuralZero * (1.0 + largest))
            << "kNonlinear claim (nested Jets): d^2 out_" << r << " / dz_" << i << " dz_" << c;
        EXPECT_PRED3(within, d2[r][i][c], 0.0, scale)
            << "kNonlinear claim (finite differences): d^2 out_" << r << " / dz_" << i << " dz_"
            << c;
      }
    }
  }

  // Weighted Hessian on the kNonlinear block.
  if constexpr (KNL > 0) {
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::array<double, R> w{};
    for (double& wr : w) wr = unit(rng);
    std::array<double, KNL * KNL> hess{};
    block.hessian(z.data(), w.data(), hess.data());
    double wjmax = 0.0;
    for (int i = 0; i < K; ++i) {
      double wj = 0.0;
      for (int r = 0; r < R; ++r) wj += w[r] * jac[r * K + i];
      wjmax = std::max(wjmax, std::abs(wj));
    }
    const double scale = std::max(wjmax, zmax);
    for (int a = 0; a < KNL; ++a) {
      for (int b = 0; b < KNL; ++b) {
        const int ia = F::kNonlinear[a];
        const int ib = F::kNonlinear[b];
        const double h = hess[a * KNL + b];
        EXPECT_NEAR(h, hess[b * KNL + a], 1e-12 * (1.0 + std::abs(h))) << "symmetry " << a << b;
        double fd_h = 0.0, nested_h = 0.0;
        for (int r = 0; r < R; ++r) {
          fd_h += w[r] * d2[r][ia][ib];
          nested_h += w[r] * nested[r][ia][ib];
        }
        EXPECT_PRED3(within, h, fd_h, scale)
            << "sum_r w_r d^2 out_r / dz_" << ia << " dz_" << ib << " vs finite differences";
        EXPECT_NEAR(h, nested_h, 1e-10 * (1.0 + std::abs(nested_h)))
            << "sum_r w_r d^2 out_r / dz_" << ia << " dz_" << ib << " vs nested Jets";
      }
    }
    // evaluate(): value, Jacobian and Hessian of one pass equal the three calls.
    std::array<double, R> all_value{};
    std::array<double, R * K> all_jac{};
    std::array<double, KNL * KNL> all_hess{};
    block.evaluate(z.data(), w.data(), all_value.data(), all_jac.data(), all_hess.data());
    for (int r = 0; r < R; ++r) {
      EXPECT_NEAR(all_value[r], expected[r], 1e-12 * (1.0 + std::abs(expected[r]))) << r;
      for (int c = 0; c < K; ++c) {
        EXPECT_NEAR(all_jac[r * K + c], jac[r * K + c], 1e-12 * (1.0 + std::abs(jac[r * K + c])))
            << "evaluate: d out_" << r << " / d z_" << c;
      }
    }
    for (int e = 0; e < KNL * KNL; ++e) {
      EXPECT_NEAR(all_hess[e], hess[e], 1e-12 * (1.0 + std::abs(hess[e]))) << "evaluate: " << e;
    }
  } else {
    std::array<double, R> all_value{};
    std::array<double, R * K> all_jac{};
    block.evaluate(z.data(), nullptr, all_value.data(), all_jac.data(), nullptr);
    for (int e = 0; e < R * K; ++e) EXPECT_EQ(all_jac[e], jac[e]) << "evaluate: " << e;
  }
}

// ---------------------------------------------------------------------------
// Random physical points near a curved route.

class PhysicalPoints {
 public:
  explicit PhysicalPoints(unsigned seed) : rng_(seed), route_(testing::curved_route()) {}

  std::mt19937& rng() { return rng_; }
  const Route& route() const { return *route_; }
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  /// An arc length on the route, away from its knots.
  double arc_length() { return testing::away_from_knots(*route_, uniform(8.0, 90.0)); }

  /// MPCC state [x, y, psi, v, (v_y, r,) s] near the route: lateral offset
  /// |d| <= 1.5 m, heading within 0.15 rad of the route's, speed 1..15 m/s,
  /// s within 0.8 m of the projection.
  template <int nx>
  std::array<double, nx> state() {
    const double s0 = uniform(8.0, 90.0);
    const Eigen::Vector2d p = route_->frenet_to_cartesian(s0, uniform(-1.5, 1.5));
    std::array<double, nx> x{};
    x[StateIndex::kX] = p.x();
    x[StateIndex::kY] = p.y();
    x[StateIndex::kPsi] = route_->heading(s0) + uniform(-0.15, 0.15);
    x[StateIndex::kV] = uniform(1.0, 15.0);
    if constexpr (nx == 7) {
      x[4] = uniform(-0.4, 0.4);  // v_y
      x[5] = uniform(-0.3, 0.3);  // r
    }
    x[StateIndex::s(nx)] = testing::away_from_knots(*route_, s0 + uniform(-0.8, 0.8));
    return x;
  }
  /// MPCC input [delta, a, s_dot] for speed v: small steering, comfortable
  /// accelerations, progress near the speed.
  std::array<double, 3> input(double v) {
    return {uniform(-0.15, 0.15), uniform(-3.0, 2.0), std::max(0.0, v + uniform(-1.0, 1.0))};
  }
  /// [x, y, s] (or [x, y, s, v] when with_speed) near the route.
  template <int n>
  std::array<double, n> position() {
    const std::array<double, 5> x = state<5>();
    std::array<double, n> z{};
    z[0] = x[StateIndex::kX];
    z[1] = x[StateIndex::kY];
    z[2] = x[4];
    if constexpr (n == 4) z[3] = x[StateIndex::kV];
    return z;
  }

 private:
  std::mt19937 rng_;
  std::shared_ptr<const Route> route_;
};

template <class Model>
std::array<double, Model::kStateDim + Model::kInputDim> state_input(PhysicalPoints& pts) {
  constexpr int nx = Model::kStateDim;
  constexpr int nu = Model::kInputDim;
  const std::array<double, nx> x = pts.state<nx>();
  const std::array<double, nu> u = pts.input(x[StateIndex::kV]);
  std::array<double, nx + nu> z{};
  std::copy(x.begin(), x.end(), z.begin());
  std::copy(u.begin(), u.end(), z.begin() + nx);
  return z;
}

/// The model a support point uses: the linear kinematic bicycle is
/// linearised about a reference near z (as the builder linearises about the
/// initial guess); other models are used as they are.
template <class Model>
Model model_near(PhysicalPoints& pts, const double* z) {
  Model m;
  if constexpr (std::is_same_v<Model, Mpcc<LinearKinematicBicycle>>) {
    double x_r[4], u_r[2];
    for (int c = 0; c < 4; ++c) x_r[c] = z[c] + pts.uniform(-0.1, 0.1);
    for (int c = 0; c < 2; ++c) u_r[c] = z[5 + c] + pts.uniform(-0.02, 0.02);
    m.base.linearize(x_r, u_r);
  }
  return m;
}

template <class Model>
void CheckDynamics(Integrator integrator, int substeps, unsigned seed) {
  constexpr int nx = Model::kStateDim;
  constexpr int nu = Model::kInputDim;
  PhysicalPoints pts(seed);
  for (int p = 0; p < kPointsPerCase; ++p) {
    const auto xu = state_input<Model>(pts);
    terms::Dynamics<Model> f{model_near<Model>(pts, xu.data()), integrator, substeps, 0.1};
    std::array<double, 2 * nx + nu> z{};
    std::copy(xu.begin(), xu.end(), z.begin());
    // x_{i+1}: the integrated state with a small defect.
    integrate(f.model, integrator, substeps, xu.data(), xu.data() + nx, f.dt, z.data() + nx + nu);
    for (int c = 0; c < nx; ++c) z[nx + nu + c] += pts.uniform(-0.05, 0.05);
    ExpectBlockMatchesFunctor(f, z, pts.rng());
  }
}

TEST(BlockTest, DynamicsPointMass) {
  CheckDynamics<Mpcc<PointMass>>(Integrator::kRk4, 1, 1);
  CheckDynamics<Mpcc<PointMass>>(Integrator::kEuler, 1, 2);
}

TEST(BlockTest, DynamicsKinematicBicycle) {
  CheckDynamics<Mpcc<KinematicBicycle>>(Integrator::kRk4, 1, 3);
  CheckDynamics<Mpcc<KinematicBicycle>>(Integrator::kEuler, 1, 4);
}

TEST(BlockTest, DynamicsLinearKinematicBicycle) {
  CheckDynamics<Mpcc<LinearKinematicBicycle>>(Integrator::kRk4, 1, 5);
  CheckDynamics<Mpcc<LinearKinematicBicycle>>(Integrator::kEuler, 1, 6);
}

TEST(BlockTest, DynamicsDynamicBicycle) {
  for (int substeps : {1, 4}) {
    SCOPED_TRACE("substeps " + std::to_string(substeps));
    CheckDynamics<Mpcc<DynamicBicycle>>(Integrator::kRk4, substeps, 7 + substeps);
    CheckDynamics<Mpcc<DynamicBicycle>>(Integrator::kEuler, substeps, 17 + substeps);
  }
}

TEST(BlockTest, Drive) {
  PhysicalPoints pts(30);
  const DriveCost cost{13.89, 0.9, 1.0};
  // Both branches of the asymmetric term: below and above v_des = 12.5 m/s.
  for (double v : {1.0, 4.0, 9.5, 12.0, 13.2, 15.0}) {
    ExpectBlockMatchesFunctor(terms::Drive{cost}, std::array{v + pts.uniform(-0.2, 0.2)},
                              pts.rng());
  }
}

TEST(BlockTest, DriveDeclaresItsCauchyBranchAndNoOtherCostDoes) {
  const DriveCost cost{13.89, 0.9, 1.5};
  const std::unique_ptr<Block> drive = make_block(terms::Drive{cost});
  ASSERT_TRUE(drive->cauchy_branch().has_value());
  const LocalCauchyBranch& b = *drive->cauchy_branch();
  EXPECT_EQ(b.local, 0);
  EXPECT_DOUBLE_EQ(b.branch.split, cost.desired_speed_mps());
  // The declaration is the block's value below the split (what a
  // least-squares transcription relies on), and not above it.
  for (double v : {0.5, 6.0, 12.0}) {
    double J = 0.0;
    drive->value(&v, &J);
    const double r = v - b.branch.split;
    EXPECT_NEAR(0.5 * b.branch.loss_scale * std::log1p(r * r), J, 1e-12) << v;
  }
  EXPECT_FALSE(make_block(terms::SteeringRate{})->cauchy_branch().has_value());
  EXPECT_FALSE(make_block(terms::Mpcc{})->cauchy_branch().has_value());
}

template <class Model>
void CheckComfort(unsigned seed) {
  constexpr int nx = Model::kStateDim;
  constexpr int nu = Model::kInputDim;
  PhysicalPoints pts(seed);
  for (int p = 0; p < kPointsPerCase; ++p) {
    const auto xu = state_input<Model>(pts);
    terms::Comfort<Model> f{model_near<Model>(pts, xu.data()), ComfortCost{}, 0.1};
    std::array<double, nx + nu + 1> z{};
    std::copy(xu.begin(), xu.end(), z.begin());
    z[nx + nu] = pts.uniform(-3.0, 2.0);  // a_{i-1}
    ExpectBlockMatchesFunctor(f, z, pts.rng());
  }
}

TEST(BlockTest, Comfort) {
  CheckComfort<Mpcc<PointMass>>(31);
  CheckComfort<Mpcc<KinematicBicycle>>(32);
  CheckComfort<Mpcc<LinearKinematicBicycle>>(33);
  CheckComfort<Mpcc<DynamicBicycle>>(34);
}

template <class Model>
void CheckLateralAcceleration(unsigned seed) {
  PhysicalPoints pts(seed);
  for (int p = 0; p < kPointsPerCase; ++p) {
    const auto z = state_input<Model>(pts);
    ExpectBlockMatchesFunctor(terms::LateralAcceleration<Model>{model_near<Model>(pts, z.data())},
                              z, pts.rng());
  }
}

TEST(BlockTest, LateralAcceleration) {
  CheckLateralAcceleration<Mpcc<PointMass>>(41);
  CheckLateralAcceleration<Mpcc<KinematicBicycle>>(42);
  CheckLateralAcceleration<Mpcc<LinearKinematicBicycle>>(43);
  CheckLateralAcceleration<Mpcc<DynamicBicycle>>(44);
}

TEST(BlockTest, SteeringRate) {
  PhysicalPoints pts(50);
  for (int p = 0; p < kPointsPerCase; ++p) {
    ExpectBlockMatchesFunctor(terms::SteeringRate{1.0, 0.1},
                              std::array{pts.uniform(-0.15, 0.15), pts.uniform(-0.15, 0.15)},
                              pts.rng());
  }
}

TEST(BlockTest, MpccOnCurvedRoute) {
  PhysicalPoints pts(60);
  for (int p = 0; p < kPointsPerCase; ++p) {
    const std::array<double, 4> xysv = pts.position<4>();
    const std::array<double, 4> z = {xysv[0], xysv[1], xysv[2], pts.uniform(0.0, 15.0)};
    ExpectBlockMatchesFunctor(terms::Mpcc{&pts.route(), MpccCost{}}, z, pts.rng());
  }
}

TEST(BlockTest, CollisionCostWithSeveralObjects) {
  PhysicalPoints pts(70);
  for (int p = 0; p < kPointsPerCase; ++p) {
    const std::array<double, 3> z = pts.position<3>();
    terms::CollisionCost f{&pts.route(), {}, 50.0};
    // Three objects around the ego (so that every overlap factor has slope),
    // spreads as the builder makes them (object sigma 0.3 m, floor 0.5 m).
    for (int o = 0; o < 3; ++o) {
      const double var = 0.3 * 0.3 + 0.5 * 0.5 + pts.uniform(0.0, 0.5);
      f.objects.push_back({z[2] + pts.uniform(-6.0, 6.0), pts.uniform(-2.5, 2.5), var,
                           var + pts.uniform(0.0, 0.2), 4.5, 1.8});
    }
    // The first one followed in the ego lane (one-sided longitudinal factor).
    f.objects[0].followed = true;
    f.objects[0].s_m = z[2] + pts.uniform(4.0, 10.0);
    ExpectBlockMatchesFunctor(f, z, pts.rng());
  }
}

TEST(BlockTest, ContouringOnCurvedRoute) {
  PhysicalPoints pts(80);
  for (int p = 0; p < kPointsPerCase; ++p) {
    ExpectBlockMatchesFunctor(terms::Contouring{&pts.route()}, pts.position<3>(), pts.rng());
  }
}

TEST(BlockTest, CircleEllipse) {
  PhysicalPoints pts(90);
  for (int p = 0; p < kPointsPerCase; ++p) {
    const std::array<double, 5> x = pts.state<5>();
    const double bearing = pts.uniform(-std::numbers::pi, std::numbers::pi);
    const double dist = pts.uniform(2.0, 8.0);
    EllipseObstacle e;
    e.x_m = x[0] + dist * std::cos(bearing);
    e.y_m = x[1] + dist * std::sin(bearing);
    e.heading_rad = pts.uniform(-std::numbers::pi, std::numbers::pi);
    e.semi_major_m = pts.uniform(3.2, 4.0);
    e.semi_minor_m = pts.uniform(1.3, 2.0);
    const terms::CircleEllipse f{EgoCircles::covering(4.5, 1.8), e, 0.2};
    ExpectBlockMatchesFunctor(f, std::array{x[0], x[1], x[2]}, pts.rng());
  }
}

TEST(BlockTest, ChanceConstraintAllKinds) {
  using Kind = terms::ChanceConstraint::Kind;
  PhysicalPoints pts(100);
  for (Kind kind : {Kind::kFollow, Kind::kVisibility, Kind::kYield}) {
    SCOPED_TRACE("kind " + std::to_string(static_cast<int>(kind)));
    for (int p = 0; p < kPointsPerCase; ++p) {
      const std::array<double, 4> z = pts.position<4>();
      terms::ChanceConstraint f;
      f.kind = kind;
      f.route = &pts.route();
      f.quantile = 1.645;
      f.threshold_s_m = z[2] + pts.uniform(5.0, 40.0);
      if (kind == Kind::kFollow) {
        f.lead_speed_mps = pts.uniform(0.0, 15.0);
        f.lead.sigma_s_m = pts.uniform(0.3, 1.0);
      }
      ExpectBlockMatchesFunctor(f, z, pts.rng());
    }
  }
}

}  // namespace
}  // namespace dtmpc

namespace dtmpc {
namespace {

// core/scalar.h's sin_cos (the models' trigonometry) is sin and cos, for a
// double, a Jet and a nested Jet: the same value and derivatives.
TEST(BlockTest, SinCosEqualsSinAndCos) {
  using J1 = ceres::Jet<double, 2>;
  using J2 = ceres::Jet<J1, 2>;
  for (double x0 : {-2.7, -0.3, 0.0, 0.9, 3.1}) {
    double s = 0.0, c = 0.0;
    sin_cos(x0, &s, &c);
    EXPECT_EQ(s, std::sin(x0));
    EXPECT_EQ(c, std::cos(x0));
    // x = x0 + 0.7 e0 - 1.3 e1 in both directions of both levels.
    J2 x(J1(x0, 0));
    x.a.v[1] = -1.3;
    x.v[0] = J1(0.7);
    x.v[1] = J1(-1.3);
    x.v[1].v[0] = 0.2;
    J2 sj, cj;
    sin_cos(x, &sj, &cj);
    const J2 se = sin(x), ce = cos(x);
    EXPECT_NEAR(sj.a.a, se.a.a, 1e-15);
    EXPECT_NEAR(cj.a.a, ce.a.a, 1e-15);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(sj.a.v[i], se.a.v[i], 1e-15);
      EXPECT_NEAR(cj.a.v[i], ce.a.v[i], 1e-15);
      EXPECT_NEAR(sj.v[i].a, se.v[i].a, 1e-15);
      EXPECT_NEAR(cj.v[i].a, ce.v[i].a, 1e-15);
      for (int j = 0; j < 2; ++j) {
        EXPECT_NEAR(sj.v[i].v[j], se.v[i].v[j], 1e-15) << i << j;
        EXPECT_NEAR(cj.v[i].v[j], ce.v[i].v[j], 1e-15) << i << j;
      }
    }
  }
}

}  // namespace
}  // namespace dtmpc
