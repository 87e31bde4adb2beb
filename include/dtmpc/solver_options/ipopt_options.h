#pragma once
// Ipopt-specific settings of the Ipopt backend (config key "ipopt"; plain
// data, the backend is made by solvers/backend_registry.h). The defaults are the ones
// measured fastest on dtmpc's replanning problems (docs/solvers.md): the
// monotone barrier strategy (fewer KKT solves per iteration than the
// adaptive one) and, on warm starts, a small initial barrier parameter.

#include <map>
#include <string>

namespace dtmpc {

struct IpoptOptions {
  /// Iterations per second of replan time [1/s] that converts a time budget
  /// into Ipopt's iteration budget in the iterations budget mode
  /// (SolverOptions::budget_mode): the reference rate every backend's is
  /// measured against, ~4 ms per Ipopt iteration of the default replan
  /// (kinematic, N = 60, two branches; setup, derivatives and MUMPS included)
  /// on the reference machine (docs/results.md: s_shape_two_groups, 17.7 ms
  /// median at 4 iterations). docs/solvers.md, "Iteration rates".
  double iterations_per_s = 250.0;
  std::string mu_strategy = "monotone";
  double cold_mu_init = 1e-1;
  double warm_mu_init = 1e-3;
  /// Warm starts (primal and dual) when the NLP provides multipliers.
  bool warm_start = true;
  double warm_bound_push = 1e-6;
  /// Without a multiplier warm start, Ipopt's least-squares estimate of the
  /// constraint multipliers can blow up when the dynamics are violated at the
  /// start; 0 disables the estimate (multipliers start at 0).
  double constr_mult_init_max = 0.0;
  double acceptable_tolerance = 1e-3;
  int acceptable_iterations = 5;
  double acceptable_constraint_tolerance = 1e-3;
  /// Ipopt's compl_inf_tol: the largest unscaled complementarity s_i z_i at
  /// termination, in units of the cost (z_i is the cost per unit of inequality
  /// i). An inequality with multiplier z_i then ends at most
  /// complementarity_tolerance / z_i inside its bound: loosening it makes a
  /// plan more conservative, never infeasible. Ipopt's default 1e-4 forced one
  /// or two extra barrier steps per replan (to mu ~1e-7) that changed the
  /// cost of a plan by < 0.1 %.
  double complementarity_tolerance = 1e-2;
  std::string nlp_scaling_method = "gradient-based";
  int mumps_mem_percent = 1000;
  int max_soc = 4;
  /// Measured on the two-branch kinematic problem (callgrind, instructions
  /// inside OptimizeTNLP): no mandatory iterative-refinement step (-13 %),
  /// no MUMPS scaling (-9 %), AMD ordering (-8 %); together -29 %.
  int min_refinement_steps = 0;
  int mumps_scaling = 0;
  int mumps_pivot_order = 0;
  /// MUMPS' node amalgamation KEEP(1) ("NEMIN", a number of pivots [-]) for
  /// the analysis of the KKT matrix; 0 keeps MUMPS' own (5). Ipopt 3.11 has
  /// no option for it: dtmpc's dmumps_c interposer sets it before each
  /// analysis (src/solvers/mumps_interposer.h) and redoes an analysis with
  /// MUMPS' default when the amalgamated one would need more than 4x its
  /// flops. 20 merges dtmpc's elimination trees of ~700 tiny fronts into
  /// ~250: -24 % instructions per factorization and -53 % per solve on
  /// s_shape_two_groups, same iterations and solutions; from ~24 on the
  /// amalgamation can cascade into dense fronts (docs/solvers.md).
  /// SolveSummary::mumps_node_amalgamation reports the value in effect.
  int mumps_node_amalgamation = 20;
  /// Print one line per MUMPS call to stderr: job, order, nonzeros, factor
  /// entries INFOG(9), flops RINFOG(3), tree nodes KEEP(28), KEEP(1), wall time.
  bool mumps_trace = false;
  /// An Ipopt options file (Ipopt's "name value" lines) read after dtmpc's
  /// settings, so it overrides them; relative paths are resolved against the
  /// working directory. Empty (the default): no file is read, not even a
  /// stray ./ipopt.opt, so runs do not depend on the working directory. A
  /// file that cannot be read fails the solve with kInvalidProblem (and the
  /// config loader rejects it).
  std::string options_file;
  /// Further raw Ipopt options, applied last (override everything above).
  std::map<std::string, std::string> string_options;
  std::map<std::string, double> numeric_options;
  std::map<std::string, int> integer_options;

  bool operator==(const IpoptOptions&) const = default;
};

}  // namespace dtmpc
