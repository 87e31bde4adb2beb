#pragma once
// The condensed (single-shooting) transcription of an OcpProblem, for dense
// SQP backends (NLopt SLSQP).
//
// Variables: the free plan entries that no dynamics term determines (the
// inputs: the shared segment once, then every branch), then one slack per
// soft row. States are not variables: every dynamics term
//   out = x_{i+1} - Phi_i(x_i, u_i)                       (terms::Dynamics)
// whose x_{i+1} is free defines it by rollout, evaluated with x_{i+1} = 0 so
// that out = -Phi_i. Derivatives are exact forward sensitivities through the
// rollout: with the block Jacobian (ceres::Jet) D = d out / d(x_i, u_i),
//   d x_{i+1} / dp = -D_x d x_i / dp - D_u d u_i / dp.
// The dynamics hold by construction, so there are no equality rows (SLSQP
// misbehaves with redundant equalities).
//
// Rows: every other constraint term (g_acc, g_cnt, g_crc, g_chn, stop lines)
// with its bounds, and the finite bounds of the eliminated states (v >= 0)
// as rows on the rolled-out state. A soft row l <= g(z) <= u gets one slack
// s >= 0 with g - s <= u and g + s >= l (a second row when both bounds are
// finite) and the exact-penalty cost rho s (rho =
// OcpOptions::safety_slack_weight): the same minimisers as the
// multiple-shooting NLP's one slack per bound, with fewer variables (the
// dense method pays for every variable).
//
// No Hessian (eval_hessian returns false): SLSQP builds its own BFGS model.
// The Jacobian pattern is the structural one (a state depends on the inputs
// before it in its branch and the shared segment); values are dense inside.

#include <vector>

#include <Eigen/Core>

#include "dtmpc/ocp/transcription.h"
#include "dtmpc/ocp/weighted_cost.h"

namespace dtmpc {

class SingleShootingNlp final : public OcpTranscription {
 public:
  /// Keeps a reference to `problem`, which must outlive this object. Throws
  /// std::logic_error when a dynamics term is not of the form x_next - Phi
  /// or the terms are not in rollout order.
  ///
  /// The slack variables are scaled: variable t = slack_scale * s, so that
  /// the penalty gradient rho / slack_scale and the row coefficient
  /// 1 / slack_scale are balanced for a quasi-Newton method (SLSQP starts
  /// from an identity Hessian; with rho = 1e4 unscaled slacks stall its
  /// line search).
  explicit SingleShootingNlp(const OcpProblem& problem, double slack_scale = 1.0);

  std::string name() const override { return "single_shooting"; }
  int num_variables() const override { return num_inputs_ + num_slacks_; }
  int num_constraints() const override { return num_rows_; }
  void get_bounds(double* x_l, double* x_u, double* g_l, double* g_u) const override;
  void get_initial_guess(double* x) const override;
  bool eval_f(const double* x, double* f) override;
  bool eval_grad_f(const double* x, double* grad) override;
  bool eval_g(const double* x, double* g) override;
  const SparsityPattern& jacobian_pattern() const override { return jac_pattern_; }
  bool eval_jacobian(const double* x, double* values) override;
  const SparsityPattern& hessian_pattern() const override { return hess_pattern_; }
  bool eval_hessian(const double* x, double sigma, const double* lambda, double* values) override;
  void finalize(const double* x, const double* lambda, const double* z_l,
                const double* z_u) override;

  const OcpProblem& problem() const override { return problem_; }
  Plan solution_plan() const override { return problem_.to_plan(store_); }

  int num_inputs() const { return num_inputs_; }  ///< condensed variables (before the slacks)
  int num_states() const { return num_states_; }  ///< eliminated (rolled-out) variables

 private:
  // Decision variable of the OcpProblem -> its role here.
  struct VarRole {
    int input = -1;  // index among the condensed variables, or
    int state = -1;  // index among the eliminated states
  };
  struct Local {
    int input = -1;
    int state = -1;
  };
  struct DynamicsDef {
    int term;
    std::vector<Local> locals;  // roles of the block's locals (next-state locals: none)
    std::vector<int> next;      // local index of x_{i+1} component c
    std::vector<int> state;     // eliminated state of component c
  };
  struct RowRef {
    int term;
    int first_row;
    bool soft = false;
    std::vector<int> mirror_row;        // per output: row of its lower half, or -1
    std::vector<int> mirror_jac_begin;  // per output: its first Jacobian position
    std::vector<Local> locals;
    std::vector<int> cols;       // condensed inputs the rows depend on (sorted)
    std::vector<int> jac_begin;  // per output: first position in jac_pattern_
  };
  struct BoundRow {
    int state;
    int row;
    int jac_begin;
    double lower, upper;
  };

  void set_point(const double* x);
  void compute_sensitivities();
  void scatter_variable(int var, double value);
  /// dense += w * d(local)/dp for a block local.
  void accumulate(const Local& l, double w, double* dense) const;
  std::vector<int> depends(const std::vector<Local>& locals) const;

  const OcpProblem& problem_;
  WeightedCost cost_;  // the objective's terms with a free local
  int num_inputs_ = 0;
  int num_states_ = 0;
  int num_slacks_ = 0;
  int num_rows_ = 0;
  std::vector<VarRole> role_;   // per OcpProblem variable
  std::vector<int> input_var_;  // condensed index -> OcpProblem variable
  std::vector<int> state_var_;  // eliminated state -> OcpProblem variable
  std::vector<int> var_store_begin_, var_store_;
  std::vector<DynamicsDef> defs_;
  std::vector<RowRef> rows_;
  std::vector<BoundRow> bound_rows_;
  // Per slack j (condensed variable num_inputs_ + j): its row reference and
  // output; per entry of a slack in a row: row, sign, slack, Jacobian position.
  std::vector<int> slack_term_, slack_output_;
  std::vector<int> slack_entry_row_, slack_entry_slack_, slack_entry_jac_;
  std::vector<double> slack_entry_sign_;
  struct Mirror {
    int ref, output, slack;
  };
  std::vector<Mirror> mirrors_;  // two-sided soft rows: their lower halves
  double slack_scale_ = 1.0;
  std::vector<std::vector<int>> state_deps_;  // inputs each state depends on (sorted)
  // Per term of cost_: the roles of its locals.
  struct CostRef {
    std::vector<Local> locals;
  };
  std::vector<CostRef> cost_refs_;
  SparsityPattern jac_pattern_, hess_pattern_;
  std::vector<double> store_;
  std::vector<double> x_last_;
  bool have_point_ = false;
  bool have_sens_ = false;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> sens_;  // states x inputs
  std::vector<double> dense_;
  std::vector<double> initial_x_;
};

}  // namespace dtmpc
