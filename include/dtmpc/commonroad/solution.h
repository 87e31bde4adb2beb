#pragma once
// The executed trajectory of a run as a CommonRoad solution file
// (CommonRoadSolution_schema.xsd of the CommonRoad project), which
// CommonRoad's own tools (commonroad_dc solution_checker) evaluate:
//
//   <CommonRoadSolution benchmark_id="KS1:SM1:ZAM_Tutorial-1_1_T-1:2020a"
//                       computation_time="1.234">
//     <ksTrajectory planningProblem="100">
//       <ksState><x/><y/><orientation/><velocity/><steeringAngle/><time/></ksState> ...
//
// Vehicle type 1 (Ford Escort, whose size and axle distances the importer
// gives the ego), cost function SM1 unless chosen otherwise, vehicle model
// KS (kinematic single track, the model the CommonRoad judge checks) or ST
// (single track). One state per CommonRoad time step from the planning
// problem's initial state; position = the centre of gravity (where
// CommonRoad's checks centre the vehicle rectangle and from which its KS
// model finds the rear axle, b behind it). KS: steeringAngle = the steering
// executed during the step that starts there (the last state keeps the
// previous one), velocity = the rear axle's speed v cos(beta). ST:
// steeringAngle = the steering executed during the step that ended there (0
// at the initial state), slipAngle and yawRate = the kinematic bicycle's
// (beta(delta), v sin(beta) / lr), or the dynamic bicycle's own
// (atan2(v_y, v_x), r; velocity |v|). The optional date attribute is left
// out: the schema types it xs:dateTime while older schemas typed it xs:date,
// so either form fails one of them.

#include <string>
#include <vector>

#include "dtmpc/scenario/scenario.h"
#include "dtmpc/sim/closed_loop.h"

namespace dtmpc::commonroad {

/// CommonRoad's cost function ids (benchmark id field 2).
inline const std::vector<std::string> kCostFunctions = {"JB1", "SA1", "WX1", "SM1",
                                                        "SM2", "SM3", "MW1", "TR1"};

struct SolutionState {
  int time_step = 0;
  double x_m = 0.0, y_m = 0.0;
  double orientation_rad = 0.0;
  double yaw_rate_radps = 0.0;
  double velocity_mps = 0.0;
  double steering_angle_rad = 0.0;
  double slip_angle_rad = 0.0;
};

struct Solution {
  std::string benchmark_id;          ///< "<model><type>:<cost>:<scenario id>:<version>"
  std::string vehicle_model = "KS";  ///< "KS" or "ST"
  int vehicle_type = 1;
  std::string cost_function = "SM1";
  std::string scenario_id;
  std::string version;
  std::string planning_problem_id;
  double computation_time_s = 0.0;  ///< the run's total replanning wall time
  std::vector<SolutionState> states;
};

/// The solution of `run` of `scenario` (which must have a CommonRoad origin,
/// and whose sample time must equal its time step; std::invalid_argument
/// otherwise, for a cost function not in kCostFunctions or a vehicle model
/// other than "KS" and "ST").
Solution make_solution(const Scenario& scenario, const RunResult& run,
                       const std::string& cost_function = "SM1",
                       const std::string& vehicle_model = "KS");

/// The solution as XML text.
std::string solution_xml(const Solution& solution);

/// Parses a solution file written by solution_xml() (a ksTrajectory or an
/// stTrajectory of one planning problem); throws ImportError (document.h)
/// naming the line.
Solution read_solution_text(const std::string& text, const std::string& file);

}  // namespace dtmpc::commonroad
