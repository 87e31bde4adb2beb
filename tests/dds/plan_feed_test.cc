// The dashboard's view of the wire: PlanFeed hands on, for every Plan a publisher sends on
// /dtmpc/plan, the record the dashboard's event stream carries for the same replan run in its
// own process (step_to_json(run, i)) — every field but the simulator's "truth" and "ticks", with
// "perception" read from the input topics, also for a plan that arrives before its inputs — and
// reports a plan of another layout naming the field instead of forwarding it; a feed that joins
// after a replan's inputs were published still shows them.

#include "dtmpc/dds/plan_feed.h"

#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/dds/adapter.h"
#include "dtmpc/dds/qos.h"
#include "dtmpc/dds/topics.h"
#include "dtmpc/runlog/run_log.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/closed_loop.h"

#include "dds/dds_test_util.h"

namespace dtmpc::dds {
namespace {

TEST(PlanFeed, ForwardsTheInProcessRecordOfEveryPlanAndReportsForeignLayouts) {
  testing::use_loopback_config();
  const int domain = 112;
  // Three replans; the phantom (perceived from t = 0) makes the perception and
  // predictions blocks non-trivial.
  const Scenario s =
      load_scenario("phantom_cleared", {"loop.duration_s=1.2", "solver.time_budget_s=5.0"});
  const RunResult run = run_closed_loop(s);
  ASSERT_GE(run.steps.size(), 3u);
  const int nx = mpcc_state_dim(run.config.loop.planner_model);

  std::mutex mutex;
  std::vector<std::pair<nlohmann::json, PlanSource>> records;
  std::vector<std::string> errors;
  PlanFeed feed(
      domain, s,
      [&](const nlohmann::json& r, const PlanSource& source) {
        std::lock_guard<std::mutex> lock(mutex);
        records.emplace_back(r, source);
      },
      [&](const std::string& e) {
        std::lock_guard<std::mutex> lock(mutex);
        errors.push_back(e);
      });

  // A node stand-in and its vehicle on their own participant, the inputs with the simulator's
  // QoS (reliable, transient-local).
  Entity participant = make_participant(domain);
  const QosPtr qos = ros_qos();
  const QosPtr inputs = ros_qos(Durability::kTransientLocal, 10);
  Writer<msg::Plan> writer(participant.get(), ros_topic(topics::kPlan), qos.get());
  Writer<msg::EgoState> ego(participant.get(), ros_topic(topics::kEgoState), inputs.get());
  Writer<msg::ObjectList> objects(participant.get(), ros_topic(topics::kObjects), inputs.get());
  Writer<msg::Visibility> visibility(participant.get(), ros_topic(topics::kVisibility),
                                     inputs.get());
  ASSERT_TRUE(testing::wait_for([&] {
    // The feed reads each input reliably (and best-effort, for best-effort publishers).
    return writer.matched() == 1 && ego.matched_reliable() == 1 &&
           objects.matched_reliable() == 1 && visibility.matched_reliable() == 1 &&
           feed.nodes() == 1;
  }));
  std::vector<nlohmann::json> expected;
  const std::vector<std::string> intersections = InputSchema::of(s).intersection_ids;
  for (size_t i = 0; i < run.steps.size(); ++i) {
    // The inputs of replan i as the simulator publishes them, then the plan — except replan 1,
    // whose plan overtakes its inputs (as when an input packet is lost and resent): the feed
    // must wait for them rather than forward the plan without its perception.
    const Perception& p = run.contexts[i].perception;
    const auto write_plan = [&] {
      OwnedSample<msg::Plan> m;
      encode(run.steps[i], run.records[i], nx, kDefaultFrameId, m.get());
      writer.write(*m);
    };
    if (i == 1) {
      write_plan();
      std::this_thread::sleep_for(std::chrono::milliseconds(30));
    }
    {
      OwnedSample<msg::ObjectList> m;
      encode(ObjectsMeasurement{p.time_s, p.objects}, kDefaultFrameId, m.get());
      objects.write(*m);
    }
    {
      OwnedSample<msg::Visibility> m;
      encode(VisibilityMeasurement{p.time_s, p.ego_visible_m, p.crossing_visible_m}, intersections,
             kDefaultFrameId, m.get());
      visibility.write(*m);
    }
    {
      EgoMeasurement e;
      e.time_s = p.time_s;
      e.state = p.ego_state;
      OwnedSample<msg::EgoState> m;
      encode(e, kDefaultFrameId, m.get());
      ego.write(*m);
    }
    if (i != 1) write_plan();
    // The in-process event's record without what only the simulator knows.
    nlohmann::json in_process = step_to_json(run, static_cast<int>(i));
    in_process.erase("truth");
    in_process.erase("ticks");
    expected.push_back(in_process);
  }
  // A plan of another horizon layout (one more pinned step).
  const int k = run.config.ocp.pinned_steps;
  {
    OwnedSample<msg::Plan> m;
    ReplanRecord other = run.records[0];
    other.index = 99;
    encode(run.steps[0], other, nx, kDefaultFrameId, m.get());
    m->pinned_steps = k + 1;
    writer.write(*m);
  }
  ASSERT_TRUE(testing::wait_for([&] {
    std::lock_guard<std::mutex> lock(mutex);
    return records.size() == run.steps.size() && errors.size() == 1;
  }));
  std::lock_guard<std::mutex> lock(mutex);
  bool some_objects = false;
  for (size_t i = 0; i < records.size(); ++i) {
    const nlohmann::json& r = records[i].first;
    EXPECT_EQ(records[i].second.index, static_cast<int>(i));
    EXPECT_EQ(records[i].second.publication, records[0].second.publication);
    EXPECT_NE(records[i].second.publication, 0u);
    for (const auto& [key, value] : expected[i].items()) {
      ASSERT_TRUE(r.contains(key)) << "replan " << i << " lacks \"" << key << "\"";
      if (key == "solver") continue;
      EXPECT_EQ(r[key], value) << "replan " << i << ", \"" << key << "\"";
    }
    // The solver's members exactly, but its times: the wire carries seconds, so a time in ms
    // computed again from them may round the other way in its last logged digit.
    const nlohmann::json& solver = expected[i]["solver"];
    for (const auto& [key, value] : solver.items()) {
      ASSERT_TRUE(r["solver"].contains(key)) << "replan " << i << " lacks solver." << key;
      const bool time = key.size() > 3 && key.compare(key.size() - 3, 3, "_ms") == 0;
      if (time && value.is_number() && r["solver"][key].is_number()) {
        const double a = value.get<double>(), b = r["solver"][key].get<double>();
        EXPECT_NEAR(b, a, 1e-5 * std::abs(a) + 1e-9) << "replan " << i << ", solver." << key;
      } else {
        EXPECT_EQ(r["solver"][key], value) << "replan " << i << ", solver." << key;
      }
    }
    EXPECT_EQ(r["solver"].size(), solver.size()) << "replan " << i;
    for (const auto& [key, value] : r.items()) {
      EXPECT_TRUE(expected[i].contains(key)) << "replan " << i << " has extra \"" << key << "\"";
    }
    some_objects = some_objects || !r["perception"]["objects"].empty();
  }
  EXPECT_TRUE(some_objects) << "no replan had a perceived object: the check is vacuous";
  EXPECT_EQ(errors[0].rfind("/dtmpc/plan: pinned_steps must be k = " + std::to_string(k), 0), 0u)
      << errors[0];
  EXPECT_EQ(feed.received(), static_cast<int>(run.steps.size()));
  EXPECT_EQ(feed.rejected(), 1);
}

TEST(PlanFeed, APlanWhoseInputsNeverComeIsForwardedWithoutPerceptionAfterTheWait) {
  testing::use_loopback_config();
  const int domain = 113;
  const Scenario s =
      load_scenario("phantom_cleared", {"loop.duration_s=0.2", "solver.time_budget_s=5.0"});
  const RunResult run = run_closed_loop(s);
  ASSERT_GE(run.steps.size(), 1u);
  const int nx = mpcc_state_dim(run.config.loop.planner_model);
  using Clock = std::chrono::steady_clock;
  std::mutex mutex;
  std::vector<std::pair<nlohmann::json, Clock::time_point>> records;
  PlanFeed feed(domain, s, [&](const nlohmann::json& r, const PlanSource&) {
    std::lock_guard<std::mutex> lock(mutex);
    records.emplace_back(r, Clock::now());
  });
  // An EgoState writer is matched (so the feed waits for it) but never sends the plan's stamp.
  Entity participant = make_participant(domain);
  const QosPtr qos = ros_qos();
  Writer<msg::Plan> writer(participant.get(), ros_topic(topics::kPlan), qos.get());
  Writer<msg::EgoState> ego(participant.get(), ros_topic(topics::kEgoState),
                            ros_qos(Durability::kTransientLocal, 10).get());
  ASSERT_TRUE(testing::wait_for([&] { return ego.matched_reliable() == 1 && feed.nodes() == 1; }));
  OwnedSample<msg::Plan> m;
  encode(run.steps[0], run.records[0], nx, kDefaultFrameId, m.get());
  const Clock::time_point sent = Clock::now();
  writer.write(*m);
  ASSERT_TRUE(testing::wait_for([&] {
    std::lock_guard<std::mutex> lock(mutex);
    return records.size() == 1;
  }));
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_FALSE(records[0].first.contains("perception"));
  EXPECT_EQ(records[0].first["index"], 0);
  const double waited_s = std::chrono::duration<double>(records[0].second - sent).count();
  EXPECT_GE(waited_s, PlanFeed::kInputWaitS - 0.01) << "forwarded before its inputs could come";
  EXPECT_EQ(feed.received(), 1);
}

TEST(PlanFeed, AFeedThatJoinsAfterAReplansInputsStillShowsItsPerception) {
  // The simulator's writers are transient-local: a dashboard whose feed starts between a
  // replan's inputs and its plan (started at about the same time as node and sim, on a loaded
  // machine) still receives the inputs. With volatile writers it would not, ever.
  testing::use_loopback_config();
  const int domain = 116;
  const Scenario s =
      load_scenario("phantom_cleared", {"loop.duration_s=0.2", "solver.time_budget_s=5.0"});
  const RunResult run = run_closed_loop(s);
  ASSERT_GE(run.steps.size(), 1u);
  const int nx = mpcc_state_dim(run.config.loop.planner_model);
  Entity participant = make_participant(domain);
  const QosPtr inputs = ros_qos(Durability::kTransientLocal, 10);
  Writer<msg::Plan> writer(participant.get(), ros_topic(topics::kPlan), ros_qos().get());
  Writer<msg::EgoState> ego(participant.get(), ros_topic(topics::kEgoState), inputs.get());
  Writer<msg::ObjectList> objects(participant.get(), ros_topic(topics::kObjects), inputs.get());
  Writer<msg::Visibility> visibility(participant.get(), ros_topic(topics::kVisibility),
                                     inputs.get());
  const Perception& p = run.contexts[0].perception;
  {
    OwnedSample<msg::ObjectList> m;
    encode(ObjectsMeasurement{p.time_s, p.objects}, kDefaultFrameId, m.get());
    objects.write(*m);
    OwnedSample<msg::Visibility> v;
    encode(VisibilityMeasurement{p.time_s, p.ego_visible_m, p.crossing_visible_m},
           InputSchema::of(s).intersection_ids, kDefaultFrameId, v.get());
    visibility.write(*v);
    EgoMeasurement e;
    e.time_s = p.time_s;
    e.state = p.ego_state;
    OwnedSample<msg::EgoState> g;
    encode(e, kDefaultFrameId, g.get());
    ego.write(*g);
  }
  std::mutex mutex;
  std::vector<nlohmann::json> records;
  PlanFeed feed(domain, s, [&](const nlohmann::json& r, const PlanSource&) {
    std::lock_guard<std::mutex> lock(mutex);
    records.push_back(r);
  });
  ASSERT_TRUE(testing::wait_for([&] {
    return feed.nodes() == 1 && ego.matched_reliable() == 1 && objects.matched_reliable() == 1 &&
           visibility.matched_reliable() == 1;
  }));
  OwnedSample<msg::Plan> m;
  encode(run.steps[0], run.records[0], nx, kDefaultFrameId, m.get());
  writer.write(*m);
  ASSERT_TRUE(testing::wait_for([&] {
    std::lock_guard<std::mutex> lock(mutex);
    return records.size() == 1;
  }));
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_TRUE(records[0].contains("perception"));
  nlohmann::json expected = step_to_json(run, 0);
  EXPECT_EQ(records[0]["perception"], expected["perception"]);
}

}  // namespace
}  // namespace dtmpc::dds
