#pragma once
// The benchmark parts of a scenario document <-> JSON: recorded agent
// trajectories (behavior "recorded_trajectory"), the goal region ("goal") and
// the CommonRoad origin ("commonroad"). Same strictness as the rest of the
// scene (scene_json.h): fixed key sets, typed and range-checked values, every
// failure a ScenarioError naming the file and the JSON pointer.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dtmpc/scenario/scenario.h"

namespace dtmpc::internal {

/// An array of at least one state {"t_s", "x_m", "y_m", "heading_rad",
/// "speed_mps"}: t_s >= 0 and strictly increasing, speed_mps >= 0.
std::vector<RecordedState> read_recorded_trajectory(const nlohmann::json& j,
                                                    const std::string& file,
                                                    const std::string& path);
nlohmann::json recorded_trajectory_to_json(const std::vector<RecordedState>& trajectory);

/// {"states": [goal state, ...]}, each {"polygons", "circles", "time_s",
/// "speed_mps", "heading_rad"} (all optional); intervals are [lo, hi] with
/// lo <= hi, time_s >= 0, speed_mps >= 0, heading_rad spanning at most 2 pi;
/// polygons need 3 points and a non-zero area, circles a radius > 0.
GoalSpec read_goal(const nlohmann::json& j, const std::string& file, const std::string& path);
nlohmann::json goal_to_json(const GoalSpec& goal);

/// {"benchmark_id", "version", "planning_problem_id", "time_step_s",
/// "initial_time_step"}: non-empty strings, time_step_s > 0,
/// initial_time_step >= 0.
CommonRoadOrigin read_commonroad_origin(const nlohmann::json& j, const std::string& file,
                                        const std::string& path);
nlohmann::json commonroad_origin_to_json(const CommonRoadOrigin& origin);

}  // namespace dtmpc::internal
