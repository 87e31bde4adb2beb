#include "dtmpc/ocp/multiple_shooting.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <unordered_map>

namespace dtmpc {
namespace {

std::int64_t key(int r, int c) {
  return (static_cast<std::int64_t>(r) << 32) | static_cast<unsigned>(c);
}

}  // namespace

MultipleShootingNlp::MultipleShootingNlp(const OcpProblem& problem, SoftRows soft_rows)
    : problem_(problem), cost_(problem, WeightedCost::Terms::kWithFreeLocal) {
  const OcpProblem& p = problem_;
  num_vars_ = p.num_variables;
  store_ = p.storage;

  variable_storage_csr(p, &var_store_begin_, &var_store_);

  auto locals = [&](const std::vector<int>& sources) {
    std::vector<int> var(sources.size());
    bool any = false;
    for (size_t j = 0; j < sources.size(); ++j) {
      var[j] = p.variable_id[sources[j]];
      any = any || var[j] >= 0;
    }
    return std::make_pair(var, any);
  };

  term_row_.assign(p.constraints.size(), -1);
  int row = 0;
  int slack = 0;
  for (int t = 0; t < static_cast<int>(p.constraints.size()); ++t) {
    const ConstraintTerm& term = p.constraints[t];
    auto [var, any] = locals(term.sources);
    if (!any) continue;
    const int R = term.block->num_outputs();
    const int K = term.block->num_vars();
    const bool slacked = term.soft && soft_rows == SoftRows::kSlack;
    RowRef ref;
    ref.term = t;
    ref.first_row = row;
    ref.first_slack = slacked ? p.num_variables + slack : -1;
    ref.soft = slacked;
    ref.var = var;
    ref.jac_pos.assign(R * K, -1);
    for (int r = 0; r < R; ++r) {
      for (int j = 0; j < K; ++j) {
        if (var[j] < 0) continue;
        ref.jac_pos[r * K + j] = jac_pattern_.nnz();
        jac_pattern_.rows.push_back(row + r);
        jac_pattern_.cols.push_back(var[j]);
      }
      if (slacked) {
        // l <= g - s_up + s_lo <= u with s_up, s_lo >= 0; an infinite bound
        // needs no slack.
        for (int side = 0; side < 2; ++side) {
          if (!std::isfinite(side == 0 ? term.upper[r] : term.lower[r])) continue;
          slack_jac_pos_.push_back(jac_pattern_.nnz());
          slack_sign_.push_back(side == 0 ? -1.0 : 1.0);
          slack_var_.push_back(p.num_variables + slack);
          slack_row_.push_back(row + r);
          jac_pattern_.rows.push_back(row + r);
          jac_pattern_.cols.push_back(p.num_variables + slack);
          ++slack;
        }
      }
    }
    ref.num_slacks = slacked ? slack - (ref.first_slack - p.num_variables) : 0;
    term_row_[t] = row;
    row += R;
    row_refs_.push_back(std::move(ref));
  }
  num_rows_ = row;
  num_slacks_ = slack;
  num_vars_ = p.num_variables + slack;
  x_last_.assign(num_vars_, 0.0);
}

void MultipleShootingNlp::build_hessian_pattern() const {
  if (have_hessian_pattern_) return;
  const OcpProblem& p = problem_;
  std::unordered_map<std::int64_t, int> hess_map;
  auto hess_pos = [&](int r, int c) {
    const std::int64_t k = key(r, c);
    auto it = hess_map.find(k);
    if (it != hess_map.end()) return it->second;
    const int pos = hess_pattern_.nnz();
    hess_pattern_.rows.push_back(r);
    hess_pattern_.cols.push_back(c);
    hess_map.emplace(k, pos);
    return pos;
  };
  auto hessian_positions = [&](const Block& b, const std::vector<int>& var) {
    const int knl = b.num_nonlinear();
    std::vector<int> pos(knl * knl, -1);
    for (int a = 0; a < knl; ++a) {
      for (int c = 0; c < knl; ++c) {
        const int ga = var[b.nonlinear()[a]];
        const int gc = var[b.nonlinear()[c]];
        if (ga < 0 || gc < 0 || ga < gc) continue;
        pos[a * knl + c] = hess_pos(ga, gc);
      }
    }
    return pos;
  };
  auto free_vars = [&](const std::vector<int>& sources) {
    std::vector<int> var(sources.size());
    for (size_t j = 0; j < sources.size(); ++j) var[j] = p.variable_id[sources[j]];
    return var;
  };
  cost_refs_.clear();
  for (int t = 0; t < cost_.size(); ++t) {
    const CostTerm& term = cost_.term(t);
    cost_refs_.push_back({hessian_positions(*term.block, free_vars(term.sources))});
  }
  for (RowRef& ref : row_refs_) {
    ref.hess_pos = hessian_positions(*p.constraints[ref.term].block, ref.var);
  }
  have_hessian_pattern_ = true;
}

int MultipleShootingNlp::row_of(int term, int r) const {
  return term_row_[term] < 0 ? -1 : term_row_[term] + r;
}

void MultipleShootingNlp::get_bounds(double* x_l, double* x_u, double* g_l, double* g_u) const {
  const OcpProblem& p = problem_;
  for (int v = 0; v < p.num_variables; ++v) {
    x_l[v] = p.variable_lower[v];
    x_u[v] = p.variable_upper[v];
  }
  for (int s = 0; s < num_slacks_; ++s) {
    x_l[p.num_variables + s] = 0.0;
    x_u[p.num_variables + s] = kInfinity;
  }
  for (const RowRef& ref : row_refs_) {
    const ConstraintTerm& term = p.constraints[ref.term];
    for (int r = 0; r < term.block->num_outputs(); ++r) {
      g_l[ref.first_row + r] = term.lower[r];
      g_u[ref.first_row + r] = term.upper[r];
    }
  }
}

void MultipleShootingNlp::get_initial_guess(double* x) const {
  const OcpProblem& p = problem_;
  for (int v = 0; v < p.num_variables; ++v) {
    x[v] = p.storage[var_store_[var_store_begin_[v]]];
  }
  // Slacks start at the violation of the initial guess (feasible for the row).
  std::vector<double> g(num_rows_, 0.0);
  std::vector<int> row_term(num_rows_, -1);
  for (const RowRef& ref : row_refs_) {
    if (!ref.soft) continue;
    const ConstraintTerm& term = p.constraints[ref.term];
    double z[kMaxBlockVars];
    gather_locals(term.sources, p.storage.data(), z);
    term.block->value(z, g.data() + ref.first_row);
    for (int r = 0; r < term.block->num_outputs(); ++r) row_term[ref.first_row + r] = ref.term;
  }
  for (size_t j = 0; j < slack_var_.size(); ++j) {
    const int row = slack_row_[j];
    const ConstraintTerm& term = p.constraints[row_term[row]];
    const int r = row - term_row_[row_term[row]];
    const double viol = slack_sign_[j] < 0.0 ? g[row] - term.upper[r] : term.lower[r] - g[row];
    x[slack_var_[j]] = std::max(0.0, viol) + 1e-6;
  }
}

bool MultipleShootingNlp::get_initial_multipliers(double* lambda, double* z_l, double* z_u) const {
  if (lambda0_.empty()) return false;
  std::copy(lambda0_.begin(), lambda0_.end(), lambda);
  std::copy(zl0_.begin(), zl0_.end(), z_l);
  std::copy(zu0_.begin(), zu0_.end(), z_u);
  return true;
}

void MultipleShootingNlp::set_initial_multipliers(std::vector<double> lambda,
                                                  std::vector<double> z_l,
                                                  std::vector<double> z_u) {
  if (static_cast<int>(lambda.size()) != num_rows_ || static_cast<int>(z_l.size()) != num_vars_ ||
      static_cast<int>(z_u.size()) != num_vars_) {
    throw std::invalid_argument("set_initial_multipliers: size mismatch");
  }
  lambda0_ = std::move(lambda);
  zl0_ = std::move(z_l);
  zu0_ = std::move(z_u);
}

void MultipleShootingNlp::set_point(const double* x) {
  if (have_point_ && std::memcmp(x, x_last_.data(), sizeof(double) * num_vars_) == 0) return;
  std::memcpy(x_last_.data(), x, sizeof(double) * num_vars_);
  have_point_ = true;
  for (int v = 0; v < problem_.num_variables; ++v) {
    for (int j = var_store_begin_[v]; j < var_store_begin_[v + 1]; ++j)
      store_[var_store_[j]] = x[v];
  }
}

bool MultipleShootingNlp::eval_f(const double* x, double* f) {
  set_point(x);
  double sum = cost_.value(store_.data());
  const double rho = problem_.options.safety_slack_weight;
  for (int s = 0; s < num_slacks_; ++s) sum += rho * x[problem_.num_variables + s];
  *f = sum;
  return std::isfinite(sum);
}

bool MultipleShootingNlp::eval_grad_f(const double* x, double* grad) {
  set_point(x);
  std::fill(grad, grad + num_vars_, 0.0);
  cost_.add_gradient(store_.data(), grad);
  const double rho = problem_.options.safety_slack_weight;
  for (int s = 0; s < num_slacks_; ++s) grad[problem_.num_variables + s] = rho;
  for (int v = 0; v < num_vars_; ++v) {
    if (!std::isfinite(grad[v])) return false;
  }
  return true;
}

bool MultipleShootingNlp::eval_g(const double* x, double* g) {
  set_point(x);
  double z[kMaxBlockVars];
  bool ok = true;
  for (const RowRef& ref : row_refs_) {
    const ConstraintTerm& term = problem_.constraints[ref.term];
    gather_locals(term.sources, store_.data(), z);
    double* out = g + ref.first_row;
    term.block->value(z, out);
    for (int r = 0; r < term.block->num_outputs(); ++r) {
      ok = ok && std::isfinite(out[r]);
    }
  }
  for (size_t j = 0; j < slack_var_.size(); ++j)
    g[slack_row_[j]] += slack_sign_[j] * x[slack_var_[j]];
  return ok;
}

bool MultipleShootingNlp::eval_jacobian(const double* x, double* values) {
  set_point(x);
  double z[kMaxBlockVars], out[kMaxBlockOutputs], jac[kMaxBlockOutputs * kMaxBlockVars];
  bool ok = true;
  for (const RowRef& ref : row_refs_) {
    const ConstraintTerm& term = problem_.constraints[ref.term];
    gather_locals(term.sources, store_.data(), z);
    term.block->jacobian(z, out, jac);
    const int n = term.block->num_outputs() * term.block->num_vars();
    for (int e = 0; e < n; ++e) {
      if (ref.jac_pos[e] >= 0) {
        values[ref.jac_pos[e]] = jac[e];
        ok = ok && std::isfinite(jac[e]);
      }
    }
  }
  for (size_t j = 0; j < slack_jac_pos_.size(); ++j) values[slack_jac_pos_[j]] = slack_sign_[j];
  return ok;
}

bool MultipleShootingNlp::eval_hessian(const double* x, double sigma, const double* lambda,
                                       double* values) {
  build_hessian_pattern();
  set_point(x);
  std::fill(values, values + hess_pattern_.nnz(), 0.0);
  cost_.for_each_hessian(store_.data(), sigma, [&](int t, const double* hess) {
    const std::vector<int>& pos = cost_refs_[t].hess_pos;
    for (size_t e = 0; e < pos.size(); ++e) {
      if (pos[e] >= 0) values[pos[e]] += hess[e];
    }
  });
  double z[kMaxBlockVars], hess[kMaxBlockVars * kMaxBlockVars];
  for (const RowRef& ref : row_refs_) {
    const ConstraintTerm& term = problem_.constraints[ref.term];
    const int knl = term.block->num_nonlinear();
    if (knl == 0) continue;
    gather_locals(term.sources, store_.data(), z);
    term.block->hessian(z, lambda + ref.first_row, hess);
    for (int e = 0; e < knl * knl; ++e) {
      if (ref.hess_pos[e] >= 0) values[ref.hess_pos[e]] += hess[e];
    }
  }
  for (int e = 0; e < hess_pattern_.nnz(); ++e) {
    if (!std::isfinite(values[e])) return false;
  }
  return true;
}

void MultipleShootingNlp::finalize(const double* x, const double* lambda, const double* z_l,
                                   const double* z_u) {
  set_point(x);
  x_final_.assign(x, x + num_vars_);
  lambda_final_.assign(lambda, lambda + num_rows_);
  zl_final_.assign(z_l, z_l + num_vars_);
  zu_final_.assign(z_u, z_u + num_vars_);
}

std::optional<DualWarmStart> MultipleShootingNlp::final_duals() const {
  if (lambda_final_.empty()) return std::nullopt;
  const OcpProblem& p = problem_;
  DualWarmStart d;
  d.num_steps = p.layout.num_steps;
  d.nx = p.nx;
  d.nu = p.nu;
  d.maneuver_names = p.maneuver_names;
  for (const RowRef& ref : row_refs_) {
    const ConstraintTerm& term = p.constraints[ref.term];
    const DualWarmStart::Key key{term.label, term.branch, term.stage};
    const int R = term.block->num_outputs();
    d.row_lambda[key].assign(lambda_final_.begin() + ref.first_row,
                             lambda_final_.begin() + ref.first_row + R);
    if (ref.num_slacks > 0) {
      d.slack_z[key].assign(zl_final_.begin() + ref.first_slack,
                            zl_final_.begin() + ref.first_slack + ref.num_slacks);
    }
  }
  d.storage_z_l.assign(p.storage_size(), 0.0);
  d.storage_z_u.assign(p.storage_size(), 0.0);
  for (int o = 0; o < p.storage_size(); ++o) {
    const int v = p.variable_id[o];
    if (v < 0) continue;
    d.storage_z_l[o] = zl_final_[v];
    d.storage_z_u[o] = zu_final_[v];
  }
  return d;
}

bool MultipleShootingNlp::start_duals_from(const DualWarmStart& d, int shift) {
  const OcpProblem& p = problem_;
  const int N = p.layout.num_steps;
  if (d.num_steps != N || d.nx != p.nx || d.nu != p.nu || shift < 0) return false;
  const int old_branches = static_cast<int>(d.maneuver_names.size());
  // Branch of the old problem that carried the same maneuver (by name).
  auto old_branch = [&](int b) {
    if (b < 0) return -1;
    const std::string& name = p.maneuver_names[b];
    for (int j = 0; j < old_branches; ++j) {
      if (d.maneuver_names[j] == name) return j;
    }
    return std::min(b, old_branches - 1);
  };
  auto find = [&](const std::map<DualWarmStart::Key, std::vector<double>>& map,
                  const ConstraintTerm& t) -> const std::vector<double>* {
    const int stage = t.stage + shift;
    const int ob = old_branch(t.branch);
    // A stage that was branch-specific can be shared now and vice versa.
    for (int b : {ob, ob < 0 ? 0 : -1}) {
      auto it = map.find({t.label, b, stage});
      if (it != map.end()) return &it->second;
    }
    return nullptr;
  };
  // A shared row (stages k..2k) whose stage i + shift was branch-specific in
  // the old problem: summing the old branches' stationarity conditions at
  // that stage gives the shared one (the branch costs there carry the weights
  // w_m, which add up to the shared weight 1), so the shared multiplier starts
  // from the sum over the old branches, not from one branch's share of it.
  std::vector<double> branch_sum;
  auto find_row = [&](const ConstraintTerm& t) -> const std::vector<double>* {
    if (t.branch >= 0) return find(d.row_lambda, t);
    const int stage = t.stage + shift;
    if (auto it = d.row_lambda.find({t.label, -1, stage}); it != d.row_lambda.end()) {
      return &it->second;
    }
    bool any = false;
    for (int j = 0; j < old_branches; ++j) {
      auto it = d.row_lambda.find({t.label, j, stage});
      if (it == d.row_lambda.end()) continue;
      if (!any) branch_sum.assign(it->second.size(), 0.0);
      if (it->second.size() != branch_sum.size()) return nullptr;
      for (size_t r = 0; r < branch_sum.size(); ++r) branch_sum[r] += it->second[r];
      any = true;
    }
    return any ? &branch_sum : nullptr;
  };
  std::vector<double> lambda(num_rows_, 0.0), z_l(num_vars_, 0.0), z_u(num_vars_, 0.0);
  const double rho = p.options.safety_slack_weight;
  for (const RowRef& ref : row_refs_) {
    const ConstraintTerm& term = p.constraints[ref.term];
    const int R = term.block->num_outputs();
    if (const auto* l = find_row(term); l != nullptr && static_cast<int>(l->size()) == R) {
      std::copy(l->begin(), l->end(), lambda.begin() + ref.first_row);
    }
    if (ref.num_slacks > 0) {
      // A slack's multiplier does not scale with the branch weights (its
      // penalty rho is unweighted): copied only from the same kind of row.
      const std::vector<double>* z = nullptr;
      if (term.branch >= 0) {
        z = find(d.slack_z, term);
      } else if (auto it = d.slack_z.find({term.label, -1, term.stage + shift});
                 it != d.slack_z.end()) {
        z = &it->second;
      }
      if (z != nullptr && static_cast<int>(z->size()) == ref.num_slacks) {
        std::copy(z->begin(), z->end(), z_l.begin() + ref.first_slack);
      } else {
        // No slack counterpart (a row that was hard or absent at stage
        // i + shift: g_cnt at 2k + 4..2k + 5, g_crc and g_chn at k + 1..2k):
        // start from the slack's stationarity rho + sign lambda - z = 0
        // (z = rho for an inactive row) instead of 0, which the solver's
        // central-path lift only raises to mu / s = 1e3 (a dual infeasibility
        // of 9e3 in every replan).
        const int first = ref.first_slack - p.num_variables;
        for (int j = first; j < first + ref.num_slacks; ++j) {
          z_l[slack_var_[j]] = std::max(0.0, rho + slack_sign_[j] * lambda[slack_row_[j]]);
        }
      }
    }
  }
  // Bound multipliers: storage entry (branch b, stage i) <- old (b', i + shift);
  // a shared variable whose old stage was branch-specific takes the sum over
  // the old branches (as the shared rows above).
  const int stride = p.branch_stride();
  const int states = (N + 1) * p.nx;
  const int old_size = static_cast<int>(d.storage_z_l.size());
  for (int o = 0; o < p.storage_size(); ++o) {
    const int v = p.variable_id[o];
    if (v < 0) continue;
    const int b = o / stride;
    const int r = o % stride;
    const int ob = std::max(0, old_branch(b));
    int old_r = -1;
    bool newly_shared = false;
    if (r < states) {
      const int i = r / p.nx;
      if (i + shift <= N) old_r = (i + shift) * p.nx + r % p.nx;
      newly_shared = p.layout.state_segment(i) == Segment::kShared &&
                     p.layout.state_segment(i + shift) == Segment::kBranch;
    } else {
      const int i = (r - states) / p.nu;
      if (i + shift < N) old_r = states + (i + shift) * p.nu + (r - states) % p.nu;
      newly_shared = p.layout.input_segment(i) == Segment::kShared &&
                     p.layout.input_segment(i + shift) == Segment::kBranch;
    }
    if (old_r < 0) continue;
    if (newly_shared) {
      if (b != 0) continue;  // one sum per shared variable
      z_l[v] = z_u[v] = 0.0;
      for (int j = 0; j < old_branches && j * stride + old_r < old_size; ++j) {
        z_l[v] += d.storage_z_l[j * stride + old_r];
        z_u[v] += d.storage_z_u[j * stride + old_r];
      }
      continue;
    }
    const int old_o = ob * stride + old_r;
    if (old_o >= old_size) continue;
    z_l[v] = d.storage_z_l[old_o];
    z_u[v] = d.storage_z_u[old_o];
  }
  set_initial_multipliers(std::move(lambda), std::move(z_l), std::move(z_u));
  return true;
}

double MultipleShootingNlp::max_slack() const {
  double m = 0.0;
  const std::vector<double>& x = x_final_.empty() ? x_last_ : x_final_;
  for (int s = 0; s < num_slacks_; ++s) m = std::max(m, x[problem_.num_variables + s]);
  return m;
}

}  // namespace dtmpc
