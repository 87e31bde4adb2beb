// The receding-horizon shift of the warm start (planner/warm_start.h, paper
// eq:parameters_planning): after k steps have executed, the new guess's input i is the previous
// plan's input i + k.

#include "dtmpc/planner/warm_start.h"

#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/ocp/ocp_problem.h"

namespace dtmpc {
namespace {

constexpr int kN = 10;
constexpr int kNu = kMpccInputDim;

/// A branch whose input i is {i, 100 + i, 200 + i}: each row says which step it came from.
BranchTrajectory numbered() {
  BranchTrajectory b(kN, 5, kNu);
  for (int i = 0; i < kN; ++i) {
    b.input(i)[InputIndex::kDelta] = i;
    b.input(i)[InputIndex::kAccel] = 100.0 + i;
    b.input(i)[InputIndex::kSDot] = 200.0 + i;
  }
  return b;
}

std::vector<double> row(const BranchTrajectory& b, int i) {
  return std::vector<double>(b.input(i), b.input(i) + kNu);
}

TEST(ShiftInputs, ByKTheGuessIsThePreviousPlanKStepsOnAfterThePinnedInputs) {
  const int k = 2;
  const std::vector<double> pinned = {-1.0, -2.0, -3.0, -4.0, -5.0, -6.0};
  BranchTrajectory out(kN, 5, kNu);
  shift_inputs(numbered(), k, pinned, k, &out);
  EXPECT_EQ(row(out, 0), std::vector<double>({-1.0, -2.0, -3.0}));
  EXPECT_EQ(row(out, 1), std::vector<double>({-4.0, -5.0, -6.0}));
  // Rows k .. N - k - 1 come from step i + k.
  for (int i = k; i < kN - k; ++i) {
    EXPECT_EQ(row(out, i), std::vector<double>({i + 2.0, 102.0 + i, 202.0 + i})) << i;
  }
  // The last k rows hold the previous plan's last input without its acceleration.
  for (int i = kN - k; i < kN; ++i) {
    EXPECT_EQ(row(out, i), std::vector<double>({9.0, 0.0, 209.0})) << i;
  }
}

TEST(ShiftInputs, AFailedReplanInBetweenShiftsByTwoK) {
  // The warm plan is two replans old: 2k = 4 steps have executed since it was computed.
  const int k = 2;
  const std::vector<double> pinned(k * kNu, 0.5);
  BranchTrajectory out(kN, 5, kNu);
  shift_inputs(numbered(), 2 * k, pinned, k, &out);
  for (int i = k; i < kN - 2 * k; ++i) {
    EXPECT_EQ(row(out, i), std::vector<double>({i + 4.0, 104.0 + i, 204.0 + i})) << i;
  }
  for (int i = kN - 2 * k; i < kN; ++i) {
    EXPECT_EQ(row(out, i), std::vector<double>({9.0, 0.0, 209.0})) << i;
  }
}

TEST(ShiftInputs, LeavesTheStatesAlone) {
  BranchTrajectory out(kN, 5, kNu);
  out.states.assign(out.states.size(), 7.0);
  shift_inputs(numbered(), 1, std::vector<double>(kNu, 0.0), 1, &out);
  for (double x : out.states) EXPECT_EQ(x, 7.0);
}

}  // namespace
}  // namespace dtmpc
