#pragma once
// The environment model: what the planner is told about the world at one
// replan (paper Section III, "environment" E with its objects O_E, and the
// visible distances of the safety indicators in Section IV-C).
//
// These are plain data, filled by whatever perceives the world and read by
// the planner (include/dtmpc/planner/):
//   - the simulator's Sensor (sim/sensor.h) measures the scenario's ground truth;
//   - a DDS adapter or the dashboard decode received messages into them.
// Nothing here refers to the ground truth: an object is known by its id, and
// its state is a measurement x^ = x + zeta with zeta ~ N(0, Sigma) (Section
// III). The simulator keeps the link from an object to the agent it measures
// on its own side (Sensor::object_agents()).
//
// Units are SI throughout: positions in the scenario's Cartesian frame [m],
// headings [rad] counter-clockwise from +x, speeds [m/s], route positions s
// [m] along the route's centre line (route/route.h).

#include <string>
#include <vector>

#include <Eigen/Core>

namespace dtmpc {

/// One perceived object o_i of O_E: a Gaussian estimate of its state and the
/// probability that it exists (a detection may be a phantom).
struct PerceivedObject {
  std::string id;     ///< stable across replans (the planner tracks objects by it)
  std::string route;  ///< id of the scenario route the object is known to follow
  /// Hypothesis group for F_DT (planner/decision.h): objects of one group
  /// exist together. The object's id when the source gives none.
  std::string group;
  double x_m = 0.0, y_m = 0.0;  ///< measured position of the centre [m]
  double heading_rad = 0.0;     ///< measured heading [rad]
  double speed_mps = 0.0;       ///< measured speed along its route [m/s], >= 0
  double s_on_route_m = 0.0;    ///< measured position projected on its route [m]
  /// Covariance Sigma_x of the measured position (x, y) [m^2]: symmetric,
  /// positive semi-definite.
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();
  double sigma_speed_mps = 0.2;        ///< standard deviation of speed_mps [m/s], >= 0
  double existence_probability = 1.0;  ///< P(the object exists), in [0, 1]
  double length_m = 4.5;               ///< footprint along the heading [m], > 0
  double width_m = 1.8;                ///< footprint across the heading [m], > 0
};

/// Everything one replan is told: the ego estimate, the perceived objects and
/// the visibility.
struct Perception {
  double time_s = 0.0;  ///< measurement time [s] (the replan time)
  /// The ego estimate: measured ego state in the layout of the vehicle model
  /// that moves the ego, [x m, y m, psi rad, v m/s] plus [v_y m/s, r rad/s]
  /// for the dynamic bicycle (vehicle/models.h). Empty when unknown.
  std::vector<double> ego_state;
  std::vector<PerceivedObject> objects;  ///< O_E without the ego
  /// Visible free distance along the ego route ahead of the ego's projected
  /// position [m], limited by the sensor range and occluders (s_vis of
  /// eq:chance_constraints_braking is the ego's s plus this), >= 0.
  double ego_visible_m = 0.0;
  /// Per scenario intersection (Scenario::intersections, same order): visible
  /// distance along the crossing route, upstream from the merge point [m], >= 0.
  std::vector<double> crossing_visible_m;

  /// Whether every value is usable: finite, sigmas and distances >= 0,
  /// probabilities in [0, 1], covariances symmetric positive semi-definite,
  /// object ids present and unique. On failure *error (if given) names the
  /// first offending field, e.g. "objects[2].existence_probability must lie
  /// in [0, 1], got 1.5". For decoders of received data; the planner trusts
  /// its input.
  bool IsValid(std::string* error) const;
};

}  // namespace dtmpc
