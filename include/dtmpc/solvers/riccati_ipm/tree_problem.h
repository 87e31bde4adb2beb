#pragma once
// What the interior-point loop (interior_point.h) needs of a problem on an
// OcpTree: the NLP
//   min f(x)  s.t.  h(x) = 0 (dynamics, one per state of every node),
//                   g_l <= g(x) + sum_a sign_a x_a <= g_u (general rows),
//                   x_l <= x <= x_u,
// over x = (w, a): the tree's variables w (OcpTree order) and "attached"
// variables a. An attached variable appears in exactly one general row,
// linearly with coefficient +-1, in f linearly and nowhere else (the
// exact-penalty slacks of soft rows, ocp/multiple_shooting.h); the linear
// algebra eliminates it analytically.
//
// The dynamics residual of node n is h_n = x_n - Phi_n(w_parent, u_n), so its
// Jacobian is [-A_n, -B_n, I] in the TreeQp convention (tree_qp.h); a problem
// whose dynamics do not have that form is not a TreeProblem.
//
// Implementations: OcpTreeView (ocp_tree_view.h; the decision-theoretic OCP)
// and NlpTreeView (nlp_tree_view.h; any Nlp as a one-node tree).

#include "dtmpc/solvers/riccati_ipm/tree_qp.h"

namespace dtmpc::riccati {

template <int NU, int NX>
class TreeProblem {
 public:
  virtual ~TreeProblem() = default;
  virtual const OcpTree& tree() const = 0;

  /// Attached variables a = 0..num_attached()-1: x index tree.num_vars() + a.
  virtual int num_attached() const { return 0; }
  virtual int attached_row(int /*a*/) const { return -1; }
  virtual double attached_sign(int /*a*/) const { return 0.0; }

  /// x_l, x_u over x (num_vars + num_attached), g_l, g_u over the general
  /// rows (g_l == g_u: an equality row); +-inf for no bound.
  virtual void bounds(double* x_l, double* x_u, double* g_l, double* g_u) const = 0;
  /// The starting point x.
  virtual void initial_point(double* x) const = 0;
  /// Warm-start multipliers, in the convention of the Lagrangian
  /// f + y_dyn^T h + y_rows^T (g + sum sign a) - z_l^T (x - x_l) + z_u^T (x - x_u)
  /// (z_l, z_u >= 0), if the problem has them.
  virtual bool initial_multipliers(double* /*y_dyn*/, double* /*y_rows*/, double* /*z_l*/,
                                   double* /*z_u*/) const {
    return false;
  }
  /// f, h (num_dyn) and g (num_rows, without the attached terms) at x.
  /// Returns false when a value is not finite.
  virtual bool eval_values(const double* x, double* f, double* dyn, double* rows) = 0;
  /// The values as eval_values and, in one pass, the gradient of f (over x),
  /// the Jacobians (A, B and the row entries of qp) and the Hessian blocks of
  /// obj_factor f + y_dyn^T h + y_rows^T g. Returns false when a number is
  /// not finite.
  virtual bool eval_all(const double* x, double obj_factor, const double* y_dyn,
                        const double* y_rows, double* f, double* grad, double* dyn, double* rows,
                        TreeQp<NU, NX>* qp) = 0;
};

}  // namespace dtmpc::riccati
