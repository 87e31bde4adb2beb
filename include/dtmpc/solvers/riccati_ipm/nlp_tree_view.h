#pragma once
// Any Nlp (ocp/nlp.h) as a TreeProblem of one node: all variables are the
// root's controls (nx = 0), every constraint row a general row of the root
// (equalities stay equalities and are eliminated in the root's null space),
// the Hessian one dense block. The Riccati recursion then is a dense
// null-space factorization; this is the riccati_ipm backend's path for the
// shared test problems and any NLP without the OCP's tree structure.

#include <vector>

#include "dtmpc/ocp/nlp.h"
#include "dtmpc/solvers/riccati_ipm/tree_problem.h"

namespace dtmpc::riccati {

class NlpTreeView final : public TreeProblem<Eigen::Dynamic, Eigen::Dynamic> {
 public:
  /// Keeps a reference to `nlp`, which must outlive the view.
  explicit NlpTreeView(Nlp& nlp);

  const OcpTree& tree() const override { return tree_; }
  void bounds(double* x_l, double* x_u, double* g_l, double* g_u) const override;
  void initial_point(double* x) const override { nlp_.get_initial_guess(x); }
  bool initial_multipliers(double* y_dyn, double* y_rows, double* z_l, double* z_u) const override;
  bool eval_values(const double* x, double* f, double* dyn, double* rows) override;
  bool eval_all(const double* x, double obj_factor, const double* y_dyn, const double* y_rows,
                double* f, double* grad, double* dyn, double* rows,
                TreeQp<Eigen::Dynamic, Eigen::Dynamic>* qp) override;
  /// Hands the final point to the Nlp (Nlp::finalize).
  void finalize(const double* x, const double* y_rows, const double* z_l, const double* z_u);

 private:
  Nlp& nlp_;
  OcpTree tree_;
  std::vector<int> jac_entry_;  // per Jacobian nonzero: its entry in the tree's rows
  std::vector<double> jac_values_, hess_values_;
};

}  // namespace dtmpc::riccati
