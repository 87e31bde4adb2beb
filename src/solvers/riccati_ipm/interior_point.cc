#include "dtmpc/solvers/riccati_ipm/interior_point.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace dtmpc::riccati {

const char* to_string(IpmStatus s) {
  switch (s) {
    case IpmStatus::kSuccess:
      return "solve_succeeded";
    case IpmStatus::kAcceptable:
      return "solved_to_acceptable_level";
    case IpmStatus::kIterationLimit:
      return "maximum_iterations_exceeded";
    case IpmStatus::kBudget:
      return "budget_exhausted";
    case IpmStatus::kRestorationNeeded:
      return "restoration_needed";
    case IpmStatus::kLinearSolverFailed:
      return "linear_solver_failed";
    case IpmStatus::kEvaluationError:
      return "evaluation_error";
    case IpmStatus::kTinyStep:
      return "search_direction_too_small";
    case IpmStatus::kDiverging:
      return "diverging_iterates";
  }
  return "unknown";
}

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = std::numeric_limits<double>::epsilon();

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Ipopt's Compare_le: lhs <= rhs up to 10 eps |basval|.
bool compare_le(double lhs, double rhs, double basval) {
  return lhs - rhs <= 10.0 * kEps * std::abs(basval);
}

/// Bound kinds of one variable or slack.
struct BoundKind {
  bool lower = false, upper = false;
};

}  // namespace

template <int NU, int NX>
struct InteriorPoint<NU, NX>::Impl {
  Impl(TreeProblem<NU, NX>& problem, const IpmOptions& options)
      : problem(problem),
        o(options),
        tree(problem.tree()),
        qp_a(tree),
        qp_b(tree),
        riccati(qp_a),
        nv(tree.num_vars()),
        na(problem.num_attached()),
        n(nv + na),
        nd(tree.num_dyn()),
        nr(tree.num_rows()),
        rhs(tree),
        sol(tree),
        resid(tree),
        corr(tree),
        prod(tree) {
    auto vec = [](int size) { return std::vector<double>(size, 0.0); };
    xl0 = vec(n), xu0 = vec(n), gl0 = vec(nr), gu0 = vec(nr);
    xl = vec(n), xu = vec(n), gl = vec(nr), gu = vec(nr);
    xk.assign(n, BoundKind{});
    sk.assign(nr, BoundKind{});
    is_eq.assign(nr, false);
    is_free.assign(nr, false);
    x = vec(n), s = vec(nr), y_dyn = vec(nd), y_rows = vec(nr);
    zl = vec(n), zu = vec(n), vl = vec(nr), vu = vec(nr);
    grad = vec(n), c_dyn = vec(nd), g_rows = vec(nr), d = vec(nr);
    x_t = vec(n), s_t = vec(nr), c_dyn_t = vec(nd), g_t = vec(nr), d_t = vec(nr);
    dx = vec(n), ds = vec(nr), dy_dyn = vec(nd), dy_rows = vec(nr);
    dzl = vec(n), dzu = vec(n), dvl = vec(nr), dvu = vec(nr);
    dx_soc = vec(n), ds_soc = vec(nr);
    y_dyn_t = vec(nd), y_rows_t = vec(nr), zl_t = vec(n), zu_t = vec(n), vl_t = vec(nr),
    vu_t = vec(nr), grad_t = vec(n), lag_t = vec(n);
    c_soc = vec(nd), dms_soc = vec(nr);
    lag_x = vec(n), r_x = vec(n), r_s = vec(nr), r_row = vec(nr), r_dyn = vec(nd);
    sigma_x = vec(n), sigma_s = vec(nr);
    diag = vec(nv), row_d = vec(nr);
    s_dyn.assign(nd, 1.0);
    s_rows.assign(nr, 1.0);
    att_row.assign(na, -1);
    att_sign.assign(na, 0.0);
    att_first.assign(nr + 1, 0);
    for (int a = 0; a < na; ++a) {
      att_row[a] = problem.attached_row(a);
      att_sign[a] = problem.attached_sign(a);
      ++att_first[att_row[a] + 1];
    }
    for (int r = 0; r < nr; ++r) att_first[r + 1] += att_first[r];
    att_list.assign(na, 0);
    std::vector<int> fill(att_first.begin(), att_first.end() - 1);
    for (int a = 0; a < na; ++a) att_list[fill[att_row[a]]++] = a;
    filter.reserve(static_cast<size_t>(std::clamp(o.max_iterations + 2, 64, 4096)));
  }

  TreeProblem<NU, NX>& problem;
  IpmOptions o;
  const OcpTree& tree;
  // Two KKT blocks: qp holds the current iterate's, qp_next the first
  // trial point's when the line search evaluates its derivatives in the
  // same pass as its values (swapped when that trial is accepted).
  TreeQp<NU, NX> qp_a, qp_b;
  TreeQp<NU, NX>* qp = &qp_a;
  TreeQp<NU, NX>* qp_next = &qp_b;
  TreeRiccati<NU, NX> riccati;
  const int nv, na, n, nd, nr;

  // Bounds: original and relaxed; kinds; equality rows.
  std::vector<double> xl0, xu0, gl0, gu0, xl, xu, gl, gu;
  std::vector<BoundKind> xk, sk;
  std::vector<bool> is_eq;
  std::vector<bool> is_free;  // rows without any bound: no constraint at all
  // Iterate (scaled objective; rows unscaled, y in units of the scaled objective).
  std::vector<double> x, s, y_dyn, y_rows, zl, zu, vl, vu;
  double f = 0.0;  // scaled
  std::vector<double> grad, c_dyn, g_rows, d;
  // Trial point.
  std::vector<double> x_t, s_t, c_dyn_t, g_t, d_t;
  double f_t = 0.0;
  // Step.
  std::vector<double> dx, ds, dy_dyn, dy_rows, dzl, dzu, dvl, dvu, dx_soc, ds_soc, c_soc, dms_soc;
  // Trial multipliers and derivatives (soft restoration).
  std::vector<double> y_dyn_t, y_rows_t, zl_t, zu_t, vl_t, vu_t, grad_t, lag_t;
  bool derivatives_at_trial = false;
  // The accepted trial point's derivatives are in qp_next and grad_t
  // (eval_trial_with_derivatives).
  bool trial_derivatives = false;
  bool fuse_first_trial = true;
  // Newton system pieces.
  std::vector<double> lag_x, r_x, r_s, r_row, r_dyn, sigma_x, sigma_s, diag, row_d;
  KktVector rhs, sol, resid, corr, prod;
  // Scaling.
  double sf = 1.0;
  std::vector<double> s_dyn, s_rows;
  // Attached variables, CSR by row.
  std::vector<int> att_row, att_first, att_list;
  std::vector<double> att_sign;
  // Barrier and line search state.
  double mu = 0.1, tau = 0.99;
  struct FilterEntry {
    double theta, phi;
  };
  std::vector<FilterEntry> filter;
  double theta_max = -1.0, theta_min = -1.0;
  double delta_w_last = 0.0, delta_w = 0.0, delta_c = 0.0;
  bool in_soft_resto = false;
  int soft_resto_count = 0;
  bool tiny_step_flag = false;
  int acceptable_count = 0;
  IpmResult res;

  // --- evaluation ---------------------------------------------------------

  void rows_with_attached(const double* xv, const double* g, double* out) const {
    for (int r = 0; r < nr; ++r) {
      double v = g[r];
      for (int k = att_first[r]; k < att_first[r + 1]; ++k) {
        const int a = att_list[k];
        v += att_sign[a] * xv[nv + a];
      }
      out[r] = v;
    }
  }

  bool eval_trial() {
    const auto t0 = Clock::now();
    double fu = 0.0;
    const bool ok = problem.eval_values(x_t.data(), &fu, c_dyn_t.data(), g_t.data());
    res.function_time_s += seconds_since(t0);
    ++res.function_evaluations;
    if (!ok || !std::isfinite(fu)) return false;
    f_t = sf * fu;
    rows_with_attached(x_t.data(), g_t.data(), d_t.data());
    for (int j = 0; j < nd; ++j) {
      if (!std::isfinite(c_dyn_t[j])) return false;
    }
    for (int r = 0; r < nr; ++r) {
      if (!std::isfinite(d_t[r])) return false;
    }
    return true;
  }

  /// The first trial point of a line search, evaluated with its
  /// derivatives in one pass (OcpTreeView: one nested-Jet pass gives the
  /// values too) at the multipliers y + alpha dy it gets when accepted, into
  /// qp_next and grad_t: the full step is usually accepted, and then the
  /// next iteration needs no evaluation of its own (trial_derivatives).
  /// When the derivatives are not finite the values are taken alone, as
  /// eval_trial() does, so that the acceptance test is the same.
  bool eval_trial_with_derivatives(double alpha) {
    for (int j = 0; j < nd; ++j) y_dyn_t[j] = y_dyn[j] + alpha * dy_dyn[j];
    for (int r = 0; r < nr; ++r) y_rows_t[r] = y_rows[r] + alpha * dy_rows[r];
    const auto t0 = Clock::now();
    qp_next->set_zero();
    double fu = 0.0;
    const bool ok = problem.eval_all(x_t.data(), sf, y_dyn_t.data(), y_rows_t.data(), &fu,
                                     grad_t.data(), c_dyn_t.data(), g_t.data(), qp_next);
    res.derivative_time_s += seconds_since(t0);
    ++res.derivative_evaluations;
    if (!ok || !std::isfinite(fu)) return eval_trial();
    trial_derivatives = true;
    f_t = sf * fu;
    for (double& g : grad_t) g *= sf;
    rows_with_attached(x_t.data(), g_t.data(), d_t.data());
    return true;
  }

  /// Values and derivatives at x with the current y (scaled objective).
  bool eval_current(double obj_factor) {
    const auto t0 = Clock::now();
    qp->set_zero();
    double fu = 0.0;
    const bool ok = problem.eval_all(x.data(), obj_factor, y_dyn.data(), y_rows.data(), &fu,
                                     grad.data(), c_dyn.data(), g_rows.data(), qp);
    res.derivative_time_s += seconds_since(t0);
    ++res.derivative_evaluations;
    if (!ok || !std::isfinite(fu)) return false;
    f = obj_factor * fu;
    if (obj_factor != 1.0) {
      for (double& g : grad) g *= obj_factor;
    }
    rows_with_attached(x.data(), g_rows.data(), d.data());
    return true;
  }

  // --- scaling ------------------------------------------------------------

  /// Ipopt's gradient-based scaling from the derivatives at the first point
  /// (evaluated unscaled): s = min(1, max_gradient / ||gradient||_inf).
  void compute_scaling() {
    if (!o.gradient_scaling) return;
    auto factor = [&](double norm) {
      return std::max(o.scaling_min_value, std::min(1.0, o.scaling_max_gradient / norm));
    };
    double gmax = 0.0;
    for (double g : grad) gmax = std::max(gmax, std::abs(g));
    sf = gmax > 0.0 ? factor(gmax) : 1.0;
    // Row norms: dynamics [-A, -B, I], general rows from the entries and attached signs.
    for (int nn = 0; nn < tree.num_nodes(); ++nn) {
      const OcpTree::Node& node = tree.node(nn);
      const auto& b = qp->block(nn);
      for (int i = 0; i < node.nx; ++i) {
        double m = 1.0;
        if (node.nu > 0) m = std::max(m, b.B.row(i).cwiseAbs().maxCoeff());
        if (node.parent >= 0) m = std::max(m, b.A.row(i).cwiseAbs().maxCoeff());
        s_dyn[node.first_dyn + i] = factor(m);
      }
    }
    const double* entries = qp->entries();
    for (int r = 0; r < nr; ++r) {
      const OcpTree::Row& row = tree.row(r);
      double m = 0.0;
      for (int e = row.first_entry; e < row.first_entry + row.num_entries; ++e) {
        m = std::max(m, std::abs(entries[e]));
      }
      if (att_first[r + 1] > att_first[r]) m = std::max(m, 1.0);
      s_rows[r] = m > 0.0 ? factor(m) : 1.0;
    }
  }

  // --- initialization -----------------------------------------------------

  void setup_bounds() {
    problem.bounds(xl0.data(), xu0.data(), gl0.data(), gu0.data());
    auto relax = [&](double b) {
      return std::min(o.bound_relax_factor * std::max(1.0, std::abs(b)), o.constr_viol_tol);
    };
    for (int i = 0; i < n; ++i) {
      xk[i].lower = std::isfinite(xl0[i]) && xl0[i] > -1e19;
      xk[i].upper = std::isfinite(xu0[i]) && xu0[i] < 1e19;
      xl[i] = xk[i].lower ? xl0[i] - relax(xl0[i]) : -kInf;
      xu[i] = xk[i].upper ? xu0[i] + relax(xu0[i]) : kInf;
    }
    for (int r = 0; r < nr; ++r) {
      const bool lo = std::isfinite(gl0[r]) && gl0[r] > -1e19;
      const bool hi = std::isfinite(gu0[r]) && gu0[r] < 1e19;
      is_eq[r] = lo && hi && gl0[r] == gu0[r];
      is_free[r] = !lo && !hi;
      sk[r].lower = lo && !is_eq[r];
      sk[r].upper = hi && !is_eq[r];
      gl[r] = is_eq[r] ? gl0[r] : (sk[r].lower ? gl0[r] - relax(gl0[r]) : -kInf);
      gu[r] = is_eq[r] ? gu0[r] : (sk[r].upper ? gu0[r] + relax(gu0[r]) : kInf);
    }
  }

  /// Ipopt's push of a value into [lo, hi] (either may be infinite).
  static double push_inside(double v, double lo, double hi, bool has_lo, bool has_hi, double k1,
                            double k2) {
    if (has_lo && has_hi) {
      const double pl = std::min(k1 * std::max(1.0, std::abs(lo)), k2 * (hi - lo));
      const double pu = std::min(k1 * std::max(1.0, std::abs(hi)), k2 * (hi - lo));
      return std::min(std::max(v, lo + pl), hi - pu);
    }
    if (has_lo) return std::max(v, lo + k1 * std::max(1.0, std::abs(lo)));
    if (has_hi) return std::min(v, hi - k1 * std::max(1.0, std::abs(hi)));
    return v;
  }

  /// A warm start of the attached variables (the exact-penalty slacks) on
  /// the central path. The previous replan's slack at its bound 0 is pushed
  /// only warm_bound_push inside, and lifting its multiplier to mu / distance
  /// (below) would make it ~mu / 1e-6 = 1e3, far above its stationarity
  /// value z_a = rho~ + sign_a y_row (the scaled penalty weight rho~ plus the
  /// row's term; an inactive row: z_a = rho~), a dual infeasibility of
  /// ~1e3 at the first iterate that costs an iteration. Instead the slack
  /// moves to the central-path distance mu / z_a from its bound and its
  /// multiplier starts at z_a. A slack is linear in f and in its one row and
  /// appears nowhere else, so f, its row's value and nothing else change
  /// (no re-evaluation); a move larger than warm_center_max_push leaves the
  /// slack to the lift below.
  void center_attached() {
    bool moved = false;
    for (int a = 0; a < na; ++a) {
      const int i = nv + a;
      if (!xk[i].lower || xk[i].upper) continue;
      const double z_stat = grad[i] + att_sign[a] * y_rows[att_row[a]];
      if (!(z_stat > o.warm_mult_bound_push)) continue;
      const double target = mu / z_stat;
      const double dist = x[i] - xl[i];
      if (dist >= target || target > o.warm_center_max_push) continue;
      f += grad[i] * (xl[i] + target - x[i]);
      x[i] = xl[i] + target;
      zl[i] = z_stat / sf;  // unscaled, as the warm multipliers are until below
      moved = true;
    }
    if (moved) rows_with_attached(x.data(), g_rows.data(), d.data());
  }

  bool initialize() {
    setup_bounds();
    problem.initial_point(x.data());
    const bool warm = o.warm_start && problem.initial_multipliers(y_dyn.data(), y_rows.data(),
                                                                  zl.data(), zu.data());
    if (!warm) {
      std::fill(y_dyn.begin(), y_dyn.end(), 0.0);
      std::fill(y_rows.begin(), y_rows.end(), 0.0);
    }
    for (int i = 0; i < n; ++i) {
      x[i] = push_inside(x[i], xl[i], xu[i], xk[i].lower, xk[i].upper, o.bound_push, o.bound_frac);
    }
    // First evaluation, unscaled (objective factor 1, TNLP multipliers):
    // the scaling comes from its derivatives, then everything is scaled.
    if (!eval_current(1.0)) return false;
    compute_scaling();
    f *= sf;
    for (double& g : grad) g *= sf;
    for (int nn = 0; nn < tree.num_nodes(); ++nn) {
      auto& b = qp->block(nn);
      b.H_cc *= sf;
      b.H_cp *= sf;
      b.H_pp *= sf;
    }
    for (double& v : y_dyn) v *= sf;
    for (int r = 0; r < nr; ++r) y_rows[r] = is_free[r] ? 0.0 : sf * y_rows[r];
    mu = o.mu_init;
    tau = std::max(o.tau_min, 1.0 - mu);
    if (warm) center_attached();
    for (int r = 0; r < nr; ++r) {
      s[r] = is_eq[r] ? 0.0
                      : push_inside(d[r], gl[r], gu[r], sk[r].lower, sk[r].upper, o.bound_push,
                                    o.bound_frac);
    }
    for (int i = 0; i < n; ++i) {
      if (warm) {
        zl[i] = xk[i].lower ? std::max(sf * zl[i], o.warm_mult_bound_push) : 0.0;
        zu[i] = xk[i].upper ? std::max(sf * zu[i], o.warm_mult_bound_push) : 0.0;
        // Central-path lift (as the Ipopt adapter's): z >= mu / distance.
        if (xk[i].lower) zl[i] = std::max(zl[i], mu / (x[i] - xl[i]));
        if (xk[i].upper) zu[i] = std::max(zu[i], mu / (xu[i] - x[i]));
      } else {
        zl[i] = xk[i].lower ? o.bound_mult_init_val : 0.0;
        zu[i] = xk[i].upper ? o.bound_mult_init_val : 0.0;
      }
    }
    for (int r = 0; r < nr; ++r) {
      if (warm) {
        // Ipopt's stationarity of the slack: v_u - v_l = y.
        vl[r] = sk[r].lower ? std::max(std::max(0.0, -y_rows[r]), o.warm_mult_bound_push) : 0.0;
        vu[r] = sk[r].upper ? std::max(std::max(0.0, y_rows[r]), o.warm_mult_bound_push) : 0.0;
        if (sk[r].lower) vl[r] = std::max(vl[r], mu / (s[r] - gl[r]));
        if (sk[r].upper) vu[r] = std::max(vu[r], mu / (gu[r] - s[r]));
      } else {
        vl[r] = sk[r].lower ? o.bound_mult_init_val : 0.0;
        vu[r] = sk[r].upper ? o.bound_mult_init_val : 0.0;
      }
    }
    return true;
  }

  // --- residuals and error measures ------------------------------------------

  /// lag_x = grad f~ + J^T y - z_l + z_u (over x).
  void compute_lagrangian_gradient() {
    for (int i = 0; i < n; ++i) lag_x[i] = grad[i] - zl[i] + zu[i];
    qp->add_jacobian_transpose(y_dyn.data(), y_rows.data(), lag_x.data());
    for (int a = 0; a < na; ++a) lag_x[nv + a] += att_sign[a] * y_rows[att_row[a]];
  }

  double slack_dual_residual(int r) const { return -y_rows[r] - vl[r] + vu[r]; }

  double primal_residual_row(int r, const std::vector<double>& dv,
                             const std::vector<double>& sv) const {
    if (is_free[r]) return 0.0;
    return is_eq[r] ? dv[r] - gl[r] : dv[r] - sv[r];
  }

  /// theta = ||(c~, d~ - s~)||_1 (scaled), the filter's constraint violation.
  double theta_of(const std::vector<double>& cv, const std::vector<double>& dv,
                  const std::vector<double>& sv) const {
    double t = 0.0;
    for (int j = 0; j < nd; ++j) t += s_dyn[j] * std::abs(cv[j]);
    for (int r = 0; r < nr; ++r) t += s_rows[r] * std::abs(primal_residual_row(r, dv, sv));
    return t;
  }

  /// phi_mu = f~ - mu sum ln(distances) + kappa_d mu (single-bound distances).
  double barrier_of(double fv, const std::vector<double>& xv, const std::vector<double>& sv) const {
    double phi = fv;
    const double kd = o.kappa_d * mu;
    for (int i = 0; i < n; ++i) {
      if (xk[i].lower) phi -= mu * std::log(xv[i] - xl[i]);
      if (xk[i].upper) phi -= mu * std::log(xu[i] - xv[i]);
      if (xk[i].lower && !xk[i].upper) phi += kd * (xv[i] - xl[i]);
      if (xk[i].upper && !xk[i].lower) phi += kd * (xu[i] - xv[i]);
    }
    for (int r = 0; r < nr; ++r) {
      if (sk[r].lower) phi -= mu * std::log(sv[r] - gl[r]);
      if (sk[r].upper) phi -= mu * std::log(gu[r] - sv[r]);
      if (sk[r].lower && !sk[r].upper) phi += kd * s_rows[r] * (sv[r] - gl[r]);
      if (sk[r].upper && !sk[r].lower) phi += kd * s_rows[r] * (gu[r] - sv[r]);
    }
    return phi;
  }

  struct Errors {
    double dual = 0.0, primal = 0.0, compl_mu = 0.0, compl0 = 0.0;
    double sd = 1.0, sc = 1.0;
    double dual_unscaled = 0.0, primal_unscaled = 0.0, compl_unscaled = 0.0;
    double barrier_error = 0.0, overall_error = 0.0;
  };

  Errors errors(double mu_value) const {
    Errors e;
    double lam1 = 0.0, z1 = 0.0;
    int nlam = nd + nr, nz = 0;
    for (int j = 0; j < nd; ++j) lam1 += std::abs(y_dyn[j] / s_dyn[j]);
    for (int r = 0; r < nr; ++r) lam1 += std::abs(y_rows[r] / s_rows[r]);
    for (int i = 0; i < n; ++i) {
      e.dual = std::max(e.dual, std::abs(lag_x[i]));
      if (xk[i].lower) {
        z1 += zl[i];
        ++nz;
        const double c = (x[i] - xl[i]) * zl[i];
        e.compl_mu = std::max(e.compl_mu, std::abs(c - mu_value));
        e.compl0 = std::max(e.compl0, std::abs(c));
      }
      if (xk[i].upper) {
        z1 += zu[i];
        ++nz;
        const double c = (xu[i] - x[i]) * zu[i];
        e.compl_mu = std::max(e.compl_mu, std::abs(c - mu_value));
        e.compl0 = std::max(e.compl0, std::abs(c));
      }
    }
    double dual_s_unscaled = 0.0;
    for (int r = 0; r < nr; ++r) {
      if (!is_eq[r]) {
        const double ds_res = slack_dual_residual(r);
        e.dual = std::max(e.dual, std::abs(ds_res / s_rows[r]));
        dual_s_unscaled = std::max(dual_s_unscaled, std::abs(ds_res));
      }
      if (sk[r].lower) {
        z1 += vl[r] / s_rows[r];
        ++nz;
        const double c = (s[r] - gl[r]) * vl[r];
        e.compl_mu = std::max(e.compl_mu, std::abs(c - mu_value));
        e.compl0 = std::max(e.compl0, std::abs(c));
      }
      if (sk[r].upper) {
        z1 += vu[r] / s_rows[r];
        ++nz;
        const double c = (gu[r] - s[r]) * vu[r];
        e.compl_mu = std::max(e.compl_mu, std::abs(c - mu_value));
        e.compl0 = std::max(e.compl0, std::abs(c));
      }
    }
    for (int j = 0; j < nd; ++j) {
      e.primal = std::max(e.primal, std::abs(s_dyn[j] * c_dyn[j]));
      e.primal_unscaled = std::max(e.primal_unscaled, std::abs(c_dyn[j]));
    }
    for (int r = 0; r < nr; ++r) {
      e.primal = std::max(e.primal, std::abs(s_rows[r] * primal_residual_row(r, d, s)));
      const double viol = std::max({0.0, gl0[r] - d[r], d[r] - gu0[r]});
      e.primal_unscaled = std::max(e.primal_unscaled, viol);
    }
    const int ny = nlam + nz;
    e.sd = ny > 0 ? std::max(o.s_max, (lam1 + z1) / ny) / o.s_max : 1.0;
    e.sc = nz > 0 ? std::max(o.s_max, z1 / nz) / o.s_max : 1.0;
    {
      double dx_max = 0.0;
      for (int i = 0; i < n; ++i) dx_max = std::max(dx_max, std::abs(lag_x[i]));
      e.dual_unscaled = std::max(dx_max, dual_s_unscaled) / sf;
    }
    e.compl_unscaled = e.compl0 / sf;
    e.barrier_error = std::max({e.dual / e.sd, e.primal, e.compl_mu / e.sc});
    e.overall_error = std::max({e.dual / e.sd, e.primal, e.compl0 / e.sc});
    return e;
  }

  // --- the Newton step ------------------------------------------------------

  double barrier_gradient_x(int i) const {
    double g = grad[i];
    if (xk[i].lower) g -= mu / (x[i] - xl[i]);
    if (xk[i].upper) g += mu / (xu[i] - x[i]);
    if (xk[i].lower && !xk[i].upper) g += o.kappa_d * mu;
    if (xk[i].upper && !xk[i].lower) g -= o.kappa_d * mu;
    return g;
  }
  double barrier_gradient_s(int r) const {
    double g = 0.0;
    if (sk[r].lower) g -= mu / (s[r] - gl[r]);
    if (sk[r].upper) g += mu / (gu[r] - s[r]);
    if (sk[r].lower && !sk[r].upper) g += o.kappa_d * mu * s_rows[r];
    if (sk[r].upper && !sk[r].lower) g -= o.kappa_d * mu * s_rows[r];
    return g;
  }

  /// Right-hand sides of the unreduced system at the current iterate
  /// (r_x, r_s from the barrier gradients; r_dyn, r_row from `cv`, `dms`).
  void build_dual_rhs() {
    for (int i = 0; i < n; ++i) {
      // lag_x holds grad + J^T y - z_l + z_u; the barrier system uses grad_phi + J^T y.
      r_x[i] = -(lag_x[i] + zl[i] - zu[i] - grad[i] + barrier_gradient_x(i));
      sigma_x[i] = 0.0;
      if (xk[i].lower) sigma_x[i] += zl[i] / (x[i] - xl[i]);
      if (xk[i].upper) sigma_x[i] += zu[i] / (xu[i] - x[i]);
    }
    for (int r = 0; r < nr; ++r) {
      sigma_s[r] = 0.0;
      r_s[r] = 0.0;
      if (is_eq[r]) continue;
      r_s[r] = -(barrier_gradient_s(r) - y_rows[r]);
      if (sk[r].lower) sigma_s[r] += vl[r] / (s[r] - gl[r]);
      if (sk[r].upper) sigma_s[r] += vu[r] / (gu[r] - s[r]);
    }
  }

  void set_shifts() {
    for (int i = 0; i < nv; ++i) diag[i] = sigma_x[i] + delta_w;
    for (int r = 0; r < nr; ++r) {
      if (is_free[r]) {
        row_d[r] = kInf;  // no constraint: its multiplier stays 0
        continue;
      }
      double D = delta_c;
      if (!is_eq[r]) D += 1.0 / (sigma_s[r] + delta_w);
      for (int k = att_first[r]; k < att_first[r + 1]; ++k) {
        const int a = att_list[k];
        D += 1.0 / (sigma_x[nv + a] + delta_w);
      }
      row_d[r] = D;
    }
  }

  /// The reduced right-hand side from r_x, r_s, r_dyn, r_row.
  void reduce_rhs() {
    for (int i = 0; i < nv; ++i) rhs.w[i] = r_x[i];
    for (int j = 0; j < nd; ++j) rhs.dyn[j] = r_dyn[j];
    for (int r = 0; r < nr; ++r) {
      double v = r_row[r];
      if (!is_eq[r] && std::isfinite(row_d[r])) v += r_s[r] / (sigma_s[r] + delta_w);
      for (int k = att_first[r]; k < att_first[r + 1]; ++k) {
        const int a = att_list[k];
        v -= att_sign[a] * r_x[nv + a] / (sigma_x[nv + a] + delta_w);
      }
      rhs.rows[r] = v;
    }
  }

  /// Solves the reduced system with iterative refinement; false when the
  /// residual stays too large (treated as a singular system).
  bool solve_refined() {
    const auto t0 = Clock::now();
    riccati.solve(rhs, &sol);
    ++res.solves;
    const double nrm_rhs = rhs.max_abs();
    double ratio = 0.0;
    for (int step = 0;; ++step) {
      qp->multiply(diag.data(), row_d.data(), sol, &prod);
      resid.w = rhs.w - prod.w;
      resid.dyn = rhs.dyn - prod.dyn;
      resid.rows = rhs.rows - prod.rows;
      // Rows without effect (D = inf) have no residual.
      for (int r = 0; r < nr; ++r) {
        if (!std::isfinite(row_d[r])) resid.rows[r] = 0.0;
      }
      const double nrm_res = resid.max_abs();
      const double nrm_sol = sol.max_abs();
      const double denom = std::min(nrm_sol, 1e6 * nrm_rhs) + nrm_rhs;
      const double new_ratio = denom > 0.0 ? nrm_res / denom : nrm_res;
      if (!std::isfinite(new_ratio)) {
        res.linear_solver_time_s += seconds_since(t0);
        return false;
      }
      if (step >= o.min_refinement_steps &&
          (new_ratio <= o.residual_ratio_max || step >= o.max_refinement_steps ||
           (step > 0 && new_ratio >= ratio))) {
        ratio = std::min(new_ratio, step > 0 ? ratio : new_ratio);
        break;
      }
      ratio = new_ratio;
      riccati.solve(resid, &corr);
      ++res.solves;
      sol.w += corr.w;
      sol.dyn += corr.dyn;
      sol.rows += corr.rows;
    }
    res.linear_solver_time_s += seconds_since(t0);
    return ratio <= o.residual_ratio_singular;
  }

  /// Recovers the full step from sol (the reduced solution) into (px, ps)
  /// and, with duals, the multiplier steps.
  void expand_step(double* px, double* ps, bool duals) {
    for (int i = 0; i < nv; ++i) px[i] = sol.w[i];
    for (int a = 0; a < na; ++a) {
      const int r = att_row[a];
      px[nv + a] = (r_x[nv + a] - att_sign[a] * sol.rows[r]) / (sigma_x[nv + a] + delta_w);
    }
    for (int r = 0; r < nr; ++r) {
      ps[r] = is_eq[r] || !std::isfinite(row_d[r])
                  ? 0.0
                  : (r_s[r] + sol.rows[r]) / (sigma_s[r] + delta_w);
    }
    if (!duals) return;
    for (int j = 0; j < nd; ++j) dy_dyn[j] = sol.dyn[j];
    for (int r = 0; r < nr; ++r) dy_rows[r] = std::isfinite(row_d[r]) ? sol.rows[r] : 0.0;
    for (int i = 0; i < n; ++i) {
      dzl[i] = xk[i].lower ? mu / (x[i] - xl[i]) - zl[i] - zl[i] / (x[i] - xl[i]) * px[i] : 0.0;
      dzu[i] = xk[i].upper ? mu / (xu[i] - x[i]) - zu[i] + zu[i] / (xu[i] - x[i]) * px[i] : 0.0;
    }
    for (int r = 0; r < nr; ++r) {
      dvl[r] = sk[r].lower ? mu / (s[r] - gl[r]) - vl[r] - vl[r] / (s[r] - gl[r]) * ps[r] : 0.0;
      dvu[r] = sk[r].upper ? mu / (gu[r] - s[r]) - vu[r] + vu[r] / (gu[r] - s[r]) * ps[r] : 0.0;
    }
  }

  /// Factorizes with Ipopt's inertia correction, from delta_w = delta_w_start
  /// (> 0 after a solve that refinement could not make accurate); false when
  /// it failed.
  bool factorize_with_correction(bool* regularized, double delta_w_start) {
    delta_w = delta_w_start;
    delta_c = 0.0;
    *regularized = delta_w_start > 0.0;
    for (int attempt = 0; attempt < 200; ++attempt) {
      set_shifts();
      const auto t0 = Clock::now();
      riccati.set_qp(*qp);
      const FactorStatus st = riccati.factorize(diag.data(), row_d.data());
      res.linear_solver_time_s += seconds_since(t0);
      ++res.factorizations;
      if (st == FactorStatus::kSuccess) {
        if (delta_w > 0.0) {
          delta_w_last = delta_w;
          *regularized = true;
        }
        return true;
      }
      if (st == FactorStatus::kNotFinite) return false;
      if (st == FactorStatus::kSingular && delta_c == 0.0) {
        delta_c = o.delta_c_bar * std::pow(mu, o.kappa_c);
        continue;
      }
      if (!increase_delta_w()) return false;
    }
    return false;
  }

  bool increase_delta_w() {
    if (delta_w == 0.0) {
      delta_w = delta_w_last == 0.0 ? o.delta_w0
                                    : std::max(o.delta_w_min, o.kappa_w_minus * delta_w_last);
    } else {
      delta_w *= delta_w_last == 0.0 ? o.kappa_w_plus_bar : o.kappa_w_plus;
    }
    return delta_w <= o.delta_w_max;
  }

  /// The search direction at the current iterate; false when no
  /// regularisation gives a usable system.
  bool compute_search_direction() {
    build_dual_rhs();
    for (int j = 0; j < nd; ++j) r_dyn[j] = -c_dyn[j];
    for (int r = 0; r < nr; ++r) r_row[r] = -primal_residual_row(r, d, s);
    bool regularized = false;
    double delta_w_start = 0.0;
    for (int attempt = 0; attempt < 60; ++attempt) {
      if (!factorize_with_correction(&regularized, delta_w_start)) return false;
      reduce_rhs();
      if (solve_refined()) break;
      // A residual that refinement cannot reduce: Ipopt treats the system as
      // singular and perturbs further, from the delta_w just used (the next
      // factorization starts there, it does not start again from 0).
      if (!increase_delta_w()) return false;
      delta_w_start = delta_w;
      if (attempt == 59) return false;
    }
    if (regularized) ++res.regularized_iterations;
    expand_step(dx.data(), ds.data(), true);
    return true;
  }

  // --- line search ------------------------------------------------------------

  double primal_fraction_to_boundary(const double* px, const double* ps) const {
    double alpha = 1.0;
    for (int i = 0; i < n; ++i) {
      if (xk[i].lower && px[i] < 0.0) alpha = std::min(alpha, -tau * (x[i] - xl[i]) / px[i]);
      if (xk[i].upper && px[i] > 0.0) alpha = std::min(alpha, tau * (xu[i] - x[i]) / px[i]);
    }
    for (int r = 0; r < nr; ++r) {
      if (sk[r].lower && ps[r] < 0.0) alpha = std::min(alpha, -tau * (s[r] - gl[r]) / ps[r]);
      if (sk[r].upper && ps[r] > 0.0) alpha = std::min(alpha, tau * (gu[r] - s[r]) / ps[r]);
    }
    return alpha;
  }

  double dual_fraction_to_boundary() const {
    double alpha = 1.0;
    auto cut = [&](double z, double dz) {
      if (dz < 0.0) alpha = std::min(alpha, -tau * z / dz);
    };
    for (int i = 0; i < n; ++i) {
      if (xk[i].lower) cut(zl[i], dzl[i]);
      if (xk[i].upper) cut(zu[i], dzu[i]);
    }
    for (int r = 0; r < nr; ++r) {
      if (sk[r].lower) cut(vl[r], dvl[r]);
      if (sk[r].upper) cut(vu[r], dvu[r]);
    }
    return alpha;
  }

  void set_trial(double alpha, const double* px, const double* ps) {
    for (int i = 0; i < n; ++i) x_t[i] = x[i] + alpha * px[i];
    for (int r = 0; r < nr; ++r) s_t[r] = is_eq[r] ? 0.0 : s[r] + alpha * ps[r];
  }

  double grad_barrier_dot_step() const {
    double g = 0.0;
    for (int i = 0; i < n; ++i) g += barrier_gradient_x(i) * dx[i];
    for (int r = 0; r < nr; ++r) {
      if (!is_eq[r]) g += barrier_gradient_s(r) * ds[r];
    }
    return g;
  }

  // Reference values of the current iterate for the acceptance tests.
  double ref_theta = 0.0, ref_phi = 0.0, ref_gbd = 0.0;
  int ls_trials = 0;
  char ls_char = ' ';
  double trial_theta = 0.0, trial_phi = 0.0;

  bool is_f_type(double alpha) const {
    return ref_gbd < 0.0 &&
           alpha * std::pow(-ref_gbd, o.s_phi) > o.delta * std::pow(ref_theta, o.s_theta);
  }
  bool armijo_holds(double alpha) const {
    return compare_le(trial_phi - ref_phi, o.eta_phi * alpha * ref_gbd, ref_phi);
  }
  bool acceptable_to_filter() const {
    for (const FilterEntry& e : filter) {
      if (!(trial_theta < e.theta || trial_phi < e.phi)) return false;
    }
    return true;
  }
  void augment_filter() {
    const FilterEntry entry{(1.0 - o.gamma_theta) * ref_theta, ref_phi - o.gamma_phi * ref_theta};
    // Drop entries the new one dominates.
    filter.erase(std::remove_if(filter.begin(), filter.end(),
                                [&](const FilterEntry& e) {
                                  return e.theta >= entry.theta && e.phi >= entry.phi;
                                }),
                 filter.end());
    if (filter.size() < filter.capacity()) filter.push_back(entry);
  }

  /// Ipopt's CheckAcceptabilityOfTrialPoint on the evaluated trial point.
  bool check_trial(double alpha_test) {
    trial_theta = theta_of(c_dyn_t, d_t, s_t);
    trial_phi = barrier_of(f_t, x_t, s_t);
    if (!std::isfinite(trial_phi) || !std::isfinite(trial_theta)) return false;
    if (trial_theta > theta_max) return false;
    if (trial_phi - ref_phi > 0.0) {
      const double basval = std::abs(ref_phi) > 10.0 ? std::log10(std::abs(ref_phi)) : 1.0;
      if (std::log10(trial_phi - ref_phi) > o.obj_max_inc + basval) return false;
    }
    bool accept;
    if (alpha_test > 0.0 && is_f_type(alpha_test) && ref_theta <= theta_min) {
      accept = armijo_holds(alpha_test);
    } else {
      accept = compare_le(trial_theta, (1.0 - o.gamma_theta) * ref_theta, ref_theta) ||
               compare_le(trial_phi - ref_phi, -o.gamma_phi * ref_theta, ref_phi);
    }
    return accept && acceptable_to_filter();
  }

  double alpha_min() const {
    double a = o.gamma_theta;
    if (ref_gbd < 0.0) {
      a = std::min(o.gamma_theta, o.gamma_phi * ref_theta / (-ref_gbd));
      if (ref_theta <= theta_min) {
        a = std::min(a, o.delta * std::pow(ref_theta, o.s_theta) / std::pow(-ref_gbd, o.s_phi));
      }
    }
    return o.alpha_min_frac * a;
  }

  /// Second-order corrections after the rejected first trial (3.6).
  bool try_soc(double alpha_test, double* alpha_out) {
    if (o.max_soc == 0) return false;
    for (int j = 0; j < nd; ++j) c_soc[j] = c_dyn[j];
    for (int r = 0; r < nr; ++r) dms_soc[r] = primal_residual_row(r, d, s);
    double alpha_soc = *alpha_out;
    double theta_old = 0.0;
    double theta_trial = trial_theta;
    for (int count = 0; count < o.max_soc; ++count) {
      if (count > 0 && theta_trial > o.kappa_soc * theta_old) break;
      theta_old = theta_trial;
      for (int j = 0; j < nd; ++j) c_soc[j] = alpha_soc * c_soc[j] + c_dyn_t[j];
      for (int r = 0; r < nr; ++r) {
        dms_soc[r] = alpha_soc * dms_soc[r] + primal_residual_row(r, d_t, s_t);
      }
      for (int j = 0; j < nd; ++j) r_dyn[j] = -c_soc[j];
      for (int r = 0; r < nr; ++r) r_row[r] = -dms_soc[r];
      reduce_rhs();
      const auto t0 = Clock::now();
      riccati.solve(rhs, &sol);
      ++res.solves;
      res.linear_solver_time_s += seconds_since(t0);
      expand_step(dx_soc.data(), ds_soc.data(), false);
      alpha_soc = primal_fraction_to_boundary(dx_soc.data(), ds_soc.data());
      set_trial(alpha_soc, dx_soc.data(), ds_soc.data());
      if (eval_trial() && check_trial(alpha_test)) {
        *alpha_out = alpha_soc;
        std::copy(dx_soc.begin(), dx_soc.end(), dx.begin());
        std::copy(ds_soc.begin(), ds_soc.end(), ds.begin());
        ++res.soc_steps;
        return true;
      }
      theta_trial = theta_of(c_dyn_t, d_t, s_t);
    }
    return false;
  }

  /// Ipopt's soft restoration step: the full fraction-to-boundary step for
  /// primal and dual variables, accepted when the original filter accepts it
  /// or when it reduces the primal-dual error by soft_resto_factor. The
  /// trial's derivatives are evaluated for that error (and kept if accepted).
  bool try_soft_resto(bool* satisfies_filter, double* alpha_primal, double* alpha_dual) {
    *satisfies_filter = false;
    derivatives_at_trial = false;
    const double ap = primal_fraction_to_boundary(dx.data(), ds.data());
    const double ad = dual_fraction_to_boundary();
    const double alpha = std::min(ap, ad);
    set_trial(alpha, dx.data(), ds.data());
    if (!eval_trial()) return false;
    *alpha_primal = alpha;
    *alpha_dual = alpha;
    if (check_trial(0.0)) {
      *satisfies_filter = true;
      return true;
    }
    const double current = pd_error(x, s, lag_x, y_rows, zl, zu, vl, vu, c_dyn, d);
    for (int j = 0; j < nd; ++j) y_dyn_t[j] = y_dyn[j] + alpha * dy_dyn[j];
    for (int r = 0; r < nr; ++r) y_rows_t[r] = y_rows[r] + alpha * dy_rows[r];
    for (int i = 0; i < n; ++i) {
      zl_t[i] = zl[i] + alpha * dzl[i];
      zu_t[i] = zu[i] + alpha * dzu[i];
    }
    for (int r = 0; r < nr; ++r) {
      vl_t[r] = vl[r] + alpha * dvl[r];
      vu_t[r] = vu[r] + alpha * dvu[r];
    }
    const auto t0 = Clock::now();
    qp->set_zero();
    double fu = 0.0;
    const bool ok = problem.eval_all(x_t.data(), sf, y_dyn_t.data(), y_rows_t.data(), &fu,
                                     grad_t.data(), c_dyn_t.data(), g_t.data(), qp);
    res.derivative_time_s += seconds_since(t0);
    ++res.derivative_evaluations;
    if (!ok) return false;
    for (double& g : grad_t) g *= sf;
    derivatives_at_trial = true;
    for (int i = 0; i < n; ++i) lag_t[i] = grad_t[i] - zl_t[i] + zu_t[i];
    qp->add_jacobian_transpose(y_dyn_t.data(), y_rows_t.data(), lag_t.data());
    for (int a = 0; a < na; ++a) lag_t[nv + a] += att_sign[a] * y_rows_t[att_row[a]];
    const double trial = pd_error(x_t, s_t, lag_t, y_rows_t, zl_t, zu_t, vl_t, vu_t, c_dyn_t, d_t);
    return trial <= o.soft_resto_factor * current;
  }

  /// Ipopt's primal-dual system error of the barrier problem: 1-norms of
  /// the dual residual, the (scaled) primal residual and complementarity - mu.
  double pd_error(const std::vector<double>& xv, const std::vector<double>& sv,
                  const std::vector<double>& lag, const std::vector<double>& yr,
                  const std::vector<double>& zlv, const std::vector<double>& zuv,
                  const std::vector<double>& vlv, const std::vector<double>& vuv,
                  const std::vector<double>& cv, const std::vector<double>& dv) const {
    double e = 0.0;
    for (int i = 0; i < n; ++i) e += std::abs(lag[i]);
    for (int r = 0; r < nr; ++r) {
      if (!is_eq[r] && !is_free[r]) e += std::abs((-yr[r] - vlv[r] + vuv[r]) / s_rows[r]);
    }
    for (int j = 0; j < nd; ++j) e += std::abs(cv[j]) * s_dyn[j];
    for (int r = 0; r < nr; ++r) e += std::abs(primal_residual_row(r, dv, sv)) * s_rows[r];
    for (int i = 0; i < n; ++i) {
      if (xk[i].lower) e += std::abs((xv[i] - xl[i]) * zlv[i] - mu);
      if (xk[i].upper) e += std::abs((xu[i] - xv[i]) * zuv[i] - mu);
    }
    for (int r = 0; r < nr; ++r) {
      if (sk[r].lower) e += std::abs((sv[r] - gl[r]) * vlv[r] - mu);
      if (sk[r].upper) e += std::abs((gu[r] - sv[r]) * vuv[r] - mu);
    }
    return e;
  }

  bool detect_tiny_step() const {
    for (int i = 0; i < n; ++i) {
      if (std::abs(dx[i]) / (1.0 + std::abs(x[i])) > o.tiny_step_tol) return false;
    }
    for (int r = 0; r < nr; ++r) {
      if (!is_eq[r] && std::abs(ds[r]) / (1.0 + std::abs(s[r])) > o.tiny_step_tol) return false;
    }
    double ymax = 0.0, dymax = 0.0;
    for (int j = 0; j < nd; ++j) {
      ymax = std::max(ymax, std::abs(y_dyn[j]));
      dymax = std::max(dymax, std::abs(dy_dyn[j]));
    }
    for (int r = 0; r < nr; ++r) {
      ymax = std::max(ymax, std::abs(y_rows[r]));
      dymax = std::max(dymax, std::abs(dy_rows[r]));
    }
    if (dymax > o.tiny_step_y_tol * (1.0 + ymax)) return false;
    double pinf = 0.0;
    for (int j = 0; j < nd; ++j) pinf = std::max(pinf, std::abs(s_dyn[j] * c_dyn[j]));
    for (int r = 0; r < nr; ++r) {
      pinf = std::max(pinf, std::abs(s_rows[r] * primal_residual_row(r, d, s)));
    }
    return pinf <= 1e-4;
  }

  enum class StepOutcome { kAccepted, kRestoration };

  /// Ipopt's backtracking filter line search; on acceptance the trial
  /// point is in x_t, s_t (evaluated) and the step sizes are returned.
  StepOutcome line_search(double* alpha_primal, double* alpha_dual) {
    derivatives_at_trial = false;
    trial_derivatives = false;
    ls_trials = 0;
    ls_char = ' ';
    ref_theta = theta_of(c_dyn, d, s);
    ref_phi = barrier_of(f, x, s);
    ref_gbd = grad_barrier_dot_step();
    if (theta_max < 0.0) theta_max = o.theta_max_fact * std::max(1.0, ref_theta);
    if (theta_min < 0.0) theta_min = o.theta_min_fact * std::max(1.0, ref_theta);
    const double alpha_max = primal_fraction_to_boundary(dx.data(), ds.data());
    *alpha_dual = dual_fraction_to_boundary();
    if (in_soft_resto) {
      ++soft_resto_count;
      bool original = false;
      if (soft_resto_count <= o.max_soft_resto_iters &&
          try_soft_resto(&original, alpha_primal, alpha_dual)) {
        ++res.soft_restoration_steps;
        if (original) {
          in_soft_resto = false;
          soft_resto_count = 0;
        }
        return StepOutcome::kAccepted;
      }
      return StepOutcome::kRestoration;
    }
    tiny_step_flag = false;
    if (detect_tiny_step()) {
      set_trial(alpha_max, dx.data(), ds.data());
      if (eval_trial()) {
        trial_theta = theta_of(c_dyn_t, d_t, s_t);
        trial_phi = barrier_of(f_t, x_t, s_t);
        *alpha_primal = alpha_max;
        tiny_step_flag = true;
        return StepOutcome::kAccepted;
      }
    }
    const double amin = alpha_min();
    double alpha = alpha_max;
    bool accept = false;
    double alpha_test = alpha;
    for (int trial = 0;; ++trial) {
      ls_trials = trial + 1;
      alpha_test = alpha;
      set_trial(alpha, dx.data(), ds.data());
      const bool finite =
          trial == 0 && fuse_first_trial ? eval_trial_with_derivatives(alpha) : eval_trial();
      if (finite) accept = check_trial(alpha_test);
      if (accept) break;
      trial_derivatives = false;
      if (finite && trial == 0 && ref_theta <= trial_theta) {
        double a = alpha;
        if (try_soc(alpha_test, &a)) {
          alpha = a;
          accept = true;
          ls_char = 'S';
          break;
        }
      }
      alpha *= o.alpha_red_factor;
      if (alpha < amin) break;
    }
    // The next line search evaluates its first trial's derivatives with its
    // values when this one took its first trial (where the first trial is
    // rejected, the derivative pass would be wasted: values alone until a
    // first trial is taken again).
    fuse_first_trial = accept && ls_trials == 1 && ls_char == ' ';
    if (accept) {
      *alpha_primal = alpha;
      if (ls_char == ' ') ls_char = is_f_type(alpha_test) && armijo_holds(alpha_test) ? 'f' : 'h';
      if (!is_f_type(alpha_test) || !armijo_holds(alpha_test)) augment_filter();
      return StepOutcome::kAccepted;
    }
    // The line search failed: Ipopt's soft restoration phase.
    bool original = false;
    if (try_soft_resto(&original, alpha_primal, alpha_dual)) {
      ++res.soft_restoration_steps;
      ls_char = 's';
      in_soft_resto = !original;
      soft_resto_count = 0;
      return StepOutcome::kAccepted;
    }
    return StepOutcome::kRestoration;
  }

  void accept_trial(double alpha_primal, double alpha_dual) {
    std::swap(x, x_t);
    std::swap(s, s_t);
    f = f_t;
    std::swap(c_dyn, c_dyn_t);
    std::swap(g_rows, g_t);
    std::swap(d, d_t);
    for (int j = 0; j < nd; ++j) y_dyn[j] += alpha_primal * dy_dyn[j];
    for (int r = 0; r < nr; ++r) y_rows[r] += alpha_primal * dy_rows[r];
    // Bound multipliers with the kappa_sigma safeguard.
    auto safeguard = [&](double z, double dist) {
      const double lo = mu / (o.kappa_sigma * dist);
      const double hi = o.kappa_sigma * mu / dist;
      return std::max(std::min(z, hi), lo);
    };
    for (int i = 0; i < n; ++i) {
      if (xk[i].lower) zl[i] = safeguard(zl[i] + alpha_dual * dzl[i], x[i] - xl[i]);
      if (xk[i].upper) zu[i] = safeguard(zu[i] + alpha_dual * dzu[i], xu[i] - x[i]);
    }
    for (int r = 0; r < nr; ++r) {
      if (sk[r].lower) vl[r] = safeguard(vl[r] + alpha_dual * dvl[r], s[r] - gl[r]);
      if (sk[r].upper) vu[r] = safeguard(vu[r] + alpha_dual * dvu[r], gu[r] - s[r]);
    }
  }

  /// max |complementarity - mu| over every bound and slack.
  double complementarity_error(double mu_value) const {
    double c = 0.0;
    for (int i = 0; i < n; ++i) {
      if (xk[i].lower) c = std::max(c, std::abs((x[i] - xl[i]) * zl[i] - mu_value));
      if (xk[i].upper) c = std::max(c, std::abs((xu[i] - x[i]) * zu[i] - mu_value));
    }
    for (int r = 0; r < nr; ++r) {
      if (sk[r].lower) c = std::max(c, std::abs((s[r] - gl[r]) * vl[r] - mu_value));
      if (sk[r].upper) c = std::max(c, std::abs((gu[r] - s[r]) * vu[r] - mu_value));
    }
    return c;
  }

  /// The monotone barrier update (with the fast decrease) from the errors
  /// `e` of the current iterate at the current mu; false when a tiny step
  /// leaves nothing to decrease.
  bool update_mu(const Errors& e) {
    // Ipopt's floor: the termination tolerances (compl_inf_tol in scaled
    // units) over kappa_eps + 1 (Ipopt's mu_min gives way to it where they are
    // tighter, so that a tight compl_inf_tol can be met at all).
    const double mu_floor = std::min(o.tol, sf * o.compl_inf_tol) / (o.kappa_eps + 1.0);
    double barrier_error = e.barrier_error;
    bool tiny = tiny_step_flag;
    while (barrier_error <= o.kappa_eps * mu || tiny) {
      const double new_mu = std::max(mu_floor, std::min(o.kappa_mu * mu, std::pow(mu, o.theta_mu)));
      if (new_mu >= mu) {
        if (tiny) return false;
        break;
      }
      mu = new_mu;
      tau = std::max(o.tau_min, 1.0 - mu);
      filter.clear();
      theta_max = theta_min = -1.0;
      tiny = false;
      barrier_error = std::max({e.dual / e.sd, e.primal, complementarity_error(mu) / e.sc});
    }
    tiny_step_flag = false;
    return true;
  }

  void finish(IpmStatus status) {
    res.status = status;
    res.restoration_needed = status == IpmStatus::kRestorationNeeded;
    res.mu = mu;
    res.objective_scaling = sf;
  }

  IpmResult run() {
    res = IpmResult{};
    filter.clear();
    theta_max = theta_min = -1.0;
    delta_w_last = 0.0;
    in_soft_resto = false;
    soft_resto_count = 0;
    tiny_step_flag = false;
    acceptable_count = 0;
    fuse_first_trial = true;
    if (!initialize()) {
      finish(IpmStatus::kEvaluationError);
      return res;
    }
    for (;;) {
      compute_lagrangian_gradient();
      const Errors e = errors(mu);
      res.scaled_error = e.overall_error;
      res.dual_infeasibility = e.dual_unscaled;
      res.constraint_violation = e.primal_unscaled;
      res.complementarity = e.compl_unscaled;
      res.objective = f / sf;
      if (e.overall_error <= o.tol && e.dual_unscaled <= o.dual_inf_tol &&
          e.primal_unscaled <= o.constr_viol_tol && e.compl_unscaled <= o.compl_inf_tol) {
        finish(IpmStatus::kSuccess);
        return res;
      }
      if (e.overall_error <= o.acceptable_tol && e.dual_unscaled <= o.acceptable_dual_inf_tol &&
          e.primal_unscaled <= o.acceptable_constr_viol_tol &&
          e.compl_unscaled <= o.acceptable_compl_inf_tol) {
        if (++acceptable_count >= o.acceptable_iter && o.acceptable_iter > 0) {
          finish(IpmStatus::kAcceptable);
          return res;
        }
      } else {
        acceptable_count = 0;
      }
      if (res.iterations >= o.max_iterations) {
        finish(o.iterations_are_budget ? IpmStatus::kBudget : IpmStatus::kIterationLimit);
        return res;
      }
      if (seconds_since(o.start) > o.time_limit_s) {
        finish(IpmStatus::kBudget);
        return res;
      }
      double xmax = 0.0;
      for (double v : x) xmax = std::max(xmax, std::abs(v));
      if (xmax > 1e20) {
        finish(IpmStatus::kDiverging);
        return res;
      }
      if (!update_mu(e)) {
        finish(IpmStatus::kTinyStep);
        return res;
      }
      if (!compute_search_direction()) {
        finish(IpmStatus::kLinearSolverFailed);
        return res;
      }
      double alpha_primal = 0.0, alpha_dual = 0.0;
      if (line_search(&alpha_primal, &alpha_dual) == StepOutcome::kRestoration) {
        finish(IpmStatus::kRestorationNeeded);
        return res;
      }
      if (o.print_level > 0) {
        double dnorm = 0.0;
        for (int i = 0; i < n; ++i) dnorm = std::max(dnorm, std::abs(dx[i]));
        std::fprintf(stderr,
                     "riccati_ipm %3d %14.7e %8.2e %8.2e %5.1f %8.2e %5.1f %8.2e %8.2e%c %2d\n",
                     res.iterations, f / sf, e.primal, e.dual, std::log10(mu), dnorm,
                     delta_w > 0.0 ? std::log10(delta_w) : -99.0, alpha_dual, alpha_primal, ls_char,
                     ls_trials);
      }
      accept_trial(alpha_primal, alpha_dual);
      ++res.iterations;
      if (derivatives_at_trial) {
        // The soft restoration step evaluated them at this point already.
        std::swap(grad, grad_t);
        derivatives_at_trial = false;
        continue;
      }
      if (trial_derivatives) {
        // The line search's first trial, accepted: evaluated with them.
        std::swap(grad, grad_t);
        std::swap(qp, qp_next);
        trial_derivatives = false;
        continue;
      }
      if (!eval_current(sf)) {
        finish(IpmStatus::kEvaluationError);
        return res;
      }
    }
  }

  void export_solution(std::vector<double>* xo, std::vector<double>* yd, std::vector<double>* yr,
                       std::vector<double>* zlo, std::vector<double>* zuo) const {
    for (int i = 0; i < n; ++i) {
      double v = x[i];
      if (xk[i].lower) v = std::max(v, xl0[i]);
      if (xk[i].upper) v = std::min(v, xu0[i]);
      (*xo)[i] = v;
      (*zlo)[i] = zl[i] / sf;
      (*zuo)[i] = zu[i] / sf;
    }
    for (int j = 0; j < nd; ++j) (*yd)[j] = y_dyn[j] / sf;
    for (int r = 0; r < nr; ++r) (*yr)[r] = y_rows[r] / sf;
  }
};

template <int NU, int NX>
InteriorPoint<NU, NX>::InteriorPoint(TreeProblem<NU, NX>& problem, const IpmOptions& options)
    : impl_(std::make_unique<Impl>(problem, options)) {
  x_out_.assign(impl_->n, 0.0);
  y_dyn_out_.assign(impl_->nd, 0.0);
  y_rows_out_.assign(impl_->nr, 0.0);
  zl_out_.assign(impl_->n, 0.0);
  zu_out_.assign(impl_->n, 0.0);
}

template <int NU, int NX>
InteriorPoint<NU, NX>::~InteriorPoint() = default;

template <int NU, int NX>
void InteriorPoint<NU, NX>::set_options(const IpmOptions& options) {
  impl_->o = options;
  const size_t want = static_cast<size_t>(std::clamp(options.max_iterations + 2, 64, 4096));
  if (impl_->filter.capacity() < want) impl_->filter.reserve(want);
}

template <int NU, int NX>
IpmResult InteriorPoint<NU, NX>::run() {
  IpmResult r = impl_->run();
  impl_->export_solution(&x_out_, &y_dyn_out_, &y_rows_out_, &zl_out_, &zu_out_);
  return r;
}

template class InteriorPoint<3, 5>;
template class InteriorPoint<3, 7>;
template class InteriorPoint<Eigen::Dynamic, Eigen::Dynamic>;

}  // namespace dtmpc::riccati
