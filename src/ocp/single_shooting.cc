#include "dtmpc/ocp/single_shooting.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace dtmpc {
namespace {

std::vector<int> merge_sorted(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> out;
  out.reserve(a.size() + b.size());
  std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

}  // namespace

SingleShootingNlp::SingleShootingNlp(const OcpProblem& problem, double slack_scale)
    : problem_(problem),
      cost_(problem, WeightedCost::Terms::kWithFreeLocal),
      slack_scale_(slack_scale) {
  if (!(slack_scale > 0.0)) throw std::invalid_argument("single shooting: slack_scale must be > 0");
  const OcpProblem& p = problem_;
  store_ = p.storage;

  variable_storage_csr(p, &var_store_begin_, &var_store_);

  // 1. Dynamics terms that define a free x_{i+1}: its components become
  //    eliminated states, in rollout order.
  role_.assign(p.num_variables, VarRole{});
  std::vector<char> is_def(p.constraints.size(), 0);
  for (int t = 0; t < static_cast<int>(p.constraints.size()); ++t) {
    const ConstraintTerm& term = p.constraints[t];
    if (term.family != ConstraintFamily::kDynamics) continue;
    if (term.block->num_outputs() != p.nx) {
      throw std::logic_error("single shooting: dynamics term " + std::to_string(t) +
                             " does not have nx outputs");
    }
    const int sb = std::max(term.branch, 0);
    DynamicsDef def;
    def.term = t;
    int free = 0;
    for (int c = 0; c < p.nx; ++c) {
      const int off = p.state_offset(sb, term.stage + 1) + c;
      const auto it = std::find(term.sources.begin(), term.sources.end(), off);
      if (it == term.sources.end()) {
        throw std::logic_error("single shooting: dynamics term " + std::to_string(t) +
                               " does not read x_{i+1}");
      }
      def.next.push_back(static_cast<int>(it - term.sources.begin()));
      if (p.variable_id[off] >= 0) ++free;
    }
    if (free == 0) continue;  // a pinned step: evaluated by the evaluator only
    if (free != p.nx) {
      throw std::logic_error("single shooting: x_{i+1} of dynamics term " + std::to_string(t) +
                             " is partly fixed");
    }
    for (int c = 0; c < p.nx; ++c) {
      const int v = p.variable_id[term.sources[def.next[c]]];
      if (role_[v].state >= 0) {
        throw std::logic_error("single shooting: a state is defined by two dynamics terms");
      }
      role_[v].state = num_states_++;
      state_var_.push_back(v);
      def.state.push_back(role_[v].state);
    }
    is_def[t] = 1;
    defs_.push_back(std::move(def));
  }
  for (int v = 0; v < p.num_variables; ++v) {
    if (role_[v].state >= 0) continue;
    role_[v].input = num_inputs_++;
    input_var_.push_back(v);
  }
  auto local_of = [&](int source) {
    const int v = p.variable_id[source];
    Local l;
    if (v >= 0) {
      l.input = role_[v].input;
      l.state = role_[v].state;
    }
    return l;
  };

  // Locals of each definition; the states it reads must be defined earlier.
  state_deps_.assign(num_states_, {});
  for (DynamicsDef& def : defs_) {
    const ConstraintTerm& term = p.constraints[def.term];
    const int K = term.block->num_vars();
    def.locals.resize(K);
    std::vector<int> deps;
    for (int j = 0; j < K; ++j) {
      if (std::find(def.next.begin(), def.next.end(), j) != def.next.end()) continue;
      def.locals[j] = local_of(term.sources[j]);
      const Local& l = def.locals[j];
      if (l.state >= def.state.front()) {
        throw std::logic_error("single shooting: dynamics terms are not in rollout order");
      }
      if (l.input >= 0) deps = merge_sorted(deps, {l.input});
      if (l.state >= 0) deps = merge_sorted(deps, state_deps_[l.state]);
    }
    for (int s : def.state) state_deps_[s] = deps;
    // The block must be x_{i+1} - Phi: identity in the next-state locals.
    double z[kMaxBlockVars], out[kMaxBlockOutputs], jac[kMaxBlockOutputs * kMaxBlockVars];
    gather_locals(term.sources, store_.data(), z);
    term.block->jacobian(z, out, jac);
    for (int c = 0; c < p.nx; ++c) {
      for (int c2 = 0; c2 < p.nx; ++c2) {
        const double expect = c == c2 ? 1.0 : 0.0;
        if (std::abs(jac[c * K + def.next[c2]] - expect) > 1e-12) {
          throw std::logic_error("single shooting: dynamics term " + std::to_string(def.term) +
                                 " is not of the form x_{i+1} - Phi(x_i, u_i)");
        }
      }
    }
  }

  // 2. Rows: every other constraint term with a free local, then the finite
  //    bounds of the eliminated states.
  int row = 0;
  for (int t = 0; t < static_cast<int>(p.constraints.size()); ++t) {
    if (is_def[t]) continue;
    const ConstraintTerm& term = p.constraints[t];
    const int K = term.block->num_vars();
    const int R = term.block->num_outputs();
    RowRef ref;
    ref.term = t;
    ref.first_row = row;
    ref.locals.resize(K);
    bool any = false;
    for (int j = 0; j < K; ++j) {
      ref.locals[j] = local_of(term.sources[j]);
      const Local& l = ref.locals[j];
      if (l.input >= 0) ref.cols = merge_sorted(ref.cols, {l.input});
      if (l.state >= 0) ref.cols = merge_sorted(ref.cols, state_deps_[l.state]);
      any = any || l.input >= 0 || l.state >= 0;
    }
    if (!any) continue;
    ref.soft = term.soft;
    ref.mirror_row.assign(R, -1);
    ref.mirror_jac_begin.assign(R, -1);
    for (int r = 0; r < R; ++r) {
      ref.jac_begin.push_back(jac_pattern_.nnz());
      for (int c : ref.cols) {
        jac_pattern_.rows.push_back(row + r);
        jac_pattern_.cols.push_back(c);
      }
      if (!term.soft) continue;
      const bool lo = std::isfinite(term.lower[r]);
      const bool hi = std::isfinite(term.upper[r]);
      if (!lo && !hi) continue;
      // One slack s >= 0 per soft row: g - s <= u and g + s >= l (at most
      // one side is violated, so one slack carries the exact penalty).
      slack_term_.push_back(static_cast<int>(rows_.size()));
      slack_output_.push_back(r);
      const int j = num_slacks_++;
      if (hi || lo) {
        slack_entry_row_.push_back(row + r);
        slack_entry_sign_.push_back(hi ? -1.0 : 1.0);
        slack_entry_slack_.push_back(j);
        slack_entry_jac_.push_back(jac_pattern_.nnz());
        jac_pattern_.rows.push_back(row + r);
        jac_pattern_.cols.push_back(num_inputs_ + j);
      }
      if (lo && hi) mirrors_.push_back({static_cast<int>(rows_.size()), r, j});
    }
    row += R;
    rows_.push_back(std::move(ref));
  }
  // The lower halves of two-sided soft rows: g + s >= l.
  for (const Mirror& mr : mirrors_) {
    RowRef& ref = rows_[mr.ref];
    ref.mirror_row[mr.output] = row;
    ref.mirror_jac_begin[mr.output] = jac_pattern_.nnz();
    for (int c : ref.cols) {
      jac_pattern_.rows.push_back(row);
      jac_pattern_.cols.push_back(c);
    }
    slack_entry_row_.push_back(row);
    slack_entry_sign_.push_back(1.0);
    slack_entry_slack_.push_back(mr.slack);
    slack_entry_jac_.push_back(jac_pattern_.nnz());
    jac_pattern_.rows.push_back(row);
    jac_pattern_.cols.push_back(num_inputs_ + mr.slack);
    ++row;
  }
  for (int s = 0; s < num_states_; ++s) {
    const int v = state_var_[s];
    const double lo = p.variable_lower[v];
    const double hi = p.variable_upper[v];
    if (!std::isfinite(lo) && !std::isfinite(hi)) continue;
    BoundRow b{s, row, jac_pattern_.nnz(), lo, hi};
    for (int c : state_deps_[s]) {
      jac_pattern_.rows.push_back(row);
      jac_pattern_.cols.push_back(c);
    }
    bound_rows_.push_back(b);
    ++row;
  }
  num_rows_ = row;

  // 3. Costs with a free local (cost_), the roles of their locals.
  for (int t = 0; t < cost_.size(); ++t) {
    CostRef ref;
    for (int src : cost_.term(t).sources) ref.locals.push_back(local_of(src));
    cost_refs_.push_back(std::move(ref));
  }

  sens_.setZero(num_states_, num_inputs_);
  dense_.assign(num_inputs_, 0.0);
  x_last_.assign(num_inputs_ + num_slacks_, 0.0);

  // Initial point: the guess's inputs; slacks at the violation of their
  // rollout (feasible for the row).
  initial_x_.assign(num_inputs_ + num_slacks_, 0.0);
  for (int i = 0; i < num_inputs_; ++i) {
    initial_x_[i] = p.storage[var_store_[var_store_begin_[input_var_[i]]]];
  }
  set_point(initial_x_.data());
  for (int j = 0; j < num_slacks_; ++j) {
    const RowRef& ref = rows_[slack_term_[j]];
    const ConstraintTerm& term = p.constraints[ref.term];
    double z[kMaxBlockVars], out[kMaxBlockOutputs];
    gather_locals(term.sources, store_.data(), z);
    term.block->value(z, out);
    const int r = slack_output_[j];
    const double g = std::isfinite(out[r]) ? out[r] : 0.0;
    const double viol = std::max({0.0, g - term.upper[r], term.lower[r] - g});
    initial_x_[num_inputs_ + j] = slack_scale_ * (viol + 1e-6);
  }
  have_point_ = false;
}

void SingleShootingNlp::get_bounds(double* x_l, double* x_u, double* g_l, double* g_u) const {
  const OcpProblem& p = problem_;
  for (int i = 0; i < num_inputs_; ++i) {
    x_l[i] = p.variable_lower[input_var_[i]];
    x_u[i] = p.variable_upper[input_var_[i]];
  }
  for (int s = 0; s < num_slacks_; ++s) {
    x_l[num_inputs_ + s] = 0.0;
    x_u[num_inputs_ + s] = kInfinity;
  }
  for (const RowRef& ref : rows_) {
    const ConstraintTerm& term = p.constraints[ref.term];
    for (int r = 0; r < term.block->num_outputs(); ++r) {
      const bool mirrored = ref.mirror_row[r] >= 0;
      g_l[ref.first_row + r] = mirrored ? -kInfinity : term.lower[r];
      g_u[ref.first_row + r] = term.upper[r];
      if (mirrored) {
        g_l[ref.mirror_row[r]] = term.lower[r];
        g_u[ref.mirror_row[r]] = kInfinity;
      }
    }
  }
  for (const BoundRow& b : bound_rows_) {
    g_l[b.row] = b.lower;
    g_u[b.row] = b.upper;
  }
}

void SingleShootingNlp::get_initial_guess(double* x) const {
  std::copy(initial_x_.begin(), initial_x_.end(), x);
}

void SingleShootingNlp::scatter_variable(int var, double value) {
  for (int j = var_store_begin_[var]; j < var_store_begin_[var + 1]; ++j)
    store_[var_store_[j]] = value;
}

void SingleShootingNlp::set_point(const double* x) {
  const int n = num_variables();
  if (have_point_ && std::memcmp(x, x_last_.data(), sizeof(double) * n) == 0) return;
  std::memcpy(x_last_.data(), x, sizeof(double) * n);
  have_point_ = true;
  have_sens_ = false;
  for (int i = 0; i < num_inputs_; ++i) scatter_variable(input_var_[i], x[i]);
  double z[kMaxBlockVars], out[kMaxBlockOutputs];
  for (const DynamicsDef& def : defs_) {
    const ConstraintTerm& term = problem_.constraints[def.term];
    gather_locals(term.sources, store_.data(), z);
    for (int j : def.next) z[j] = 0.0;
    term.block->value(z, out);  // = -Phi(x_i, u_i)
    for (size_t c = 0; c < def.state.size(); ++c) {
      scatter_variable(state_var_[def.state[c]], -out[c]);
    }
  }
}

void SingleShootingNlp::accumulate(const Local& l, double w, double* dense) const {
  if (l.input >= 0) {
    dense[l.input] += w;
  } else if (l.state >= 0) {
    const double* row = sens_.data() + static_cast<std::ptrdiff_t>(l.state) * num_inputs_;
    for (int c : state_deps_[l.state]) dense[c] += w * row[c];
  }
}

void SingleShootingNlp::compute_sensitivities() {
  if (have_sens_) return;
  double z[kMaxBlockVars], out[kMaxBlockOutputs], jac[kMaxBlockOutputs * kMaxBlockVars];
  for (const DynamicsDef& def : defs_) {
    const ConstraintTerm& term = problem_.constraints[def.term];
    const int K = term.block->num_vars();
    gather_locals(term.sources, store_.data(), z);
    for (int j : def.next) z[j] = 0.0;
    term.block->jacobian(z, out, jac);
    for (size_t c = 0; c < def.state.size(); ++c) {
      double* row = sens_.data() + static_cast<std::ptrdiff_t>(def.state[c]) * num_inputs_;
      for (int col : state_deps_[def.state[c]]) row[col] = 0.0;
      for (int j = 0; j < K; ++j) {
        const double w = -jac[c * K + j];
        if (w != 0.0) accumulate(def.locals[j], w, row);
      }
    }
  }
  have_sens_ = true;
}

bool SingleShootingNlp::eval_f(const double* x, double* f) {
  set_point(x);
  double sum = cost_.value(store_.data());
  const double rho = problem_.options.safety_slack_weight / slack_scale_;
  for (int s = 0; s < num_slacks_; ++s) sum += rho * x[num_inputs_ + s];
  *f = sum;
  return std::isfinite(sum);
}

bool SingleShootingNlp::eval_grad_f(const double* x, double* grad) {
  set_point(x);
  compute_sensitivities();
  std::fill(grad, grad + num_variables(), 0.0);
  cost_.for_each_gradient(store_.data(), [&](int t, const double* g) {
    const std::vector<Local>& locals = cost_refs_[t].locals;
    for (size_t j = 0; j < locals.size(); ++j) {
      if (g[j] != 0.0) accumulate(locals[j], g[j], grad);
    }
  });
  const double rho = problem_.options.safety_slack_weight / slack_scale_;
  for (int s = 0; s < num_slacks_; ++s) grad[num_inputs_ + s] = rho;
  for (int v = 0; v < num_variables(); ++v) {
    if (!std::isfinite(grad[v])) return false;
  }
  return true;
}

bool SingleShootingNlp::eval_g(const double* x, double* g) {
  set_point(x);
  double z[kMaxBlockVars];
  bool ok = true;
  for (const RowRef& ref : rows_) {
    const ConstraintTerm& term = problem_.constraints[ref.term];
    gather_locals(term.sources, store_.data(), z);
    double* out = g + ref.first_row;
    term.block->value(z, out);
    for (int r = 0; r < term.block->num_outputs(); ++r) {
      ok = ok && std::isfinite(out[r]);
      if (ref.mirror_row[r] >= 0) g[ref.mirror_row[r]] = out[r];
    }
  }
  for (size_t e = 0; e < slack_entry_row_.size(); ++e) {
    g[slack_entry_row_[e]] +=
        slack_entry_sign_[e] * x[num_inputs_ + slack_entry_slack_[e]] / slack_scale_;
  }
  for (const BoundRow& b : bound_rows_) {
    const int v = state_var_[b.state];
    g[b.row] = store_[var_store_[var_store_begin_[v]]];
    ok = ok && std::isfinite(g[b.row]);
  }
  return ok;
}

bool SingleShootingNlp::eval_jacobian(const double* x, double* values) {
  set_point(x);
  compute_sensitivities();
  double z[kMaxBlockVars], out[kMaxBlockOutputs], jac[kMaxBlockOutputs * kMaxBlockVars];
  bool ok = true;
  for (const RowRef& ref : rows_) {
    const ConstraintTerm& term = problem_.constraints[ref.term];
    const int K = term.block->num_vars();
    gather_locals(term.sources, store_.data(), z);
    term.block->jacobian(z, out, jac);
    for (int r = 0; r < term.block->num_outputs(); ++r) {
      for (int j = 0; j < K; ++j) {
        if (jac[r * K + j] != 0.0) accumulate(ref.locals[j], jac[r * K + j], dense_.data());
      }
      double* v = values + ref.jac_begin[r];
      for (size_t q = 0; q < ref.cols.size(); ++q) {
        v[q] = dense_[ref.cols[q]];
        dense_[ref.cols[q]] = 0.0;
        ok = ok && std::isfinite(v[q]);
      }
      if (ref.mirror_jac_begin[r] >= 0) {
        std::copy(v, v + ref.cols.size(), values + ref.mirror_jac_begin[r]);
      }
    }
  }
  for (size_t e = 0; e < slack_entry_jac_.size(); ++e) {
    values[slack_entry_jac_[e]] = slack_entry_sign_[e] / slack_scale_;
  }
  for (const BoundRow& b : bound_rows_) {
    const double* row = sens_.data() + static_cast<std::ptrdiff_t>(b.state) * num_inputs_;
    const std::vector<int>& cols = state_deps_[b.state];
    for (size_t q = 0; q < cols.size(); ++q) {
      values[b.jac_begin + q] = row[cols[q]];
      ok = ok && std::isfinite(row[cols[q]]);
    }
  }
  return ok;
}

bool SingleShootingNlp::eval_hessian(const double*, double, const double*, double*) {
  return false;  // first-order transcription: SLSQP keeps its own BFGS model
}

void SingleShootingNlp::finalize(const double* x, const double*, const double*, const double*) {
  set_point(x);
}

}  // namespace dtmpc
