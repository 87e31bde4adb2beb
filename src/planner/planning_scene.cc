// The scene of one replan (Planner::build_scene): tracked and predicted
// objects, the F_DT branches and weights, and the stop points of the yield
// rule (Section IV-C3) and of F_DT.

#include <algorithm>
#include <optional>
#include <vector>

#include "dtmpc/planner/goal_speed.h"
#include "dtmpc/planner/planner.h"
#include "dtmpc/planner/prediction.h"
#include "dtmpc/safety/chance_constraints.h"

namespace dtmpc {

OcpScene Planner::build_scene(const std::vector<double>& x0, const Perception& perception,
                              DecisionResult* decision) {
  const OcpOptions& o = config_.ocp;
  OcpScene scene;
  scene.route = route_;
  scene.speed_limit_mps = speed_limit_mps_;
  const double ego_s = x0[StateIndex::s(nx_)];
  const double v0 = x0[StateIndex::kV];
  if (!goal_approaches_.empty()) {
    scene.desired_speed_mps =
        goal_desired_speed(goal_approaches_, ego_s, perception.time_s,
                           o.drive.desired_speed_fraction * speed_limit_mps_, speed_limit_mps_,
                           config_.decision.comfort_decel_mps2);
  }
  std::vector<PerceivedObject> objects;
  std::vector<double> accel;
  for (const PerceivedObject& measured : perception.objects) {
    if (measured.existence_probability < config_.decision.existence_threshold) continue;
    const PerceivedObject p = tracker_.smooth_position(measured, perception.time_s);
    objects.push_back(p);
    accel.push_back(tracker_.acceleration(p.id, perception.time_s, p.speed_mps));
    // Decelerations below the tracker's noise level (~0.5 m/s^2) are not
    // predicted: constant speed.
    const double a_pred = accel.back() < -0.5 ? accel.back() : 0.0;
    scene.objects.push_back(
        predict_object(p, scenario_, ego_s, o.num_steps, o.sample_time_s, a_pred, v0));
  }
  DecisionInput in;
  in.scenario = &scenario_;
  in.planner = config_.loop.planner;
  in.objects = &objects;
  in.predictions = &scene.objects;
  in.object_accel_mps2 = &accel;
  in.ego_s_m = ego_s;
  in.ego_speed_mps = v0;
  *decision = decision_->decide(in);
  scene.maneuvers = decision->maneuvers;
  for (int i = 0; i < static_cast<int>(scene.objects.size()); ++i)
    scene.safety_objects.push_back(i);
  scene.visible_until_s = ego_s + perception.ego_visible_m;
  // Yield intersections: stop before the merge point while the crossing route
  // is not visible far enough (Section IV-C3). The rule binds every branch.
  const double front = ego_s + 0.5 * o.vehicle.length_m;
  std::optional<double> rule_stop;
  for (size_t j = 0; j < scenario_.intersections.size(); ++j) {
    const IntersectionSpec& x = scenario_.intersections[j];
    if (x.kind != IntersectionSpec::Kind::kYield || front >= x.ego_merge_s_m) continue;
    // The planner learns of an intersection once its merge point is within
    // sensor range (Section VII-A: "initially unaware of the intersection").
    if (intersection_known_.size() != scenario_.intersections.size()) {
      intersection_known_.assign(scenario_.intersections.size(), false);
    }
    const Eigen::Vector2d mp = route_->frenet_to_cartesian(x.ego_merge_s_m, 0.0);
    const Eigen::Vector2d eye = route_->frenet_to_cartesian(front, 0.0);
    if ((mp - eye).norm() <= config_.sensor.range_m) intersection_known_[j] = true;
    if (!intersection_known_[j]) continue;
    const double v_max =
        x.crossing_speed_mps.value_or(scenario_.route(x.crossing_route).speed_limit_mps);
    const double visible =
        j < perception.crossing_visible_m.size() ? perception.crossing_visible_m[j] : 0.0;
    if (yield_required(visible, v0, v_max, config_.decision.comfort_decel_mps2,
                       config_.decision.time_headway_s)) {
      rule_stop = rule_stop ? std::min(*rule_stop, x.ego_merge_s_m) : x.ego_merge_s_m;
    }
  }
  if (rule_stop) {
    for (ManeuverBranch& b : scene.maneuvers) {
      b.stop_before_s_m = b.stop_before_s_m ? std::min(*b.stop_before_s_m, *rule_stop) : *rule_stop;
    }
  }
  // The prefix keeps the Z-plan before the nearest active stop point
  // (eq:chance_constraints_braking_MP_general), from the rule or from F_DT.
  std::optional<double> stop = decision->stop_before_s_m;
  if (rule_stop) stop = stop ? std::min(*stop, *rule_stop) : *rule_stop;
  if (stop && front < *stop) scene.yield_stop_s = stop;
  return scene;
}

}  // namespace dtmpc
