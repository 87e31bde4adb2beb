#include "dtmpc/io/run_log.h"

#include <cmath>
#include <map>

#include "dtmpc/scenario/scenario_loader.h"

namespace dtmpc {
namespace {

/// JSON has no infinity: non-finite numbers become null.
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json rows(const std::vector<double>& v, int width) {
  nlohmann::json out = nlohmann::json::array();
  for (size_t i = 0; i + width <= v.size(); i += width) {
    nlohmann::json r = nlohmann::json::array();
    for (int c = 0; c < width; ++c) r.push_back(num(v[i + c]));
    out.push_back(r);
  }
  return out;
}

}  // namespace

nlohmann::json summary_to_json(const RunSummary& s) {
  nlohmann::json j = {{"collisions", s.collisions},
                      {"min_clearance_m", num(s.min_clearance_m)},
                      {"min_true_gap_m", num(s.min_true_gap_m)},
                      {"min_chance_margin_m", num(s.min_chance_margin_m)},
                      {"min_z_plan_margin_m", num(s.min_z_plan_margin_m)},
                      {"max_decel_mps2", num(s.max_decel_mps2)},
                      {"max_abs_jerk_mps3", num(s.max_abs_jerk_mps3)},
                      {"rms_jerk_mps3", num(s.rms_jerk_mps3)},
                      {"min_speed_mps", num(s.min_speed_mps)},
                      {"final_speed_mps", num(s.final_speed_mps)},
                      {"distance_travelled_m", num(s.distance_travelled_m)},
                      {"solve_ms",
                       {{"median", num(s.solve_ms_median)},
                        {"p95", num(s.solve_ms_p95)},
                        {"max", num(s.solve_ms_max)}}},
                      {"iterations_median", num(s.iterations_median)},
                      {"replans", s.replans},
                      {"solver_failures", s.solver_failures},
                      {"deadline_misses", s.deadline_misses},
                      {"time_limit_replans", s.time_limit_replans},
                      {"late_replans", s.late_replans},
                      {"infeasible_replans", s.infeasible_replans},
                      {"fallback_steps", s.fallback_steps}};
  if (s.goal_reached) {
    j["goal_reached"] = *s.goal_reached;
    j["goal_note"] = s.goal_note;
  }
  if (!s.commonroad_collision_note.empty()) {
    j["commonroad_collision_free"] = s.commonroad_collision_free
                                         ? nlohmann::json(*s.commonroad_collision_free)
                                         : nlohmann::json(nullptr);
    j["commonroad_collision_note"] = s.commonroad_collision_note;
  }
  return j;
}

nlohmann::json step_to_json(const PlannerStep& p, int nx) {
  nlohmann::json j;
  j["t_s"] = p.time_s;
  j["accepted"] = p.solved;
  j["deadline_missed"] = p.deadline_missed;
  if (!p.note.empty()) j["note"] = p.note;
  j["ego_measured"] = rows(p.x0, nx)[0];
  j["pinned_inputs"] = rows(p.pinned, kMpccInputDim);
  nlohmann::json branches = nlohmann::json::array();
  for (int m = 0; m < p.plan.num_branches(); ++m) {
    nlohmann::json b;
    b["maneuver"] = p.plan.maneuver_names[m];
    b["weight"] = p.plan.weights[m];
    b["states"] = rows(p.plan.branches[m].states, nx);
    b["inputs"] = rows(p.plan.branches[m].inputs, kMpccInputDim);
    branches.push_back(b);
  }
  j["plan"] = {{"shared_until_index", p.plan.layout.safety_end()},
               {"pinned_steps", p.plan.layout.pinned_steps},
               {"state_layout", nx == 7 ? "x,y,psi,v,v_y,r,s" : "x,y,psi,v,s"},
               {"input_layout", "delta,a,s_dot"},
               {"branches", branches}};
  nlohmann::json zpath = nlohmann::json::array();
  for (const auto& q : p.z_plan.path) zpath.push_back({num(q.x()), num(q.y())});
  j["z_plan"] = {{"start_index", p.z_plan.start_index},
                 {"start_s_m", num(p.z_plan.start_s_m)},
                 {"start_speed_mps", num(p.z_plan.start_speed_mps)},
                 {"stop_s_m", num(p.z_plan.stop_s_m)},
                 {"stop_sigma_m", num(p.z_plan.stop_sigma_m)},
                 {"path", zpath}};
  nlohmann::json weights = nlohmann::json::object();
  for (const ManeuverBranch& b : p.scene.maneuvers) weights[b.name] = b.weight;
  j["weights"] = weights;
  j["decision"] = p.decision.summary;
  nlohmann::json chance = nlohmann::json::array();
  for (const SafetyRow& r : p.evaluation.safety_rows) {
    if (r.family != ConstraintFamily::kChance) continue;
    chance.push_back({{"constraint", r.label}, {"index", r.stage}, {"margin_m", num(-r.value)}});
  }
  j["chance_margins"] = chance;
  // g_crc per support point: the smallest normalised distance D (> 1 clear).
  std::map<int, double> crc;
  for (const SafetyRow& r : p.evaluation.safety_rows) {
    if (r.family != ConstraintFamily::kCollision) continue;
    auto [it, inserted] = crc.emplace(r.stage, 1.0 - r.value);
    if (!inserted) it->second = std::min(it->second, 1.0 - r.value);
  }
  nlohmann::json crc_rows = nlohmann::json::array();
  for (const auto& [stage, dist] : crc)
    crc_rows.push_back({{"index", stage}, {"min_distance", num(dist)}});
  j["collision_distance"] = crc_rows;
  nlohmann::json viol = nlohmann::json::object();
  for (int f = 0; f < kNumConstraintFamilies; ++f) {
    viol[std::string(to_string(static_cast<ConstraintFamily>(f)))] =
        num(p.evaluation.max_violation[f]);
  }
  j["max_violation_by_family"] = viol;
  j["min_chance_margin_m"] = num(p.evaluation.min_chance_margin_m);
  j["z_plan_margin_m"] = num(p.evaluation.z_plan_margin_m);
  j["min_clearance_m"] = num(p.min_clearance_m);
  j["visible_until_s_m"] =
      p.scene.visible_until_s ? num(*p.scene.visible_until_s) : nlohmann::json();
  j["yield_stop_s_m"] = p.scene.yield_stop_s ? num(*p.scene.yield_stop_s) : nlohmann::json();
  const SolveSummary& s = p.summary;
  j["solver"] = {
      {"name", s.solver},
      {"status", std::string(to_string(s.status))},
      {"raw_status", s.raw_status_name},
      {"message", s.message},
      {"iterations", s.iterations},
      {"solve_ms", num(s.wall_time_s * 1e3)},
      {"setup_ms", num(p.setup_ms)},
      {"time_budget_s", num(p.time_budget_s)},
      {"iteration_budget", p.iteration_budget},
      {"derivative_ms", num(s.derivative_time_s * 1e3)},
      {"function_ms", num(s.function_time_s * 1e3)},
      {"kkt_factorizations", s.kkt_factorizations},
      {"kkt_solves", s.kkt_solves},
      {"linear_solver_ms",
       s.linear_solver_time_s < 0.0 ? nlohmann::json() : num(s.linear_solver_time_s * 1e3)},
      {"variables", s.num_variables},
      {"constraints", s.num_constraints},
      {"objective", num(s.objective)},
      {"max_violation", num(p.evaluation.max_violation_overall())}};
  return j;
}

nlohmann::json run_to_json(const RunResult& run) {
  nlohmann::json j;
  j["scenario"] = run.scenario;
  j["planner"] = std::string(to_string(run.config.loop.planner));
  j["model"] = std::string(to_string(run.config.loop.planner_model));
  j["solver"] = run.config.loop.solver;
  j["config"] = config_to_json(run.config);
  const int nx = mpcc_state_dim(run.config.loop.planner_model);
  nlohmann::json steps = nlohmann::json::array();
  for (const PlannerStep& p : run.steps) steps.push_back(step_to_json(p, nx));
  j["steps"] = steps;
  nlohmann::json traj = nlohmann::json::array();
  for (const Tick& t : run.ticks) {
    traj.push_back({{"t_s", t.time_s},
                    {"x_m", t.ego[0]},
                    {"y_m", t.ego[1]},
                    {"psi_rad", t.ego[2]},
                    {"v_mps", t.ego[3]},
                    {"s_m", t.s_m},
                    {"delta_rad", t.delta_rad},
                    {"a_mps2", t.accel_mps2},
                    {"fallback", t.fallback},
                    {"collision", t.collision},
                    {"min_gap_m", num(t.min_gap_m)}});
  }
  j["trajectory"] = traj;
  j["summary"] = summary_to_json(run.summary);
  return j;
}

}  // namespace dtmpc
