// The inputs committed to the vehicle (planner/command_queue.h, paper Section V-A): k pinned
// inputs execute during each solve; an accepted plan appends its C segment, inputs k .. 2k - 1
// of branch 0; a queue that runs short is topped up with the Z-plan (full braking). On the
// straight road of scenarios/follow_drive.json (along +x, s = x) the route-following inputs
// have closed forms: delta = 0, a as commanded, s_dot = v.

#include "dtmpc/planner/command_queue.h"

#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/solvers/backend_registry.h"

namespace dtmpc {
namespace {

constexpr int kNu = kMpccInputDim;

class CommandQueueTest : public ::testing::Test {
 protected:
  const Scenario scenario_ = load_scenario("follow_drive");
  const Planner planner_{
      scenario_, make_solver(scenario_.config.loop.solver, backend_options(scenario_.config))};
  const int k_ = scenario_.config.ocp.pinned_steps;
  const double dt_ = scenario_.config.ocp.sample_time_s;
  const double decel_ = scenario_.config.ocp.ego_stop.decel_mps2;

  /// The MPCC state on the centre line at s, heading along the road, speed v.
  std::vector<double> at(double s, double v) const {
    std::vector<double> x(planner_.state_dim(), 0.0);
    x[StateIndex::kX] = s;
    x[StateIndex::kV] = v;
    x[StateIndex::s(planner_.state_dim())] = s;
    return x;
  }

  /// An accepted step whose branch-0 input i is {0.001 i, 0.1 i, 10 + i}.
  PlannerStep accepted() const {
    const OcpOptions& o = scenario_.config.ocp;
    PlannerStep step;
    step.solved = true;
    step.plan.layout = HorizonLayout{o.num_steps, k_, 1};
    step.plan.sample_time_s = dt_;
    BranchTrajectory b(o.num_steps, planner_.state_dim(), kNu);
    for (int i = 0; i < o.num_steps; ++i) {
      b.input(i)[InputIndex::kDelta] = 0.001 * i;
      b.input(i)[InputIndex::kAccel] = 0.1 * i;
      b.input(i)[InputIndex::kSDot] = 10.0 + i;
    }
    step.plan.branches.push_back(b);
    step.plan.maneuver_names.push_back("nominal");
    step.plan.weights.push_back(1.0);
    return step;
  }
};

TEST_F(CommandQueueTest, HoldPinsKSteadyInputsAtTheCurrentSpeed) {
  ASSERT_GE(k_, 1);
  CommandQueue q(planner_);
  q.hold(at(10.0, 8.0));
  EXPECT_EQ(q.size(), k_);
  const std::vector<double> pinned = q.pinned(at(10.0, 8.0));
  ASSERT_EQ(pinned.size(), static_cast<size_t>(k_ * kNu));
  for (int i = 0; i < k_; ++i) {
    EXPECT_NEAR(pinned[i * kNu + InputIndex::kDelta], 0.0, 1e-12) << i;
    EXPECT_EQ(pinned[i * kNu + InputIndex::kAccel], 0.0) << i;
    EXPECT_EQ(pinned[i * kNu + InputIndex::kSDot], 8.0) << i;
  }
}

TEST_F(CommandQueueTest, AnAcceptedPlanAppendsItsCSegmentInputsKTo2KMinusOne) {
  CommandQueue q(planner_);
  q.hold(at(10.0, 8.0));
  q.pinned(at(10.0, 8.0));
  q.commit(accepted());
  ASSERT_EQ(q.size(), 2 * k_);
  for (int i = 0; i < k_; ++i) {
    const CommandQueue::Command c = q.pop();
    EXPECT_FALSE(c.z_plan);
    EXPECT_EQ(c.input[InputIndex::kSDot], 8.0) << "held input " << i;
  }
  for (int i = k_; i < 2 * k_; ++i) {
    const CommandQueue::Command c = q.pop();
    EXPECT_FALSE(c.z_plan);
    EXPECT_EQ(c.input, std::vector<double>({0.001 * i, 0.1 * i, 10.0 + i})) << i;
  }
  EXPECT_TRUE(q.empty());
}

TEST_F(CommandQueueTest, ARejectedPlanAddsNothingAndTheQueueRunsOutIntoTheZPlan) {
  CommandQueue q(planner_);
  q.hold(at(10.0, 8.0));
  q.pinned(at(10.0, 8.0));
  PlannerStep rejected = accepted();
  rejected.solved = false;
  q.commit(rejected);
  ASSERT_EQ(q.size(), k_);
  for (int i = 0; i < k_; ++i) q.pop();
  ASSERT_TRUE(q.empty());
  // Nothing committed: all k pinned inputs are the Z-plan, full braking a = -decel along the road.
  const std::vector<double> pinned = q.pinned(at(20.0, 8.0));
  ASSERT_EQ(q.size(), k_);
  for (int i = 0; i < k_; ++i) {
    EXPECT_NEAR(pinned[i * kNu + InputIndex::kDelta], 0.0, 1e-12) << i;
    EXPECT_DOUBLE_EQ(pinned[i * kNu + InputIndex::kAccel], -decel_) << i;
    // s_dot holds the speed the braking has reached: 8 - decel t_s i.
    EXPECT_NEAR(pinned[i * kNu + InputIndex::kSDot], 8.0 - decel_ * dt_ * i, 1e-9) << i;
  }
  for (int i = 0; i < k_; ++i) EXPECT_TRUE(q.pop().z_plan) << i;
}

TEST_F(CommandQueueTest, TheCSegmentIsWhatTheNextReplanPins) {
  CommandQueue q(planner_);
  q.hold(at(10.0, 8.0));
  q.pinned(at(10.0, 8.0));
  q.commit(accepted());
  for (int i = 0; i < k_; ++i) q.pop();  // the held inputs executed; the C segment remains
  // Now k committed: pinned() needs none from the Z-plan.
  const std::vector<double> pinned = q.pinned(at(10.0, 8.0));
  for (int i = 0; i < k_; ++i) {
    EXPECT_EQ(pinned[i * kNu + InputIndex::kSDot], 10.0 + k_ + i) << i;
  }
  q.commit(accepted());
  EXPECT_EQ(q.size(), 2 * k_);
}

TEST_F(CommandQueueTest, ZPlanInputsStopAtStandstillInsteadOfReversing) {
  CommandQueue q(planner_);
  q.hold(at(0.0, 0.0));
  for (int i = 0; i < k_; ++i) q.pop();
  // v = 0.2 m/s brakes to standstill within one step: a = -v / t_s, then 0.
  const std::vector<double> pinned = q.pinned(at(5.0, 0.2));
  EXPECT_NEAR(pinned[InputIndex::kAccel], -0.2 / dt_, 1e-12);
  for (int i = 1; i < k_; ++i) EXPECT_NEAR(pinned[i * kNu + InputIndex::kAccel], 0.0, 1e-12) << i;
}

TEST_F(CommandQueueTest, PopOnAnEmptyQueueIsALogicError) {
  CommandQueue q(planner_);
  EXPECT_TRUE(q.empty());
  EXPECT_THROW(q.pop(), std::logic_error);
}

TEST(ClipPinnedAtStandstill, DecelerationsPastStandstillAreClippedToMinusVOverTs) {
  // v0 = 1 m/s, t_s = 0.1 s: a_0 = max(-20, -10) = -10 reaches v = 0; a_1 = max(-20, 0) = 0.
  std::vector<double> pinned = {0.1, -20.0, 1.0, 0.2, -20.0, 1.0, 0.3, 1.5, 0.0};
  clip_pinned_at_standstill(1.0, 0.1, &pinned);
  EXPECT_EQ(pinned, std::vector<double>({0.1, -10.0, 1.0, 0.2, 0.0, 1.0, 0.3, 1.5, 0.0}));
  // Braking that does not reach standstill is left as it is: 3 - 0.5 - 0.5 > 0.
  std::vector<double> mild = {0.0, -5.0, 3.0, 0.0, -5.0, 3.0};
  clip_pinned_at_standstill(3.0, 0.1, &mild);
  EXPECT_EQ(mild, std::vector<double>({0.0, -5.0, 3.0, 0.0, -5.0, 3.0}));
}

}  // namespace
}  // namespace dtmpc
