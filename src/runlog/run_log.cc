#include "dtmpc/runlog/run_log.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>

#include "dtmpc/safety/collision_ellipse.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/uncertainty/quantile.h"

namespace dtmpc {

nlohmann::json log_number(double v, int digits) {
  if (!std::isfinite(v)) return nlohmann::json();  // JSON has no infinity
  // Round through the decimal text: nlohmann writes the shortest text that
  // reads back as the double, which for the rounded value has <= 6 digits.
  char buf[32];
  const auto written = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, digits);
  double rounded = v;
  std::from_chars(buf, written.ptr, rounded);
  return rounded;
}

namespace {

nlohmann::json num(double v) { return log_number(v); }

nlohmann::json xy(const Eigen::Vector2d& p) { return {num(p.x()), num(p.y())}; }

nlohmann::json numbers(const std::vector<double>& v) {
  nlohmann::json out = nlohmann::json::array();
  for (double x : v) out.push_back(num(x));
  return out;
}

nlohmann::json tick_to_json(const Tick& t) {
  return {{"t_s", num(t.time_s)},          {"x_m", num(t.ego[0])},         {"y_m", num(t.ego[1])},
          {"psi_rad", num(t.ego[2])},      {"v_mps", num(t.ego[3])},       {"s_m", num(t.s_m)},
          {"delta_rad", num(t.delta_rad)}, {"a_mps2", num(t.accel_mps2)},  {"fallback", t.fallback},
          {"collision", t.collision},      {"min_gap_m", num(t.min_gap_m)}};
}

/// A vehicle state [x, y, psi, v, (v_y, r)] as named fields, with its
/// position `s_m` along its route.
nlohmann::json state_to_json(const std::vector<double>& x, double s_m) {
  nlohmann::json j = {{"x_m", num(x.at(0))},
                      {"y_m", num(x.at(1))},
                      {"psi_rad", num(x.at(2))},
                      {"v_mps", num(x.at(3))},
                      {"s_m", num(s_m)}};
  if (x.size() >= 6) {
    j["v_y_mps"] = num(x[4]);
    j["r_radps"] = num(x[5]);
  }
  return j;
}

nlohmann::json perception_to_json(const Perception& p, double ego_s_m) {
  nlohmann::json objects = nlohmann::json::array();
  for (const PerceivedObject& o : p.objects) {
    const Eigen::Matrix2d& c = o.covariance;
    objects.push_back(
        {{"id", o.id},
         {"route", o.route},
         {"group", o.group},
         {"x_m", num(o.x_m)},
         {"y_m", num(o.y_m)},
         {"heading_rad", num(o.heading_rad)},
         {"speed_mps", num(o.speed_mps)},
         {"s_on_route_m", num(o.s_on_route_m)},
         {"covariance_m2", {{num(c(0, 0)), num(c(0, 1))}, {num(c(1, 0)), num(c(1, 1))}}},
         {"sigma_speed_mps", num(o.sigma_speed_mps)},
         {"existence_probability", num(o.existence_probability)},
         {"length_m", num(o.length_m)},
         {"width_m", num(o.width_m)}});
  }
  return {{"t_s", num(p.time_s)},
          {"ego", state_to_json(p.ego_state, ego_s_m)},
          {"ego_visible_m", num(p.ego_visible_m)},
          {"crossing_visible_m", numbers(p.crossing_visible_m)},
          {"objects", objects}};
}

nlohmann::json truth_to_json(const ReplanContext& c) {
  nlohmann::json agents = nlohmann::json::array();
  for (const AgentSnapshot& a : c.agents) {
    agents.push_back({{"id", a.id},
                      {"x_m", num(a.x_m)},
                      {"y_m", num(a.y_m)},
                      {"heading_rad", num(a.heading_rad)},
                      {"speed_mps", num(a.speed_mps)},
                      {"s_m", num(a.s_m)},
                      {"real", a.real}});
  }
  return {{"ego", state_to_json(c.ego, c.ego_s_m)}, {"agents", agents}};
}

}  // namespace

nlohmann::json verdict_to_json(const ReplanVerdict& v) {
  nlohmann::json cost = nlohmann::json::object();
  for (int f = 0; f < kNumCostFamilies; ++f) {
    cost[std::string(to_string(static_cast<CostFamily>(f)))] = num(v.cost_by_family[f]);
  }
  return {{"ok", v.ok},
          {"label", v.label},
          {"total_cost", num(v.total_cost)},
          {"cost_by_family", cost},
          {"max_violation", num(v.max_violation)},
          {"tolerance", num(v.tolerance)},
          {"within_tolerance", v.within_tolerance},
          {"min_collision_distance", num(v.min_collision_distance)}};
}

namespace {

/// Per predicted object, columns over the support points 0..N (what the
/// page's s-t bands and ellipses are drawn from): the centre's pose, its
/// projection on the ego route (eq:cartesian2frenet) with the projected
/// standard deviations (eq:projection), whether that projection is used
/// (near_route, 1/0), and the semi-axes [major along heading_rad, minor] of
/// the occupancy ellipse of g_crc (the record's, PredictionRecord); the ellipse
/// of eq:collision_ellipse adds world.ellipse_epsilon_m to both. Written with
/// kPredictionSignificantDigits: a prediction is uncertain by sigma >= the
/// sensor's (0.2 m by default), 5 digits resolve 1 cm up to 999 m.
nlohmann::json predictions_to_json(const OcpScene& scene, const ReplanRecord& record) {
  if (record.predictions.size() != scene.objects.size()) {
    throw std::logic_error("replan record: " + std::to_string(record.predictions.size()) +
                           " predictions for " + std::to_string(scene.objects.size()) + " objects");
  }
  auto p = [](double v) { return log_number(v, kPredictionSignificantDigits); };
  nlohmann::json out = nlohmann::json::array();
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const ObjectPrediction& ob = scene.objects[o];
    const PredictionRecord& pr = record.predictions[o];
    const size_t n = ob.samples.size();
    if (pr.sigma_lon_m.size() != n || pr.sigma_lat_m.size() != n || pr.ellipse_m.size() != n) {
      throw std::logic_error("replan record: prediction " + ob.id + " has other columns than " +
                             std::to_string(n) + " samples");
    }
    nlohmann::json x = nlohmann::json::array(), y = x, heading = x, s = x, d = x, sig_lon = x,
                   sig_lat = x, near = x, ellipse = x;
    for (size_t i = 0; i < n; ++i) {
      const ObjectPrediction::Sample& smp = ob.samples[i];
      x.push_back(p(smp.x_m));
      y.push_back(p(smp.y_m));
      heading.push_back(p(smp.heading_rad));
      s.push_back(p(smp.s_m));
      d.push_back(p(smp.d_m));
      sig_lon.push_back(p(pr.sigma_lon_m[i]));
      sig_lat.push_back(p(pr.sigma_lat_m[i]));
      near.push_back(smp.near_route ? 1 : 0);
      ellipse.push_back({p(pr.ellipse_m[i][0]), p(pr.ellipse_m[i][1])});
    }
    out.push_back({{"id", ob.id},
                   {"existence_probability", num(ob.existence_probability)},
                   {"length_m", num(ob.length_m)},
                   {"width_m", num(ob.width_m)},
                   {"x_m", x},
                   {"y_m", y},
                   {"heading_rad", heading},
                   {"s_m", s},
                   {"d_m", d},
                   {"sigma_lon_m", sig_lon},
                   {"sigma_lat_m", sig_lat},
                   {"near_route", near},
                   {"ellipse_m", ellipse}});
  }
  return out;
}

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
                      {"continued_replans", s.continued_replans},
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
  j["t_s"] = num(p.time_s);
  j["accepted"] = p.solved;
  j["continued"] = p.continued;
  j["deadline_missed"] = p.deadline_missed;
  if (!p.note.empty()) j["note"] = p.note;
  j["ego_measured"] = rows(p.x0, nx)[0];
  j["pinned_inputs"] = rows(p.pinned, kMpccInputDim);
  nlohmann::json branches = nlohmann::json::array();
  for (int m = 0; m < p.plan.num_branches(); ++m) {
    nlohmann::json b;
    b["maneuver"] = p.plan.maneuver_names[m];
    b["weight"] = num(p.plan.weights[m]);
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
  for (const ManeuverBranch& b : p.scene.maneuvers) weights[b.name] = num(b.weight);
  j["weights"] = weights;
  j["decision"] = p.decision.summary;
  nlohmann::json chance = nlohmann::json::array();
  for (const SafetyRow& r : p.evaluation.safety_rows) {
    if (r.family != ConstraintFamily::kChance) continue;
    chance.push_back({{"constraint", r.label}, {"index", r.stage}, {"margin_m", num(-r.value)}});
  }
  j["chance_margins"] = chance;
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
      {"replan_ms", num(p.replan_ms)},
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

nlohmann::json plan_record_to_json(const PlannerStep& p, const ReplanRecord& record,
                                   const RunConfig& config) {
  nlohmann::json j = step_to_json(p, mpcc_state_dim(config.loop.planner_model));
  // g_crc per support point: the smallest normalised distance D (> 1 clear).
  nlohmann::json crc_rows = nlohmann::json::array();
  for (const CollisionDistanceRecord& c : record.collision_distance)
    crc_rows.push_back({{"index", c.index}, {"min_distance", num(c.min_distance)}});
  j["collision_distance"] = crc_rows;
  j["index"] = record.index;
  j["t_pin_s"] = num(p.time_budget_s);
  j["verdict"] = verdict_to_json(record.verdict);
  j["predictions"] = predictions_to_json(p.scene, record);
  return j;
}

nlohmann::json perception_record_to_json(const Perception& perception, const PlannerStep& step) {
  // The measured ego's s is the last entry of the MPCC state it was projected to.
  return perception_to_json(perception, step.x0.empty() ? 0.0 : step.x0.back());
}

nlohmann::json step_to_json(const RunResult& run, int index) {
  const PlannerStep& p = run.steps.at(index);
  const ReplanContext& c = run.contexts.at(index);
  nlohmann::json j = plan_record_to_json(p, run.records.at(index), run.config_at(index));
  j["perception"] = perception_record_to_json(c.perception, p);
  j["truth"] = truth_to_json(c);
  nlohmann::json ticks = nlohmann::json::array();
  for (int i = c.first_tick; i < c.first_tick + c.num_ticks; ++i)
    ticks.push_back(tick_to_json(run.ticks.at(i)));
  j["ticks"] = ticks;
  return j;
}

nlohmann::json world_to_json(const Scenario& scenario, const RunConfig& config) {
  nlohmann::json routes = nlohmann::json::array();
  for (const RouteSpec& r : scenario.routes) {
    nlohmann::json line = nlohmann::json::array();
    for (const Eigen::Vector2d& v : r.route->vertices()) line.push_back(xy(v));
    routes.push_back({{"id", r.id},
                      {"speed_limit_mps", num(r.speed_limit_mps)},
                      {"lane_half_width_m", num(r.lane_half_width_m)},
                      {"length_m", num(r.route->length())},
                      {"centerline_m", line}});
  }
  nlohmann::json occluders = nlohmann::json::array();
  for (const OccluderSpec& o : scenario.occluders) {
    nlohmann::json poly = nlohmann::json::array();
    for (const Eigen::Vector2d& v : o.polygon) poly.push_back(xy(v));
    occluders.push_back({{"id", o.id}, {"polygon_m", poly}});
  }
  nlohmann::json intersections = nlohmann::json::array();
  for (const IntersectionSpec& x : scenario.intersections) {
    const bool row = x.kind == IntersectionSpec::Kind::kRightOfWay;
    const Route& ego_route = *scenario.route(scenario.ego.route).route;
    nlohmann::json j = {{"id", x.id},
                        {"type", row ? "right_of_way" : "yield"},
                        {"crossing_route", x.crossing_route},
                        {"ego_merge_s_m", num(x.ego_merge_s_m)},
                        {"crossing_merge_s_m", num(x.crossing_merge_s_m)},
                        {"merge_point_m", xy(ego_route.frenet_to_cartesian(x.ego_merge_s_m, 0.0))}};
    if (row) j["crossing_stop_s_m"] = num(x.crossing_stop_s_m);
    intersections.push_back(j);
  }
  nlohmann::json agents = nlohmann::json::array();
  for (const AgentSpec& a : scenario.agents) {
    agents.push_back({{"id", a.id},
                      {"route", a.route},
                      {"real", a.real},
                      {"existence_probability", num(a.existence_probability)},
                      {"resolved_at_s", a.resolved_at_s ? num(*a.resolved_at_s) : nlohmann::json()},
                      {"group", a.group.empty() ? a.id : a.group},
                      {"length_m", num(a.length_m)},
                      {"width_m", num(a.width_m)}});
  }
  const VehicleParams& veh = config.ocp.vehicle;
  const EgoCircles circles = EgoCircles::covering(veh.length_m, veh.width_m);
  const nlohmann::json ego = {
      {"route", scenario.ego.route},
      {"length_m", num(veh.length_m)},
      {"width_m", num(veh.width_m)},
      {"circle_offsets_m",
       {num(circles.offsets_m[0]), num(circles.offsets_m[1]), num(circles.offsets_m[2])}},
      {"circle_radius_m", num(circles.radius_m)}};
  const OcpOptions& o = config.ocp;
  return {{"routes", routes},
          {"occluders", occluders},
          {"intersections", intersections},
          {"agents", agents},
          {"ego", ego},
          {"sample_time_s", num(o.sample_time_s)},
          {"num_steps", o.num_steps},
          {"pinned_steps", o.pinned_steps},
          {"duration_s", num(config.loop.duration_s)},
          {"sensor_range_m", num(config.sensor.range_m)},
          {"risk_alpha", num(o.risk_alpha)},
          {"quantile", num(chance_quantile(o.risk_alpha))},
          {"ellipse_epsilon_m", num(o.ellipse_epsilon_m)},
          {"planner", std::string(to_string(config.loop.planner))},
          {"model", std::string(to_string(config.loop.planner_model))},
          {"backend", config.loop.solver}};
}

nlohmann::json continuity_to_json(const ReplanContinuity& c) {
  return {{"warm_start",
           {{"kept", c.warm_start_kept},
            {"multipliers_kept", c.multipliers_kept},
            {"reason", c.warm_start_reason}}},
          {"pinned_inputs", {{"kept", c.pinned_inputs_kept}, {"reason", c.pinned_inputs_reason}}}};
}

nlohmann::json edit_to_json(const AppliedEdit& e) {
  nlohmann::json j = {{"index", e.index},
                      {"before_replan", e.before_replan},
                      {"t_s", num(e.time_s)},
                      {"patch", e.patch},
                      {"undo_of", e.undo_of ? nlohmann::json(*e.undo_of) : nlohmann::json()}};
  const nlohmann::json continuity = continuity_to_json(e.continuity);
  j["warm_start"] = continuity["warm_start"];
  j["pinned_inputs"] = continuity["pinned_inputs"];
  j["world"] = world_to_json(*e.scenario, e.scenario->config);
  j["config"] = config_to_json(e.scenario->config);
  return j;
}

namespace {

/// The top-level members of a log except the steps, in file order.
std::vector<std::pair<std::string, nlohmann::json>> log_head(const Scenario& scenario,
                                                             const RunResult& run) {
  nlohmann::json edits = nlohmann::json::array();
  for (const AppliedEdit& e : run.edits) edits.push_back(edit_to_json(e));
  return {{"schema", kRunLogSchema},
          {"scenario", run.scenario},
          {"planner", std::string(to_string(run.config.loop.planner))},
          {"model", std::string(to_string(run.config.loop.planner_model))},
          {"solver", run.config.loop.solver},
          {"stopped_early", run.stopped_early},
          {"config", config_to_json(run.config)},
          {"world", world_to_json(scenario, run.config)},
          {"document", run.document.is_null() ? scenario_to_json(scenario) : run.document},
          {"edits", edits}};
}

nlohmann::json trajectory_to_json(const RunResult& run) {
  nlohmann::json traj = nlohmann::json::array();
  for (const Tick& t : run.ticks) traj.push_back(tick_to_json(t));
  return traj;
}

}  // namespace

nlohmann::json run_to_json(const Scenario& scenario, const RunResult& run) {
  nlohmann::json j;
  for (auto& [key, value] : log_head(scenario, run)) j[key] = std::move(value);
  nlohmann::json steps = nlohmann::json::array();
  for (size_t i = 0; i < run.steps.size(); ++i)
    steps.push_back(step_to_json(run, static_cast<int>(i)));
  j["steps"] = steps;
  j["trajectory"] = trajectory_to_json(run);
  j["summary"] = summary_to_json(run.summary);
  return j;
}

std::string run_log_text(const Scenario& scenario, const RunResult& run) {
  std::ostringstream out;
  auto array_lines = [&](const nlohmann::json& rows) {
    out << "[";
    for (size_t i = 0; i < rows.size(); ++i) out << (i ? ",\n  " : "\n  ") << rows[i].dump();
    out << (rows.empty() ? "]" : "\n ]");
  };
  out << "{";
  for (const auto& [key, value] : log_head(scenario, run)) {
    if (key == "edits") {  // one edit per line, as the steps
      out << "\n \"edits\": ";
      array_lines(value);
      out << ",";
      continue;
    }
    out << "\n " << nlohmann::json(key).dump() << ": " << value.dump() << ",";
  }
  out << "\n \"steps\": [";
  for (size_t i = 0; i < run.steps.size(); ++i) {
    out << (i ? ",\n  " : "\n  ") << step_to_json(run, static_cast<int>(i)).dump();
  }
  out << (run.steps.empty() ? "]," : "\n ],");
  out << "\n \"trajectory\": ";
  array_lines(trajectory_to_json(run));
  out << ",\n \"summary\": " << summary_to_json(run.summary).dump() << "\n}\n";
  return out.str();
}

std::string replan_record_difference(const nlohmann::json& a, const nlohmann::json& b) {
  auto untimed = [](nlohmann::json r) {
    r.erase("emitted_unix_ms");
    if (r.contains("solver") && r["solver"].is_object()) {
      for (const char* k : {"solve_ms", "setup_ms", "replan_ms", "derivative_ms", "function_ms",
                            "linear_solver_ms"}) {
        r["solver"].erase(k);
      }
    }
    return r;
  };
  const nlohmann::json ua = untimed(a), ub = untimed(b);
  const nlohmann::json d = nlohmann::json::diff(ua, ub);
  if (d.empty()) return "";
  const nlohmann::json& op = d[0];
  const std::string path = op["path"].get<std::string>();
  const nlohmann::json::json_pointer ptr(path);
  if (op["op"] == "add") return path + ": missing in a";
  if (op["op"] == "remove") return path + ": missing in b";
  return path + ": " + ua.at(ptr).dump() + " vs " + ub.at(ptr).dump();
}

}  // namespace dtmpc
