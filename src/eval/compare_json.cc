// The backend comparison's JSON record (dtmpc/eval/compare_json.h).

#include "dtmpc/eval/compare_json.h"

#include <cmath>
#include <string>

namespace dtmpc {
namespace {

using nlohmann::json;

json number(double v) { return std::isfinite(v) ? json(v) : json(); }

json evaluation_json(const OcpEvaluation& e) {
  json fam = json::object();
  for (int f = 0; f < kNumConstraintFamilies; ++f) {
    fam[std::string(to_string(static_cast<ConstraintFamily>(f)))] = number(e.max_violation[f]);
  }
  json cost = json::object();
  for (int f = 0; f < kNumCostFamilies; ++f) {
    cost[std::string(to_string(static_cast<CostFamily>(f)))] = number(e.cost_by_family[f]);
  }
  return {{"total_cost", number(e.total_cost)},
          {"cost_by_family", cost},
          {"max_violation", number(e.max_violation_overall())},
          {"max_violation_by_family", fam},
          {"min_chance_margin_m", number(e.min_chance_margin_m)},
          {"z_plan_margin_m", number(e.z_plan_margin_m)},
          {"min_collision_distance", number(e.min_collision_distance)}};
}

json summary_json(const SolveSummary& s) {
  return {{"status", std::string(to_string(s.status))},
          {"usable", s.usable()},
          {"raw_status", s.raw_status},
          {"raw_status_name", s.raw_status_name},
          {"message", s.message},
          {"iterations", s.iterations},
          {"wall_time_ms", s.wall_time_s * 1e3},
          {"derivative_time_ms", s.derivative_time_s * 1e3},
          {"function_time_ms", s.function_time_s * 1e3},
          {"num_variables", s.num_variables},
          {"num_constraints", s.num_constraints},
          {"backend_objective", number(s.objective)},
          {"backend_max_violation", number(s.max_constraint_violation)}};
}

json instance_json(const InstanceResult& r) {
  return {{"backend", r.backend},
          {"num_steps", r.num_steps},
          {"solve", summary_json(r.step.summary)},
          {"evaluation", evaluation_json(r.step.evaluation)},
          {"min_clearance_m", number(r.step.min_clearance_m)},
          {"accepted", r.step.solved},
          {"note", r.step.note}};
}

json growth_json(const GrowthRow& g) {
  json points = json::array();
  for (const GrowthPoint& q : g.points) {
    points.push_back({{"num_steps", q.num_steps},
                      {"num_variables", q.num_variables},
                      {"time_ms", q.time_ms},
                      {"ms_per_iteration", number(q.ms_per_iteration)},
                      {"usable", q.usable},
                      {"status", q.status}});
  }
  return {{"backend", g.backend},
          {"points", points},
          {"exponent_time", number(g.exponent_time)},
          {"exponent_per_iteration", number(g.exponent_per_iteration)}};
}

json loop_json(const LoopResult& r) {
  const RunSummary& s = r.summary;
  return {{"backend", r.backend},
          {"solve_ms_median", s.solve_ms_median},
          {"solve_ms_p95", s.solve_ms_p95},
          {"solve_ms_max", s.solve_ms_max},
          {"iterations_median", s.iterations_median},
          {"cost_median", number(r.cost_median)},
          {"max_violation", number(r.max_violation)},
          {"accepted_plans", r.accepted},
          {"accepted_over_tolerance", r.accepted_over_tolerance},
          {"min_chance_margin_m", number(s.min_chance_margin_m)},
          {"min_z_plan_margin_m", number(s.min_z_plan_margin_m)},
          {"min_clearance_m", number(s.min_clearance_m)},
          {"min_true_gap_m", number(s.min_true_gap_m)},
          {"collisions", s.collisions},
          {"replans", s.replans},
          {"failed_replans", s.solver_failures},
          {"deadline_misses", s.deadline_misses},
          {"fallback_ticks", s.fallback_steps},
          {"distance_travelled_m", s.distance_travelled_m},
          {"final_speed_mps", s.final_speed_mps},
          {"safe", r.safe},
          {"wall_s", r.wall_s}};
}

template <typename T, typename F>
json array_of(const std::vector<T>& items, F to_json) {
  json out = json::array();
  for (const T& item : items) out.push_back(to_json(item));
  return out;
}

}  // namespace

json compare_to_json(const CompareRequest& request, const CompareResults& results,
                     const std::string& build) {
  const RunConfig& cfg = request.scenario.config;
  json doc;
  doc["command"] = request.command_line;
  doc["scenario"] = request.scenario.name;
  doc["planner"] = std::string(to_string(cfg.loop.planner));
  doc["model"] = std::string(to_string(cfg.loop.planner_model));
  doc["duration_s"] = cfg.loop.duration_s;
  doc["time_budget_s"] = cfg.solver.time_budget_s;
  doc["instance_budget_s"] = request.instance_budget_s;
  doc["tolerance"] = request.tolerance;
  doc["build"] = build;
  doc["instances"] = array_of(results.instances, instance_json);
  doc["growth"] = array_of(results.growth, growth_json);
  doc["closed_loop"] = array_of(results.loops, loop_json);
  return doc;
}

}  // namespace dtmpc
