#pragma once
// The decision-theoretic OCP (an OcpProblem in its multiple-shooting
// transcription, ocp/multiple_shooting.h) as a TreeProblem: the tree of
// ocp_tree.h and a stage-wise evaluation of its blocks.
//
// The tree comes from the plan layout alone: every NLP variable is an input
// u_{i-1} or a state x_i of support point i, of the shared segment or of one
// branch (OcpProblem::variable_id and HorizonLayout), so node (i, branch)
// holds w = (u_{i-1}, x_i); its parent is (i - 1, branch), or (i - 1, shared)
// at the split. Every term of the problem is then assigned to the one node
// whose z = (w_parent, w_node) holds all of its free locals (J_comf at i reads
// x_i, a_{i-1} of the parent and u_i of the node: it belongs to node i + 1);
// h_dyn of stage i is node i + 1's dynamics (x_{i+1} with coefficient I,
// checked). A term that fits no node makes the constructor throw
// std::invalid_argument naming it: such a problem is not tree-structured.
// The exact-penalty slacks of the soft rows are the TreeProblem's attached
// variables.
//
// eval_all() evaluates each block once, with Block::evaluate (value,
// Jacobian and weighted Hessian in one nested-Jet pass), and writes the
// results straight into the node blocks of the TreeQp; eval_values() uses
// Block::value. The formulas are the blocks' (ocp/terms.h): this view only
// places their numbers.
//
// Bounds, the starting point, warm-start multipliers and the final point go
// through the MultipleShootingNlp, so the planner's warm start
// (OcpTranscription::start_duals_from, final_duals) and every check over the
// sparse NLP interface see the same problem.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "dtmpc/ocp/multiple_shooting.h"
#include "dtmpc/ocp/ocp_problem.h"
#include "dtmpc/solvers/riccati_ipm/tree_problem.h"

namespace dtmpc::riccati {

template <int NU, int NX>
class OcpTreeView final : public TreeProblem<NU, NX> {
 public:
  /// Builds the tree of `nlp`'s problem (both must outlive the view).
  /// Throws std::invalid_argument when the problem is not tree-structured
  /// or (fixed NU, NX) has other dimensions.
  explicit OcpTreeView(MultipleShootingNlp& nlp);

  /// Points the view at `nlp` when its problem has the same structure as
  /// the one the view was built for (the same plan layout and decision
  /// variables, the same terms over the same plan entries with blocks of the
  /// same shape, the same rows and slacks), as consecutive replans usually
  /// have: the tree, the maps and every buffer are kept and only the blocks,
  /// the plan values and the starting point are taken from `nlp`. Returns
  /// false (and changes nothing) when the structure differs. Reads nothing of
  /// the problem the view was built for (which may be gone).
  bool rebind(MultipleShootingNlp& nlp);

  const OcpTree& tree() const override { return tree_; }
  int num_attached() const override { return static_cast<int>(attached_row_.size()); }
  int attached_row(int a) const override { return attached_row_[a]; }
  double attached_sign(int a) const override { return attached_sign_[a]; }
  void bounds(double* x_l, double* x_u, double* g_l, double* g_u) const override;
  void initial_point(double* x) const override;
  bool initial_multipliers(double* y_dyn, double* y_rows, double* z_l, double* z_u) const override;
  bool eval_values(const double* x, double* f, double* dyn, double* rows) override;
  bool eval_all(const double* x, double obj_factor, const double* y_dyn, const double* y_rows,
                double* f, double* grad, double* dyn, double* rows, TreeQp<NU, NX>* qp) override;

  /// Hands the point (tree order, unscaled multipliers of TreeProblem's
  /// convention) to the transcription (MultipleShootingNlp::finalize) and
  /// writes it in the NLP's variable order to *x_nlp.
  void finalize(const double* x, const double* y_dyn, const double* y_rows, const double* z_l,
                const double* z_u, std::vector<double>* x_nlp);

  /// NLP variable of tree variable i (attached: the slack variable).
  int nlp_variable(int i) const { return nlp_of_x_[i]; }
  /// Where NLP row r is in the tree: a dynamics row (index into the tree's
  /// dynamics rows) or a general row (index into its general rows).
  bool nlp_row_is_dynamics(int r) const { return row_kind_[r] == 0; }
  int nlp_row_index(int r) const { return row_index_[r]; }

 private:
  enum class Kind { kCost, kDynamics, kRow };
  // The stored entries of a block's Hessian and Jacobian (the others, the
  // transposed H_cp entries, fixed locals and the dynamics' identity in
  // x_{i+1}, are not kept): where each goes and which entry q of the block's
  // output (row-major KNL x KNL Hessian, R x K Jacobian) it is.
  struct HessTarget {
    int which = -1;  // 0: H_cc, 1: H_cp, 2: H_pp
    int i = 0, j = 0;
    int q = 0;
  };
  struct JacTarget {
    int which = -1;  // dynamics: 0 B (u of the node), 1 A (parent); rows: 2 (entry index i)
    int i = 0;
    int q = 0;
  };
  struct TermEval {
    const Block* block = nullptr;
    const int* sources = nullptr;
    int K = 0, R = 0, KNL = 0;
    Kind kind = Kind::kCost;
    int node = 0;
    double weight = 1.0;  // cost: w_t
    int first_out = 0;    // first tree dynamics row / general row
    int source_term = 0;  // index in OcpProblem::costs or ::constraints
    int loc = 0;          // into loc_var_
    int hess = 0;         // into hess_: num_hess stored Hessian entries
    int jac = 0;          // into jac_: num_jac stored Jacobian entries
    int num_hess = 0, num_jac = 0;
  };

  // The addresses in one TreeQp of every Hessian and Jacobian entry (entries
  // that are not stored go to sink_).
  struct Binding {
    std::uint64_t qp = 0;  // TreeQp::id() of the bound one (0: none)
    std::vector<double*> hess, jac;
  };

  void set_point(const double* x);
  /// The binding of `qp`: one of the two kept (the interior-point loop
  /// alternates between two TreeQp), else the older one resolved anew.
  const Binding& binding_of(TreeQp<NU, NX>* qp);
  template <bool kDerivatives>
  bool evaluate(const double* x, double obj_factor, const double* y_dyn, const double* y_rows,
                double* f, double* grad, double* dyn, double* rows, const Binding* binding);

  MultipleShootingNlp* nlp_;
  const OcpProblem* problem_;
  // The structure the view was built for (rebind() compares against it).
  std::array<int, 7> fp_shape_{};  // nu, nx, N, k, M, NLP variables, NLP rows
  std::vector<int> fp_variable_id_, fp_sources_, fp_slacks_;
  std::vector<const int*> fp_nonlinear_;  // per term: Block::nonlinear(), the functor's kNonlinear
  OcpTree tree_;
  std::vector<TermEval> terms_;
  std::vector<int> loc_var_;  // per term local: tree variable, -1 fixed
  std::vector<HessTarget> hess_;
  std::vector<JacTarget> jac_;
  std::array<Binding, 2> bindings_;
  int next_binding_ = 0;  // the slot binding_of() fills next
  double sink_ = 0.0;
  std::vector<double> store_;
  std::vector<int> store_begin_, store_offsets_;  // CSR: tree variable -> storage offsets
  std::vector<int> nlp_of_x_;                     // tree x index -> NLP variable
  std::vector<int> x_of_nlp_;                     // NLP variable -> tree x index
  std::vector<int> row_kind_;                     // per NLP row: 0 dynamics, 1 general
  std::vector<int> row_index_;                    // per NLP row: tree dynamics or general index
  std::vector<int> attached_row_;
  std::vector<double> attached_sign_;
  double slack_weight_ = 0.0;
  std::vector<double> x0_;  // the starting point, tree order
  mutable std::vector<double> nlp_x_, nlp_xl_, nlp_xu_, nlp_gl_, nlp_gu_, nlp_lambda_;
};

extern template class OcpTreeView<3, 5>;
extern template class OcpTreeView<3, 7>;
extern template class OcpTreeView<Eigen::Dynamic, Eigen::Dynamic>;

}  // namespace dtmpc::riccati
