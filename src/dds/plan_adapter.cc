// The plan's side of the adapter (dds/adapter.h): PlannerStep <-> dtmpc_msgs/Plan, field for
// field the run-log record of the replan.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "dtmpc/dds/adapter.h"

#include "adapter_checks.h"
#include "idl_util.h"

namespace dtmpc::dds {

using internal::Check;
using internal::header;
using internal::point;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void assign_named(dds_sequence_dtmpc_msgs_msg_dds__NamedValue_& seq,
                  const std::vector<std::pair<std::string, double>>& values) {
  auto out = resize(seq, values.size());
  for (size_t i = 0; i < values.size(); ++i) out[i] = {dup(values[i].first), values[i].second};
}

/// NaN for an unset optional (the log's null), and back.
double or_nan(const std::optional<double>& v) { return v ? *v : kNaN; }
std::optional<double> unless_nan(double v) {
  return std::isnan(v) ? std::nullopt : std::optional<double>(v);
}

const char* state_layout(int nx) { return nx == 7 ? "x,y,psi,v,v_y,r,s" : "x,y,psi,v,s"; }

bool parse_status(const std::string& name, SolveStatus* out) {
  for (int s = 0; s <= static_cast<int>(SolveStatus::kNotRun); ++s) {
    if (to_string(static_cast<SolveStatus>(s)) == name) {
      *out = static_cast<SolveStatus>(s);
      return true;
    }
  }
  return false;
}

}  // namespace

// ---- the plan ----

void encode(const PlannerStep& p, const ReplanRecord& record, int nx, const std::string& frame_id,
            msg::Plan* out) {
  out->header = header(p.time_s, frame_id);
  out->index = record.index;
  out->t_s = p.time_s;
  out->accepted = p.solved;
  out->continued = p.continued;
  out->deadline_missed = p.deadline_missed;
  out->note = dup(p.note);
  assign(out->ego_measured, p.x0);
  assign(out->pinned_inputs, p.pinned);
  out->shared_until_index = p.plan.layout.safety_end();
  out->pinned_steps = p.plan.layout.pinned_steps;
  out->state_layout = dup(state_layout(nx));
  out->input_layout = dup("delta,a,s_dot");
  auto branches = resize(out->branches, p.plan.num_branches());
  for (int m = 0; m < p.plan.num_branches(); ++m) {
    branches[m].maneuver = dup(p.plan.maneuver_names[m]);
    branches[m].weight = p.plan.weights[m];
    assign(branches[m].states, p.plan.branches[m].states);
    assign(branches[m].inputs, p.plan.branches[m].inputs);
  }
  const ZPlan& z = p.z_plan;
  out->z_plan.start_index = z.start_index;
  out->z_plan.start_s_m = z.start_s_m;
  out->z_plan.start_speed_mps = z.start_speed_mps;
  out->z_plan.stop_s_m = z.stop_s_m;
  out->z_plan.stop_sigma_m = z.stop_sigma_m;
  auto zpath = resize(out->z_plan.path, z.path.size());
  for (size_t i = 0; i < z.path.size(); ++i) zpath[i] = point(z.path[i]);
  std::vector<std::pair<std::string, double>> weights;
  for (const ManeuverBranch& b : p.scene.maneuvers) weights.emplace_back(b.name, b.weight);
  assign_named(out->weights, weights);
  out->decision = dup(p.decision.summary);
  size_t chance = 0;
  for (const SafetyRow& r : p.evaluation.safety_rows)
    chance += r.family == ConstraintFamily::kChance;
  auto margins = resize(out->chance_margins, chance);
  size_t ci = 0;
  for (const SafetyRow& r : p.evaluation.safety_rows) {
    if (r.family == ConstraintFamily::kChance) margins[ci++] = {dup(r.label), r.stage, -r.value};
  }
  auto dist = resize(out->collision_distance, record.collision_distance.size());
  for (size_t i = 0; i < dist.size(); ++i) {
    dist[i] = {record.collision_distance[i].index, record.collision_distance[i].min_distance};
  }
  std::vector<std::pair<std::string, double>> viol;
  for (int f = 0; f < kNumConstraintFamilies; ++f) {
    viol.emplace_back(std::string(to_string(static_cast<ConstraintFamily>(f))),
                      p.evaluation.max_violation[f]);
  }
  assign_named(out->max_violation_by_family, viol);
  out->min_chance_margin_m = p.evaluation.min_chance_margin_m;
  out->z_plan_margin_m = p.evaluation.z_plan_margin_m;
  out->min_clearance_m = p.min_clearance_m;
  out->visible_until_s_m = or_nan(p.scene.visible_until_s);
  out->yield_stop_s_m = or_nan(p.scene.yield_stop_s);
  const SolveSummary& s = p.summary;
  auto& os = out->solver;
  os.name = dup(s.solver);
  os.status = dup(to_string(s.status));
  os.raw_status = dup(s.raw_status_name);
  os.message = dup(s.message);
  os.iterations = s.iterations;
  os.iteration_budget = p.iteration_budget;
  os.solve_ms = s.wall_time_s * 1e3;
  os.setup_ms = p.setup_ms;
  os.replan_ms = p.replan_ms;
  os.derivative_ms = s.derivative_time_s * 1e3;
  os.function_ms = s.function_time_s * 1e3;
  os.kkt_factorizations = s.kkt_factorizations;
  os.kkt_solves = s.kkt_solves;
  os.linear_solver_ms = s.linear_solver_time_s < 0.0 ? kNaN : s.linear_solver_time_s * 1e3;
  os.variables = s.num_variables;
  os.constraints = s.num_constraints;
  os.objective = s.objective;
  os.max_violation = p.evaluation.max_violation_overall();
  out->t_pin_s = p.time_budget_s;
  const ReplanVerdict& v = record.verdict;
  out->verdict.ok = v.ok;
  out->verdict.label = dup(v.label);
  out->verdict.total_cost = v.total_cost;
  std::vector<std::pair<std::string, double>> cost;
  for (int f = 0; f < kNumCostFamilies; ++f) {
    cost.emplace_back(std::string(to_string(static_cast<CostFamily>(f))), v.cost_by_family[f]);
  }
  assign_named(out->verdict.cost_by_family, cost);
  out->verdict.max_violation = v.max_violation;
  out->verdict.tolerance = v.tolerance;
  out->verdict.within_tolerance = v.within_tolerance;
  out->verdict.min_collision_distance = v.min_collision_distance;
  if (record.predictions.size() != p.scene.objects.size()) {
    throw std::logic_error("encode(Plan): the record has " +
                           std::to_string(record.predictions.size()) + " predictions for " +
                           std::to_string(p.scene.objects.size()) + " objects");
  }
  auto preds = resize(out->predictions, p.scene.objects.size());
  for (size_t i = 0; i < preds.size(); ++i) {
    const ObjectPrediction& ob = p.scene.objects[i];
    const PredictionRecord& pr = record.predictions[i];
    auto& m = preds[i];
    m.id = dup(ob.id);
    m.existence_probability = ob.existence_probability;
    m.length_m = ob.length_m;
    m.width_m = ob.width_m;
    const size_t n = ob.samples.size();
    if (pr.sigma_lon_m.size() != n || pr.sigma_lat_m.size() != n || pr.ellipse_m.size() != n) {
      throw std::logic_error("encode(Plan): the record's prediction " + ob.id +
                             " has other columns than its " + std::to_string(n) + " samples");
    }
    auto x = resize(m.x_m, n), y = resize(m.y_m, n), h = resize(m.heading_rad, n),
         v = resize(m.speed_mps, n), cov = resize(m.covariance_m2, 3 * n), s = resize(m.s_m, n),
         d = resize(m.d_m, n), lon = resize(m.sigma_lon_m, n), lat = resize(m.sigma_lat_m, n),
         along = resize(m.speed_along_mps, n), ell = resize(m.ellipse_m, 2 * n);
    auto near = resize(m.near_route, n), follow = resize(m.follow, n);
    for (size_t j = 0; j < n; ++j) {
      const ObjectPrediction::Sample& smp = ob.samples[j];
      x[j] = smp.x_m;
      y[j] = smp.y_m;
      h[j] = smp.heading_rad;
      v[j] = smp.speed_mps;
      cov[3 * j] = smp.covariance(0, 0);
      cov[3 * j + 1] = smp.covariance(0, 1);
      cov[3 * j + 2] = smp.covariance(1, 1);
      s[j] = smp.s_m;
      d[j] = smp.d_m;
      lon[j] = pr.sigma_lon_m[j];
      lat[j] = pr.sigma_lat_m[j];
      along[j] = smp.speed_along_mps;
      near[j] = smp.near_route;
      follow[j] = smp.follow;
      ell[2 * j] = pr.ellipse_m[j][0];
      ell[2 * j + 1] = pr.ellipse_m[j][1];
    }
  }
}

bool decode(const msg::Plan& in, const RunConfig& config, PlannerStep* out, ReplanRecord* record,
            std::string* error) {
  Check c(error);
  const int N = config.ocp.num_steps;
  const int k = config.ocp.pinned_steps;
  const int nx = mpcc_state_dim(config.loop.planner_model);
  const int nu = kMpccInputDim;
  if (!c.finite("t_s", in.t_s)) return false;
  if (str(in.state_layout) != state_layout(nx)) {
    return c.fail("state_layout", "'" + str(in.state_layout) + "' is not the planner model's '" +
                                      state_layout(nx) + "'");
  }
  if (in.pinned_steps != k || in.shared_until_index != 2 * k) {
    return c.fail("pinned_steps", "must be k = " + std::to_string(k) +
                                      " with shared_until_index 2k, got " +
                                      std::to_string(in.pinned_steps) + " and " +
                                      std::to_string(in.shared_until_index));
  }
  PlannerStep p;
  p.time_s = in.t_s;
  p.solved = in.accepted;
  p.continued = in.continued && !in.accepted;
  p.deadline_missed = in.deadline_missed;
  p.note = str(in.note);
  p.x0 = doubles(in.ego_measured);
  p.pinned = doubles(in.pinned_inputs);
  if (p.x0.size() != static_cast<size_t>(nx) && (in.accepted || !p.x0.empty())) {
    return c.fail("ego_measured", "must hold nx = " + std::to_string(nx) + " values, got " +
                                      std::to_string(p.x0.size()));
  }
  if (p.pinned.size() != static_cast<size_t>(k) * static_cast<size_t>(nu) &&
      (in.accepted || !p.pinned.empty())) {
    return c.fail("pinned_inputs", "must hold k * 3 = " + std::to_string(k * nu) + " values, got " +
                                       std::to_string(p.pinned.size()));
  }
  const auto branches = view(in.branches);
  if (in.accepted && branches.empty()) return c.fail("branches", "must not be empty");
  p.plan.layout = HorizonLayout{N, k, static_cast<int>(branches.size())};
  p.plan.sample_time_s = config.ocp.sample_time_s;
  for (size_t m = 0; m < branches.size(); ++m) {
    const std::string at = "branches[" + std::to_string(m) + "].";
    BranchTrajectory b(N, nx, nu);
    const auto states = view(branches[m].states);
    const auto inputs = view(branches[m].inputs);
    if (states.size() != b.states.size() || inputs.size() != b.inputs.size()) {
      return c.fail(at + "states", "and inputs must hold (N + 1) * " + std::to_string(nx) + " = " +
                                       std::to_string(b.states.size()) +
                                       " and N * 3 = " + std::to_string(b.inputs.size()) +
                                       " values, got " + std::to_string(states.size()) + " and " +
                                       std::to_string(inputs.size()));
    }
    if (in.accepted && (!c.all_finite(at + "states", branches[m].states) ||
                        !c.all_finite(at + "inputs", branches[m].inputs))) {
      return false;
    }
    b.states.assign(states.begin(), states.end());
    b.inputs.assign(inputs.begin(), inputs.end());
    p.plan.branches.push_back(std::move(b));
    p.plan.maneuver_names.push_back(str(branches[m].maneuver));
    p.plan.weights.push_back(branches[m].weight);
  }
  const auto& z = in.z_plan;
  p.z_plan.start_index = z.start_index;
  p.z_plan.start_s_m = z.start_s_m;
  p.z_plan.start_speed_mps = z.start_speed_mps;
  p.z_plan.stop_s_m = z.stop_s_m;
  p.z_plan.stop_sigma_m = z.stop_sigma_m;
  for (const auto& q : view(z.path)) p.z_plan.path.emplace_back(q.x, q.y);
  for (const auto& w : view(in.weights)) {
    ManeuverBranch b;
    b.name = str(w.name);
    b.weight = w.value;
    p.scene.maneuvers.push_back(std::move(b));
  }
  p.decision.summary = str(in.decision);
  for (const auto& r : view(in.chance_margins)) {
    p.evaluation.safety_rows.push_back(
        {ConstraintFamily::kChance, str(r.constraint), r.index, -r.margin_m});
  }
  ReplanRecord rec;
  rec.index = in.index;
  for (const auto& r : view(in.collision_distance)) {
    rec.collision_distance.push_back({r.index, r.min_distance});
  }
  for (const auto& v : view(in.max_violation_by_family)) {
    for (int f = 0; f < kNumConstraintFamilies; ++f) {
      if (to_string(static_cast<ConstraintFamily>(f)) == str(v.name)) {
        p.evaluation.max_violation[f] = v.value;
      }
    }
  }
  p.evaluation.min_chance_margin_m = in.min_chance_margin_m;
  p.evaluation.z_plan_margin_m = in.z_plan_margin_m;
  p.min_clearance_m = in.min_clearance_m;
  p.scene.visible_until_s = unless_nan(in.visible_until_s_m);
  p.scene.yield_stop_s = unless_nan(in.yield_stop_s_m);
  const auto& s = in.solver;
  SolveSummary& ps = p.summary;
  ps.solver = str(s.name);
  if (!parse_status(str(s.status), &ps.status)) {
    return c.fail("solver.status", "'" + str(s.status) + "' is not a solve status");
  }
  ps.raw_status_name = str(s.raw_status);
  ps.message = str(s.message);
  ps.iterations = s.iterations;
  p.iteration_budget = s.iteration_budget;
  ps.wall_time_s = s.solve_ms * 1e-3;
  p.setup_ms = s.setup_ms;
  p.replan_ms = s.replan_ms;
  ps.derivative_time_s = s.derivative_ms * 1e-3;
  ps.function_time_s = s.function_ms * 1e-3;
  ps.kkt_factorizations = s.kkt_factorizations;
  ps.kkt_solves = s.kkt_solves;
  ps.linear_solver_time_s = std::isnan(s.linear_solver_ms) ? -1.0 : s.linear_solver_ms * 1e-3;
  ps.num_variables = s.variables;
  ps.num_constraints = s.constraints;
  ps.objective = s.objective;
  p.time_budget_s = in.t_pin_s;
  ReplanVerdict& verdict = rec.verdict;
  verdict.ok = in.verdict.ok;
  verdict.label = str(in.verdict.label);
  verdict.total_cost = in.verdict.total_cost;
  for (const auto& v : view(in.verdict.cost_by_family)) {
    for (int f = 0; f < kNumCostFamilies; ++f) {
      if (to_string(static_cast<CostFamily>(f)) == str(v.name)) verdict.cost_by_family[f] = v.value;
    }
  }
  verdict.max_violation = in.verdict.max_violation;
  verdict.tolerance = in.verdict.tolerance;
  verdict.within_tolerance = in.verdict.within_tolerance;
  verdict.min_collision_distance = in.verdict.min_collision_distance;
  p.evaluation.total_cost = verdict.total_cost;
  p.evaluation.cost_by_family = verdict.cost_by_family;
  p.evaluation.min_collision_distance = verdict.min_collision_distance;
  const auto preds = view(in.predictions);
  for (size_t i = 0; i < preds.size(); ++i) {
    const auto& m = preds[i];
    ObjectPrediction ob;
    ob.id = str(m.id);
    ob.existence_probability = m.existence_probability;
    ob.length_m = m.length_m;
    ob.width_m = m.width_m;
    const size_t n = m.x_m._length;
    const bool consistent = m.y_m._length == n && m.heading_rad._length == n &&
                            m.speed_mps._length == n && m.covariance_m2._length == 3 * n &&
                            m.s_m._length == n && m.d_m._length == n &&
                            m.sigma_lon_m._length == n && m.sigma_lat_m._length == n &&
                            m.speed_along_mps._length == n && m.near_route._length == n &&
                            m.follow._length == n && m.ellipse_m._length == 2 * n;
    if (!consistent) {
      return c.fail("predictions[" + std::to_string(i) + "]",
                    "columns must hold one entry per support point (" + std::to_string(n) +
                        "; covariance_m2 three, ellipse_m two)");
    }
    PredictionRecord pr;
    for (size_t j = 0; j < n; ++j) {
      pr.sigma_lon_m.push_back(m.sigma_lon_m._buffer[j]);
      pr.sigma_lat_m.push_back(m.sigma_lat_m._buffer[j]);
      pr.ellipse_m.push_back({m.ellipse_m._buffer[2 * j], m.ellipse_m._buffer[2 * j + 1]});
      ObjectPrediction::Sample smp;
      smp.x_m = m.x_m._buffer[j];
      smp.y_m = m.y_m._buffer[j];
      smp.heading_rad = m.heading_rad._buffer[j];
      smp.speed_mps = m.speed_mps._buffer[j];
      const double* cv = m.covariance_m2._buffer + 3 * j;
      smp.covariance << cv[0], cv[1], cv[1], cv[2];
      smp.s_m = m.s_m._buffer[j];
      smp.d_m = m.d_m._buffer[j];
      smp.variance_lon_m2 = m.sigma_lon_m._buffer[j] * m.sigma_lon_m._buffer[j];
      smp.variance_lat_m2 = m.sigma_lat_m._buffer[j] * m.sigma_lat_m._buffer[j];
      smp.speed_along_mps = m.speed_along_mps._buffer[j];
      smp.near_route = m.near_route._buffer[j];
      smp.follow = m.follow._buffer[j];
      ob.samples.push_back(smp);
    }
    p.scene.objects.push_back(std::move(ob));
    rec.predictions.push_back(std::move(pr));
  }
  *out = std::move(p);
  *record = std::move(rec);
  return true;
}

}  // namespace dtmpc::dds
