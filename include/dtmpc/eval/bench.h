#pragma once
// Replanning-time benchmark: the paper's Table II analogue (vehicle models x
// scenarios) and scaling rows in the horizon length N and the number of
// objects. Every row is a closed-loop run; times are per warm replan (the
// first, cold solve of a run is excluded and reported separately), measured
// on this machine, with a generous time budget so slow solves are measured
// rather than cut off (replans over t_pin = k t_s are counted).

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace dtmpc {

struct Scenario;

struct BenchCase {
  std::string label;     ///< "table2", "scaling_N", "scaling_objects" or a backends_* label
  std::string scenario;  ///< scenario name
  std::string model = "kinematic";
  std::string solver = "ipopt";
  int num_steps = 60;
  int objects = -1;         ///< -1: the scenario's own objects; else parked cars added
  double duration_s = 0.0;  ///< 0: the scenario's duration
  /// -1: the scenario's own hypotheses; else its objects regrouped into this
  /// many maneuver branches M (regroup_into_maneuvers).
  int maneuvers = -1;
};

struct BenchRow {
  BenchCase bench;
  int objects = 0;    ///< objects in the scene
  int replans = 0;    ///< warm replans measured
  int variables = 0;  ///< NLP size of the last replan
  int constraints = 0;
  double median_ms = 0.0, avg_ms = 0.0, p95_ms = 0.0, max_ms = 0.0, cold_ms = 0.0;
  double iterations_median = 0.0;
  double derivative_share = 0.0;     ///< callbacks (gradient, Jacobian, Hessian) / solve time
  double function_share = 0.0;       ///< objective and constraint callbacks / solve time
  double linear_solver_share = 0.0;  ///< inside MUMPS / solve time
  double kkt_factorizations_per_iteration = 0.0;
  double kkt_solves_per_iteration = 0.0;
  /// Per warm replan, means [ms]: the setup (the planner's scene, OCP and NLP
  /// construction plus the backend's own setup inside solve(), where it
  /// reports one), the derivative callbacks (values, gradient, Jacobian,
  /// Hessian) and the linear algebra (KKT factorizations and solves: MUMPS
  /// for Ipopt, the tree recursion for riccati_ipm; -1 when the backend does
  /// not report it).
  double setup_ms = 0.0, derivative_ms = 0.0, linear_algebra_ms = -1.0;
  int maneuvers_max = 0;  ///< the most maneuver branches M of a replan of the run
  int restorations = 0;   ///< replans where the backend needed (or would have needed) restoration
  int over_t_pin = 0;     ///< warm replans slower than t_pin = k t_s
  int failures = 0;       ///< replans without a usable solution
  int collisions = 0;
};

/// The default case list: Table II (point_mass, kinematic, linear_kinematic,
/// dynamic x s_shape_free, s_shape_two_groups, corner_180_two_groups), N in
/// {30, 60, 120} and 1 / 4 / 16 objects (kinematic, s_shape_free road).
std::vector<BenchCase> default_bench_cases();

/// The backend comparison (docs/solvers.md): each case for Ipopt and for
/// riccati_ipm, one after the other — kinematic, N = 60 on s_shape_two_groups
/// and corner_180_two_groups (label "backends_pair"); N in {30, 60, 120, 240}
/// on s_shape_two_groups ("backends_growth_N"); M in {1, 2, 3, 4} at N = 60
/// on s_shape_two_groups ("backends_growth_M"); the dynamic model on every
/// shipped scenario ("backends_dynamic").
std::vector<BenchCase> backend_bench_cases();

/// Regroups the objects of a scenario into M maneuver branches: M = 1 makes
/// every object real and certain (one branch); M >= 2 puts object i into
/// hypothesis group i mod M with existence 1/M, the group of object 0 real
/// (M = 2 on s_shape_two_groups is its own layout). Throws
/// std::invalid_argument for M < 1 or M > the number of objects.
void regroup_into_maneuvers(Scenario* scenario, int maneuvers);

/// Runs one case. `progress` receives a one-line description when it starts.
BenchRow run_bench_case(const BenchCase& c);

nlohmann::json bench_row_to_json(const BenchRow& row);
/// A GitHub-markdown table of the rows.
std::string bench_table_markdown(const std::vector<BenchRow>& rows);

}  // namespace dtmpc
