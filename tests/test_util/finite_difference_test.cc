// Self-test of the finite-difference checker in test_util/finite_difference.h:
// it must accept correct derivatives and reject slightly wrong ones, or every
// derivative test built on it would pass vacuously.

#include "test_util/finite_difference.h"

#include <array>
#include <cmath>
#include <type_traits>

#include <gtest/gtest.h>

namespace dtmpc::test {
namespace {

// f(x, y) = (sin(x) y, x^2 y): J = [[cos(x) y, sin(x)], [2 x y, x^2]].
struct Exact {
  template <typename T>
  void operator()(const T* in, T* out) const {
    using std::sin;
    out[0] = sin(in[0]) * in[1];
    out[1] = in[0] * in[0] * in[1];
  }
};

// The same function with its Jet derivative d f_1 / d x_0 off by `error`
// relative (the double value is untouched).
struct WrongJacobian {
  double error;
  template <typename T>
  void operator()(const T* in, T* out) const {
    Exact{}(in, out);
    if constexpr (std::is_same_v<T, FirstJet<2>>) out[1].v[0] *= 1.0 + error;
  }
};

// The same function with a wrong nested-Jet second derivative d^2 f_0 / dx_0^2.
struct WrongHessian {
  double error;
  template <typename T>
  void operator()(const T* in, T* out) const {
    Exact{}(in, out);
    if constexpr (std::is_same_v<T, SecondJet<2>>) out[0].v[0].v[0] += error;
  }
};

// A double evaluation that disagrees with the Jet value part.
struct WrongValue {
  template <typename T>
  void operator()(const T* in, T* out) const {
    Exact{}(in, out);
    if constexpr (std::is_same_v<T, double>) out[0] += 1e-9;
  }
};

constexpr std::array kX = {0.7, -1.3};

TEST(FiniteDifferenceChecker, AcceptsCorrectDerivatives) {
  EXPECT_TRUE(JetMatchesCentralDifferences<2>(Exact{}, kX));
  EXPECT_TRUE(NestedJetMatchesFiniteDifferences<2>(Exact{}, kX));
  const Matrix<2, 2> j = jet_jacobian<2>(Exact{}, kX);
  EXPECT_DOUBLE_EQ(j[0][0], std::cos(0.7) * -1.3);
  EXPECT_DOUBLE_EQ(j[1][1], 0.49);
  std::array<Matrix<2, 2>, 2> h{};
  nested_jet_derivatives<2>(Exact{}, kX, nullptr, &h);
  EXPECT_DOUBLE_EQ(h[1][0][0], 2.0 * -1.3);  // d^2 (x^2 y) / dx^2 = 2 y
  EXPECT_DOUBLE_EQ(h[1][0][1], 1.4);         // 2 x
  EXPECT_DOUBLE_EQ(h[1][1][1], 0.0);
}

TEST(FiniteDifferenceChecker, RejectsAJacobianEntryOffByTenPpm) {
  EXPECT_FALSE(JetMatchesCentralDifferences<2>(WrongJacobian{1e-5}, kX));
  // ... and accepts 1e-8 relative, well inside the documented tolerance.
  EXPECT_TRUE(JetMatchesCentralDifferences<2>(WrongJacobian{1e-8}, kX));
}

TEST(FiniteDifferenceChecker, RejectsAWrongSecondDerivative) {
  EXPECT_FALSE(NestedJetMatchesFiniteDifferences<2>(WrongHessian{1e-4}, kX));
}

TEST(FiniteDifferenceChecker, RejectsAJetValueThatDiffersFromTheDoubleValue) {
  EXPECT_FALSE(JetMatchesCentralDifferences<2>(WrongValue{}, kX));
}

}  // namespace
}  // namespace dtmpc::test
