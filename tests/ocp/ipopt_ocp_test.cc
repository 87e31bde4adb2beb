// The multiple-shooting OCP solved by the Ipopt backend:
//  - a two-branch solve on a straight road with an obstacle converges, the
//    evaluator finds the solution feasible, Ipopt's objective equals the
//    evaluator's cost plus the slack penalty, and a warm re-solve from the
//    solution converges too;
//  - Ipopt's own derivative checker (derivative_test = second-order, i.e.
//    gradient, Jacobian and Hessian against Ipopt's finite differences),
//    an independent second check of tests/ocp/multiple_shooting_test.cc,
//    reports no error on the rich curved-route scene.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/ocp/evaluator.h"
#include "dtmpc/ocp/multiple_shooting.h"
#include "dtmpc/solver_options/ipopt_options.h"
#include "dtmpc/solvers/solver.h"

#include "ocp/ocp_test_util.h"
#include <unistd.h>

namespace dtmpc {
namespace {

TEST(IpoptOcp, StraightRoadTwoBranchesSolvesFeasiblyAndWarmStarts) {
  OcpOptions o;
  OcpScene scene;
  scene.route = testing::straight_route();
  scene.speed_limit_mps = 13.89;
  scene.maneuvers = {{"a", 0.5, {}, std::nullopt}, {"b", 0.5, {}, std::nullopt}};
  const int N = o.num_steps;
  scene.objects.push_back(testing::static_object(*scene.route, "obs", 40.0, 0.5, N));
  scene.maneuvers[0].cost_objects = {0};
  scene.safety_objects = {0};
  OcpInitialState init;
  init.x0 = {0, 0, 0, 10, 0};
  init.pinned = {0, 0, 10, 0, 0, 10};
  const Plan guess = testing::straight_guess(o, 2, 10.0);
  const OcpProblem p = build_ocp_problem(VehicleModelKind::kKinematic, o, scene, init, guess);
  MultipleShootingNlp nlp(p);
  auto solver = make_ipopt_solver();
  SolverOptions so;
  so.time_budget_s = 5.0;
  std::vector<double> x;
  const SolveSummary s = solver->solve(nlp, so, &x);
  ASSERT_TRUE(s.usable()) << s.BriefReport();
  EXPECT_EQ(s.num_variables, nlp.num_variables());
  EXPECT_EQ(s.num_constraints, nlp.num_constraints());

  // The evaluator judges the solution with the OCP's own functions.
  const Plan sol = nlp.solution_plan();
  const OcpEvaluation e = evaluate_plan(p, sol);
  // Hard families (no slack) hold to the constraint tolerance.
  std::array<bool, kNumConstraintFamilies> soft{};
  for (const ConstraintTerm& t : p.constraints) soft[static_cast<int>(t.family)] |= t.soft;
  for (int f = 0; f < kNumConstraintFamilies; ++f) {
    if (soft[f]) continue;
    EXPECT_LE(e.max_violation[f], so.constraint_tolerance)
        << to_string(static_cast<ConstraintFamily>(f));
  }
  EXPECT_FALSE(soft[static_cast<int>(ConstraintFamily::kDynamics)]);
  // The NLP objective at the returned point is the plan cost plus the exact
  // penalty on the slacks, less the cost terms on pinned entries only
  // (constants the NLP leaves out).
  double slack_sum = 0.0;
  for (int v = nlp.first_slack(); v < nlp.num_variables(); ++v) slack_sum += x[v];
  double fixed_cost = 0.0;
  const std::vector<double> storage = p.storage_from_plan(sol);
  for (const CostTerm& t : p.costs) {
    bool any_variable = false;
    std::vector<double> z;
    for (int src : t.sources) {
      any_variable = any_variable || p.variable_id[src] >= 0;
      z.push_back(storage[src]);
    }
    if (any_variable) continue;
    double out = 0.0;
    t.block->value(z.data(), &out);
    fixed_cost += t.weight * out;
  }
  EXPECT_GT(fixed_cost, 0.0);
  double f_x = 0.0;
  ASSERT_TRUE(nlp.eval_f(x.data(), &f_x));
  EXPECT_NEAR(f_x, e.total_cost - fixed_cost + o.safety_slack_weight * slack_sum,
              1e-12 * std::abs(f_x));
  // Ipopt reports the objective at its last iterate, where every bound is
  // relaxed by bound_relax_factor = 1e-8 (times max(1, |bound|)), and returns
  // that iterate projected into the original bounds (honor_original_bounds):
  // each slack at its bound 0 may differ by up to 1e-8 at cost rho.
  const int num_slacks = nlp.num_variables() - nlp.first_slack();
  EXPECT_NEAR(s.objective, f_x,
              2e-8 * (std::abs(f_x) + o.safety_slack_weight * std::max(num_slacks, 1)));

  // Warm re-solve from the solution and its multipliers.
  const OcpProblem p2 = build_ocp_problem(VehicleModelKind::kKinematic, o, scene, init, sol);
  MultipleShootingNlp nlp2(p2);
  nlp2.set_initial_multipliers(nlp.solution_multipliers(), nlp.solution_bound_multipliers_lower(),
                               nlp.solution_bound_multipliers_upper());
  const SolveSummary s2 = solver->solve(nlp2, so, &x);
  EXPECT_TRUE(s2.usable()) << s2.BriefReport();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(IpoptOcp, IpoptDerivativeCheckerFindsNoErrors) {
  OcpOptions o;
  // Ipopt's second-order check evaluates the Hessian once per constraint and
  // variable (~n m evaluations): a short horizon keeps it to a second.
  o.num_steps = 10;
  // The checker differences f forward with steps of 1e-8 |x_j| and flags
  // relative errors above 1e-4: its round-off eps |f| / h stays below that
  // only for |f| << 1e4 (f includes rho * sum of slacks, the guess violating
  // some safety rows by metres), so the penalty weight is lowered here; the
  // derivatives of the penalty are exact for any rho.
  o.safety_slack_weight = 10.0;
  const double s0 = 5.0;
  const OcpScene scene = testing::rich_scene(o, 2, s0);
  const Plan guess =
      testing::route_guess(VehicleModelKind::kKinematic, o, *scene.route, 2, s0, 0.3, 11.0);
  const OcpProblem p = build_ocp_problem(VehicleModelKind::kKinematic, o, scene,
                                         testing::initial_state_of(guess), guess);
  MultipleShootingNlp nlp(p);

  // One file per process: the test may run in several builds at once.
  const std::string log = ::testing::TempDir() + "dtmpc_ipopt_derivative_checker_" +
                          std::to_string(::getpid()) + ".txt";
  std::remove(log.c_str());
  IpoptOptions io;
  io.string_options["derivative_test"] = "second-order";
  io.string_options["output_file"] = log;
  io.integer_options["file_print_level"] = 5;  // J_ITERSUMMARY: includes the checker's summary
  // Check at the initial guess itself (by default Ipopt perturbs it by up to
  // 10 in every variable, which leaves the physical range of the model).
  io.numeric_options["point_perturbation_radius"] = 0.0;
  auto solver = make_ipopt_solver(io);
  SolverOptions so;
  so.time_budget_s = 30.0;
  so.max_iterations = 3;  // the checker runs before the first iteration
  std::vector<double> x;
  const SolveSummary s = solver->solve(nlp, so, &x);
  const std::string out = read_file(log);
  ASSERT_NE(out.find("Starting derivative checker for second derivatives."), std::string::npos)
      << "the derivative checker did not run; " << s.BriefReport() << "\n"
      << out;
  EXPECT_NE(out.find("No errors detected by derivative checker."), std::string::npos) << out;
  EXPECT_EQ(out.find("Derivative checker detected"), std::string::npos) << out;
  std::remove(log.c_str());
}

}  // namespace
}  // namespace dtmpc
