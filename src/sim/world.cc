#include "dtmpc/sim/world.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dtmpc {

AgentPose recorded_pose(const std::vector<RecordedState>& trajectory, double t_s) {
  if (trajectory.empty()) throw std::invalid_argument("recorded_pose: empty trajectory");
  constexpr double kTolerance = 1e-9;
  auto pose_of = [](const RecordedState& s, bool present) {
    return AgentPose{{s.x_m, s.y_m}, s.heading_rad, s.speed_mps, present};
  };
  const RecordedState& first = trajectory.front();
  const RecordedState& last = trajectory.back();
  if (t_s < first.t_s - kTolerance) return pose_of(first, false);
  if (t_s > last.t_s + kTolerance) return pose_of(last, false);
  const auto after = std::upper_bound(trajectory.begin(), trajectory.end(), t_s,
                                      [](double t, const RecordedState& s) { return t < s.t_s; });
  if (after == trajectory.begin()) return pose_of(first, true);
  if (after == trajectory.end()) return pose_of(last, true);
  const RecordedState& a = *(after - 1);
  const RecordedState& b = *after;
  const double w = (t_s - a.t_s) / (b.t_s - a.t_s);
  const double dpsi = std::remainder(b.heading_rad - a.heading_rad, 2.0 * std::numbers::pi);
  return {{a.x_m + w * (b.x_m - a.x_m), a.y_m + w * (b.y_m - a.y_m)},
          a.heading_rad + w * dpsi,
          a.speed_mps + w * (b.speed_mps - a.speed_mps),
          true};
}

AgentPose time_only_pose(const AgentSpec& agent, const Route& route, double t_s) {
  switch (agent.behavior.kind) {
    case AgentBehavior::Kind::kRecordedTrajectory:
      return recorded_pose(agent.behavior.trajectory, t_s);
    case AgentBehavior::Kind::kStatic:
      return {route.frenet_to_cartesian(agent.s_m, agent.d_m),
              agent.behavior.heading_rad.value_or(route.heading(agent.s_m)), 0.0, true};
    default:
      throw std::invalid_argument("agent '" + agent.id +
                                  "': its pose is not a function of time alone (a scripted "
                                  "behaviour reacting to the closed loop)");
  }
}

World::World(const Scenario& scenario) : scenario_(scenario) {
  for (const AgentSpec& a : scenario.agents) {
    AgentTruth t;
    t.s_m = a.s_m;
    t.speed_mps = a.behavior.kind == AgentBehavior::Kind::kStatic ? 0.0 : a.speed_mps;
    const Route* route = scenario.route(a.route).route.get();
    AgentPose pose;
    if (a.behavior.kind == AgentBehavior::Kind::kRecordedTrajectory) {
      pose = recorded_pose(a.behavior.trajectory, 0.0);
      t.present = pose.present;
      t.speed_mps = pose.speed_mps;
    }
    agents_.push_back(t);
    poses_.push_back(pose);
    routes_.push_back(route);
  }
  for (const OccluderSpec& o : scenario.occluders) occluders_.push_back(o.polygon);
}

World::World(const Scenario& next, const World& previous, std::vector<std::string>* moved)
    : scenario_(next), time_s_(previous.time_s_) {
  for (const AgentSpec& a : next.agents) {
    const Route* route = next.route(a.route).route.get();
    const bool recorded = a.behavior.kind == AgentBehavior::Kind::kRecordedTrajectory;
    int j = -1;
    for (int p = 0; p < previous.num_agents(); ++p) {
      if (previous.spec(p).id == a.id) j = p;
    }
    AgentTruth t;
    AgentPose pose;
    bool placed = true;
    if (j < 0 || previous.spec(j).route != a.route) {
      // New (or on another route): as a scenario's agents at t = 0, but now.
      t.s_m = a.s_m;
      t.speed_mps = a.behavior.kind == AgentBehavior::Kind::kStatic ? 0.0 : a.speed_mps;
    } else {
      const AgentSpec& old = previous.spec(j);
      t = previous.agents_[j];
      pose = previous.poses_[j];
      placed = false;
      if (a.s_m != old.s_m) {
        t.s_m += a.s_m - old.s_m;
        placed = true;
      }
      if (a.speed_mps != old.speed_mps) {
        t.speed_mps = a.speed_mps;
        placed = true;
      }
      if (!(a.behavior == old.behavior)) {
        t.accel_mps2 = 0.0;
        t.braking = t.stopped = t.resumed = false;
        t.present = true;
        placed = true;
      }
      if (a.behavior.kind == AgentBehavior::Kind::kStatic) t.speed_mps = 0.0;
    }
    if (recorded && placed) {
      pose = recorded_pose(a.behavior.trajectory, time_s_);
      t.present = pose.present;
      t.speed_mps = pose.speed_mps;
      t.s_m = route->cartesian_to_frenet(pose.position.x(), pose.position.y(), t.s_m, 20.0).s;
    }
    if (placed && moved) moved->push_back(a.id);
    agents_.push_back(t);
    poses_.push_back(pose);
    routes_.push_back(route);
  }
  for (const OccluderSpec& o : next.occluders) occluders_.push_back(o.polygon);
}

Eigen::Vector2d World::agent_position(int i) const {
  if (spec(i).behavior.kind == AgentBehavior::Kind::kRecordedTrajectory) {
    return poses_[i].position;
  }
  return routes_[i]->frenet_to_cartesian(agents_[i].s_m, scenario_.agents[i].d_m);
}

double World::agent_heading(int i) const {
  const AgentBehavior& b = spec(i).behavior;
  if (b.kind == AgentBehavior::Kind::kRecordedTrajectory) return poses_[i].heading_rad;
  if (b.kind == AgentBehavior::Kind::kStatic && b.heading_rad) return *b.heading_rad;
  return routes_[i]->heading(agents_[i].s_m);
}

OrientedBox World::agent_box(int i) const {
  return {agent_position(i), agent_heading(i), spec(i).length_m, spec(i).width_m};
}

void World::step(double dt, double ego_s_m) {
  time_s_ += dt;
  for (int i = 0; i < num_agents(); ++i) {
    const AgentBehavior& b = spec(i).behavior;
    AgentTruth& a = agents_[i];
    if (b.kind == AgentBehavior::Kind::kRecordedTrajectory) {
      const AgentPose pose = recorded_pose(b.trajectory, time_s_);
      a.accel_mps2 = (pose.speed_mps - a.speed_mps) / dt;
      a.speed_mps = pose.speed_mps;
      a.present = pose.present;
      a.s_m = routes_[i]->cartesian_to_frenet(pose.position.x(), pose.position.y(), a.s_m, 20.0).s;
      poses_[i] = pose;
      continue;
    }
    double accel = 0.0;
    switch (b.kind) {
      case AgentBehavior::Kind::kConstantSpeed:
        break;
      case AgentBehavior::Kind::kStatic:
        a.speed_mps = 0.0;
        break;
      case AgentBehavior::Kind::kRecordedTrajectory:
        break;  // replayed above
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
