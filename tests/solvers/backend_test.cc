// The shared test problems, solved by every registered backend
// (solvers/backend_registry.h) with per-backend tolerances; OCP answers
// judged by evaluate_plan().

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "dtmpc/ocp/evaluator.h"
#include "dtmpc/ocp/least_squares_ocp.h"
#include "dtmpc/ocp/multiple_shooting.h"
#include "dtmpc/ocp/single_shooting.h"
#include "dtmpc/ocp/weighted_cost.h"
#include "dtmpc/solver_options/backend_options.h"
#include "dtmpc/solver_options/ipopt_options.h"
#include "dtmpc/solvers/backend_registry.h"
#include "dtmpc/solvers/solver.h"

#include "ocp/ocp_test_util.h"
#include "solvers/test_problems.h"

namespace dtmpc {
namespace {

/// Per-backend tolerances of the shared problems.
struct Backend {
  std::string name;
  double objective_rel;  ///< |f - f*| <= objective_rel * max(1, |f*|)
  double solution_abs;   ///< |x - x*| per component
  double ocp_cost_rel;   ///< evaluator cost against Ipopt's on the DT-MPC instance
};

/// Every registered backend, with its tolerances (a backend added to the
/// registry needs a row here: BackendTolerances.CoverEveryRegisteredBackend).
const std::vector<Backend> kBackends = {
    Backend{"ipopt", 1e-6, 1e-4, 1e-6}, Backend{"slsqp", 1e-5, 2e-3, 1e-2},
    Backend{"ceres", 1e-4, 5e-3, 1e-2}, Backend{"riccati_ipm", 1e-6, 1e-4, 1e-6}};

std::unique_ptr<Solver> make(const std::string& name) {
  // These problems check accuracy against known optima: ask Ipopt for a tight
  // complementarity (the default 1e-2 is in cost units of dtmpc's OCP).
  BackendOptions options;
  options.ipopt.complementarity_tolerance = 1e-8;
  options.riccati_ipm.complementarity_tolerance = 1e-8;
  return make_solver(name, options);
}

TEST(BackendTolerances, CoverEveryRegisteredBackend) {
  std::vector<std::string> names;
  for (const Backend& b : kBackends) names.push_back(b.name);
  EXPECT_EQ(names, solver_backend_names());
}

SolverOptions generous() {
  SolverOptions o;
  o.time_budget_s = 20.0;
  o.max_iterations = 1000;
  o.constraint_tolerance = 1e-6;
  return o;
}

class BackendTest : public ::testing::TestWithParam<Backend> {
 protected:
  std::unique_ptr<Solver> solver_ = make(GetParam().name);
};

TEST_P(BackendTest, Hs071) {
  testing::Hs071 nlp;
  std::vector<double> x;
  const SolveSummary s = solver_->solve(nlp, generous(), &x);
  std::cout << s.BriefReport() << "\n  " << s.message << "\n";
  ASSERT_TRUE(s.usable()) << s.message;
  EXPECT_NEAR(testing::Hs071::objective(x.data()), testing::Hs071::kOptimum,
              GetParam().objective_rel * testing::Hs071::kOptimum);
  const double expect[4] = {1.0, 4.74299963, 3.82114998, 1.37940829};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(x[i], expect[i], GetParam().solution_abs) << i;
  EXPECT_GE(x[0] * x[1] * x[2] * x[3], 25.0 - 1e-4);
  EXPECT_NEAR(x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3], 40.0, 1e-4);
}

TEST_P(BackendTest, Rosenbrock) {
  testing::Rosenbrock nlp;
  std::vector<double> x;
  const SolveSummary s = solver_->solve(nlp, generous(), &x);
  std::cout << s.BriefReport() << "\n";
  ASSERT_TRUE(s.usable()) << s.message;
  double f = 0.0;
  nlp.eval_f(x.data(), &f);
  EXPECT_LT(f, GetParam().objective_rel);
  EXPECT_NEAR(x[0], 1.0, GetParam().solution_abs);
  EXPECT_NEAR(x[1], 1.0, 2.0 * GetParam().solution_abs);
}

TEST_P(BackendTest, LinearQuadraticMpcMatchesRiccati) {
  testing::LinearQuadraticMpc nlp;
  double cost = 0.0, u0 = 0.0;
  nlp.riccati(&cost, &u0);
  std::vector<double> x;
  const SolveSummary s = solver_->solve(nlp, generous(), &x);
  std::cout << s.BriefReport() << "; Riccati cost " << cost << ", u0 " << u0 << "\n";
  ASSERT_TRUE(s.usable()) << s.message;
  double f = 0.0;
  nlp.eval_f(x.data(), &f);
  EXPECT_NEAR(f, cost, GetParam().objective_rel * cost);
  EXPECT_NEAR(x[testing::LinearQuadraticMpc::u(0)], u0, GetParam().solution_abs * 10.0);
  std::vector<double> g(nlp.num_constraints());
  nlp.eval_g(x.data(), g.data());
  for (double v : g) EXPECT_NEAR(v, 0.0, 1e-4);
}

TEST_P(BackendTest, InfeasibleProblemIsNeverASuccess) {
  testing::Infeasible nlp;
  std::vector<double> x;
  const SolveSummary s = solver_->solve(nlp, generous(), &x);
  std::cout << s.BriefReport() << "\n  " << s.message << "\n";
  EXPECT_FALSE(s.usable()) << s.message;
  EXPECT_TRUE(s.status == SolveStatus::kInfeasible ||
              testing::Infeasible::violation(x.data()) > 1e-3)
      << to_string(s.status);
  EXPECT_GT(testing::Infeasible::violation(x.data()), 1e-3);
}

TEST_P(BackendTest, ZeroBudgetReportsTimeLimit) {
  testing::Hs071 nlp;
  SolverOptions o;
  o.time_budget_s = 0.0;
  std::vector<double> x;
  const SolveSummary s = solver_->solve(nlp, o, &x);
  EXPECT_EQ(s.status, SolveStatus::kTimeLimit);
  ASSERT_EQ(x.size(), 4u);
}

TEST_P(BackendTest, IterationBudgetIsACountNotATime) {
  // budget_mode iterations: time_budget_s stands for floor(time_budget_s *
  // iterations_per_s) iterations and no clock is read. A budget that runs
  // out is time_limit, the iteration limit stays max_iterations.
  SolverOptions o = generous();
  o.budget_mode = BudgetMode::kIterations;
  o.time_budget_s = 1.0;
  o.iterations_per_s = 3.0;
  ASSERT_EQ(o.iteration_budget(), 3);
  std::vector<double> x, again;
  testing::Rosenbrock nlp;
  const SolveSummary s = solver_->solve(nlp, o, &x);
  std::cout << s.BriefReport() << "\n";
  EXPECT_EQ(s.status, SolveStatus::kTimeLimit) << s.message;
  // SLSQP counts objective evaluations (evaluations_per_iteration per iteration).
  const int per_iteration =
      GetParam().name == "slsqp" ? SlsqpOptions{}.evaluations_per_iteration : 1;
  EXPECT_LE(s.iterations, 3 * per_iteration + 1);
  EXPECT_GE(s.iterations, 1);
  // The same count on a second solve: the same point, bit for bit.
  testing::Rosenbrock nlp2;
  const SolveSummary s2 = solver_->solve(nlp2, o, &again);
  EXPECT_EQ(s2.iterations, s.iterations);
  EXPECT_EQ(x, again);
  // A microsecond standing for a million iterations per second is the same
  // budget: wall-clock time plays no part.
  o.time_budget_s = 3e-6;
  o.iterations_per_s = 1e6;
  ASSERT_EQ(o.iteration_budget(), 3);
  testing::Rosenbrock nlp3;
  EXPECT_EQ(solver_->solve(nlp3, o, &again).iterations, s.iterations);
  EXPECT_EQ(x, again);
  // When max_iterations is the smaller, running into it is max_iterations.
  o.iterations_per_s = 1e9;
  o.max_iterations = 2;
  testing::Rosenbrock nlp4;
  EXPECT_EQ(solver_->solve(nlp4, o, &again).status, SolveStatus::kMaxIterations);
  // A zero budget is a zero budget in either mode.
  o.time_budget_s = 0.0;
  EXPECT_EQ(o.iteration_budget(), 0);
  testing::Rosenbrock nlp5;
  EXPECT_EQ(solver_->solve(nlp5, o, &again).status, SolveStatus::kTimeLimit);
}

TEST_P(BackendTest, RawStatusIsKeptBesideTheCommonStatus) {
  for (const bool infeasible : {false, true}) {
    testing::Hs071 hs071;
    testing::Infeasible bad;
    Nlp& nlp = infeasible ? static_cast<Nlp&>(bad) : static_cast<Nlp&>(hs071);
    std::vector<double> x;
    const SolveSummary s = solver_->solve(nlp, generous(), &x);
    EXPECT_EQ(s.solver, GetParam().name);
    EXPECT_FALSE(s.raw_status_name.empty()) << s.message;
    // The message names the backend's own status, so a user can look it up.
    EXPECT_NE(s.message.find(s.raw_status_name), std::string::npos) << s.message;
    EXPECT_NE(s.status, SolveStatus::kNotRun);
  }
}

/// The small DT-MPC instance of tests/ocp: straight road, two branches, a
/// static obstacle beside the lane, a yield branch and a visibility limit;
/// N = 15 keeps the dense SLSQP solve at a few seconds.
struct DtMpcInstance {
  OcpOptions options;
  OcpScene scene;
  OcpInitialState init;
  OcpProblem problem;
  explicit DtMpcInstance(int N = 15) {
    options.num_steps = N;
    scene.route = testing::straight_route();
    scene.speed_limit_mps = 13.89;
    scene.maneuvers = {{"a", 0.6, {}, std::nullopt}, {"b", 0.4, {}, std::nullopt}};
    scene.objects.push_back(testing::static_object(*scene.route, "obs", 30.0, 2.5, N));
    scene.maneuvers[0].cost_objects = {0};
    scene.safety_objects = {0};
    scene.maneuvers[1].stop_before_s_m = 45.0;
    scene.visible_until_s = 12.0;
    init.x0 = {0, 0, 0, 8, 0};
    init.pinned = {0, 0, 8, 0, 0, 8};
    problem = build_ocp_problem(VehicleModelKind::kKinematic, options, scene, init,
                                testing::straight_guess(options, 2, 8.0));
  }
};

/// The cost of the terms that read no decision variable (constant for every
/// transcription, included by the evaluator).
double fixed_cost(const OcpProblem& p) {
  return WeightedCost(p, WeightedCost::Terms::kFixed).value(p.storage.data());
}

/// Ipopt's evaluation of the instance: the reference of every backend.
const OcpEvaluation& ipopt_reference() {
  static const OcpEvaluation e = [] {
    DtMpcInstance inst;
    auto ipopt = make_ipopt_solver();
    auto nlp = ipopt->transcribe(inst.problem);
    std::vector<double> x;
    const SolveSummary s = ipopt->solve(*nlp, generous(), &x);
    EXPECT_TRUE(s.usable()) << s.message;
    return evaluate_plan(inst.problem, nlp->solution_plan());
  }();
  return e;
}

TEST_P(BackendTest, SmallDtMpcMatchesIpoptThroughTheEvaluator) {
  DtMpcInstance inst;
  auto nlp = solver_->transcribe(inst.problem);
  std::vector<double> x;
  const SolveSummary s = solver_->solve(*nlp, generous(), &x);
  std::cout << s.BriefReport() << " [" << nlp->name() << ", n = " << nlp->num_variables()
            << ", m = " << nlp->num_constraints() << "]\n  " << s.message << "\n";
  ASSERT_TRUE(s.usable()) << s.message;
  const OcpEvaluation e = evaluate_plan(inst.problem, nlp->solution_plan());
  const OcpEvaluation& ref = ipopt_reference();
  std::cout << "  evaluator: cost " << e.total_cost << " (ipopt " << ref.total_cost
            << "), max violation " << e.max_violation_overall() << ", chance margin "
            << e.min_chance_margin_m << ", collision distance " << e.min_collision_distance << "\n";
  EXPECT_NEAR(e.total_cost, ref.total_cost, GetParam().ocp_cost_rel * ref.total_cost);
  for (int f = 0; f < kNumConstraintFamilies; ++f) {
    EXPECT_LE(e.max_violation[f], 1e-3) << to_string(static_cast<ConstraintFamily>(f));
  }
  EXPECT_GT(e.min_collision_distance, 1.0);
}

TEST_P(BackendTest, EarlyStopsThatViolateAreNeverUsable) {
  // Stopped after a few iterations, a backend may return any point; the
  // evaluator judges it, and a plan that violates a hard constraint family
  // must not come back as usable (penalty methods hide violation otherwise).
  // Every outcome is checked: a usable plan meets the hard families, an
  // unusable one reports the iteration limit; 2 iterations are too few for
  // every backend (the unusable outcome occurs) and 500 enough (the usable
  // one does).
  DtMpcInstance inst;
  for (const int iterations : {2, 8, 30, 500}) {
    auto nlp = solver_->transcribe(inst.problem);
    SolverOptions o = generous();
    o.max_iterations = iterations;
    std::vector<double> x;
    const SolveSummary s = solver_->solve(*nlp, o, &x);
    const OcpEvaluation e = evaluate_plan(inst.problem, nlp->solution_plan());
    double hard = 0.0;
    for (const ConstraintFamily f : {ConstraintFamily::kDynamics, ConstraintFamily::kAcceleration,
                                     ConstraintFamily::kContouring}) {
      hard = std::max(hard, e.max_violation[static_cast<int>(f)]);
    }
    std::cout << iterations << " iterations: " << s.BriefReport() << "; evaluator hard violation "
              << hard << "\n";
    if (s.usable()) {
      EXPECT_LE(hard, 1e-3) << iterations << ": " << s.message;
    } else {
      EXPECT_EQ(s.status, SolveStatus::kMaxIterations) << iterations << ": " << s.message;
    }
    if (iterations == 2) {
      EXPECT_FALSE(s.usable()) << s.message;
    } else if (iterations == 500) {
      EXPECT_TRUE(s.usable()) << s.message;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllBackends, BackendTest, ::testing::ValuesIn(kBackends),
                         [](const ::testing::TestParamInfo<Backend>& i) { return i.param.name; });

// --- Transcription-specific checks -----------------------------------------

TEST(CeresBackend, NlpWithoutLeastSquaresFormIsInvalid) {
  DtMpcInstance inst;
  MultipleShootingNlp nlp(inst.problem);
  std::vector<double> x;
  const SolveSummary s = make_ceres_solver()->solve(nlp, generous(), &x);
  EXPECT_EQ(s.status, SolveStatus::kInvalidProblem);
  EXPECT_NE(s.message.find("least-squares form"), std::string::npos) << s.message;
}

TEST(CeresBackend, CurvatureResidualsConvergeWhereRankOneResidualsCrawl) {
  DtMpcInstance inst;
  SolverOptions o = generous();
  o.max_iterations = 3000;
  o.constraint_tolerance = 1e-4;
  CeresOptions plain;
  plain.curvature_residuals = false;
  SolveSummary s[2];
  OcpEvaluation e[2];
  for (int k = 0; k < 2; ++k) {
    auto solver = make_ceres_solver(k == 0 ? plain : CeresOptions{});
    auto nlp = solver->transcribe(inst.problem);
    std::vector<double> x;
    s[k] = solver->solve(*nlp, o, &x);
    e[k] = evaluate_plan(inst.problem, nlp->solution_plan());
    std::cout << (k == 0 ? "value residuals:     " : "curvature residuals: ") << s[k].BriefReport()
              << "; evaluator cost " << e[k].total_cost << ", max violation "
              << e[k].max_violation_overall() << "\n";
  }
  ASSERT_TRUE(s[1].usable()) << s[1].message;
  EXPECT_NEAR(e[1].total_cost, ipopt_reference().total_cost, 1e-3 * e[1].total_cost);
  // The rank-one model needs many times the iterations, or does not converge.
  EXPECT_TRUE(!s[0].usable() || s[0].iterations > 5 * s[1].iterations) << s[0].iterations;
}

TEST(LeastSquaresOcp, ResidualsReproduceTheEvaluatorCost) {
  DtMpcInstance inst;
  LeastSquaresOcpNlp nlp(inst.problem);
  const LeastSquaresForm& form = *nlp.least_squares_form();
  // Perturb the guess so that speeds lie on both sides of v_des.
  std::vector<double> x(nlp.num_variables());
  nlp.get_initial_guess(x.data());
  for (size_t i = 0; i < x.size(); ++i) x[i] += 0.3 * std::sin(1.7 * i);
  double f = 0.0;
  for (const LeastSquaresForm::ResidualBlock& b : form.residuals) {
    std::vector<double> xl, r(b.num_residuals);
    for (int v : b.variables) xl.push_back(x[v]);
    ASSERT_TRUE(b.eval(xl.data(), r.data(), nullptr));
    double s = 0.0;
    for (double v : r) s += v * v;
    f += b.loss == LeastSquaresForm::Loss::kCauchy ? 0.5 * b.loss_scale * std::log1p(s) : 0.5 * s;
  }
  nlp.finalize(x.data(), std::vector<double>(nlp.num_constraints()).data(),
               std::vector<double>(x.size()).data(), std::vector<double>(x.size()).data());
  const OcpEvaluation e = evaluate_plan(inst.problem, nlp.solution_plan());
  EXPECT_NEAR(f + fixed_cost(inst.problem), e.total_cost, 1e-9 * e.total_cost);
}

TEST(LeastSquaresOcp, ResidualJacobiansMatchFiniteDifferences) {
  DtMpcInstance inst;
  LeastSquaresOcpNlp value(inst.problem, CostResiduals::kValue);
  LeastSquaresOcpNlp curvature(inst.problem, CostResiduals::kCurvature);
  std::vector<double> x(value.num_variables());
  value.get_initial_guess(x.data());
  for (size_t i = 0; i < x.size(); ++i) x[i] += 0.2 * std::cos(0.9 * i);
  // Checks the first `rows` outputs against central differences.
  auto check = [&](const std::vector<int>& vars, int R, int rows,
                   const LeastSquaresForm::Eval& eval) {
    const int K = static_cast<int>(vars.size());
    std::vector<double> xl, r(R), jac(R * K), rp(R), rm(R);
    for (int v : vars) xl.push_back(x[v]);
    ASSERT_TRUE(eval(xl.data(), r.data(), jac.data()));
    for (int j = 0; j < K; ++j) {
      const double h = 1e-6 * std::max(1.0, std::abs(xl[j]));
      std::vector<double> a = xl, b = xl;
      a[j] += h;
      b[j] -= h;
      eval(a.data(), rp.data(), nullptr);
      eval(b.data(), rm.data(), nullptr);
      for (int k = 0; k < rows; ++k) {
        const double fd = (rp[k] - rm[k]) / (2 * h);
        EXPECT_NEAR(jac[k * K + j], fd, 1e-5 * (1.0 + std::abs(fd))) << "row " << k << " var " << j;
      }
    }
    for (int k = rows; k < R; ++k) EXPECT_EQ(r[k], 0.0);
  };
  const LeastSquaresForm& fv = *value.least_squares_form();
  for (const auto& b : fv.residuals) check(b.variables, b.num_residuals, b.num_residuals, b.eval);
  for (const auto& c : fv.constraints) {
    const int R = static_cast<int>(c.lower.size());
    check(c.variables, R, R, c.eval);
  }
  // Curvature residuals: the first row is the derivative of sqrt(2 w J),
  // the other residuals are zero.
  const LeastSquaresForm& fc = *curvature.least_squares_form();
  for (const auto& b : fc.residuals) check(b.variables, b.num_residuals, 1, b.eval);
}

TEST(SingleShooting, RolloutSatisfiesTheDynamicsAndMatchesMultipleShooting) {
  DtMpcInstance inst;
  SingleShootingNlp ss(inst.problem);
  MultipleShootingNlp ms(inst.problem);
  EXPECT_LT(ss.num_variables(), ms.num_variables());
  std::vector<double> x(ss.num_variables());
  ss.get_initial_guess(x.data());
  for (int i = 0; i < ss.num_inputs(); ++i) x[i] += 0.05 * std::sin(2.3 * i);
  double f = 0.0;
  ASSERT_TRUE(ss.eval_f(x.data(), &f));
  const Plan plan = ss.solution_plan();
  const OcpEvaluation e = evaluate_plan(inst.problem, plan);
  EXPECT_LT(e.max_violation[static_cast<int>(ConstraintFamily::kDynamics)], 1e-12);
  // Same cost as the evaluator's plus the slack penalty.
  double slack_cost = 0.0;
  for (int s = ss.num_inputs(); s < ss.num_variables(); ++s)
    slack_cost += inst.problem.options.safety_slack_weight * x[s];
  EXPECT_NEAR(f + fixed_cost(inst.problem), e.total_cost + slack_cost, 1e-9 * f);
}

TEST(SingleShooting, SensitivitiesMatchFiniteDifferences) {
  DtMpcInstance inst;
  SingleShootingNlp nlp(inst.problem);
  const int n = nlp.num_variables();
  const int m = nlp.num_constraints();
  std::vector<double> x(n);
  nlp.get_initial_guess(x.data());
  for (int i = 0; i < nlp.num_inputs(); ++i) x[i] += 0.05 * std::cos(1.3 * i);
  std::vector<double> grad(n), jac(nlp.jacobian_pattern().nnz());
  ASSERT_TRUE(nlp.eval_grad_f(x.data(), grad.data()));
  ASSERT_TRUE(nlp.eval_jacobian(x.data(), jac.data()));
  std::vector<std::vector<double>> dense(m, std::vector<double>(n, 0.0));
  const SparsityPattern& p = nlp.jacobian_pattern();
  for (int e = 0; e < p.nnz(); ++e) dense[p.rows[e]][p.cols[e]] += jac[e];
  std::vector<double> gp(m), gm(m);
  int checked = 0;
  for (int j = 0; j < n; j += 7) {  // every 7th variable keeps the test fast
    const double h = 1e-6;
    std::vector<double> a = x, b = x;
    a[j] += h;
    b[j] -= h;
    double fp = 0.0, fm = 0.0;
    nlp.eval_f(a.data(), &fp);
    nlp.eval_f(b.data(), &fm);
    const double fd = (fp - fm) / (2 * h);
    EXPECT_NEAR(grad[j], fd, 1e-5 * (1.0 + std::abs(fd))) << "df/dx" << j;
    nlp.eval_g(a.data(), gp.data());
    nlp.eval_g(b.data(), gm.data());
    for (int r = 0; r < m; ++r) {
      const double d = (gp[r] - gm[r]) / (2 * h);
      EXPECT_NEAR(dense[r][j], d, 1e-5 * (1.0 + std::abs(d))) << "dg" << r << "/dx" << j;
    }
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

TEST(BackendBudget, EveryBackendStopsOnAnExhaustedBudgetOnTheFullHorizon) {
  // How close to its budget a backend stops is a wall-clock property, measured
  // by `dtmpc bench`; what a test can check is the outcome: a solve whose
  // budget is used up before it starts reports the time limit, not a plan,
  // and still returns a point of the right size.
  for (const std::string& name : solver_backend_names()) {
    DtMpcInstance inst(60);
    auto solver = make(name);
    auto nlp = solver->transcribe(inst.problem);
    SolverOptions o;
    o.time_budget_s = 0.0;
    std::vector<double> x;
    const SolveSummary s = solver->solve(*nlp, o, &x);
    std::cout << s.BriefReport() << "\n";
    EXPECT_EQ(s.status, SolveStatus::kTimeLimit) << name << ": " << s.message;
    EXPECT_FALSE(s.usable()) << name;
    EXPECT_EQ(static_cast<int>(x.size()), nlp->num_variables()) << name;
    EXPECT_LE(s.iterations, 1) << name;
  }
}

}  // namespace
}  // namespace dtmpc
