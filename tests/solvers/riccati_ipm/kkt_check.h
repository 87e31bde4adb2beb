#pragma once
// An independent check of a solver's final point over the sparse Nlp
// interface alone (ocp/nlp.h): the first-order (KKT) conditions of
//   min f(x) s.t. g_l <= g(x) <= g_u, x_l <= x <= x_u
// at (x, lambda, z_l, z_u) in Ipopt's convention (Lagrangian
// f + lambda^T g - z_l^T (x - x_l) + z_u^T (x - x_u)), from eval_grad_f,
// eval_g and eval_jacobian, never from a backend's own bookkeeping; and the
// active set of the point.

#include <algorithm>
#include <cmath>
#include <vector>

#include "dtmpc/ocp/nlp.h"

namespace dtmpc::testing {

struct KktResiduals {
  double stationarity = 0.0;  ///< ||grad f + J^T lambda - z_l + z_u||_inf / max(1, ||grad f||_inf)
  double primal = 0.0;        ///< largest violation of a row or a bound
  double dual_sign =
      0.0;  ///< largest multiplier of the wrong sign (z < 0, lambda against its bound)
  double complementarity = 0.0;  ///< largest |multiplier| * distance to its bound
};

inline KktResiduals check_kkt(Nlp& nlp, const std::vector<double>& x,
                              const std::vector<double>& lambda, const std::vector<double>& z_l,
                              const std::vector<double>& z_u) {
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  std::vector<double> xl(n), xu(n), gl(m), gu(m), grad(n), g(m);
  nlp.get_bounds(xl.data(), xu.data(), gl.data(), gu.data());
  nlp.eval_grad_f(x.data(), grad.data());
  nlp.eval_g(x.data(), g.data());
  const SparsityPattern& jp = nlp.jacobian_pattern();
  std::vector<double> jac(jp.nnz());
  nlp.eval_jacobian(x.data(), jac.data());
  std::vector<double> r(n);
  double gmax = 1.0;
  for (int i = 0; i < n; ++i) {
    r[i] = grad[i] - z_l[i] + z_u[i];
    gmax = std::max(gmax, std::abs(grad[i]));
  }
  for (int k = 0; k < jp.nnz(); ++k) r[jp.cols[k]] += jac[k] * lambda[jp.rows[k]];
  KktResiduals out;
  for (int i = 0; i < n; ++i) out.stationarity = std::max(out.stationarity, std::abs(r[i]) / gmax);
  for (int i = 0; i < n; ++i) {
    out.primal = std::max({out.primal, xl[i] - x[i], x[i] - xu[i]});
    out.dual_sign = std::max({out.dual_sign, -z_l[i], -z_u[i]});
    if (std::isfinite(xl[i])) {
      out.complementarity = std::max(out.complementarity, std::abs(z_l[i] * (x[i] - xl[i])));
    }
    if (std::isfinite(xu[i])) {
      out.complementarity = std::max(out.complementarity, std::abs(z_u[i] * (xu[i] - x[i])));
    }
  }
  for (int j = 0; j < m; ++j) {
    out.primal = std::max({out.primal, gl[j] - g[j], g[j] - gu[j]});
    if (gl[j] == gu[j]) continue;  // an equality: lambda of either sign
    // lambda > 0 pushes against the upper bound, lambda < 0 against the lower.
    if (lambda[j] > 0.0) {
      if (!std::isfinite(gu[j]))
        out.dual_sign = std::max(out.dual_sign, lambda[j]);
      else
        out.complementarity = std::max(out.complementarity, lambda[j] * (gu[j] - g[j]));
    } else if (lambda[j] < 0.0) {
      if (!std::isfinite(gl[j]))
        out.dual_sign = std::max(out.dual_sign, -lambda[j]);
      else
        out.complementarity = std::max(out.complementarity, -lambda[j] * (g[j] - gl[j]));
    }
  }
  out.primal = std::max(out.primal, 0.0);
  return out;
}

/// The active set of x: per bound and row side, +1 active (within `active`
/// of the bound), -1 inactive (farther than `inactive`), 0 in between.
inline std::vector<int> active_set(Nlp& nlp, const std::vector<double>& x, double active,
                                   double inactive) {
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  std::vector<double> xl(n), xu(n), gl(m), gu(m), g(m);
  nlp.get_bounds(xl.data(), xu.data(), gl.data(), gu.data());
  nlp.eval_g(x.data(), g.data());
  std::vector<int> out;
  auto classify = [&](double dist) {
    if (!std::isfinite(dist)) return -1;
    const double d = std::abs(dist);
    return d <= active ? 1 : (d >= inactive ? -1 : 0);
  };
  for (int i = 0; i < n; ++i) {
    out.push_back(classify(x[i] - xl[i]));
    out.push_back(classify(xu[i] - x[i]));
  }
  for (int j = 0; j < m; ++j) {
    if (gl[j] == gu[j]) continue;
    out.push_back(classify(g[j] - gl[j]));
    out.push_back(classify(gu[j] - g[j]));
  }
  return out;
}

/// Entries classified active in one set and inactive in the other.
inline int active_set_mismatches(const std::vector<int>& a, const std::vector<int>& b) {
  int count = 0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) count += a[i] * b[i] < 0;
  return count;
}

}  // namespace dtmpc::testing
