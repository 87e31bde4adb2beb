#pragma once
// Test helper (header-only): checks the derivatives that ceres::Jet propagates
// through a templated functor against central finite differences of the same
// functor evaluated with double.
//
// A functor under test is anything callable as f(const T* in, T* out) for
// T = double, ceres::Jet<double, N> and ceres::Jet<ceres::Jet<double, N>, N>,
// most simply a C++20 template lambda:
//
//   const auto f = []<typename T>(const T* in, T* out) {
//     out[0] = dtmpc::braking_distance(in[0], in[1]);
//   };
//   EXPECT_TRUE(JetMatchesCentralDifferences<1>(f, std::array{10.0, 8.0}));
//
// Tolerances. The central difference (f(x + h e_j) - f(x - h e_j)) / 2h with
// h_j = cbrt(eps) max(|x_j|, min_scale) ~ 6e-6 max(|x_j|, min_scale) has a
// truncation error h^2 |f'''| / 6 (~6e-12 |f'''| for unit scale) and a
// round-off error ~ eps |f| / h (~4e-11 |f| for unit scale). An entry passes
// when
//   |J_jet - J_fd| <= rel_tol |J_fd| + abs_floor (1 + |f_i(x)|),
// with rel_tol = 1e-6 and abs_floor = 1e-8: the floor is ~250x the round-off
// bound, so derivatives that are exactly zero (where a relative test is
// meaningless) pass, while a wrong derivative of order 1e-6 |f| or larger
// fails. Callers that need a smaller step (an input close to the end of its
// domain, e.g. a probability near 0 or 1) set min_scale or absolute_step and
// widen the floor by the same factor, since the round-off grows as 1 / h.
//
// Second derivatives are checked the same way with the Jet Jacobian as the
// functor (its central differences against the nested-Jet Hessian), with the
// floor scaled by 1 + |J_ij|.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <string>
#include <type_traits>

#include <ceres/jet.h>
#include <gtest/gtest.h>

namespace dtmpc::test {

/// cbrt(DBL_EPSILON): the central-difference step that balances truncation
/// and round-off for functions of unit scale.
inline constexpr double kCbrtEps = 6.0554544523933395e-06;

struct FdOptions {
  double relative_step = kCbrtEps;  ///< h_j = relative_step * max(|x_j|, min_scale)
  double min_scale = 1.0;           ///< scale of x_j below which the step stops shrinking
  double absolute_step = 0.0;       ///< if > 0, h_j = absolute_step for every input instead
  double rel_tol = 1e-6;            ///< relative tolerance on each derivative
  double abs_floor = 1e-8;          ///< absolute floor, multiplied by (1 + |f_i|)
};

template <std::size_t kOut, std::size_t kIn>
using Matrix = std::array<std::array<double, kIn>, kOut>;  // [row][col]

template <std::size_t kIn>
using FirstJet = ceres::Jet<double, static_cast<int>(kIn)>;
template <std::size_t kIn>
using SecondJet = ceres::Jet<FirstJet<kIn>, static_cast<int>(kIn)>;

/// f evaluated with doubles.
template <std::size_t kOut, std::size_t kIn, class F>
std::array<double, kOut> evaluate(const F& f, const std::array<double, kIn>& x) {
  std::array<double, kOut> out{};
  f(x.data(), out.data());
  return out;
}

/// The Jacobian d f_i / d x_j from one evaluation with ceres::Jet<double, kIn>;
/// optionally the Jet's value part.
template <std::size_t kOut, std::size_t kIn, class F>
Matrix<kOut, kIn> jet_jacobian(const F& f, const std::array<double, kIn>& x,
                               std::array<double, kOut>* value = nullptr) {
  using J = FirstJet<kIn>;
  std::array<J, kIn> in;
  for (std::size_t j = 0; j < kIn; ++j) in[j] = J(x[j], static_cast<int>(j));
  std::array<J, kOut> out;
  f(in.data(), out.data());
  Matrix<kOut, kIn> jac{};
  for (std::size_t i = 0; i < kOut; ++i) {
    if (value) (*value)[i] = out[i].a;
    for (std::size_t j = 0; j < kIn; ++j) jac[i][j] = out[i].v[j];
  }
  return jac;
}

/// Central-difference step for an input of value `xj`.
inline double fd_step(double xj, const FdOptions& o) {
  if (o.absolute_step > 0.0) return o.absolute_step;
  return o.relative_step * std::max(std::abs(xj), o.min_scale);
}

/// Central differences of the double evaluation of f.
template <std::size_t kOut, std::size_t kIn, class F>
Matrix<kOut, kIn> central_difference_jacobian(const F& f, const std::array<double, kIn>& x,
                                              const FdOptions& o = {}) {
  Matrix<kOut, kIn> jac{};
  for (std::size_t j = 0; j < kIn; ++j) {
    const double h = fd_step(x[j], o);
    std::array<double, kIn> xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    const double width = xp[j] - xm[j];  // the step actually taken
    const std::array<double, kOut> fp = evaluate<kOut>(f, xp);
    const std::array<double, kOut> fm = evaluate<kOut>(f, xm);
    for (std::size_t i = 0; i < kOut; ++i) jac[i][j] = (fp[i] - fm[i]) / width;
  }
  return jac;
}

namespace internal {

template <std::size_t kIn>
std::string format_point(const std::array<double, kIn>& x) {
  std::ostringstream os;
  os.precision(17);
  os << "(";
  for (std::size_t j = 0; j < kIn; ++j) os << (j ? ", " : "") << x[j];
  os << ")";
  return os.str();
}

}  // namespace internal

/// Checks (1) that the Jet's value part equals the double evaluation and
/// (2) every entry of the Jet Jacobian against central differences, with the
/// tolerance described at the top of this file.
template <std::size_t kOut, std::size_t kIn, class F>
::testing::AssertionResult JetMatchesCentralDifferences(const F& f,
                                                        const std::array<double, kIn>& x,
                                                        const FdOptions& o = {}) {
  const std::array<double, kOut> value = evaluate<kOut>(f, x);
  std::array<double, kOut> jet_value{};
  const Matrix<kOut, kIn> jac = jet_jacobian<kOut>(f, x, &jet_value);
  const Matrix<kOut, kIn> fd = central_difference_jacobian<kOut>(f, x, o);
  std::ostringstream failures;
  failures.precision(12);
  bool ok = true;
  for (std::size_t i = 0; i < kOut; ++i) {
    if (!std::isfinite(value[i]) ||
        std::abs(jet_value[i] - value[i]) > 1e-12 * (1.0 + std::abs(value[i]))) {
      ok = false;
      failures << "\n  value f_" << i << ": double " << value[i] << " vs Jet " << jet_value[i];
    }
    const double floor = o.abs_floor * (1.0 + std::abs(value[i]));
    for (std::size_t j = 0; j < kIn; ++j) {
      const double err = std::abs(jac[i][j] - fd[i][j]);
      if (!std::isfinite(jac[i][j]) || !(err <= o.rel_tol * std::abs(fd[i][j]) + floor)) {
        ok = false;
        failures << "\n  d f_" << i << " / d x_" << j << ": Jet " << jac[i][j] << " vs FD "
                 << fd[i][j] << " (|diff| " << err << ")";
      }
    }
  }
  if (ok) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "Jet derivatives disagree with central differences at x = " << internal::format_point(x)
         << ":" << failures.str();
}

/// First and second derivatives from one evaluation with nested Jets
/// (forward over forward): jac[i][j] = d f_i / d x_j and
/// hess[i][j][k] = d^2 f_i / d x_j d x_k.
template <std::size_t kOut, std::size_t kIn, class F>
void nested_jet_derivatives(const F& f, const std::array<double, kIn>& x,
                            std::type_identity_t<Matrix<kOut, kIn>>* jac,
                            std::type_identity_t<std::array<Matrix<kIn, kIn>, kOut>>* hess) {
  using J1 = FirstJet<kIn>;
  using J2 = SecondJet<kIn>;
  std::array<J2, kIn> in;
  for (std::size_t j = 0; j < kIn; ++j) {
    in[j] = J2(J1(x[j], static_cast<int>(j)));
    in[j].v[j] = J1(1.0);
  }
  std::array<J2, kOut> out;
  f(in.data(), out.data());
  for (std::size_t i = 0; i < kOut; ++i) {
    for (std::size_t j = 0; j < kIn; ++j) {
      if (jac) (*jac)[i][j] = out[i].a.v[j];
      if (hess) {
        for (std::size_t k = 0; k < kIn; ++k) (*hess)[i][j][k] = out[i].v[j].v[k];
      }
    }
  }
}

/// Checks the nested-Jet second derivatives of f: (1) its first derivatives
/// equal the single-Jet Jacobian, (2) each Hessian is symmetric, (3) every
/// Hessian entry agrees with central differences of the single-Jet Jacobian.
template <std::size_t kOut, std::size_t kIn, class F>
::testing::AssertionResult NestedJetMatchesFiniteDifferences(const F& f,
                                                             const std::array<double, kIn>& x,
                                                             const FdOptions& o = {}) {
  Matrix<kOut, kIn> jac2{};
  std::array<Matrix<kIn, kIn>, kOut> hess{};
  nested_jet_derivatives<kOut>(f, x, &jac2, &hess);
  const Matrix<kOut, kIn> jac1 = jet_jacobian<kOut>(f, x);
  // d/dx_k of the Jet Jacobian by central differences.
  std::array<Matrix<kIn, kIn>, kOut> fd{};
  for (std::size_t k = 0; k < kIn; ++k) {
    const double h = fd_step(x[k], o);
    std::array<double, kIn> xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    const Matrix<kOut, kIn> jp = jet_jacobian<kOut>(f, xp);
    const Matrix<kOut, kIn> jm = jet_jacobian<kOut>(f, xm);
    for (std::size_t i = 0; i < kOut; ++i) {
      for (std::size_t j = 0; j < kIn; ++j) fd[i][j][k] = (jp[i][j] - jm[i][j]) / (xp[k] - xm[k]);
    }
  }
  std::ostringstream failures;
  failures.precision(12);
  bool ok = true;
  for (std::size_t i = 0; i < kOut; ++i) {
    for (std::size_t j = 0; j < kIn; ++j) {
      if (!(std::abs(jac2[i][j] - jac1[i][j]) <= 1e-12 * (1.0 + std::abs(jac1[i][j])))) {
        ok = false;
        failures << "\n  nested first derivative d f_" << i << " / d x_" << j << ": " << jac2[i][j]
                 << " vs Jet " << jac1[i][j];
      }
      const double floor = o.abs_floor * (1.0 + std::abs(jac1[i][j]));
      for (std::size_t k = 0; k < kIn; ++k) {
        const double h = hess[i][j][k];
        if (!(std::abs(h - hess[i][k][j]) <= 1e-12 * (1.0 + std::abs(h)))) {
          ok = false;
          failures << "\n  Hessian of f_" << i << " not symmetric at (" << j << ", " << k << ")";
        }
        const double err = std::abs(h - fd[i][j][k]);
        if (!std::isfinite(h) || !(err <= o.rel_tol * std::abs(fd[i][j][k]) + floor)) {
          ok = false;
          failures << "\n  d^2 f_" << i << " / d x_" << j << " d x_" << k << ": nested Jet " << h
                   << " vs FD " << fd[i][j][k] << " (|diff| " << err << ")";
        }
      }
    }
  }
  if (ok) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "nested-Jet second derivatives disagree with finite differences at x = "
         << internal::format_point(x) << ":" << failures.str();
}

}  // namespace dtmpc::test
