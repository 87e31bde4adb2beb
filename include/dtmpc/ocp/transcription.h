#pragma once
// OcpTranscription: one OcpProblem written as an Nlp for one kind of
// backend, able to turn the backend's final point back into a Plan.
//
// Every backend solves the same OcpProblem, each in the transcription that
// suits it (Solver::transcribe):
//   MultipleShootingNlp  (ocp/multiple_shooting.h)  sparse, exact Hessian: Ipopt
//   SingleShootingNlp    (ocp/single_shooting.h)    dense, condensed inputs: NLopt SLSQP
//   LeastSquaresOcpNlp   (ocp/least_squares_ocp.h)  residual blocks: Ceres
// The planner only sees this interface; plans are judged by evaluate_plan()
// (ocp/evaluator.h), never by a transcription's own numbers.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dtmpc/ocp/nlp.h"
#include "dtmpc/ocp/ocp_problem.h"

namespace dtmpc {

/// The multipliers of a finished solve, keyed by what they belong to rather
/// than by NLP index, so the next replan (whose rows and variables differ)
/// can start from them shifted by the steps the horizon advanced.
struct DualWarmStart {
  struct Key {
    std::string label;  ///< ConstraintTerm::label
    int branch = -1;    ///< ConstraintTerm::branch (-1 shared)
    int stage = 0;      ///< support point i
    auto operator<=>(const Key&) const = default;
  };
  std::map<Key, std::vector<double>> row_lambda;  ///< one per output of the term
  std::map<Key, std::vector<double>> slack_z;     ///< lower-bound multipliers of its slacks
  std::vector<std::string> maneuver_names;        ///< per branch of the solved problem
  int num_steps = 0;
  int nx = 0;
  int nu = 0;
  /// Bound multipliers per plan-storage entry (0 for fixed entries).
  std::vector<double> storage_z_l, storage_z_u;
};

class OcpTranscription : public Nlp {
 public:
  /// The problem this transcription reads (it must outlive the transcription).
  virtual const OcpProblem& problem() const = 0;
  /// The plan at the last point the backend evaluated or finalized (the
  /// initial guess before any evaluation), states included.
  virtual Plan solution_plan() const = 0;
  /// The final multipliers, when this transcription keeps them.
  virtual std::optional<DualWarmStart> final_duals() const { return std::nullopt; }
  /// Starts the next solve's multipliers from `duals` of the previous replan,
  /// whose stage i + shift_steps is this problem's stage i; entries without a
  /// counterpart start at 0. Returns false when not supported or not applied.
  virtual bool start_duals_from(const DualWarmStart& /*duals*/, int /*shift_steps*/) {
    return false;
  }
};

}  // namespace dtmpc
