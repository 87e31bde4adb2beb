#include "dtmpc/planner/replan_record.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "dtmpc/uncertainty/quantile.h"

namespace dtmpc {
ReplanVerdict judge_replan(const PlannerStep& p, double tolerance) {
  ReplanVerdict v;
  v.max_violation = p.evaluation.max_violation_overall();
  v.tolerance = tolerance;
  v.within_tolerance = v.max_violation <= tolerance;
  v.ok = p.solved && v.within_tolerance;
  v.label = "ok";
  if (!p.solved) {
    v.label = "rejected: " + (p.note.empty() ? std::string(to_string(p.summary.status)) : p.note);
  } else if (!v.within_tolerance) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "violation %.1e above the tolerance %.1e", v.max_violation,
                  tolerance);
    v.label = buf;
  }
  v.total_cost = p.evaluation.total_cost;
  v.cost_by_family = p.evaluation.cost_by_family;
  v.min_collision_distance = p.evaluation.min_collision_distance;
  return v;
}

ReplanRecord make_replan_record(const PlannerStep& p, int index, const RunConfig& config) {
  ReplanRecord r;
  r.index = index;
  r.verdict = judge_replan(p, config.solver.constraint_tolerance);
  const double quantile = chance_quantile(config.ocp.risk_alpha);
  r.predictions.reserve(p.scene.objects.size());
  for (const ObjectPrediction& ob : p.scene.objects) {
    PredictionRecord pr;
    pr.sigma_lon_m.reserve(ob.samples.size());
    pr.sigma_lat_m.reserve(ob.samples.size());
    pr.ellipse_m.reserve(ob.samples.size());
    for (const ObjectPrediction::Sample& smp : ob.samples) {
      pr.sigma_lon_m.push_back(std::sqrt(std::max(0.0, smp.variance_lon_m2)));
      pr.sigma_lat_m.push_back(std::sqrt(std::max(0.0, smp.variance_lat_m2)));
      const EllipseObstacle e = occupancy_ellipse(ob, smp, quantile);
      pr.ellipse_m.push_back({e.semi_major_m, e.semi_minor_m});
    }
    r.predictions.push_back(std::move(pr));
  }
  std::map<int, double> crc;
  for (const SafetyRow& row : p.evaluation.safety_rows) {
    if (row.family != ConstraintFamily::kCollision) continue;
    auto [it, inserted] = crc.emplace(row.stage, 1.0 - row.value);
    if (!inserted) it->second = std::min(it->second, 1.0 - row.value);
  }
  for (const auto& [stage, d] : crc) r.collision_distance.push_back({stage, d});
  return r;
}

}  // namespace dtmpc
