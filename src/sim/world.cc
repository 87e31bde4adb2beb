#include "dtmpc/sim/world.h"

#include <algorithm>
#include <cmath>

namespace dtmpc {

World::World(const Scenario& scenario) : scenario_(scenario) {
  for (const AgentSpec& a : scenario.agents) {
    AgentTruth t;
    t.s_m = a.s_m;
    t.speed_mps = a.behavior.kind == AgentBehavior::Kind::kStatic ? 0.0 : a.speed_mps;
    agents_.push_back(t);
    routes_.push_back(scenario.route(a.route).route.get());
  }
  for (const OccluderSpec& o : scenario.occluders) occluders_.push_back(o.polygon);
}

Eigen::Vector2d World::agent_position(int i) const {
  return routes_[i]->frenet_to_cartesian(agents_[i].s_m, scenario_.agents[i].d_m);
}

double World::agent_heading(int i) const { return routes_[i]->heading(agents_[i].s_m); }

OrientedBox World::agent_box(int i) const {
  return {agent_position(i), agent_heading(i), spec(i).length_m, spec(i).width_m};
}

void World::step(double dt, double ego_s_m) {
  time_s_ += dt;
  for (int i = 0; i < num_agents(); ++i) {
    const AgentBehavior& b = spec(i).behavior;
    AgentTruth& a = agents_[i];
    double accel = 0.0;
    switch (b.kind) {
      case AgentBehavior::Kind::kConstantSpeed:
        break;
      case AgentBehavior::Kind::kStatic:
        a.speed_mps = 0.0;
        break;
      case AgentBehavior::Kind::kBrakeAtTime:
        if (time_s_ - dt >= b.time_s - 1e-9) accel = -b.decel_mps2;
        break;
      case AgentBehavior::Kind::kBrakeAtLastMoment: {
        const double remaining = b.stop_s_m - a.s_m;
        if (a.resumed) {
          accel = a.speed_mps < spec(i).speed_mps ? b.resume_accel_mps2 : 0.0;
        } else if (a.stopped) {
          a.speed_mps = 0.0;
          if (b.resume_after_ego_s_m && ego_s_m >= *b.resume_after_ego_s_m) {
            a.resumed = true;
            accel = b.resume_accel_mps2;
          }
        } else {
          // Brake at the last moment: once the braking distance at `decel`
          // reaches the remaining distance, with the deceleration that stops
          // exactly at the line.
          if (!a.braking && remaining > 0.0 &&
              a.speed_mps * a.speed_mps / (2.0 * b.decel_mps2) >= remaining - a.speed_mps * dt) {
            a.braking = true;
          }
          if (a.braking) {
            accel =
                remaining > 1e-3 ? -a.speed_mps * a.speed_mps / (2.0 * remaining) : -b.decel_mps2;
          }
        }
        break;
      }
    }
    // Exact constant-acceleration update, no reversing.
    double v1 = a.speed_mps + accel * dt;
    double ds;
    if (v1 < 0.0) {
      const double t_stop = accel < 0.0 ? a.speed_mps / -accel : 0.0;
      ds = a.speed_mps * t_stop + 0.5 * accel * t_stop * t_stop;
      v1 = 0.0;
    } else {
      ds = a.speed_mps * dt + 0.5 * accel * dt * dt;
    }
    a.s_m += ds;
    a.speed_mps = v1;
    a.accel_mps2 = accel;
    if (b.kind == AgentBehavior::Kind::kBrakeAtLastMoment && a.braking && !a.stopped &&
        !a.resumed && (a.speed_mps <= 1e-3 || a.s_m >= b.stop_s_m)) {
      a.stopped = true;
      a.speed_mps = 0.0;
      a.s_m = std::min(a.s_m, b.stop_s_m);
    }
    if (a.resumed) a.speed_mps = std::min(a.speed_mps, spec(i).speed_mps);
  }
}

}  // namespace dtmpc
