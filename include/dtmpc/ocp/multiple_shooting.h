#pragma once
// The sparse multiple-shooting transcription of an OcpProblem: decision
// variables are the free plan entries (states and inputs of the shared
// segment once, of every branch separately) plus one slack per soft safety
// row; h_dyn, g_acc, g_cnt, g_crc and g_chn are constraint rows. Exact
// first and second derivatives come from the blocks (Jets per support
// point), assembled into patterns that are computed once in the constructor.
//
// Soft rows l <= g(z) <= u become l <= g(z) - s_u + s_l <= u with slacks
// s_u, s_l >= 0 (one per finite bound) and the exact-penalty cost
// rho (s_u + s_l) (rho = OcpOptions::safety_slack_weight).

#include <vector>

#include "dtmpc/ocp/nlp.h"
#include "dtmpc/ocp/ocp_problem.h"
#include "dtmpc/ocp/transcription.h"
#include "dtmpc/ocp/weighted_cost.h"

namespace dtmpc {

class MultipleShootingNlp final : public OcpTranscription {
 public:
  enum class SoftRows { kSlack, kHard };
  /// Keeps a reference to `problem`, which must outlive this object.
  explicit MultipleShootingNlp(const OcpProblem& problem, SoftRows soft_rows = SoftRows::kSlack);

  std::string name() const override { return "multiple_shooting"; }
  int num_variables() const override { return num_vars_; }
  int num_constraints() const override { return num_rows_; }
  void get_bounds(double* x_l, double* x_u, double* g_l, double* g_u) const override;
  void get_initial_guess(double* x) const override;
  bool get_initial_multipliers(double* lambda, double* z_l, double* z_u) const override;
  bool eval_f(const double* x, double* f) override;
  bool eval_grad_f(const double* x, double* grad) override;
  bool eval_g(const double* x, double* g) override;
  const SparsityPattern& jacobian_pattern() const override { return jac_pattern_; }
  bool eval_jacobian(const double* x, double* values) override;
  /// Built on the first call (a backend that does not ask for it, such as
  /// riccati_ipm, does not pay for it).
  const SparsityPattern& hessian_pattern() const override {
    build_hessian_pattern();
    return hess_pattern_;
  }
  bool eval_hessian(const double* x, double sigma, const double* lambda, double* values) override;
  void finalize(const double* x, const double* lambda, const double* z_l,
                const double* z_u) override;

  std::optional<DualWarmStart> final_duals() const override;
  bool start_duals_from(const DualWarmStart& duals, int shift_steps) override;

  /// Sets multipliers to start from (sizes num_constraints / num_variables).
  void set_initial_multipliers(std::vector<double> lambda, std::vector<double> z_l,
                               std::vector<double> z_u);

  /// Plan-storage values at the final (or current) point.
  const std::vector<double>& storage() const { return store_; }
  const OcpProblem& problem() const override { return problem_; }
  Plan solution_plan() const override { return problem_.to_plan(store_); }
  const std::vector<double>& solution() const { return x_final_; }
  const std::vector<double>& solution_multipliers() const { return lambda_final_; }
  const std::vector<double>& solution_bound_multipliers_lower() const { return zl_final_; }
  const std::vector<double>& solution_bound_multipliers_upper() const { return zu_final_; }
  /// Largest slack of the soft rows at the final point.
  double max_slack() const;

  /// NLP row of output `r` of constraint term `t`, or -1 when the term has
  /// no decision variable (it is only evaluated by the evaluator).
  int row_of(int term, int r) const;
  /// NLP variable of plan-storage entry `offset`, or -1 when fixed.
  int variable_of_storage(int offset) const { return problem_.variable_id[offset]; }
  int first_slack() const { return problem_.num_variables; }
  /// The exact-penalty slacks: num_slacks() of them, NLP variables
  /// first_slack() + j; slack j enters row slack_row(j) with coefficient
  /// slack_sign(j) (-1 for the slack of the upper bound, +1 for the lower's)
  /// and the objective with safety_slack_weight.
  int num_slacks() const { return num_slacks_; }
  int slack_row(int j) const { return slack_row_[j]; }
  double slack_sign(int j) const { return slack_sign_[j]; }

 private:
  struct CostRef {              // per term of cost_
    std::vector<int> hess_pos;  // per (a, b) nonlinear pair, -1 when not stored
  };
  struct RowRef {
    int term;
    int first_row;
    int first_slack;  // -1 for hard rows
    int num_slacks = 0;
    bool soft = false;  // has slack variables
    std::vector<int> var;
    std::vector<int> jac_pos;  // per (output, local), -1 for fixed locals
    std::vector<int> hess_pos;
  };

  void set_point(const double* x);
  void build_hessian_pattern() const;

  const OcpProblem& problem_;
  WeightedCost cost_;  // the objective's terms with a free local
  int num_vars_ = 0;
  int num_rows_ = 0;
  int num_slacks_ = 0;
  std::vector<double> store_;
  std::vector<int> var_store_begin_, var_store_;  // CSR: variable -> storage offsets
  mutable std::vector<CostRef> cost_refs_;        // Hessian positions: build_hessian_pattern()
  mutable std::vector<RowRef> row_refs_;          // their hess_pos too
  std::vector<int> term_row_;                     // first row per constraint term or -1
  SparsityPattern jac_pattern_;
  mutable SparsityPattern hess_pattern_;
  mutable bool have_hessian_pattern_ = false;
  // Per slack variable: its row, its sign in that row (-1 upper, +1 lower
  // bound) and its Jacobian position.
  std::vector<int> slack_jac_pos_;
  std::vector<int> slack_row_;
  std::vector<int> slack_var_;
  std::vector<double> slack_sign_;
  std::vector<double> x_last_;
  bool have_point_ = false;
  std::vector<double> lambda0_, zl0_, zu0_;
  std::vector<double> x_final_, lambda_final_, zl_final_, zu_final_;
};

}  // namespace dtmpc
