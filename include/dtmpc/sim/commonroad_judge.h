#pragma once
// A run judged as CommonRoad's own tools judge a solution
// (commonroad_dc.feasibility.solution_checker.obstacle_collision), on the
// scenario alone: the ego is a rectangle of the vehicle's length and width
// centred on its position and turned by its heading, every obstacle the
// agents' boxes at their recorded poses (the import's cover of its shape:
// exact for rectangles, commonroad/covering.h), and they collide when they
// overlap (touching counts) at the same time step. Obstacles are taken from
// the scenario's recorded ground truth — standing agents and recorded
// trajectories, present only within their recording — never from dtmpc's
// perception or predictions. The judge on the file's exact shapes, the road
// and the KS model is commonroad/judge.h (dtmpc commonroad-benchmark).

#include <optional>
#include <string>
#include <vector>

#include "dtmpc/scenario/scenario.h"
#include "dtmpc/sim/closed_loop.h"
#include "dtmpc/sim/goal.h"

namespace dtmpc {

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

/// The executed ego motion of `run`: its initial state and every tick.
std::vector<EgoSample> ego_samples(const RunResult& run);

/// Fills the goal and CommonRoad verdicts of run->summary from the scenario
/// the run was made of (run_closed_loop() calls it).
void judge_benchmark(const Scenario& scenario, RunResult* run);

}  // namespace dtmpc
