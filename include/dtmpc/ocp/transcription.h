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

#include "dtmpc/ocp/nlp.h"
#include "dtmpc/ocp/ocp_problem.h"

namespace dtmpc {

class OcpTranscription : public Nlp {
 public:
  /// The problem this transcription reads (it must outlive the transcription).
  virtual const OcpProblem& problem() const = 0;
  /// The plan at the last point the backend evaluated or finalized (the
  /// initial guess before any evaluation), states included.
  virtual Plan solution_plan() const = 0;
};

}  // namespace dtmpc
