#pragma once
// Scalar helpers shared by every templated formula in dtmpc.
//
// Every formula of the paper is a function template on its scalar type `T` so
// that the same code is evaluated with `double` (values), `ceres::Jet<double, N>`
// (first derivatives) and `ceres::Jet<ceres::Jet<double, K>, K>` (second
// derivatives, forward over forward). Functions therefore call math functions
// unqualified (`using std::sin;` plus argument-dependent lookup finds the Jet
// overloads from ceres/jet.h) and branch only on `value_of(x)`.

#include <cmath>

#include <ceres/jet.h>

namespace dtmpc {

/// The plain value of a double or of a (nested) Jet: the point at which the
/// derivatives are taken. Use it for branching and table look-ups only.
inline double value_of(double x) { return x; }
template <typename T, int N>
double value_of(const ceres::Jet<T, N>& x) {
  return value_of(x.a);
}

template <typename T>
T square(const T& x) {
  return x * x;
}

/// True for ceres::Jet (any nesting), false for double.
template <typename T>
inline constexpr bool kIsJet = false;
template <typename T, int N>
inline constexpr bool kIsJet<ceres::Jet<T, N>> = true;

}  // namespace dtmpc
