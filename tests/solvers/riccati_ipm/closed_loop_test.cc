// riccati_ipm in closed loop on every scenario with every planner model, in
// the iterations budget mode (deterministic; each backend at the scenario's
// real-time budget converted by its own iteration rate, <backend>.iterations_per_s): no
// collision, every accepted plan's Z-plan margin >= 0 (to the constraint tolerance), and no more
// rejected replans than Ipopt on the same scenario and model (both are printed).

#include "dtmpc/sim/closed_loop.h"

#include <iostream>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/scenario/scenario_loader.h"

namespace dtmpc {
namespace {

using Case = std::tuple<std::string, std::string>;  // scenario, model

RunResult run(const Case& c, const std::string& solver) {
  const Scenario scenario =
      load_scenario(std::get<0>(c), {"solver.budget_mode=iterations",
                                     "loop.planner_model=\"" + std::get<1>(c) + "\"",
                                     "loop.solver=\"" + solver + "\""});
  return run_closed_loop(scenario);
}

int rejected(const RunResult& r) {
  int n = 0;
  for (const PlannerStep& s : r.steps) n += !s.solved;
  return n;
}

class RiccatiIpmClosedLoop : public ::testing::TestWithParam<Case> {};

TEST_P(RiccatiIpmClosedLoop, NoCollisionAndTheZPlanMarginHolds) {
  const RunResult ric = run(GetParam(), "riccati_ipm");
  const RunResult ipopt = run(GetParam(), "ipopt");
  int resto = 0;
  for (const PlannerStep& s : ric.steps) resto += s.summary.restoration_needed;
  std::cout << std::get<0>(GetParam()) << " / " << std::get<1>(GetParam()) << ": riccati_ipm "
            << rejected(ric) << " rejected of " << ric.steps.size() << " (restoration needed "
            << resto << "), iterations median " << ric.summary.iterations_median
            << ", min Z-plan margin " << ric.summary.min_z_plan_margin_m << " m; ipopt "
            << rejected(ipopt) << " rejected of " << ipopt.steps.size() << ", iterations median "
            << ipopt.summary.iterations_median << ", min Z-plan margin "
            << ipopt.summary.min_z_plan_margin_m << " m\n";
  EXPECT_EQ(ric.summary.collisions, 0);
  EXPECT_LE(rejected(ric), rejected(ipopt));
  for (const PlannerStep& s : ric.steps) {
    if (!s.solved) continue;
    EXPECT_GE(s.evaluation.z_plan_margin_m, -ric.config.solver.constraint_tolerance)
        << "t = " << s.time_s;
  }
}

std::vector<Case> cases() {
  std::vector<Case> out;
  for (const char* model : {"kinematic", "point_mass", "linear_kinematic", "dynamic"}) {
    for (const char* sc : {"phantom_cleared", "phantom_persistent", "follow_drive",
                           "limited_fov_intersection", "s_shape_free", "s_shape_two_groups",
                           "corner_180_two_groups", "t_intersection_rule_violation"}) {
      out.emplace_back(sc, model);
    }
  }
  return out;
}

INSTANTIATE_TEST_SUITE_P(EveryScenarioAndModel, RiccatiIpmClosedLoop, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           return std::get<0>(i.param) + "_" + std::get<1>(i.param);
                         });

}  // namespace
}  // namespace dtmpc
