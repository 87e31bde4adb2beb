#include <chrono>
#include <iostream>
#include <map>

#include <gtest/gtest.h>

#include "dtmpc/ocp/multiple_shooting.h"
#include "dtmpc/solvers/solver.h"

#include "ocp/ocp_test_util.h"

namespace dtmpc {
namespace {

TEST(IpoptOcp, StraightRoadTwoBranchesSolves) {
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
  Plan guess = testing::straight_guess(o, 2, 10.0);
  OcpProblem p = build_ocp_problem(VehicleModelKind::kKinematic, o, scene, init, guess);
  MultipleShootingNlp nlp(p);
  std::cout << "n = " << nlp.num_variables() << " m = " << nlp.num_constraints()
            << " nnz_jac = " << nlp.jacobian_pattern().nnz()
            << " nnz_h = " << nlp.hessian_pattern().nnz() << "\n";
  auto solver = make_ipopt_solver();
  SolverOptions so;
  so.time_budget_s = 5.0;
  std::vector<double> x;
  SolveSummary s = solver->solve(nlp, so, &x);
  std::cout << s.BriefReport() << " kkt " << s.kkt_factorizations << "/" << s.kkt_solves << "\n";
  EXPECT_TRUE(s.usable());
  // Warm re-solve from the solution.
  Plan sol = nlp.solution_plan();
  OcpProblem p2 = build_ocp_problem(VehicleModelKind::kKinematic, o, scene, init, sol);
  MultipleShootingNlp nlp2(p2);
  nlp2.set_initial_multipliers(nlp.solution_multipliers(), nlp.solution_bound_multipliers_lower(),
                               nlp.solution_bound_multipliers_upper());
  SolveSummary s2 = solver->solve(nlp2, so, &x);
  std::cout << s2.BriefReport() << " kkt " << s2.kkt_factorizations << "/" << s2.kkt_solves << "\n";
  EXPECT_TRUE(s2.usable());
}

}  // namespace
}  // namespace dtmpc

namespace dtmpc {
TEST(IpoptOcp, DebugCounts) {
  OcpOptions o;
  OcpScene scene;
  scene.route = testing::straight_route();
  scene.maneuvers = {{"a", 0.5, {}, std::nullopt}, {"b", 0.5, {}, std::nullopt}};
  OcpInitialState init;
  init.x0 = {0, 0, 0, 10, 0};
  init.pinned = {0, 0, 10, 0, 0, 10};
  Plan guess = testing::straight_guess(o, 2, 10.0);
  OcpProblem p = build_ocp_problem(VehicleModelKind::kKinematic, o, scene, init, guess);
  MultipleShootingNlp nlp(p);
  std::map<std::string, int> rows;
  for (size_t t = 0; t < p.constraints.size(); ++t) {
    if (nlp.row_of(t, 0) >= 0)
      rows[std::string(to_string(p.constraints[t].family))] +=
          p.constraints[t].block->num_outputs();
  }
  for (auto& [k, v] : rows) std::cout << k << ": " << v << "\n";
  std::vector<double> x0(nlp.num_variables()), g(nlp.num_constraints()), gl(g.size()), gu(g.size()),
      xl(x0.size()), xu(x0.size());
  nlp.get_initial_guess(x0.data());
  nlp.get_bounds(xl.data(), xu.data(), gl.data(), gu.data());
  nlp.eval_g(x0.data(), g.data());
  for (size_t r = 0; r < g.size(); ++r)
    if (g[r] < gl[r] - 1e-6 || g[r] > gu[r] + 1e-6)
      std::cout << "row " << r << " g=" << g[r] << " [" << gl[r] << "," << gu[r] << "]\n";
}
}  // namespace dtmpc

namespace dtmpc {
TEST(IpoptOcp, DebugTiming) {
  OcpOptions o;
  OcpScene scene;
  scene.route = testing::straight_route();
  scene.maneuvers = {{"a", 0.5, {}, std::nullopt}, {"b", 0.5, {}, std::nullopt}};
  OcpInitialState init;
  init.x0 = {0, 0, 0, 10, 0};
  init.pinned = {0, 0, 10, 0, 0, 10};
  Plan guess = testing::straight_guess(o, 2, 10.0);
  auto t0 = std::chrono::steady_clock::now();
  OcpProblem p = build_ocp_problem(VehicleModelKind::kKinematic, o, scene, init, guess);
  MultipleShootingNlp nlp(p);
  auto t1 = std::chrono::steady_clock::now();
  std::cout << "build " << std::chrono::duration<double, std::milli>(t1 - t0).count() << " ms\n";
  std::vector<double> x(nlp.num_variables()), g(nlp.num_constraints()),
      lam(nlp.num_constraints(), 0.1), jac(nlp.jacobian_pattern().nnz()),
      h(nlp.hessian_pattern().nnz()), grad(x.size());
  nlp.get_initial_guess(x.data());
  auto bench = [&](const char* name, auto f) {
    const int reps = 200;
    auto a = std::chrono::steady_clock::now();
    for (int r = 0; r < reps; ++r) {
      x[5] += 1e-9;
      f();
    }
    auto b = std::chrono::steady_clock::now();
    std::cout << name << " " << std::chrono::duration<double, std::micro>(b - a).count() / reps
              << " us\n";
  };
  double f;
  bench("eval_f", [&] { nlp.eval_f(x.data(), &f); });
  bench("eval_g", [&] { nlp.eval_g(x.data(), g.data()); });
  bench("grad_f", [&] { nlp.eval_grad_f(x.data(), grad.data()); });
  bench("jac", [&] { nlp.eval_jacobian(x.data(), jac.data()); });
  bench("hess", [&] { nlp.eval_hessian(x.data(), 1.0, lam.data(), h.data()); });
  std::map<std::string, int> cnt;
  for (auto& c : p.costs) cnt[std::string(to_string(c.family))]++;
  for (auto& [k, v] : cnt) std::cout << "cost " << k << ": " << v << "\n";
}
}  // namespace dtmpc
