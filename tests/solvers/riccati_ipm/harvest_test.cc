// Replan NLPs harvested from closed-loop runs of every scenario with the
// kinematic model, and of the scenarios where the ego slows down to a stop
// with the dynamic model (its stiff lateral mode at low speed, models.h; the loop
// driven by Ipopt, sim/loop_hooks.h's solver decorator), each solved from the
// same start (the same initial guess and shifted multipliers) by Ipopt and
// by riccati_ipm to tight tolerances: the two final points agree to 1e-4 in
// every variable, have the same active set, and satisfy the KKT conditions
// as an independent check over the sparse NLP interface computes them
// (tests/solvers/riccati_ipm/kkt_check.h; not the backends' own numbers).

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/ocp/multiple_shooting.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/closed_loop.h"
#include "dtmpc/solvers/solver.h"

#include "solvers/riccati_ipm/kkt_check.h"

namespace dtmpc {
namespace {

struct Comparison {
  std::string scenario;
  int replan = 0;
  bool warm = false;
  SolveSummary ipopt, riccati;
  double max_dx = 0.0;
  double f_ipopt = 0.0, f_riccati = 0.0;  ///< objective at each final point (Nlp::eval_f)
  int mismatches = 0;
  testing::KktResiduals kkt_ipopt, kkt_riccati;
};

/// Ipopt drives the loop; every `every`-th replan is also solved, from the
/// same start, by tight Ipopt and tight riccati_ipm on fresh transcriptions.
class ComparingSolver final : public Solver {
 public:
  ComparingSolver(std::unique_ptr<Solver> inner, std::string scenario, int every,
                  std::vector<Comparison>* out)
      : inner_(std::move(inner)), scenario_(std::move(scenario)), every_(every), out_(out) {
    IpoptOptions ipopt;
    ipopt.complementarity_tolerance = 1e-9;
    ipopt.acceptable_iterations = 0;
    RiccatiIpmOptions ric;
    ric.complementarity_tolerance = 1e-9;
    ric.acceptable_iterations = 0;
    ipopt_ = make_ipopt_solver(ipopt);
    riccati_ = make_riccati_ipm_solver(ric);
  }
  std::string name() const override { return inner_->name(); }
  std::unique_ptr<OcpTranscription> transcribe(const OcpProblem& p) const override {
    return inner_->transcribe(p);
  }
  SolveSummary solve(Nlp& nlp, const SolverOptions& options, std::vector<double>* x) override {
    auto* ms = dynamic_cast<MultipleShootingNlp*>(&nlp);
    if (ms != nullptr && count_++ % every_ == 0) compare(*ms, count_ - 1);
    return inner_->solve(nlp, options, x);
  }

 private:
  void compare(MultipleShootingNlp& nlp, int replan) {
    const OcpProblem& p = nlp.problem();
    MultipleShootingNlp a(p), b(p);
    std::vector<double> lam(nlp.num_constraints()), zl(nlp.num_variables()),
        zu(nlp.num_variables());
    Comparison c;
    c.scenario = scenario_;
    c.replan = replan;
    c.warm = nlp.get_initial_multipliers(lam.data(), zl.data(), zu.data());
    if (c.warm) {
      a.set_initial_multipliers(lam, zl, zu);
      b.set_initial_multipliers(lam, zl, zu);
    }
    SolverOptions tight;
    tight.time_budget_s = 60.0;
    tight.budget_mode = BudgetMode::kIterations;
    tight.max_iterations = 500;
    tight.tolerance = 1e-9;
    tight.constraint_tolerance = 1e-9;
    tight.print_level = std::getenv("HARVEST_PRINT") ? 1 : 0;
    std::vector<double> xa, xb;
    c.ipopt = ipopt_->solve(a, tight, &xa);
    c.riccati = riccati_->solve(b, tight, &xb);
    for (size_t i = 0; i < xa.size(); ++i) c.max_dx = std::max(c.max_dx, std::abs(xa[i] - xb[i]));
    a.eval_f(a.solution().data(), &c.f_ipopt);
    b.eval_f(b.solution().data(), &c.f_riccati);
    c.mismatches = testing::active_set_mismatches(testing::active_set(a, a.solution(), 1e-6, 1e-4),
                                                  testing::active_set(b, b.solution(), 1e-6, 1e-4));
    c.kkt_ipopt = testing::check_kkt(a, a.solution(), a.solution_multipliers(),
                                     a.solution_bound_multipliers_lower(),
                                     a.solution_bound_multipliers_upper());
    c.kkt_riccati = testing::check_kkt(b, b.solution(), b.solution_multipliers(),
                                       b.solution_bound_multipliers_lower(),
                                       b.solution_bound_multipliers_upper());
    out_->push_back(c);
  }

  std::unique_ptr<Solver> inner_;
  std::unique_ptr<Solver> ipopt_, riccati_;
  std::string scenario_;
  int every_ = 1;
  int count_ = 0;
  std::vector<Comparison>* out_;
};

using Case = std::tuple<std::string, std::string>;  // scenario, planner model

class HarvestTest : public ::testing::TestWithParam<Case> {};

TEST_P(HarvestTest, RiccatiIpmReachesIpoptsOptimumOnHarvestedReplans) {
  const std::string name = std::get<0>(GetParam());
  Scenario scenario = load_scenario(
      name, {"solver.budget_mode=iterations", "solver.time_budget_s=2.0", "loop.duration_s=4",
             "loop.planner_model=\"" + std::get<1>(GetParam()) + "\""});
  std::vector<Comparison> results;
  LoopHooks hooks;
  hooks.solver_decorator = [&](std::unique_ptr<Solver> inner) -> std::unique_ptr<Solver> {
    return std::make_unique<ComparingSolver>(std::move(inner), name, 4, &results);
  };
  run_closed_loop(scenario, {}, {}, hooks);
  ASSERT_GE(results.size(), 3u);
  int compared = 0;
  for (const Comparison& c : results) {
    SCOPED_TRACE(name + " replan " + std::to_string(c.replan) + (c.warm ? " (warm)" : " (cold)"));
    std::cout << name << " replan " << c.replan << (c.warm ? " warm" : " cold") << ": ipopt "
              << to_string(c.ipopt.status) << " " << c.ipopt.iterations << " it, riccati_ipm "
              << to_string(c.riccati.status) << " " << c.riccati.iterations << " it; max |dx| "
              << c.max_dx << ", active-set mismatches " << c.mismatches
              << "; KKT riccati_ipm (stat " << c.kkt_riccati.stationarity << ", primal "
              << c.kkt_riccati.primal << ", compl " << c.kkt_riccati.complementarity
              << "), ipopt (stat " << c.kkt_ipopt.stationarity << ", primal " << c.kkt_ipopt.primal
              << ", compl " << c.kkt_ipopt.complementarity << ")\n";
    if (!c.ipopt.usable()) continue;  // no reference on this replan
    ++compared;
    ASSERT_TRUE(c.riccati.usable()) << c.riccati.message;
    EXPECT_LE(c.max_dx, 1e-4);
    EXPECT_EQ(c.mismatches, 0);
    EXPECT_LE(c.kkt_riccati.stationarity, 1e-6);
    EXPECT_LE(c.kkt_riccati.primal, 1e-6);
    EXPECT_LE(c.kkt_riccati.dual_sign, 1e-8);
    EXPECT_LE(c.kkt_riccati.complementarity, 1e-6);
    EXPECT_NEAR(c.f_riccati, c.f_ipopt, 1e-6 * std::max(1.0, std::abs(c.f_ipopt)));
  }
  EXPECT_GE(compared, 3);
}

std::vector<Case> cases() {
  std::vector<Case> out;
  for (const char* sc : {"phantom_cleared", "phantom_persistent", "follow_drive",
                         "limited_fov_intersection", "s_shape_free", "s_shape_two_groups",
                         "corner_180_two_groups", "t_intersection_rule_violation"}) {
    out.emplace_back(sc, "kinematic");
  }
  for (const char* sc : {"phantom_cleared", "phantom_persistent", "follow_drive"}) {
    out.emplace_back(sc, "dynamic");
  }
  return out;
}

INSTANTIATE_TEST_SUITE_P(EveryScenario, HarvestTest, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           return std::get<0>(i.param) + "_" + std::get<1>(i.param);
                         });

}  // namespace
}  // namespace dtmpc
