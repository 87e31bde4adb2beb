#include "dtmpc/planner/decision.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "dtmpc/safety/chance_constraints.h"

namespace dtmpc {
namespace {

constexpr double kCertain = 0.999;

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

/// Drops branches below the minimum weight and renormalises.
void prune(const DecisionConfig& cfg, std::vector<ManeuverBranch>* branches) {
  std::vector<ManeuverBranch> kept;
  for (const ManeuverBranch& b : *branches) {
    if (b.weight >= cfg.min_branch_weight) kept.push_back(b);
  }
  if (kept.empty()) {
    // Keep the heaviest.
    kept.push_back(
        *std::max_element(branches->begin(), branches->end(),
                          [](const auto& a, const auto& b) { return a.weight < b.weight; }));
  }
  double sum = 0.0;
  for (const ManeuverBranch& b : kept) sum += b.weight;
  for (ManeuverBranch& b : kept) b.weight /= sum;
  *branches = std::move(kept);
}

}  // namespace

DecisionResult ExistenceDecision::decide(const DecisionInput& in) const {
  const std::vector<PerceivedObject>& objects = *in.objects;
  DecisionResult r;
  std::vector<int> certain;
  std::map<std::string, std::vector<int>> groups;
  std::map<std::string, double> existence;
  for (int i = 0; i < static_cast<int>(objects.size()); ++i) {
    if (objects[i].existence_probability >= kCertain) {
      certain.push_back(i);
    } else {
      groups[objects[i].group].push_back(i);
      existence[objects[i].group] =
          std::max(existence[objects[i].group], objects[i].existence_probability);
    }
  }
  std::vector<int> all;
  for (int i = 0; i < static_cast<int>(objects.size()); ++i) all.push_back(i);
  std::ostringstream summary;
  if (in.planner == PlannerKind::kConventional || groups.empty()) {
    r.maneuvers.push_back({groups.empty() ? "nominal" : "all_objects", 1.0, all, std::nullopt});
  } else if (groups.size() == 1) {
    const auto& [g, members] = *groups.begin();
    std::vector<int> with = certain;
    with.insert(with.end(), members.begin(), members.end());
    const double p = existence[g];
    r.maneuvers.push_back({g, p, with, std::nullopt});
    r.maneuvers.push_back({"no_" + g, 1.0 - p, certain, std::nullopt});
  } else {
    for (const auto& [g, members] : groups) {
      std::vector<int> with = certain;
      with.insert(with.end(), members.begin(), members.end());
      r.maneuvers.push_back({g, existence[g], with, std::nullopt});
    }
  }
  prune(in.scenario->config.decision, &r.maneuvers);
  summary << "existence:";
  for (const ManeuverBranch& b : r.maneuvers) summary << " " << b.name << "=" << b.weight;
  r.summary = summary.str();
  return r;
}

DecisionResult CrossingDecision::decide(const DecisionInput& in) const {
  const Scenario& sc = *in.scenario;
  const DecisionConfig& cfg = sc.config.decision;
  const std::vector<PerceivedObject>& objects = *in.objects;
  DecisionResult r;
  r.crossing_probability.assign(objects.size(), 0.0);
  int crossing = -1;
  double p_cross = 0.0;
  const IntersectionSpec* at = nullptr;
  for (const IntersectionSpec& x : sc.intersections) {
    if (x.kind != IntersectionSpec::Kind::kRightOfWay) continue;
    if (in.ego_s_m > x.ego_merge_s_m + 0.5 * sc.config.ocp.vehicle.length_m) continue;  // passed
    for (int i = 0; i < static_cast<int>(objects.size()); ++i) {
      const PerceivedObject& o = objects[i];
      if (o.route != x.crossing_route) continue;
      const double to_line = x.crossing_stop_s_m - o.s_on_route_m;
      if (to_line < -0.5 * o.length_m) continue;  // already beyond its stop line
      const double observed = in.object_accel_mps2 ? -(*in.object_accel_mps2)[i] : 0.0;
      StopUncertainty u = sc.config.object_stop;
      u.decel_mps2 = std::max(observed, cfg.comfort_decel_mps2);
      u.sigma_s_m = std::sqrt(0.5 * (o.covariance(0, 0) + o.covariance(1, 1)));
      u.sigma_v_mps = o.sigma_speed_mps;
      const double mean = stop_position(o.s_on_route_m, o.speed_mps, u);
      const double sd = std::sqrt(stop_position_variance(o.speed_mps, u));
      // It crosses when its front would stop inside the conflict zone, which
      // begins half an ego width (plus 0.5 m) before the merge point.
      const double conflict_entry =
          x.crossing_merge_s_m - 0.5 * sc.config.ocp.vehicle.width_m - 0.5 - 0.5 * o.length_m;
      const double p = normal_cdf((mean - conflict_entry) / sd);
      r.crossing_probability[i] = p;
      if (p >= p_cross) {
        p_cross = p;
        crossing = i;
        at = &x;
      }
    }
  }
  if (crossing < 0) return ExistenceDecision().decide(in);
  std::vector<int> all, others;
  for (int i = 0; i < static_cast<int>(objects.size()); ++i) {
    all.push_back(i);
    if (i != crossing) others.push_back(i);
  }
  if (in.planner == PlannerKind::kConventional) {
    r.maneuvers.push_back({"yield", 1.0, all, at->ego_merge_s_m});
  } else {
    r.maneuvers.push_back({"yield", p_cross, all, at->ego_merge_s_m});
    r.maneuvers.push_back({"go", 1.0 - p_cross, others, std::nullopt});
    prune(cfg, &r.maneuvers);
  }
  if (p_cross > cfg.crossing_stop_threshold) r.stop_before_s_m = at->ego_merge_s_m;
  std::ostringstream summary;
  summary << "crossing: " << objects[crossing].id << " P=" << p_cross
          << (r.stop_before_s_m ? " (stop constraint kept)" : " (stop constraint released)");
  r.summary = summary.str();
  return r;
}

std::unique_ptr<DecisionFunction> default_decision_function(const Scenario& scenario) {
  for (const IntersectionSpec& x : scenario.intersections) {
    if (x.kind == IntersectionSpec::Kind::kRightOfWay) return std::make_unique<CrossingDecision>();
  }
  return std::make_unique<ExistenceDecision>();
}

}  // namespace dtmpc
