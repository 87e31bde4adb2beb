#pragma once
// The least-squares transcription of an OcpProblem, for Ceres.
//
// Variables: the multiple-shooting variables (free states and inputs, the
// shared segment once), without slacks; the Nlp view is the
// multiple-shooting NLP with soft rows listed as plain rows
// (MultipleShootingNlp::SoftRows::kHard). The least-squares form
// (least_squares_form()) is what Ceres minimises:
//   - every cost term w J(z) >= 0 as a value-type residual r = sqrt(2 w J),
//     so that 1/2 r^2 = w J exactly, with one of two Jacobians:
//       CostResiduals::kValue      the derivative of sqrt(2 w J), w dJ / r
//                                  (block Jets): a rank-one Gauss-Newton
//                                  model of J, which loses the curvature of
//                                  composite terms (J_comf and J_mpcc are
//                                  sums of squares);
//       CostResiduals::kCurvature  (default) the residual (sqrt(2 w J), 0..0)
//                                  whose Jacobian has that derivative as its
//                                  first row j1' and below it rows L' with
//                                  L L' = psd(w d^2 J - j1 j1'), from the
//                                  block's nested-Jet Hessian. Cost and
//                                  gradient J_r' r = w dJ stay exact; Ceres'
//                                  model then carries the block's curvature
//                                  (a Newton-like trust-region model). The
//                                  extra rows are not derivatives of a
//                                  residual function: Ceres only uses them in
//                                  its model and accepts steps by the cost.
//   - a cost block that declares a Cauchy branch (Block::cauchy_branch(),
//     ocp/block.h) split at that branch: above, the value-type residual of
//     the block itself; below, the residual r = min(0, z - split) under the
//     Cauchy loss with scale w loss_scale, which is the block's declared
//     value there. J_drive declares its J_asym branch below v_des
//     (drive_cost_cauchy_branch: w w_drive log(1 + (v - v_des)^2));
//   - every constraint term (h_dyn, g_acc, g_cnt, maneuver rows, g_crc,
//     g_chn) as a constraint block with its bounds; the soft rows
//     (ConstraintTerm::soft) as exact penalties with weight
//     OcpOptions::safety_slack_weight per unit of violation (the slack
//     formulation's minimisers, without slack variables).
// Variable bounds stay bounds (Ceres projects onto boxes). No formula is
// restated: every value and Jacobian comes from the OcpProblem's blocks and
// their declarations, the weights w_t from the weighted objective
// (ocp/weighted_cost.h).

#include "dtmpc/ocp/least_squares_form.h"
#include "dtmpc/ocp/multiple_shooting.h"
#include "dtmpc/ocp/transcription.h"

namespace dtmpc {

enum class CostResiduals { kCurvature, kValue };

class LeastSquaresOcpNlp final : public OcpTranscription {
 public:
  /// Keeps a reference to `problem`, which must outlive this object.
  explicit LeastSquaresOcpNlp(const OcpProblem& problem,
                              CostResiduals residuals = CostResiduals::kCurvature);

  std::string name() const override { return "least_squares"; }
  int num_variables() const override { return ms_.num_variables(); }
  int num_constraints() const override { return ms_.num_constraints(); }
  void get_bounds(double* x_l, double* x_u, double* g_l, double* g_u) const override {
    ms_.get_bounds(x_l, x_u, g_l, g_u);
  }
  void get_initial_guess(double* x) const override { ms_.get_initial_guess(x); }
  bool eval_f(const double* x, double* f) override { return ms_.eval_f(x, f); }
  bool eval_grad_f(const double* x, double* grad) override { return ms_.eval_grad_f(x, grad); }
  bool eval_g(const double* x, double* g) override { return ms_.eval_g(x, g); }
  const SparsityPattern& jacobian_pattern() const override { return ms_.jacobian_pattern(); }
  bool eval_jacobian(const double* x, double* values) override {
    return ms_.eval_jacobian(x, values);
  }
  const SparsityPattern& hessian_pattern() const override { return ms_.hessian_pattern(); }
  bool eval_hessian(const double* x, double sigma, const double* lambda, double* values) override {
    return ms_.eval_hessian(x, sigma, lambda, values);
  }
  void finalize(const double* x, const double* lambda, const double* z_l,
                const double* z_u) override {
    ms_.finalize(x, lambda, z_l, z_u);
  }
  const LeastSquaresForm* least_squares_form() const override { return &form_; }

  const OcpProblem& problem() const override { return problem_; }
  Plan solution_plan() const override { return ms_.solution_plan(); }

 private:
  const OcpProblem& problem_;
  MultipleShootingNlp ms_;
  LeastSquaresForm form_;
};

}  // namespace dtmpc
