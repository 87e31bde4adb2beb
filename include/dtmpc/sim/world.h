#pragma once
// Ground truth of a closed-loop run: the scripted agents moving along their
// routes, the standing ones, and those replaying a recorded trajectory. The
// ego is simulated by the closed loop (sim/closed_loop.h).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "dtmpc/core/geometry.h"
#include "dtmpc/scenario/scenario.h"

namespace dtmpc {

/// 1-D state of an agent along its route.
struct AgentTruth {
  double s_m = 0.0;
  double speed_mps = 0.0;
  double accel_mps2 = 0.0;
  bool braking = false;  ///< committed to its scripted stop
  bool stopped = false;  ///< reached its scripted stop
  bool resumed = false;  ///< driving on after a stop
  /// Whether the agent is in the world now: false before the first and after
  /// the last state of a recorded trajectory (it is then neither perceived
  /// nor collides); always true for the other behaviours.
  bool present = true;
};

/// The true pose of an agent at one time.
struct AgentPose {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< centre of the footprint [m]
  double heading_rad = 0.0;
  double speed_mps = 0.0;
  bool present = true;  ///< see AgentTruth::present
};

/// A recorded trajectory at time `t_s` (AgentBehavior::Kind::kRecordedTrajectory):
/// linear interpolation between the neighbouring states, the heading along
/// the shorter arc; present iff t_s lies within [first, last] state time
/// (1e-9 s tolerance); outside, the nearest end state with present = false.
/// `trajectory` must not be empty.
AgentPose recorded_pose(const std::vector<RecordedState>& trajectory, double t_s);

/// The true pose at time `t_s` of an agent whose pose is a function of time
/// alone: kStatic (its route position, heading_rad or the route's heading)
/// and kRecordedTrajectory. Throws std::invalid_argument for the scripted
/// kinds, whose pose depends on the closed loop.
AgentPose time_only_pose(const AgentSpec& agent, const Route& route, double t_s);

class World {
 public:
  /// Keeps a reference to `scenario`, which must outlive the world.
  explicit World(const Scenario& scenario);
  /// The world of `next`, an edited scenario, continuing `previous` from its time (an edit applied
  /// from the current instant, sim/scenario_edit.h). Keeps a reference to `next`. Agents are
  /// matched by id:
  ///  - an agent `previous` did not have appears now as a scenario's agents do at t = 0: at its
  ///    s_m with its speed_mps (standing if static; a recorded trajectory at its pose of now);
  ///  - an agent `previous` had keeps its state — position along its route, speed, the progress
  ///    of its script (braking, stopped, resumed) — except where the edit changed its motion:
  ///      route:      it is placed at s_m on the new route;
  ///      s_m:        its position moves by the same amount, s <- s + (s_m' - s_m): a static agent
  ///                  stands at its new s_m, a moving one is that much ahead of where it was, and
  ///                  undoing the edit moves it back;
  ///      speed_mps:  it drives on at the new speed (a static one stands; a script that holds it,
  ///                  a stop reached, still does);
  ///      behavior:   its script starts anew from its current position and speed (a recorded
  ///                  trajectory: its recorded pose of now);
  ///    d_m, length, width, real, existence probability, resolution time and group take effect at
  ///    once (they are read from the scenario);
  ///  - an agent `next` lacks is gone.
  /// `moved`, when given, receives the ids of the agents placed anew, moved or restarted.
  World(const Scenario& next, const World& previous, std::vector<std::string>* moved = nullptr);

  const Scenario& scenario() const { return scenario_; }
  double time_s() const { return time_s_; }
  int num_agents() const { return static_cast<int>(agents_.size()); }
  const AgentTruth& agent(int i) const { return agents_[i]; }
  const AgentSpec& spec(int i) const { return scenario_.agents[i]; }
  const Route& agent_route(int i) const { return *routes_[i]; }
  Eigen::Vector2d agent_position(int i) const;
  double agent_heading(int i) const;
  OrientedBox agent_box(int i) const;
  const std::vector<Polygon>& occluders() const { return occluders_; }

  /// Advances time and every agent by dt [s] with its scripted behaviour;
  /// `ego_s_m` is the ego's position along the ego route (resume conditions).
  void step(double dt, double ego_s_m);

 private:
  const Scenario& scenario_;
  std::vector<AgentTruth> agents_;
  std::vector<AgentPose> poses_;  // kRecordedTrajectory: the replayed pose
  std::vector<const Route*> routes_;
  std::vector<Polygon> occluders_;
  double time_s_ = 0.0;
};

}  // namespace dtmpc
