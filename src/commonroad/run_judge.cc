#include "dtmpc/commonroad/run_judge.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "dtmpc/core/geometry.h"
#include "dtmpc/sim/world.h"

namespace dtmpc::commonroad {

CollisionVerdict judge_collisions(const Scenario& scenario, const std::vector<EgoSample>& samples,
                                  double time_step_s, double length_m, double width_m) {
  CollisionVerdict v;
  int real_agents = 0;
  for (const AgentSpec& a : scenario.agents) {
    if (!a.real) continue;
    ++real_agents;
    if (a.behavior.kind != AgentBehavior::Kind::kStatic &&
        a.behavior.kind != AgentBehavior::Kind::kRecordedTrajectory) {
      v.note = "cannot judge: agent '" + a.id +
               "' has a scripted behaviour (only static agents and recorded trajectories are "
               "CommonRoad obstacles)";
      return v;
    }
  }
  for (const EgoSample& s : samples) {
    const double steps = s.t_s / time_step_s;
    if (std::abs(steps - std::round(steps)) > 1e-6 * std::max(1.0, std::abs(steps))) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "cannot judge: sample at t = %.6g s is off the CommonRoad time grid (time "
                    "step %.6g s)",
                    s.t_s, time_step_s);
      v.note = buf;
      return v;
    }
  }
  for (const EgoSample& s : samples) {
    const OrientedBox ego{{s.x_m, s.y_m}, s.heading_rad, length_m, width_m};
    for (const AgentSpec& a : scenario.agents) {
      if (!a.real) continue;
      const AgentPose pose = time_only_pose(a, *scenario.route(a.route).route, s.t_s);
      if (!pose.present) continue;
      const OrientedBox box{pose.position, pose.heading_rad, a.length_m, a.width_m};
      if (boxes_overlap(ego, box)) {
        char buf[160];
        const long first = scenario.commonroad ? scenario.commonroad->initial_time_step : 0;
        std::snprintf(buf, sizeof buf, "overlaps obstacle %s at time step %ld (t = %.2f s)",
                      a.id.c_str(), first + std::lround(s.t_s / time_step_s), s.t_s);
        v.collision_free = false;
        v.note = buf;
        return v;
      }
    }
  }
  v.collision_free = true;
  v.note = "no overlap in " + std::to_string(samples.size()) + " time steps with " +
           std::to_string(real_agents) + " obstacle" + (real_agents == 1 ? "" : "s");
  return v;
}

void judge_commonroad(const Scenario& scenario, RunResult* run) {
  if (!scenario.commonroad) return;
  const VehicleParams& v = scenario.config.ocp.vehicle;
  const CollisionVerdict c = judge_collisions(
      scenario, ego_samples(*run), scenario.commonroad->time_step_s, v.length_m, v.width_m);
  run->summary.commonroad_collision_free = c.collision_free;
  run->summary.commonroad_collision_note = c.note;
}

}  // namespace dtmpc::commonroad
