#pragma once
// Run configuration: everything a closed-loop run needs besides the scene
// geometry. One defaults file (scenarios/defaults.json) sets every value,
// with units; a scenario's "config" object and `--set path=value` on the
// command line override individual fields. Every struct compares field by
// field with its defaulted operator== (exact, so a NaN field never compares
// equal).
//
// Plain data: the option structs come from option headers that include
// nothing of the OCP or the solver interface, so reading a scenario does not
// compile against them (tests/layering/include_rules.cmake).

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "dtmpc/ocp/ocp_options.h"
#include "dtmpc/safety/chance_constraints.h"
#include "dtmpc/solver_options/backend_options.h"
#include "dtmpc/solver_options/ipopt_options.h"
#include "dtmpc/solver_options/solver_options.h"
#include "dtmpc/vehicle/model_kind.h"

namespace dtmpc {

enum class PlannerKind {
  kDecisionTheoretic,  ///< M maneuver branches weighted by F_DT (the paper's planner)
  kConventional,       ///< M = 1: commits to the defensive maneuver (all uncertain objects real)
};
std::string_view to_string(PlannerKind kind);
PlannerKind parse_planner(std::string_view name);  ///< "dt" | "conventional"

/// Perception of the simulated sensor.
struct SensorConfig {
  double range_m = 100.0;              ///< objects and route points farther away are unseen
  double sigma_position_m = 0.2;       ///< std of the measured object position (each axis)
  double sigma_speed_mps = 0.2;        ///< std of the measured object speed
  double ego_sigma_position_m = 0.05;  ///< std of the ego's measured position (each axis)
  double ego_sigma_speed_mps = 0.05;   ///< std of the ego's measured speed
  double visibility_step_m = 0.5;      ///< sampling step of the visible-distance ray casts
  std::uint64_t seed = 1;              ///< measurement-noise seed (runs are reproducible)

  bool operator==(const SensorConfig&) const = default;
};

/// Constant-velocity prediction of perceived objects along their routes.
struct PredictionConfig {
  /// Growth of the position std along the route with prediction time [m/s].
  double sigma_growth_mps = 0.3;
  /// Objects whose projection is farther than this from the ego route are
  /// not projected for J_coll [m].
  double near_route_m = 8.0;

  bool operator==(const PredictionConfig&) const = default;
};

/// F_DT, the decision function producing maneuver weights (Section V-E, VII).
struct DecisionConfig {
  /// Objects with a lower existence probability are ignored entirely.
  double existence_threshold = 0.02;
  /// Branches whose weight falls below this are dropped for the replan.
  double min_branch_weight = 0.01;
  /// Comfortable deceleration a_cft [m/s^2] (magnitude) for S_req and the
  /// right-of-way check.
  double comfort_decel_mps2 = 3.0;
  double time_headway_s = 2.0;  ///< t_hw of eq:intersection_required_deceleration
  /// Crossing probability above which the ego keeps the stop constraint at a
  /// right-of-way intersection.
  double crossing_stop_threshold = 0.05;

  bool operator==(const DecisionConfig&) const = default;
};

/// The closed loop around the planner.
struct LoopConfig {
  PlannerKind planner = PlannerKind::kDecisionTheoretic;
  VehicleModelKind planner_model = VehicleModelKind::kKinematic;
  /// Vehicle model of the simulated ego (may be of higher fidelity than the
  /// planner's); defaults to the planner's.
  std::optional<VehicleModelKind> sim_model;
  /// Solver backend by name (solvers/backend_registry.h: ipopt, slsqp, ceres, riccati_ipm).
  std::string solver = "ipopt";
  double duration_s = 10.0;
  /// Budget [s] of the first solve (measured as solver.time_budget_s, see
  /// SolverOptions::budget_mode), made before the ego engages:
  /// there is no plan to fall back on yet, and a cold start needs several
  /// times the iterations of a warm replan. Later replans get
  /// solver.time_budget_s.
  double initial_time_budget_s = 2.0;
  /// Substeps of the dynamic bicycle (stiff at low speed) in planner and sim
  /// per t_s. With a dynamic model the config requires at least
  /// stable_substeps(integrator, t_s, DynamicBicycle::stiffest_lateral_rate_per_s())
  /// (models.h): 6 for RK4 at t_s = 0.1 s with the default vehicle (~157 1/s).
  int dynamic_substeps = 6;

  bool operator==(const LoopConfig&) const = default;
};

struct RunConfig {
  OcpOptions ocp;
  SolverOptions solver;
  IpoptOptions ipopt;             ///< used when loop.solver is "ipopt"
  SlsqpOptions slsqp;             ///< used when loop.solver is "slsqp"
  CeresOptions ceres;             ///< used when loop.solver is "ceres"
  RiccatiIpmOptions riccati_ipm;  ///< used when loop.solver is "riccati_ipm"
  SensorConfig sensor;
  PredictionConfig prediction;
  DecisionConfig decision;
  LoopConfig loop;
  StopUncertainty object_stop;  ///< Z-plan model of other vehicles (follow drive)

  bool operator==(const RunConfig&) const = default;
};

/// The iteration rate [1/s] of the backend config.loop.solver names: its
/// section's iterations_per_s (ipopt, slsqp, ceres or riccati_ipm). Throws
/// std::invalid_argument naming an unknown backend.
inline double iterations_per_s(const RunConfig& config) {
  const std::string& b = config.loop.solver;
  if (b == "ipopt") return config.ipopt.iterations_per_s;
  if (b == "slsqp") return config.slsqp.iterations_per_s;
  if (b == "ceres") return config.ceres.iterations_per_s;
  if (b == "riccati_ipm") return config.riccati_ipm.iterations_per_s;
  throw std::invalid_argument("loop.solver: unknown backend '" + b + "'");
}

/// The options a replan of `config` solves with: config.solver with its
/// iterations_per_s set to the solving backend's rate, iterations_per_s(config),
/// so in the iterations budget mode each backend gets the iterations the
/// time budget buys it (SolverOptions::iteration_budget()).
inline SolverOptions solve_options(const RunConfig& config) {
  SolverOptions o = config.solver;
  o.iterations_per_s = iterations_per_s(config);
  return o;
}

/// The backend sections of `config`, as make_solver() takes them.
inline BackendOptions backend_options(const RunConfig& config) {
  return {config.ipopt, config.slsqp, config.ceres, config.riccati_ipm};
}

}  // namespace dtmpc
