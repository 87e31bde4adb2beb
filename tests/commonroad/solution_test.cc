// A closed-loop run of a CommonRoad sample, its verdicts and its solution
// file (sim/closed_loop.h, commonroad/solution.h).

#include "dtmpc/commonroad/solution.h"

#include <cmath>

#include <gtest/gtest.h>

#include "dtmpc/commonroad/import.h"
#include "dtmpc/commonroad/run_judge.h"
#include "dtmpc/commonroad/vehicle_parameters.h"
#include "dtmpc/sim/closed_loop.h"

#include "commonroad_test_util.h"

namespace dtmpc::commonroad {
namespace {

struct TutorialRun {
  Scenario scenario;
  RunResult run;
};

// ZAM_Tutorial-1_1: 22 m/s behind a slower recorded car; goal lanelet 1
// in time steps 35..40.
const TutorialRun& tutorial() {
  static const TutorialRun r = [] {
    TutorialRun t;
    // The iterations budget: the outcome does not depend on the machine's load.
    t.scenario = load_commonroad_scenario(testing::sample("ZAM_Tutorial-1_1_T-1"), {},
                                          {"solver.budget_mode=iterations"});
    t.run = run_closed_loop(t.scenario);
    judge_commonroad(t.scenario, &t.run);
    return t;
  }();
  return r;
}

TEST(CommonRoadRun, TutorialReachesTheGoalAndEndsThere) {
  const RunSummary& s = tutorial().run.summary;
  ASSERT_TRUE(s.goal_reached);
  EXPECT_TRUE(*s.goal_reached) << s.goal_note;
  EXPECT_EQ(s.goal_note, "reached at t = 3.50 s");
  // Judged (whether or not the recorded car 42, merging in at 23 m/s, reaches
  // the ego: the benchmark reports that), and the sim's count agrees.
  ASSERT_TRUE(s.commonroad_collision_free) << s.commonroad_collision_note;
  EXPECT_EQ(*s.commonroad_collision_free, s.collisions == 0) << s.commonroad_collision_note;
  // The goal ends the run at its first tick (time step 35), before 4.0 s.
  EXPECT_EQ(tutorial().run.ticks.size(), 35u);
}

TEST(CommonRoadRun, TheSolutionStartsAtTheInitialStateOnePerTimeStep) {
  const Solution s = make_solution(tutorial().scenario, tutorial().run);
  EXPECT_EQ(s.benchmark_id, "KS1:SM1:ZAM_Tutorial-1_1_T-1:2020a");
  EXPECT_EQ(s.planning_problem_id, "100");
  ASSERT_EQ(s.states.size(), tutorial().run.ticks.size() + 1);
  EXPECT_DOUBLE_EQ(s.states[0].x_m, 15.0);
  EXPECT_DOUBLE_EQ(s.states[0].y_m, 0.0);
  // KS: the rear axle's speed v cos(beta), beta of the first step's steering.
  const double beta0 = std::atan(kFordEscort.b_m / kFordEscort.wheelbase_m() *
                                 std::tan(tutorial().run.ticks[0].delta_rad));
  EXPECT_NEAR(s.states[0].velocity_mps, 22.0 * std::cos(beta0), 1e-12);
  EXPECT_DOUBLE_EQ(s.states[0].steering_angle_rad, tutorial().run.ticks[0].delta_rad);
  const Solution st = make_solution(tutorial().scenario, tutorial().run, "SM1", "ST");
  EXPECT_EQ(st.benchmark_id, "ST1:SM1:ZAM_Tutorial-1_1_T-1:2020a");
  EXPECT_DOUBLE_EQ(st.states[0].velocity_mps, 22.0);
  EXPECT_DOUBLE_EQ(st.states[0].steering_angle_rad, 0.0);
  for (std::size_t i = 0; i < s.states.size(); ++i) EXPECT_EQ(s.states[i].time_step, int(i));
  EXPECT_GT(s.computation_time_s, 0.0);
}

TEST(CommonRoadRun, TheSolutionXmlReadsBack) {
  for (const char* model : {"KS", "ST"}) {
    SCOPED_TRACE(model);
    const Solution s = make_solution(tutorial().scenario, tutorial().run, "JB1", model);
    const std::string xml = solution_xml(s);
    EXPECT_NE(xml.find("<CommonRoadSolution benchmark_id=\"" + std::string(model) +
                       "1:JB1:ZAM_Tutorial-1_1_T-1:2020a\""),
              std::string::npos);
    EXPECT_NE(xml.find(std::string("<") + (model[0] == 'K' ? "ksState" : "stState") + ">"),
              std::string::npos);
    const Solution t = read_solution_text(xml, "solution.xml");
    EXPECT_EQ(t.vehicle_model, model);
    EXPECT_EQ(t.vehicle_type, 1);
    EXPECT_EQ(t.cost_function, "JB1");
    EXPECT_EQ(t.scenario_id, "ZAM_Tutorial-1_1_T-1");
    ASSERT_EQ(t.states.size(), s.states.size());
    for (std::size_t i = 0; i < s.states.size(); ++i) {
      EXPECT_EQ(t.states[i].x_m, s.states[i].x_m);  // %.17g: exact
      EXPECT_EQ(t.states[i].velocity_mps, s.states[i].velocity_mps);
      EXPECT_EQ(t.states[i].time_step, s.states[i].time_step);
    }
  }
}

TEST(CommonRoadRun, ASolutionNeedsACommonRoadScenarioAndAKnownCostFunction) {
  Scenario plain = tutorial().scenario;
  plain.commonroad.reset();
  EXPECT_THROW(make_solution(plain, tutorial().run), std::invalid_argument);
  EXPECT_THROW(make_solution(tutorial().scenario, tutorial().run, "XX9"), std::invalid_argument);
  EXPECT_THROW(make_solution(tutorial().scenario, tutorial().run, "SM1", "MB"),
               std::invalid_argument);
}

}  // namespace
}  // namespace dtmpc::commonroad
