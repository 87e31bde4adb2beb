#pragma once
// The objective of equ:decision_theoretic_opt_probl, in one place.
//
// eq:parameters_homotopy_free_planning_cost weights the total cost of each
// maneuver's parameter vector by the maneuver preference:
//   J* = w_A J_total(p*_A) + w_B J_total(p*_B),
// and dtmpc allows M >= 1 branches: J* = sum_m w_m J_total(p*_m), with
// J_total = J_drive + J_comf + J_coll + J_mpcc (eq:cost_decision_theoretic,
// plus dtmpc's steering-rate regularisation) summed over the support points
// of p*_m. Every p*_m contains the pinned and shared segments (stages 0..2k,
// eq:parameters_homotopy_free_planning), so the sum is written term by term:
//   J* = sum_t w_t J_t(z_t),   w_t = w_m for a term of branch m,
//                              w_t = sum_m w_m = 1 for a term of the shared
//                              segment (one term stands for all branches),
// where J_t is one cost block (ocp/terms.h) and z_t its locals gathered from
// the plan storage (CostTerm::sources). The builder attaches w_t to each
// term (CostTerm::weight, from maneuver_weight()); WeightedCost gathers,
// evaluates and weights the terms for the evaluator and every transcription,
// so the weighted sum exists once. The exact-penalty cost of the slacks is
// not part of J*: each transcription adds its own.

#include <span>
#include <vector>

#include "dtmpc/ocp/block.h"
#include "dtmpc/ocp/ocp_problem.h"
#include "dtmpc/ocp/scene.h"

namespace dtmpc {

/// eq:parameters_homotopy_free_planning_cost — the maneuver weights w_m: the
/// branches' F_DT weights normalised to sum 1 (in branch order). Throws
/// std::invalid_argument naming the first branch whose weight is not > 0 and
/// finite (drop such branches before building the OCP).
std::vector<double> normalized_maneuver_weights(const std::vector<ManeuverBranch>& maneuvers);

/// w_t of a cost term on a support point of `branch`: w_branch, or 1 (the sum
/// of all w_m) for a term of the shared segment (branch -1).
inline double maneuver_weight(const std::vector<double>& weights, int branch) {
  return branch < 0 ? 1.0 : weights[branch];
}

/// eq:parameters_homotopy_free_planning_cost — the weighted maneuver cost
/// J* = sum_m w_m J_total(p*_m), as the sum sum_t w_t J_t(z_t) over a
/// selection of the cost terms of an OcpProblem, with its first and second
/// derivatives with respect to the locals z_t (each transcription maps those
/// to its own variables).
///
/// Evaluated at plan-storage values `store` (OcpProblem::storage_size()
/// entries). Keeps pointers into the problem, which must outlive it and keep
/// its cost terms.
class WeightedCost {
 public:
  enum class Terms {
    kAll,            ///< every term (as the static for_each_value, the evaluator's)
    kWithFreeLocal,  ///< terms that read a decision variable (the transcriptions)
    kFixed,          ///< the others: a constant every transcription leaves out
  };
  WeightedCost(const OcpProblem& problem, Terms terms);

  /// Number of selected terms; t below runs over 0..size()-1.
  int size() const { return static_cast<int>(entries_.size()); }
  /// The t-th selected term and its index in OcpProblem::costs.
  const CostTerm& term(int t) const { return problem_->costs[entries_[t].term]; }
  int term_index(int t) const { return entries_[t].term; }

  /// sum_t w_t J_t(z_t).
  double value(const double* store) const {
    double sum = 0.0;
    for_each_value(store, [&](int, double c) { sum += c; });
    return sum;
  }
  /// Calls f(t, w_t J_t(z_t)) for every selected term, in order.
  template <class F>
  void for_each_value(const double* store, F&& f) const {
    weighted_values(entries_, store, f);
  }
  /// The same over every cost term of `problem` (t indexes
  /// OcpProblem::costs), without building a selection: the evaluator's loop.
  template <class F>
  static void for_each_value(const OcpProblem& problem, const double* store, F&& f) {
    weighted_values(problem.costs, store, f);
  }
  /// grad[v] += w_t dJ_t/dz_j for every local j of every selected term that
  /// is decision variable v = OcpProblem::variable_id[source] (fixed locals
  /// add nothing): the gradient in the OcpProblem's own variables.
  void add_gradient(const double* store, double* grad) const {
    double z[kMaxBlockVars], out[1], jac[kMaxBlockVars];
    for (const Entry& e : entries_) {
      gather_locals(e.sources, store, z);
      e.block->jacobian(z, out, jac);
      const int* var = variables_.data() + e.first_variable;
      for (size_t j = 0; j < e.sources.size(); ++j) {
        if (var[j] >= 0) grad[var[j]] += e.weight * jac[j];
      }
    }
  }
  /// Calls f(t, g) for every selected term, g[j] = w_t dJ_t/dz_j for each of
  /// its K locals (duplicated and fixed locals included: the caller maps them).
  template <class F>
  void for_each_gradient(const double* store, F&& f) const {
    double z[kMaxBlockVars], out[1], jac[kMaxBlockVars];
    int t = 0;
    for (const Entry& e : entries_) {
      gather_locals(e.sources, store, z);
      e.block->jacobian(z, out, jac);
      for (size_t j = 0; j < e.sources.size(); ++j) jac[j] *= e.weight;
      f(t++, static_cast<const double*>(jac));
    }
  }
  /// Calls f(t, h) for every selected term with nonlinear locals, h the
  /// row-major KNL x KNL Hessian sigma w_t d^2 J_t / dz_nl^2 over the block's
  /// nonlinear locals (Block::nonlinear()); sigma is the NLP's objective factor.
  template <class F>
  void for_each_hessian(const double* store, double sigma, F&& f) const {
    double z[kMaxBlockVars], hess[kMaxBlockVars * kMaxBlockVars];
    int t = -1;
    for (const Entry& e : entries_) {
      ++t;
      if (e.block->num_nonlinear() == 0) continue;
      gather_locals(e.sources, store, z);
      const double w = sigma * e.weight;
      e.block->hessian(z, &w, hess);
      f(t, static_cast<const double*>(hess));
    }
  }

 private:
  // Range: of CostTerm or Entry, both with block, sources and weight.
  template <class Range, class F>
  static void weighted_values(const Range& terms, const double* store, F& f) {
    double z[kMaxBlockVars], out[1];
    int t = 0;
    for (const auto& e : terms) {
      gather_locals(e.sources, store, z);
      e.block->value(z, out);
      f(t++, e.weight * out[0]);
    }
  }

  struct Entry {
    const Block* block;
    std::span<const int> sources;
    double weight;       // w_t
    int term;            // index in OcpProblem::costs
    int first_variable;  // its locals' decision variables start here in variables_
  };
  const OcpProblem* problem_;
  std::vector<Entry> entries_;
  std::vector<int> variables_;  // OcpProblem::variable_id of each local, entry by entry
};

}  // namespace dtmpc
