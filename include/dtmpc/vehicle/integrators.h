#pragma once
// Time integration of a vehicle model over one sampling interval with a
// piecewise-constant input (paper Section V-B).

#include <stdexcept>
#include <string_view>

namespace dtmpc {

enum class Integrator {
  kRk4,    ///< classic 4th-order Runge-Kutta (global error O(dt^4))
  kEuler,  ///< explicit Euler (global error O(dt))
};

std::string_view to_string(Integrator integrator);
/// Parses "rk4" or "euler"; throws std::invalid_argument naming the value.
Integrator parse_integrator(std::string_view name);

/// The stability interval [-c, 0] of `integrator` on the real axis: the step
/// h of x' = -lambda x (lambda > 0) is non-expansive, |R(-h lambda)| <= 1,
/// iff h lambda <= c. Euler: R(z) = 1 + z, c = 2. RK4:
/// R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24, c = 2.785293563405282 (the real
/// root of R(-c) = 1 besides 0). Beyond it |R| grows like (h lambda)^4 / 24.
double stability_limit(Integrator integrator);

/// The fewest equal substeps of `integrator` over `dt_s` [s] that keep a
/// mode of rate `rate_per_s` [1/s] inside the stability interval:
/// ceil(dt_s * rate_per_s / stability_limit(integrator)), at least 1.
/// Throws std::invalid_argument unless dt_s > 0 and rate_per_s >= 0 (finite).
int stable_substeps(Integrator integrator, double dt_s, double rate_per_s);

/// RK4 of x' = g(x) (the input already bound into g).
template <int n, class G, typename T>
void rk4_step_autonomous(const G& g, const T* x, double dt, T* x_next) {
  T k1[n], k2[n], k3[n], k4[n], tmp[n];
  g(x, k1);
  for (int i = 0; i < n; ++i) tmp[i] = x[i] + (0.5 * dt) * k1[i];
  g(tmp, k2);
  for (int i = 0; i < n; ++i) tmp[i] = x[i] + (0.5 * dt) * k2[i];
  g(tmp, k3);
  for (int i = 0; i < n; ++i) tmp[i] = x[i] + dt * k3[i];
  g(tmp, k4);
  for (int i = 0; i < n; ++i)
    x_next[i] = x[i] + (dt / 6.0) * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
}

/// One classic RK4 step of length dt [s]: x_next = x + dt/6 (k1 + 2 k2 + 2 k3 + k4).
/// A model with `freeze(u)` (the input-only terms of its right-hand side,
/// e.g. the kinematic bicycle's slip angle) evaluates those once per step
/// instead of once per stage; the result is the same function.
template <class Model, typename T>
void rk4_step(const Model& model, const T* x, const T* u, double dt, T* x_next) {
  constexpr int n = Model::kStateDim;
  if constexpr (requires { model.freeze(u); }) {
    rk4_step_autonomous<n>(model.freeze(u), x, dt, x_next);
  } else {
    rk4_step_autonomous<n>([&](const T* xx, T* xdot) { model(xx, u, xdot); }, x, dt, x_next);
  }
}

/// One explicit Euler step of length dt [s]: x_next = x + dt g(x, u).
template <class Model, typename T>
void euler_step(const Model& model, const T* x, const T* u, double dt, T* x_next) {
  constexpr int n = Model::kStateDim;
  T k1[n];
  model(x, u, k1);
  for (int i = 0; i < n; ++i) x_next[i] = x[i] + dt * k1[i];
}

/// Advances `x` over `dt` [s] in `substeps` >= 1 equal steps of `integrator`.
template <class Model, typename T>
void integrate(const Model& model, Integrator integrator, int substeps, const T* x, const T* u,
               double dt, T* x_next) {
  constexpr int n = Model::kStateDim;
  if (substeps < 1) throw std::invalid_argument("integrate: substeps must be >= 1");
  const double h = dt / substeps;
  T cur[n];
  for (int i = 0; i < n; ++i) cur[i] = x[i];
  for (int k = 0; k < substeps; ++k) {
    if (integrator == Integrator::kRk4) {
      rk4_step(model, cur, u, h, x_next);
    } else {
      euler_step(model, cur, u, h, x_next);
    }
    for (int i = 0; i < n; ++i) cur[i] = x_next[i];
  }
}

}  // namespace dtmpc
