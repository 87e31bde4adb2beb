#pragma once
// The simulated sensor: measures the scenario's ground truth (sim/world.h)
// into the environment model the planner reads (environment/perception.h):
// noisy measurements of the ego and of every detected agent (including
// phantom detections), existence probabilities, and visible free distances
// limited by occluders and the sensor range (paper Section III and IV-C).

#include <random>
#include <vector>

#include <Eigen/Core>

#include "dtmpc/environment/perception.h"
#include "dtmpc/sim/world.h"

namespace dtmpc {

/// The ego's true state in the simulator: [x, y, psi, v] plus [v_y, r] for
/// the dynamic bicycle (the layout of Perception::ego_state).
struct EgoTruth {
  std::vector<double> state;
  Eigen::Vector2d position() const { return {state[0], state[1]}; }
};

class Sensor {
 public:
  Sensor(const Scenario& scenario, const SensorConfig& config);
  /// The sensor of an edited scenario continuing `previous` (sim/scenario_edit.h): the noise goes
  /// on with the previous generator's state, unless the edit changed the seed, which starts it
  /// anew from the new seed.
  Sensor(const Scenario& scenario, const SensorConfig& config, const Sensor& previous);

  /// Measures the world at its current time; `ego_s_m` is the ego's
  /// projected position on the ego route (where the visible distance starts).
  Perception sense(const World& world, const EgoTruth& ego, double ego_s_m);

  /// The truth link of the last sense(), kept on the simulator's side of the
  /// environment model: for each of its objects (same order), the index of
  /// the world agent (Scenario::agents) it measures. For logs and tests; the
  /// planner never sees it.
  const std::vector<int>& object_agents() const { return object_agents_; }

  /// Visible distance [m] along `route` from `s_start` in direction `dir`
  /// (+1 / -1), up to `max_m`, seen from `eye`: the last of the samples
  /// s_start + dir i visibility_step_m before the first one that is out of
  /// range or occluded. The samples cover the mapped route [0, length()]
  /// only, so the cost is bounded by the route (at most length /
  /// visibility_step_m samples), not by max_m; a walk that reaches the
  /// route's end unobstructed returns max_m (nothing hidden can come from
  /// beyond the map). 0 when s_start lies beyond the end in direction `dir`.
  double visible_distance(const Route& route, double s_start, int dir, double max_m,
                          const Eigen::Vector2d& eye, const World& world) const;

 private:
  const Scenario& scenario_;
  SensorConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::vector<int> object_agents_;
};

}  // namespace dtmpc
