#pragma once
// Each backend's iteration rate for the iterations budget mode
// (SolverOptions::budget_mode), measured from `dtmpc bench --only backends`
// rows: the backends run the same closed-loop cases one after the other in
// one run, so their times per iteration compare on the same machine under the
// same load, while the absolute times of a shared machine do not. The rate of
// backend b is the reference backend's rate (Ipopt's, IpoptOptions::
// iterations_per_s) times b's speed per iteration against the reference:
//   t_b,c         = median replan time / median iterations of b on case c [ms]
//                   (a replan's setup, derivatives and linear algebra included:
//                   the time budget covers all of it)
//   speed_b       = geometric mean over the cases c of t_ref,c / t_b,c
//   iterations_b  = reference_iterations_per_s * speed_b            [1/s]
// The defaults of the backends' iterations_per_s are these figures (rounded),
// docs/solvers.md "Iteration rates" has the table and the command.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dtmpc/eval/bench.h"

namespace dtmpc {

struct IterationRate {
  std::string backend;
  int cases = 0;                  ///< cases measured for both this backend and the reference
  double ms_per_iteration = 0.0;  ///< geometric mean over the cases of t_b,c [ms]
  double speed = 0.0;             ///< speed_b against the reference (1 for the reference)
  double iterations_per_s = 0.0;  ///< reference_iterations_per_s * speed [1/s]
};

/// The rates of every backend with rows labelled `label` in `rows` (in the
/// order the backends first appear), against `reference` ("ipopt"). Cases are
/// matched by scenario, model, N and M; a case counts only when both backends
/// have it with > 0 iterations and > 0 ms. Throws std::invalid_argument when
/// `reference` has no such row, when reference_iterations_per_s is not finite
/// and > 0, or when a backend shares no case with the reference.
std::vector<IterationRate> iteration_rates(const std::vector<BenchRow>& rows,
                                           double reference_iterations_per_s,
                                           const std::string& reference = "ipopt",
                                           const std::string& label = "backends_pair");

/// {reference, reference_iterations_per_s, label, rates: [{backend, cases,
///  ms_per_iteration, speed, iterations_per_s}]}.
nlohmann::json iteration_rates_json(const std::vector<IterationRate>& rates,
                                    double reference_iterations_per_s,
                                    const std::string& reference = "ipopt",
                                    const std::string& label = "backends_pair");

/// A Markdown table: backend, cases, ms per iteration, speed against the
/// reference, iterations per second, and the iteration budget of a 0.2 s replan
/// (floor(0.2 * rate)).
std::string iteration_rates_markdown(const std::vector<IterationRate>& rates);

}  // namespace dtmpc
