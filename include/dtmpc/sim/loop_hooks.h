#pragma once
// Extension points of the closed loop (sim/closed_loop.h), empty by default:
// fault injection (sim/faults.h) and sensor models plug in here without
// touching the loop.

#include <functional>
#include <memory>

#include "dtmpc/environment/perception.h"
#include "dtmpc/solvers/solver.h"

namespace dtmpc {

struct LoopHooks {
  /// Called with every perception before the planner sees it; may change it.
  /// Returning false drops the frame: the replan is not attempted and is
  /// logged as failed ("perception frame dropped").
  std::function<bool(Perception*)> perception_filter;
  /// Wraps the backend the planner solves with.
  std::function<std::unique_ptr<Solver>(std::unique_ptr<Solver>)> solver_decorator;
};

}  // namespace dtmpc
