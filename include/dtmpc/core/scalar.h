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
#include <type_traits>

#include <ceres/jet.h>

// Ceres defines arithmetic between Jet<T, N> and its own scalar T only, so
// for a nested Jet<Jet<double, K>, K> an expression like `0.5 * x` does not
// compile. These overloads add double operands for nested Jets (T itself a
// Jet); they live in namespace ceres so that argument-dependent lookup finds
// them, and they do not compete with Ceres' own overloads for Jet<double, N>.
namespace ceres {
namespace internal_dtmpc {
template <typename T>
inline constexpr bool kIsJetType = false;
template <typename T, int N>
inline constexpr bool kIsJetType<Jet<T, N>> = true;
}  // namespace internal_dtmpc

#define DTMPC_NESTED_JET_OPS(OP)                                                   \
  template <typename T, int N>                                                     \
  requires internal_dtmpc::kIsJetType<T>                                           \
  inline Jet<T, N> operator OP(const Jet<T, N>& f, double s) { return f OP T(s); } \
  template <typename T, int N>                                                     \
  requires internal_dtmpc::kIsJetType<T>                                           \
  inline Jet<T, N> operator OP(double s, const Jet<T, N>& f) { return T(s) OP f; }
DTMPC_NESTED_JET_OPS(+)
DTMPC_NESTED_JET_OPS(-)
DTMPC_NESTED_JET_OPS(*)
DTMPC_NESTED_JET_OPS(/)
#undef DTMPC_NESTED_JET_OPS

#define DTMPC_NESTED_JET_CMP(OP)                                             \
  template <typename T, int N>                                               \
  requires internal_dtmpc::kIsJetType<T>                                     \
  inline bool operator OP(const Jet<T, N>& f, double s) { return f.a OP s; } \
  template <typename T, int N>                                               \
  requires internal_dtmpc::kIsJetType<T>                                     \
  inline bool operator OP(double s, const Jet<T, N>& f) { return s OP f.a; }
DTMPC_NESTED_JET_CMP(<)
DTMPC_NESTED_JET_CMP(>)
DTMPC_NESTED_JET_CMP(<=)
DTMPC_NESTED_JET_CMP(>=)
#undef DTMPC_NESTED_JET_CMP
}  // namespace ceres

namespace dtmpc {

/// The plain value of a double or of a (nested) Jet: the point at which the
/// derivatives are taken. Use it for branching and table look-ups only.
inline double value_of(double x) { return x; }
template <typename T, int N>
double value_of(const ceres::Jet<T, N>& x) {
  return value_of(x.a);
}

/// The constant `v` as scalar type T: double, Jet or nested Jet (a nested
/// Jet cannot be constructed from a double directly, `T(v)` does not compile).
template <typename T>
T constant(double v) {
  if constexpr (std::is_same_v<T, double>) {
    return v;
  } else {
    using Inner = decltype(T().a);
    return T(constant<Inner>(v));
  }
}

/// Second-order Taylor lift of a scalar function g of one variable x: given
/// g(x0), g'(x0) and g''(x0) at x0 = value_of(x), returns g(x) as a T whose
/// value, first and second derivatives (with respect to whatever x depends
/// on) are exact:  g0 + g1 d + g2 d^2 / 2  with d = x - x0 (value 0).
/// Lets an expensive 1-D function (a spline, a slip angle) be differentiated
/// once in one dimension instead of inside a K-dimensional nested Jet.
template <typename T>
T lift_second_order(const T& x, double g0, double g1, double g2) {
  if constexpr (std::is_same_v<T, double>) {
    return g0;
  } else {
    const T d = x - value_of(x);
    return g0 + d * (g1 + 0.5 * g2 * d);
  }
}

/// Value, first and second derivative of a 1-D function g(t) (a functor
/// templated on its scalar) at t0, by a 1-D nested Jet.
template <class G>
void second_order_coefficients(const G& g, double t0, double* g0, double* g1, double* g2) {
  using J1 = ceres::Jet<double, 1>;
  using J2 = ceres::Jet<J1, 1>;
  J2 t(J1(t0, 0));
  t.v[0] = J1(1.0);
  const J2 r = g(t);
  *g0 = r.a.a;
  *g1 = r.a.v[0];
  *g2 = r.v[0].v[0];
}

template <typename T>
T square(const T& x) {
  return x * x;
}

/// sin(x) and cos(x) of one argument together. For a (nested) Jet this takes
/// one sine and cosine of the value where sin(x) and cos(x) called apart take
/// one each per nesting level and function (the derivatives of both are made
/// of the same two numbers); the results are the same.
inline void sin_cos(double x, double* s, double* c) {
  *s = std::sin(x);
  *c = std::cos(x);
}
template <typename T, int N>
void sin_cos(const ceres::Jet<T, N>& x, ceres::Jet<T, N>* s, ceres::Jet<T, N>* c) {
  T sa, ca;
  sin_cos(x.a, &sa, &ca);
  s->a = sa;
  c->a = ca;
  s->v = ca * x.v;
  c->v = -sa * x.v;
}

/// True for ceres::Jet (any nesting), false for double.
template <typename T>
inline constexpr bool kIsJet = false;
template <typename T, int N>
inline constexpr bool kIsJet<ceres::Jet<T, N>> = true;

}  // namespace dtmpc
