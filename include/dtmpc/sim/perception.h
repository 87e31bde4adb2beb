#pragma once
// What the planner is told about the world: noisy measurements of the ego
// and of every detected agent (including phantom detections), existence
// probabilities, and visible free distances limited by occluders and the
// sensor range (paper Section III and IV-C).

#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dtmpc/sim/world.h"

namespace dtmpc {

struct PerceivedObject {
  std::string id;
  int agent = -1;  ///< index into the scenario's agents (for logs; the planner must not use truth)
  std::string route;  ///< route the object is known to follow
  std::string group;  ///< hypothesis group (its id when the scenario gives none)
  double x_m = 0.0, y_m = 0.0, heading_rad = 0.0;  ///< measured pose
  double speed_mps = 0.0;                          ///< measured speed along its route
  double s_on_route_m = 0.0;                       ///< measured position projected on its route
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();  ///< of the position [m^2]
  double sigma_speed_mps = 0.2;
  double existence_probability = 1.0;
  double length_m = 4.5, width_m = 1.8;
};

/// The ego's true state in the simulator: [x, y, psi, v] plus [v_y, r] for
/// the dynamic bicycle.
struct EgoTruth {
  std::vector<double> state;
  Eigen::Vector2d position() const { return {state[0], state[1]}; }
};

struct Perception {
  double time_s = 0.0;
  std::vector<double> ego_state;  ///< measured, layout as EgoTruth::state
  std::vector<PerceivedObject> objects;
  /// Visible free distance along the ego route ahead of the ego's projected
  /// position [m] (sensor range and occluders).
  double ego_visible_m = 0.0;
  /// Per scenario intersection: visible distance along the crossing route,
  /// upstream from the merge point [m].
  std::vector<double> crossing_visible_m;
};

class Sensor {
 public:
  Sensor(const Scenario& scenario, const SensorConfig& config);

  /// Measures the world at its current time; `ego_s_m` is the ego's
  /// projected position on the ego route (where the visible distance starts).
  Perception sense(const World& world, const EgoTruth& ego, double ego_s_m);

  /// Visible distance [m] along `route` from `s_start` in direction `dir`
  /// (+1 / -1), up to `max_m`, seen from `eye`.
  double visible_distance(const Route& route, double s_start, int dir, double max_m,
                          const Eigen::Vector2d& eye, const World& world) const;

 private:
  const Scenario& scenario_;
  SensorConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace dtmpc
