// The dashboard's view of the wire: PlanFeed hands on the run-log record of every Plan a publisher
// sends on /dtmpc/plan — the record step_to_json writes for the planner's own step — and reports a
// plan of another layout naming the field instead of forwarding it.

#include "dtmpc/dds/plan_feed.h"

#include <mutex>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/dds/adapter.h"
#include "dtmpc/dds/qos.h"
#include "dtmpc/dds/topics.h"
#include "dtmpc/io/run_log.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/closed_loop.h"

#include "dds/dds_test_util.h"

namespace dtmpc::dds {
namespace {

TEST(PlanFeed, ForwardsTheRunLogRecordOfEveryPlanAndReportsForeignLayouts) {
  testing::use_loopback_config();
  const int domain = 112;
  const Scenario s =
      load_scenario("phantom_cleared", {"loop.duration_s=0.6", "solver.time_budget_s=5.0"});
  const RunResult run = run_closed_loop(s);
  ASSERT_GE(run.steps.size(), 2u);
  const int nx = mpcc_state_dim(run.config.loop.planner_model);

  std::mutex mutex;
  std::vector<std::pair<nlohmann::json, int>> records;
  std::vector<std::string> errors;
  PlanFeed feed(
      domain, run.config,
      [&](const nlohmann::json& r, int index) {
        std::lock_guard<std::mutex> lock(mutex);
        records.emplace_back(r, index);
      },
      [&](const std::string& e) {
        std::lock_guard<std::mutex> lock(mutex);
        errors.push_back(e);
      });

  // A node stand-in on its own participant.
  Entity participant = make_participant(domain);
  const QosPtr qos = ros_qos();
  Writer<msg::Plan> writer(participant.get(), ros_topic(topics::kPlan), qos.get());
  ASSERT_TRUE(testing::wait_for([&] { return writer.matched() == 1 && feed.nodes() == 1; }));
  std::vector<nlohmann::json> expected;
  for (size_t i = 0; i < run.steps.size(); ++i) {
    OwnedSample<msg::Plan> m;
    encode(run.steps[i], static_cast<int>(i), nx, run.config, kDefaultFrameId, m.get());
    writer.write(*m);
    // What the page gets is what the message carries, decoded as the sim decodes it.
    PlannerStep back;
    std::string error;
    ASSERT_TRUE(decode(*m, run.config, &back, nullptr, &error)) << error;
    expected.push_back(step_to_json(back, nx));
  }
  // A plan of another horizon layout (one more pinned step).
  const int k = run.config.ocp.pinned_steps;
  {
    OwnedSample<msg::Plan> m;
    encode(run.steps[0], 99, nx, run.config, kDefaultFrameId, m.get());
    m->pinned_steps = k + 1;
    writer.write(*m);
  }
  ASSERT_TRUE(testing::wait_for([&] {
    std::lock_guard<std::mutex> lock(mutex);
    return records.size() == run.steps.size() && errors.size() == 1;
  }));
  std::lock_guard<std::mutex> lock(mutex);
  for (size_t i = 0; i < records.size(); ++i) {
    EXPECT_EQ(records[i].second, static_cast<int>(i));
    EXPECT_EQ(records[i].first, expected[i]) << "replan " << i;
    EXPECT_EQ(records[i].first["t_s"].get<double>(), run.steps[i].time_s);
  }
  EXPECT_EQ(errors[0].rfind("/dtmpc/plan: pinned_steps must be k = " + std::to_string(k), 0), 0u)
      << errors[0];
  EXPECT_EQ(feed.received(), static_cast<int>(run.steps.size()));
  EXPECT_EQ(feed.rejected(), 1);
}

}  // namespace
}  // namespace dtmpc::dds
