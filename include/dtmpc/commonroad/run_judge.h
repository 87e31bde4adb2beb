#pragma once
// The CommonRoad verdict of a closed-loop run (RunSummary::commonroad_collision_free), judged as
// CommonRoad's own tools judge a solution for collisions
// (commonroad_dc.feasibility.solution_checker.obstacle_collision), on the scenario alone: the
// ego is a rectangle of the vehicle's length and width centred on its position and turned by its
// heading, every obstacle the agents' boxes at their recorded poses (the import's cover of its
// shape: exact for rectangles, commonroad/covering.h), and they collide when they overlap
// (touching counts) at the same time step. Obstacles are taken from the scenario's recorded
// ground truth — standing agents and recorded trajectories, present only within their
// recording — never from dtmpc's perception or predictions. The judge on the file's exact
// shapes, the road and the KS model is commonroad/judge.h (dtmpc commonroad-benchmark).

#include <optional>
#include <string>
#include <vector>

#include "dtmpc/scenario/scenario.h"
#include "dtmpc/sim/closed_loop.h"
#include "dtmpc/sim/goal.h"

namespace dtmpc::commonroad {

struct CollisionVerdict {
  /// Unset when the run cannot be judged (see note).
  std::optional<bool> collision_free;
  /// "no overlap in 41 time steps with 2 obstacles", "overlaps obstacle 42
  /// at time step 23 (t = 2.30 s)", or why it cannot be judged (an agent
  /// with a scripted behaviour, samples off the CommonRoad time grid).
  std::string note;
};

/// Judges `samples` (the ego's initial state and every tick) against the
/// real agents of `scenario`, whose behaviours must be kStatic or
/// kRecordedTrajectory. Every sample time must be a multiple of
/// `time_step_s` (1e-6 relative). The ego rectangle is `length_m` x
/// `width_m`.
CollisionVerdict judge_collisions(const Scenario& scenario, const std::vector<EgoSample>& samples,
                                  double time_step_s, double length_m, double width_m);

/// Fills the CommonRoad verdict of run->summary (commonroad_collision_free
/// and _note) when `scenario` is a CommonRoad scenario (Scenario::commonroad),
/// from the executed ego motion (ego_samples()) and the vehicle's length and
/// width; leaves them unset otherwise. The closed loop (sim/closed_loop.h)
/// does not judge CommonRoad rules: whoever reports a run of a CommonRoad
/// scenario (dtmpc run, dtmpc sim, the dashboard server) calls this once the
/// run has ended.
void judge_commonroad(const Scenario& scenario, RunResult* run);

}  // namespace dtmpc::commonroad
