#include "dtmpc/solvers/riccati_ipm/nlp_tree_view.h"

#include <algorithm>
#include <cmath>

namespace dtmpc::riccati {

NlpTreeView::NlpTreeView(Nlp& nlp) : nlp_(nlp) {
  const int n = nlp.num_variables();
  const int m = nlp.num_constraints();
  const int root = tree_.add_node(-1, n, 0);
  std::vector<double> xl(n), xu(n), gl(m), gu(m);
  nlp.get_bounds(xl.data(), xu.data(), gl.data(), gu.data());
  const SparsityPattern& jp = nlp.jacobian_pattern();
  std::vector<std::vector<int>> cols(m);
  for (int k = 0; k < jp.nnz(); ++k) cols[jp.rows[k]].push_back(jp.cols[k]);
  std::vector<int> first_entry(m, 0);
  for (int r = 0; r < m; ++r) {
    std::sort(cols[r].begin(), cols[r].end());
    cols[r].erase(std::unique(cols[r].begin(), cols[r].end()), cols[r].end());
    const bool equality = std::isfinite(gl[r]) && gl[r] == gu[r];
    first_entry[r] = tree_.num_entries();
    tree_.add_row(root, equality, cols[r]);
  }
  tree_.finalize();
  jac_entry_.resize(jp.nnz());
  for (int k = 0; k < jp.nnz(); ++k) {
    const int r = jp.rows[k];
    const auto it = std::lower_bound(cols[r].begin(), cols[r].end(), jp.cols[k]);
    jac_entry_[k] = first_entry[r] + static_cast<int>(it - cols[r].begin());
  }
  jac_values_.assign(jp.nnz(), 0.0);
  hess_values_.assign(nlp.hessian_pattern().nnz(), 0.0);
}

void NlpTreeView::bounds(double* x_l, double* x_u, double* g_l, double* g_u) const {
  nlp_.get_bounds(x_l, x_u, g_l, g_u);
}

bool NlpTreeView::initial_multipliers(double* /*y_dyn*/, double* y_rows, double* z_l,
                                      double* z_u) const {
  return nlp_.get_initial_multipliers(y_rows, z_l, z_u);
}

bool NlpTreeView::eval_values(const double* x, double* f, double* /*dyn*/, double* rows) {
  return nlp_.eval_f(x, f) && nlp_.eval_g(x, rows);
}

bool NlpTreeView::eval_all(const double* x, double obj_factor, const double* /*y_dyn*/,
                           const double* y_rows, double* f, double* grad, double* /*dyn*/,
                           double* rows, TreeQp<Eigen::Dynamic, Eigen::Dynamic>* qp) {
  if (!nlp_.eval_f(x, f) || !nlp_.eval_g(x, rows) || !nlp_.eval_grad_f(x, grad)) return false;
  if (!nlp_.eval_jacobian(x, jac_values_.data())) return false;
  if (!nlp_.eval_hessian(x, obj_factor, y_rows, hess_values_.data())) return false;
  double* entries = qp->entries();
  for (size_t k = 0; k < jac_entry_.size(); ++k) entries[jac_entry_[k]] += jac_values_[k];
  auto& H = qp->block(0).H_cc;
  const SparsityPattern& hp = nlp_.hessian_pattern();
  for (int k = 0; k < hp.nnz(); ++k) {
    const int r = hp.rows[k], c = hp.cols[k];
    H(r, c) += hess_values_[k];
    if (r != c) H(c, r) += hess_values_[k];
  }
  return H.allFinite();
}

void NlpTreeView::finalize(const double* x, const double* y_rows, const double* z_l,
                           const double* z_u) {
  nlp_.finalize(x, y_rows, z_l, z_u);
}

}  // namespace dtmpc::riccati
