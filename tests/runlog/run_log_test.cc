// The run log (schema dtmpc.run/2): bounded significant digits, the file text
// parses to the same value as run_to_json, one record per replan with its
// index, ticks and the new blocks, the per-replan callback (and stopping a run
// from it), and the size of an M = 2, N = 60 record.

#include "dtmpc/runlog/run_log.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/scenario/scenario_loader.h"

namespace dtmpc {
namespace {

TEST(LogNumberTest, RoundsToSixSignificantDigits) {
  EXPECT_EQ(log_number(1.23456789).dump(), "1.23457");
  EXPECT_EQ(log_number(-0.000123456789).dump(), "-0.000123457");
  EXPECT_EQ(log_number(1234.56789).dump(), "1234.57");
  EXPECT_EQ(log_number(0.1).dump(), "0.1");
  EXPECT_EQ(log_number(10.0).dump(), "10.0");
  EXPECT_TRUE(log_number(std::numeric_limits<double>::quiet_NaN()).is_null());
  EXPECT_TRUE(log_number(std::numeric_limits<double>::infinity()).is_null());
  // Rounding is idempotent: what the log holds reads back to the same text.
  const double once = log_number(2.0 / 3.0).get<double>();
  EXPECT_EQ(log_number(once).dump(), log_number(2.0 / 3.0).dump());
}

/// A short phantom_cleared run (1 s, k = 4: three replans). Its first replan
/// plans M = 2 branches (phantom real / not) over N = 60 support points.
class RunLogTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario_ = new Scenario(
        load_scenario("phantom_cleared", {"loop.duration_s=1.0", "solver.time_budget_s=2.0"}));
    indices_ = new std::vector<int>();
    run_ = new RunResult(run_closed_loop(*scenario_, {}, [](const RunResult& run, int i) {
      // The record of replan i can be made in the callback.
      EXPECT_EQ(static_cast<int>(run.steps.size()), i + 1);
      EXPECT_EQ(static_cast<int>(run.contexts.size()), i + 1);
      EXPECT_EQ(step_to_json(run, i).at("index"), i);
      indices_->push_back(i);
      return true;
    }));
  }
  static void TearDownTestSuite() {
    delete run_;
    delete indices_;
    delete scenario_;
  }
  static Scenario* scenario_;
  static RunResult* run_;
  static std::vector<int>* indices_;
};
Scenario* RunLogTest::scenario_ = nullptr;
RunResult* RunLogTest::run_ = nullptr;
std::vector<int>* RunLogTest::indices_ = nullptr;

TEST_F(RunLogTest, CallbackSeesEveryReplanInOrder) {
  ASSERT_EQ(run_->steps.size(), 3u);
  EXPECT_EQ(*indices_, (std::vector<int>{0, 1, 2}));
  EXPECT_FALSE(run_->stopped_early);
}

TEST_F(RunLogTest, FileTextParsesToTheLogValue) {
  const std::string text = run_log_text(*scenario_, *run_);
  const nlohmann::json parsed = nlohmann::json::parse(text);
  EXPECT_EQ(parsed, run_to_json(*scenario_, *run_));
  EXPECT_EQ(parsed.at("schema"), "dtmpc.run/2");
  // One record per line: the line of step i is its record's compact text.
  for (int i = 0; i < 3; ++i) {
    EXPECT_NE(text.find("\n  " + step_to_json(*run_, i).dump()), std::string::npos) << i;
  }
}

TEST_F(RunLogTest, RecordHasTheSchemaTwoBlocks) {
  const nlohmann::json log = run_to_json(*scenario_, *run_);
  const int k = scenario_->config.ocp.pinned_steps;
  int ticks = 0;
  for (int i = 0; i < 3; ++i) {
    const nlohmann::json& r = log.at("steps").at(i);
    EXPECT_EQ(r.at("index"), i);
    for (const char* key :
         {"t_s", "accepted", "ego_measured", "pinned_inputs", "plan", "z_plan", "weights",
          "decision", "chance_margins", "collision_distance", "min_clearance_m", "solver",
          "t_pin_s", "verdict", "perception", "truth", "predictions", "ticks"}) {
      EXPECT_TRUE(r.contains(key)) << "replan " << i << " lacks " << key;
    }
    // k ticks per replan; the last replan of the 10-tick run commands the remaining 2.
    EXPECT_EQ(r.at("ticks").size(), static_cast<size_t>(i < 2 ? k : 10 - 2 * k));
    // The ticks of the records are the log's trajectory, in order.
    for (const nlohmann::json& t : r.at("ticks")) EXPECT_EQ(t, log.at("trajectory").at(ticks++));
    EXPECT_EQ(r.at("truth").at("agents").size(), scenario_->agents.size());
    EXPECT_FALSE(r.at("truth").at("agents").at(0).at("real").get<bool>());  // the phantom
    EXPECT_EQ(r.at("verdict").at("ok").get<bool>(), r.at("accepted").get<bool>());
  }
  EXPECT_EQ(ticks, static_cast<int>(log.at("trajectory").size()));
  // The phantom is perceived (existence 0.5) before it is resolved at 0.3 s:
  // replan 0 sees it and predicts it over the whole horizon.
  const nlohmann::json& r0 = log.at("steps").at(0);
  ASSERT_EQ(r0.at("perception").at("objects").size(), 1u);
  EXPECT_DOUBLE_EQ(r0.at("perception").at("objects").at(0).at("existence_probability"), 0.5);
  const nlohmann::json& pred = r0.at("predictions").at(0);
  const size_t n1 = static_cast<size_t>(scenario_->config.ocp.num_steps) + 1;
  EXPECT_EQ(pred.at("s_m").size(), n1);
  EXPECT_EQ(pred.at("ellipse_m").size(), n1);
  // The occupancy ellipse holds at least the object's rectangle (sqrt 2 times its half-sides).
  EXPECT_GE(pred.at("ellipse_m").at(5).at(0).get<double>(),
            std::sqrt(2.0) * 0.5 * pred.at("length_m").get<double>());
  EXPECT_EQ(pred.at("near_route").at(0), 1);
  EXPECT_EQ(log_number(1.23456789, kPredictionSignificantDigits).dump(), "1.2346");
  // Along-route uncertainty grows with prediction time.
  EXPECT_GT(pred.at("sigma_lon_m").at(60).get<double>(),
            pred.at("sigma_lon_m").at(0).get<double>());
  // World block: the route's centerline and the ego's covering circles.
  const nlohmann::json& world = log.at("world");
  EXPECT_EQ(world.at("num_steps"), 60);
  EXPECT_EQ(world.at("pinned_steps"), k);
  EXPECT_GE(world.at("routes").at(0).at("centerline_m").size(), 2u);
  EXPECT_EQ(world.at("ego").at("circle_offsets_m").size(), 3u);
}

TEST_F(RunLogTest, TwoBranchRecordStaysBelow32KiB) {
  // phantom_cleared predicts one object; four (s_shape_two_groups) make ~30 KB,
  // measured by tests/server/server_bench.
  const nlohmann::json r0 = step_to_json(*run_, 0);
  ASSERT_EQ(r0.at("plan").at("branches").size(), 2u);
  ASSERT_EQ(r0.at("plan").at("branches").at(0).at("states").size(), 61u);
  const size_t bytes = r0.dump().size();
  EXPECT_LE(bytes, 32u * 1024u);
  RecordProperty("record_bytes", static_cast<int>(bytes));
}

TEST(RunLogStopTest, CallbackReturningFalseEndsTheRun) {
  const Scenario scenario =
      load_scenario("phantom_cleared", {"loop.duration_s=2.0", "solver.time_budget_s=2.0"});
  int calls = 0;
  const RunResult run = run_closed_loop(scenario, {}, [&](const RunResult&, int i) {
    ++calls;
    return i < 1;  // stop after the second replan
  });
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(run.steps.size(), 2u);
  EXPECT_TRUE(run.stopped_early);
  EXPECT_EQ(run.summary.replans, 2);
  EXPECT_EQ(run.ticks.size(), 2u * scenario.config.ocp.pinned_steps);
  EXPECT_TRUE(run_to_json(scenario, run).at("stopped_early").get<bool>());
}

}  // namespace
}  // namespace dtmpc
