#pragma once
// What one replan knows about the world: the ego route, the predicted scene
// objects (Section III), the maneuver branches with their preference weights
// from F_DT (Section V-E) and the safety thresholds of Section IV-C.

#include <algorithm>
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dtmpc/route/route.h"
#include "dtmpc/safety/chance_constraints.h"
#include "dtmpc/safety/collision_ellipse.h"

namespace dtmpc {

/// One scene object predicted over the support points 0..N.
struct ObjectPrediction {
  struct Sample {
    double x_m = 0.0, y_m = 0.0, heading_rad = 0.0;  ///< Cartesian pose of the centre
    double speed_mps = 0.0;                          ///< along its own route
    Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity() * 0.25;  ///< position [m^2]
    double s_m = 0.0, d_m = 0.0;  ///< centre projected on the ego route (eq:cartesian2frenet)
    double variance_lon_m2 = 0.25, variance_lat_m2 = 0.25;  ///< eq:projection on t and n
    double speed_along_mps = 0.0;  ///< velocity component along the ego route
    bool near_route = false;       ///< projection meaningful (|d| small, within the route)
    bool follow = false;           ///< ahead in the ego lane: follow-drive constraint applies
  };
  std::string id;
  double length_m = 4.5;
  double width_m = 1.8;
  double existence_probability = 1.0;
  StopUncertainty stop;  ///< its Z-plan (full braking) for eq:chance_constraints_braking_delta
  std::vector<Sample> samples;
};

/// One maneuver branch of eq:parameters_homotopy_free_planning.
struct ManeuverBranch {
  std::string name;
  double weight = 1.0;            ///< preference w_m from F_DT
  std::vector<int> cost_objects;  ///< objects in this branch's J_coll
  /// A yield maneuver: on every support point of the branch the ego keeps its
  /// Z-plan before this position [m, along the ego route]
  /// (eq:chance_constraints_braking_MP_general, soft rows of family
  /// kManeuver); the shared prefix has the same constraint through
  /// OcpScene::yield_stop_s.
  std::optional<double> stop_before_s_m;
};

/// Occupancy ellipse of an object sample for g_crc (eq:collision_ellipse): the
/// ellipse through the corners of its rectangle with the rectangle's aspect
/// ratio (semi-axes sqrt(2) times the half-length and half-width), enlarged
/// along each axis by `quantile` times the position standard deviation
/// projected on that axis (eq:projection).
EllipseObstacle occupancy_ellipse(const ObjectPrediction& object,
                                  const ObjectPrediction::Sample& sample, double quantile);

/// Margin [m] by which a widened g_cnt bound lies beyond the reference's
/// error (OcpScene::reference_contouring): room for the interior-point method
/// around a reference that may be the only feasible point in that direction
/// (a parked vehicle); the order of the ego's position noise
/// (sensor.ego_sigma_position_m 0.05).
inline constexpr double kReferenceContouringMarginM = 0.05;

/// The bounds of one g_cnt row: [-limit, limit], widened to contain
/// error +- kReferenceContouringMarginM where that lies outside.
inline std::array<double, 2> widened_contouring_bounds(double limit, double error) {
  return {std::min(-limit, error - kReferenceContouringMarginM),
          std::max(limit, error + kReferenceContouringMarginM)};
}

struct OcpScene {
  std::shared_ptr<const Route> route;
  double speed_limit_mps = 13.89;
  /// v_des of J_drive and the MPCC's desired progress for this replan [m/s]
  /// (planner/goal_speed.h); unset: OcpOptions' desired_speed_fraction times
  /// speed_limit_mps (eq:cost_driving_terms).
  std::optional<double> desired_speed_mps;
  std::vector<ObjectPrediction> objects;
  std::vector<ManeuverBranch> maneuvers;  ///< M branches, weights sum to 1
  /// Objects in g_crc and the follow-drive constraint on 0..2k (all objects
  /// that may exist, whatever the maneuver).
  std::vector<int> safety_objects;
  /// s_vis [m, absolute along the ego route] of eq:chance_constraints_braking
  /// (indicator 1_vis = 1 when set).
  std::optional<double> visible_until_s;
  /// s_MP [m] of eq:chance_constraints_braking_MP_general (1_yield = 1 when set).
  std::optional<double> yield_stop_s;
  /// Contouring errors {e_lon, e_lat} [m] at the state stages 0..N of a
  /// trajectory that meets every other hard row (planner/braking_reference.h):
  /// g_cnt's bounds at stage i are widened to contain entry i, so the NLP
  /// stays feasible where the vehicle cannot return into the corridor
  /// (standstill). Empty: the bounds of OcpOptions alone.
  std::vector<std::array<double, 2>> reference_contouring;
};

}  // namespace dtmpc
