// The adapter between dtmpc's structs and the dtmpc_msgs types: a plan travels so that the run-log
// record written from the received message equals the one written from the planner's step (one
// schema from planner to screen), the perception inputs round-trip exactly, and every kind of bad
// sample is rejected with the field named.

#include "dtmpc/dds/adapter.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "dtmpc/runlog/run_log.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/closed_loop.h"
#include "dtmpc/sim/sensor.h"
#include "dtmpc/sim/world.h"

#include "dds/dds_test_util.h"

namespace dtmpc::dds {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Whether two JSON values have the same structure, keys, strings and booleans, and numbers equal
/// to a relative 1e-12 (unit conversions on the way, ms -> s -> ms, may change the last bit).
::testing::AssertionResult same_record(const nlohmann::json& a, const nlohmann::json& b,
                                       const std::string& at = "") {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    if (std::abs(x - y) <= 1e-12 * std::max(1.0, std::abs(x))) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << at << ": " << x << " != " << y;
  }
  if (a.type() != b.type()) {
    return ::testing::AssertionFailure() << at << ": " << a.dump() << " vs " << b.dump();
  }
  if (a.is_object()) {
    if (a.size() != b.size()) return ::testing::AssertionFailure() << at << ": key sets differ";
    for (auto it = a.begin(); it != a.end(); ++it) {
      if (!b.contains(it.key())) return ::testing::AssertionFailure() << at << ": no " << it.key();
      auto r = same_record(it.value(), b.at(it.key()), at + "/" + it.key());
      if (!r) return r;
    }
    return ::testing::AssertionSuccess();
  }
  if (a.is_array()) {
    if (a.size() != b.size()) return ::testing::AssertionFailure() << at << ": lengths differ";
    for (size_t i = 0; i < a.size(); ++i) {
      auto r = same_record(a[i], b[i], at + "/" + std::to_string(i));
      if (!r) return r;
    }
    return ::testing::AssertionSuccess();
  }
  if (a == b) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << at << ": " << a.dump() << " vs " << b.dump();
}

/// A short phantom_cleared run (M = 2 branches, one phantom and one real object).
const RunResult& sample_run() {
  static const RunResult run = [] {
    const Scenario s =
        load_scenario("phantom_cleared", {"loop.duration_s=1.0", "solver.time_budget_s=5.0"});
    return run_closed_loop(s);
  }();
  return run;
}

TEST(PlanAdapter, RunLogRecordFromTheMessageEqualsTheRecordFromThePlannerStep) {
  const RunResult& run = sample_run();
  ASSERT_GE(run.steps.size(), 3u);
  const int nx = mpcc_state_dim(run.config.loop.planner_model);
  for (size_t i = 0; i < run.steps.size(); ++i) {
    const PlannerStep& step = run.steps[i];
    const ReplanRecord& record = run.records[i];
    OwnedSample<msg::Plan> m;
    encode(step, record, nx, kDefaultFrameId, m.get());
    PlannerStep back;
    ReplanRecord back_record;
    std::string error;
    ASSERT_TRUE(decode(*m, run.config, &back, &back_record, &error)) << error;
    EXPECT_EQ(back_record.index, static_cast<int>(i));
    EXPECT_TRUE(same_record(plan_record_to_json(back, back_record, run.config),
                            plan_record_to_json(step, record, run.config)))
        << "replan " << i;
    EXPECT_EQ(back_record, record) << "replan " << i;
    // Beyond the schema-1 fields: the plan executes exactly, and costs, budget and predictions
    // (what the dashboard draws) arrive unchanged.
    ASSERT_EQ(back.plan.num_branches(), step.plan.num_branches());
    for (int b = 0; b < step.plan.num_branches(); ++b) {
      EXPECT_EQ(back.plan.branches[b].inputs, step.plan.branches[b].inputs);
      EXPECT_EQ(back.plan.branches[b].states, step.plan.branches[b].states);
    }
    EXPECT_EQ(back.time_budget_s, step.time_budget_s);
    EXPECT_EQ(back.evaluation.total_cost, step.evaluation.total_cost);
    EXPECT_EQ(back.evaluation.cost_by_family, step.evaluation.cost_by_family);
    EXPECT_EQ(back.evaluation.min_collision_distance, step.evaluation.min_collision_distance);
    ASSERT_EQ(back.scene.objects.size(), step.scene.objects.size());
    for (size_t o = 0; o < step.scene.objects.size(); ++o) {
      const ObjectPrediction& a = step.scene.objects[o];
      const ObjectPrediction& b = back.scene.objects[o];
      EXPECT_EQ(b.id, a.id);
      ASSERT_EQ(b.samples.size(), a.samples.size());
      for (size_t j = 0; j < a.samples.size(); ++j) {
        EXPECT_EQ(b.samples[j].x_m, a.samples[j].x_m);
        EXPECT_EQ(b.samples[j].covariance, a.samples[j].covariance);
        EXPECT_DOUBLE_EQ(b.samples[j].variance_lon_m2, a.samples[j].variance_lon_m2);
        EXPECT_EQ(b.samples[j].near_route, a.samples[j].near_route);
        EXPECT_EQ(b.samples[j].follow, a.samples[j].follow);
      }
    }
  }
  // The sample exercises what matters: two branches and predicted objects.
  EXPECT_EQ(run.steps[0].plan.num_branches(), 2);
  EXPECT_FALSE(run.steps[0].scene.objects.empty());
}

// The receiver logs the sender's judgement: a receiver configured with another tolerance and
// risk level reads the verdict and the occupancy ellipses from the wire instead of recomputing
// them with its own.
TEST(PlanAdapter, TheDecodedRecordIsTheSendersNotTheReceiversJudgement) {
  const RunResult& run = sample_run();
  const int nx = mpcc_state_dim(run.config.loop.planner_model);
  const PlannerStep& step = run.steps[0];
  ASSERT_FALSE(step.scene.objects.empty());
  OwnedSample<msg::Plan> m;
  encode(step, run.records[0], nx, kDefaultFrameId, m.get());
  RunConfig receiver = run.config;
  receiver.solver.constraint_tolerance = 1e-30;  // the receiver would call the plan violating
  receiver.ocp.risk_alpha = 0.4;                 // and draw smaller ellipses
  PlannerStep back;
  ReplanRecord record;
  std::string error;
  ASSERT_TRUE(decode(*m, receiver, &back, &record, &error)) << error;
  EXPECT_EQ(record, run.records[0]);
  const nlohmann::json logged = plan_record_to_json(back, record, receiver);
  EXPECT_EQ(logged.at("verdict").at("tolerance"),
            log_number(run.config.solver.constraint_tolerance));
  EXPECT_EQ(logged.at("verdict").at("ok"), run.records[0].verdict.ok);
  EXPECT_EQ(
      logged.at("predictions").at(0).at("ellipse_m").at(0).at(0),
      log_number(run.records[0].predictions[0].ellipse_m[0][0], kPredictionSignificantDigits));
  // What the receiver's own judgement would have been differs, so the check above can fail.
  const ReplanRecord own = make_replan_record(back, 0, receiver);
  EXPECT_NE(own.verdict.tolerance, record.verdict.tolerance);
  EXPECT_NE(own.predictions[0].ellipse_m[0], record.predictions[0].ellipse_m[0]);
}

TEST(PlanAdapter, RejectsAPlanOfAnotherLayoutOrWithNonFiniteInputs) {
  const RunResult& run = sample_run();
  const int nx = mpcc_state_dim(run.config.loop.planner_model);
  OwnedSample<msg::Plan> m;
  encode(run.steps[0], run.records[0], nx, kDefaultFrameId, m.get());
  PlannerStep back;
  ReplanRecord record;
  std::string error;
  RunConfig other = run.config;
  other.ocp.num_steps = 40;
  EXPECT_FALSE(decode(*m, other, &back, &record, &error));
  EXPECT_NE(error.find("branches[0].states and inputs must hold"), std::string::npos) << error;
  other = run.config;
  other.loop.planner_model = VehicleModelKind::kDynamic;
  EXPECT_FALSE(decode(*m, other, &back, &record, &error));
  EXPECT_NE(error.find("state_layout 'x,y,psi,v,s' is not the planner model's"), std::string::npos)
      << error;
  m->branches._buffer[1].inputs._buffer[7] = kNaN;
  EXPECT_FALSE(decode(*m, run.config, &back, &record, &error));
  EXPECT_EQ(error, "branches[1].inputs[7] must be finite, got nan");
  m->accepted = false;  // a rejected candidate may hold anything
  EXPECT_TRUE(decode(*m, run.config, &back, &record, &error)) << error;
}

/// Perception of s_shape_two_groups at t = 0 (several objects), and its scenario.
struct Sensed {
  Scenario scenario = load_scenario("s_shape_two_groups");
  Perception perception = testing::first_perception(scenario);
};

TEST(InputAdapter, PerceptionRoundTripsExactly) {
  const Sensed s;
  const InputSchema schema = InputSchema::of(s.scenario);
  ASSERT_GE(s.perception.objects.size(), 2u);

  OwnedSample<msg::ObjectList> objects;
  encode(ObjectsMeasurement{1.5, s.perception.objects}, kDefaultFrameId, objects.get());
  ObjectsMeasurement got;
  std::string error;
  ASSERT_TRUE(decode(*objects, schema, &got, &error)) << error;
  EXPECT_EQ(got.time_s, 1.5);
  ASSERT_EQ(got.objects.size(), s.perception.objects.size());
  for (size_t i = 0; i < got.objects.size(); ++i) {
    const PerceivedObject& a = s.perception.objects[i];
    const PerceivedObject& b = got.objects[i];
    EXPECT_EQ(b.id, a.id);
    EXPECT_EQ(b.route, a.route);
    EXPECT_EQ(b.group, a.group);
    EXPECT_EQ(b.x_m, a.x_m);
    EXPECT_EQ(b.y_m, a.y_m);
    EXPECT_EQ(b.heading_rad, a.heading_rad);
    EXPECT_EQ(b.speed_mps, a.speed_mps);
    EXPECT_EQ(b.s_on_route_m, a.s_on_route_m);
    EXPECT_EQ(b.covariance, a.covariance);
    EXPECT_EQ(b.sigma_speed_mps, a.sigma_speed_mps);
    EXPECT_EQ(b.existence_probability, a.existence_probability);
    EXPECT_EQ(b.length_m, a.length_m);
    EXPECT_EQ(b.width_m, a.width_m);
  }

  EgoMeasurement ego;
  ego.time_s = 1.5;
  ego.state = s.perception.ego_state;
  ego.covariance[0] = ego.covariance[7] = 0.0025;
  ego.pinned = {0.01, -1.0, 9.0, 0.02, -1.5, 8.9};
  OwnedSample<msg::EgoState> em;
  encode(ego, kDefaultFrameId, em.get());
  EgoMeasurement ego_back;
  ASSERT_TRUE(decode(*em, schema, &ego_back, &error)) << error;
  EXPECT_EQ(ego_back.state, ego.state);
  EXPECT_EQ(ego_back.pinned, ego.pinned);
  EXPECT_EQ(ego_back.covariance, ego.covariance);
  EXPECT_EQ(ego_back.time_s, 1.5);

  OwnedSample<msg::Visibility> vm;
  encode(VisibilityMeasurement{1.5, s.perception.ego_visible_m, s.perception.crossing_visible_m},
         schema.intersection_ids, kDefaultFrameId, vm.get());
  VisibilityMeasurement v;
  ASSERT_TRUE(decode(*vm, schema, &v, &error)) << error;
  EXPECT_EQ(v.ego_visible_m, s.perception.ego_visible_m);
  EXPECT_EQ(v.crossing_visible_m, s.perception.crossing_visible_m);

  OwnedSample<msg::RouteArray> rm;
  encode(s.scenario.routes, 0.0, kDefaultFrameId, rm.get());
  std::vector<RouteSpec> routes;
  ASSERT_TRUE(decode(*rm, &routes, &error)) << error;
  ASSERT_EQ(routes.size(), s.scenario.routes.size());
  EXPECT_EQ(routes[0].id, s.scenario.routes[0].id);
  EXPECT_EQ(routes[0].route->vertices(), s.scenario.routes[0].route->vertices());
  EXPECT_EQ(routes[0].route->length(), s.scenario.routes[0].route->length());
}

/// Encodes the perception's objects, lets `mutate` damage the message and returns the error.
template <class F>
std::string object_error(F mutate) {
  const Sensed s;
  OwnedSample<msg::ObjectList> m;
  encode(ObjectsMeasurement{0.0, s.perception.objects}, kDefaultFrameId, m.get());
  mutate(*m);
  ObjectsMeasurement out;
  std::string error;
  if (decode(*m, InputSchema::of(s.scenario), &out, &error)) return "accepted";
  return error;
}

TEST(InputAdapter, RejectsBadObjectsNamingTheField) {
  EXPECT_EQ(object_error([](msg::ObjectList& m) { m.objects._buffer[1].x_m = kNaN; }),
            "objects[1].x_m must be finite, got nan");
  EXPECT_EQ(object_error([](msg::ObjectList& m) { m.objects._buffer[0].sigma_speed_mps = -0.5; }),
            "objects[0].sigma_speed_mps must be finite and >= 0, got -0.5");
  EXPECT_EQ(
      object_error([](msg::ObjectList& m) { m.objects._buffer[0].existence_probability = 1.5; }),
      "objects[0].existence_probability must lie in [0, 1], got 1.5");
  EXPECT_EQ(object_error([](msg::ObjectList& m) {
              m.objects._buffer[0].covariance_m2[3] = -1.0;
            }).rfind("objects[0].covariance_m2 must be positive semi-definite", 0),
            0u);
  const std::string unknown = object_error([](msg::ObjectList& m) {
    dds_free(m.objects._buffer[1].routes._buffer[0].route);
    m.objects._buffer[1].routes._buffer[0].route = dds_string_dup("nowhere");
  });
  EXPECT_EQ(unknown.rfind("objects[1].routes[0].route 'nowhere' is not a known route (known: ", 0),
            0u)
      << unknown;
  EXPECT_EQ(object_error([](msg::ObjectList& m) {
              dds_free(m.objects._buffer[1].id);
              m.objects._buffer[1].id = dds_string_dup(m.objects._buffer[0].id);
            }).find("objects[1].id"),
            0u);
  EXPECT_EQ(object_error([](msg::ObjectList& m) { m.objects._buffer[0].object_class = 17; }),
            "objects[0].object_class must be a CLASS_* value (0..5), got 17");
}

TEST(InputAdapter, SplitsRouteHypothesesIntoWeightedObjects) {
  const Sensed s;
  const InputSchema schema = InputSchema::of(s.scenario);
  ASSERT_GE(s.scenario.routes.size(), 1u);
  OwnedSample<msg::ObjectList> m;
  encode(ObjectsMeasurement{0.0, {s.perception.objects[0]}}, kDefaultFrameId, m.get());
  msg::Object& o = m->objects._buffer[0];
  const std::string route = s.scenario.routes[0].id;
  dds_free(o.routes._buffer[0].route);
  dds_free(o.routes._buffer);
  o.routes._buffer = static_cast<dtmpc_msgs_msg_dds__RouteHypothesis_*>(
      dds_alloc(2 * sizeof(dtmpc_msgs_msg_dds__RouteHypothesis_)));
  o.routes._length = o.routes._maximum = 2;
  o.routes._release = true;
  o.routes._buffer[0] = {dds_string_dup(route.c_str()), 0.75, 10.0};
  o.routes._buffer[1] = {dds_string_dup(route.c_str()), 0.25, 12.0};
  o.existence_probability = 0.8;
  ObjectsMeasurement out;
  std::string error;
  ASSERT_TRUE(decode(*m, schema, &out, &error)) << error;
  ASSERT_EQ(out.objects.size(), 2u);
  EXPECT_EQ(out.objects[0].id, s.perception.objects[0].id + "@" + route);
  EXPECT_DOUBLE_EQ(out.objects[0].existence_probability, 0.6);
  EXPECT_DOUBLE_EQ(out.objects[1].existence_probability, 0.2);
  EXPECT_EQ(out.objects[1].s_on_route_m, 12.0);
  o.routes._buffer[1].probability = 0.5;
  EXPECT_FALSE(decode(*m, schema, &out, &error));
  EXPECT_EQ(error, "objects[0].routes probabilities must sum to at most 1, got 1.25");
}

TEST(InputAdapter, RejectsBadEgoStatesVisibilityRoutesAndWeights) {
  const Sensed s;
  const InputSchema schema = InputSchema::of(s.scenario);
  std::string error;
  EgoMeasurement ego;
  ego.state = s.perception.ego_state;
  OwnedSample<msg::EgoState> em;
  encode(ego, kDefaultFrameId, em.get());
  EgoMeasurement out;
  em->covariance[21] = -0.01;  // variance of v_mps
  EXPECT_FALSE(decode(*em, schema, &out, &error));
  EXPECT_EQ(error, "covariance[21] (variance of v_mps) must be >= 0, got -0.01");
  em->covariance[21] = 0.0;
  em->v_mps = kNaN;
  EXPECT_FALSE(decode(*em, schema, &out, &error));
  EXPECT_EQ(error, "v_mps must be finite, got nan");

  OwnedSample<msg::Visibility> vm;
  encode(VisibilityMeasurement{0.0, -3.0, {}}, {}, kDefaultFrameId, vm.get());
  VisibilityMeasurement v;
  EXPECT_FALSE(decode(*vm, schema, &v, &error));
  EXPECT_EQ(error, "ego_visible_m must be finite and >= 0, got -3");
  InputSchema with_crossing = schema;
  with_crossing.intersection_ids = {"x1"};
  vm->ego_visible_m = 10.0;
  EXPECT_FALSE(decode(*vm, with_crossing, &v, &error));
  EXPECT_EQ(error,
            "crossing_visible_m must hold one distance per intersection of the scenario (1: x1), "
            "got 0");

  RouteSpec bad;
  bad.id = "short";
  bad.route = std::make_shared<const Route>(
      std::vector<Eigen::Vector2d>{Eigen::Vector2d(0, 0), Eigen::Vector2d(10, 0)});
  OwnedSample<msg::RouteArray> rm;
  encode({bad}, 0.0, kDefaultFrameId, rm.get());
  rm->routes._buffer[0].centerline_m._length = 1;
  std::vector<RouteSpec> routes;
  EXPECT_FALSE(decode(*rm, &routes, &error));
  EXPECT_EQ(error.rfind("routes[0].centerline_m is not a usable route: ", 0), 0u) << error;
  rm->routes._buffer[0].centerline_m._length = 2;
  rm->routes._buffer[0].speed_limit_mps = 0.0;
  EXPECT_FALSE(decode(*rm, &routes, &error));
  EXPECT_EQ(error, "routes[0].speed_limit_mps must be finite and > 0, got 0");
}

TEST(InputAdapter, OdometryGivesPositionYawBodySpeedsAndCovariance) {
  OwnedSample<msg::Odometry> m;
  m->header.stamp = {3, 500000000};
  m->pose.pose.position = {10.0, -2.0, 0.0};
  const double yaw = 0.3;
  m->pose.pose.orientation = {0.0, 0.0, 2.0 * std::sin(yaw / 2), 2.0 * std::cos(yaw / 2)};
  m->twist.twist.linear = {8.0, 0.2, 0.0};
  m->twist.twist.angular = {0.0, 0.0, 0.05};
  m->pose.covariance[0] = 0.04;   // x
  m->pose.covariance[35] = 0.01;  // yaw
  m->twist.covariance[0] = 0.09;  // v_x
  EgoMeasurement out;
  std::string error;
  ASSERT_TRUE(decode(*m, &out, &error)) << error;
  EXPECT_EQ(out.time_s, 3.5);
  ASSERT_EQ(out.state.size(), 6u);
  EXPECT_EQ(out.state[0], 10.0);
  EXPECT_NEAR(out.state[2], yaw, 1e-12);  // the quaternion need not be normalised
  EXPECT_EQ(out.state[3], 8.0);
  EXPECT_EQ(out.state[4], 0.2);
  EXPECT_EQ(out.state[5], 0.05);
  EXPECT_EQ(out.covariance[0], 0.04);
  EXPECT_EQ(out.covariance[14], 0.01);  // (psi, psi)
  EXPECT_EQ(out.covariance[21], 0.09);  // (v, v)
  m->pose.pose.orientation = {0.0, 0.0, 0.0, 0.0};
  EXPECT_FALSE(decode(*m, &out, &error));
  EXPECT_EQ(error, "pose.pose.orientation must be a non-zero quaternion");
}

TEST(InputAdapter, StampsRoundToTheNanosecond) {
  const auto t = to_stamp(1.25);
  EXPECT_EQ(t.sec, 1);
  EXPECT_EQ(t.nanosec, 250000000u);
  EXPECT_EQ(from_stamp(to_stamp(0.2)), 0.2);
  const auto n = to_stamp(-0.5);
  EXPECT_EQ(n.sec, -1);
  EXPECT_EQ(n.nanosec, 500000000u);
  EXPECT_EQ(to_stamp(0.9999999999).sec, 1);
}

}  // namespace
}  // namespace dtmpc::dds
