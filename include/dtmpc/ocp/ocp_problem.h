#pragma once
// One instance of the decision-theoretic OCP (equ:decision_theoretic_opt_probl),
// built for a replan: the plan storage with its fixed and free entries, the
// cost terms sum_m w_m J_total(p*_m) and the constraint rows, each as a Block
// over a few plan entries. Transcriptions (multiple shooting for Ipopt,
// single shooting for SLSQP, penalties for Ceres) and the shared evaluator all
// read this one description, so every backend solves the same problem.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "dtmpc/ocp/block.h"
#include "dtmpc/ocp/ocp_options.h"
#include "dtmpc/ocp/scene.h"
#include "dtmpc/ocp/trajectory.h"
#include "dtmpc/vehicle/model_kind.h"

namespace dtmpc {

/// State dimension including s (MPCC), and input dimension including s_dot.
int mpcc_state_dim(VehicleModelKind kind);
inline constexpr int kMpccInputDim = 3;  ///< [delta, a, s_dot] for every model

/// Index conventions of the MPCC state and input (every model).
struct StateIndex {
  static constexpr int kX = 0, kY = 1, kPsi = 2, kV = 3;
  /// s, the position along the route [m] (Mpcc<Base>::kS): the last entry of
  /// the MPCC state of every model, whose dimension is `nx`.
  static constexpr int s(int nx) { return nx - 1; }
};
struct InputIndex {
  static constexpr int kDelta = 0, kAccel = 1, kSDot = 2;
};

enum class CostFamily { kDrive, kComfort, kCollision, kMpcc, kRegularization };
enum class ConstraintFamily {
  kDynamics,      ///< h_dyn
  kAcceleration,  ///< g_acc (lateral; longitudinal limits are variable bounds)
  kContouring,    ///< g_cnt
  kCollision,     ///< g_crc on 0..2k
  kChance,        ///< g_chn on 0..2k
  kManeuver,      ///< a branch's own stop constraints beyond 0..2k (yield, follow)
};
inline constexpr int kNumCostFamilies = 5;
inline constexpr int kNumConstraintFamilies = 6;
std::string_view to_string(CostFamily f);
std::string_view to_string(ConstraintFamily f);

struct CostTerm {
  std::unique_ptr<Block> block;
  std::vector<int> sources;  ///< plan-storage offset of each local variable
  double weight = 1.0;       ///< maneuver weight w_m (or sum of weights on shared stages)
  CostFamily family = CostFamily::kDrive;
  int branch = -1;  ///< -1: shared by all branches
  int stage = 0;
};

struct ConstraintTerm {
  std::unique_ptr<Block> block;
  std::vector<int> sources;
  std::vector<double> lower, upper;  ///< per output row
  ConstraintFamily family = ConstraintFamily::kDynamics;
  bool soft = false;  ///< exact-penalty slack allowed (safety rows)
  int branch = -1;
  int stage = 0;
  std::string label;  ///< e.g. "follow:car1", "visibility", "yield", "crc:obstacle3"
};

class OcpProblem {
 public:
  HorizonLayout layout;
  OcpOptions options;
  VehicleModelKind model = VehicleModelKind::kKinematic;
  int nx = 0;
  int nu = 0;
  std::vector<std::string> maneuver_names;
  std::vector<double> weights;

  // Plan storage: branch-major, per branch (N + 1) * nx states then N * nu inputs.
  int branch_stride() const { return (layout.num_steps + 1) * nx + layout.num_steps * nu; }
  int state_offset(int branch, int i) const { return branch * branch_stride() + i * nx; }
  int input_offset(int branch, int i) const {
    return branch * branch_stride() + (layout.num_steps + 1) * nx + i * nu;
  }
  int storage_size() const { return layout.num_branches * branch_stride(); }

  /// Initial plan values (fixed entries final, free entries the initial guess).
  std::vector<double> storage;
  /// Decision-variable id of each storage entry, -1 when fixed; shared
  /// entries of all branches carry the same id.
  std::vector<int> variable_id;
  int num_variables = 0;
  std::vector<double> variable_lower, variable_upper;  ///< per decision variable

  std::vector<CostTerm> costs;
  std::vector<ConstraintTerm> constraints;

  using Storage = std::vector<double>;
  /// Copies plan values into the storage (all entries) / out of it.
  void load_plan(const Plan& plan);
  /// A copy of the storage holding `plan` (for evaluation).
  Storage storage_from_plan(const Plan& plan) const;
  Plan to_plan(const std::vector<double>& values) const;
  Plan initial_plan() const { return to_plan(storage); }
};

/// The measured state and the pinned inputs of one replan.
struct OcpInitialState {
  std::vector<double> x0;      ///< MPCC state [x, y, psi, v, (model extras), s]
  std::vector<double> pinned;  ///< k * nu inputs u_0..u_{k-1} executed during the solve
  /// The pinned inputs are the committed segment of a plan, so the jerk of the first free input
  /// u_k against u_{k-1} is the plan's own and J_comf charges it (eq:cost_comfort_terms). False
  /// when they are the fallback's (the Z-plan's full braking after a rejected replan): the
  /// transition out of the fallback is then not charged as jerk — with the range term on the
  /// jerk, releasing a 9.5 m/s^2 full braking within one step would cost more than braking on
  /// for a second, and the planner would keep braking a vehicle whose danger has passed.
  bool pinned_from_plan = true;
};

/// The inverse of OcpProblem::variable_id as a CSR map: the plan-storage
/// offsets that hold NLP variable v are offsets[begin[v] .. begin[v + 1])
/// (a variable of the shared prefix appears once per branch).
void variable_storage_csr(const OcpProblem& problem, std::vector<int>* begin,
                          std::vector<int>* offsets);

/// Builds the OCP for `scene` from `initial` with the given initial guess
/// (its free entries; its pinned entries are recomputed by rollout from x0).
/// The initial guess also is the linearisation point of the linear kinematic
/// model. Throws std::invalid_argument on inconsistent sizes.
OcpProblem build_ocp_problem(VehicleModelKind model, const OcpOptions& options,
                             const OcpScene& scene, const OcpInitialState& initial,
                             const Plan& initial_guess);

/// One step x_next = Phi(x, u) of the MPCC model over t_s (options'
/// integrator and substeps); the linear kinematic model steps with the
/// kinematic bicycle it linearises.
void step_vehicle(VehicleModelKind model, const OcpOptions& options, const double* x,
                  const double* u, double* x_next);

/// Rolls the plan's inputs out through the vehicle model from each branch's
/// x_0 (no optimisation): the states a given input sequence produces.
void rollout_plan(VehicleModelKind model, const OcpOptions& options, Plan* plan);

}  // namespace dtmpc
