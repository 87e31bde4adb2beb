// RunConfig <-> JSON. One visitor (visit_config) lists every configurable
// field with its JSON key and range check; the reader and the writer both run
// it, so the two directions cannot disagree on names or structure.

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dtmpc/io/strict_json.h"
#include "dtmpc/scenario/config.h"
#include "dtmpc/scenario/limits.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/solver_options/backend_options.h"
#include "dtmpc/vehicle/integrators.h"
#include "dtmpc/vehicle/models.h"

namespace dtmpc {

std::string_view to_string(PlannerKind kind) {
  switch (kind) {
    case PlannerKind::kDecisionTheoretic:
      return "dt";
    case PlannerKind::kConventional:
      return "conventional";
  }
  return "unknown";
}

PlannerKind parse_planner(std::string_view name) {
  if (name == "dt") return PlannerKind::kDecisionTheoretic;
  if (name == "conventional") return PlannerKind::kConventional;
  throw std::invalid_argument("unknown planner '" + std::string(name) +
                              "' (expected dt or conventional)");
}

namespace {

using internal::at_least;
using internal::both;
using internal::Check;
using internal::closed_interval;
using internal::json;
using internal::negative;
using internal::non_negative;
using internal::open_interval;
using internal::positive;
using internal::probability;
using internal::sigma;

Check above(const limits::Limit& l) { return internal::limited_above(l.value, l.reason); }
Check below(const limits::Limit& l) { return internal::limited_below(l.value, l.reason); }
const std::vector<std::string> kMuStrategies = {"monotone", "adaptive"};
const std::vector<std::string> kScalingMethods = {"gradient-based", "equilibration-based",
                                                  "user-scaling", "none"};
const std::vector<std::string> kCeresLinearSolvers = {"auto", "dense_qr", "sparse_normal_cholesky"};
const std::vector<std::string> kRiccatiScalingMethods = {"gradient-based", "none"};

/// > 1.
Check greater_than_one() {
  return [](double v) {
    return v > 1.0 ? std::string() : "must be > 1, got " + internal::format_number(v);
  };
}

// Every configurable field, in file order. `C` is RunConfig (reading) or
// const RunConfig (writing); `V` is ConfigReader or ConfigWriter.
// A file the program reads: empty, or a readable file (relative to the
// working directory).
std::string readable_file(const std::string& path) {
  if (path.empty() || std::ifstream(path).good()) return "";
  return "cannot read the file '" + path + "' (relative paths start at the working directory)";
}

template <class V, class C>
void visit_stop(V& v, C& s) {
  v.number("decel_mps2", s.decel_mps2, positive());
  v.number("sigma_decel_mps2", s.sigma_decel_mps2, sigma());
  v.number("sigma_s_m", s.sigma_s_m, sigma());
  v.number("sigma_v_mps", s.sigma_v_mps, sigma());
}

template <class V, class C>
void visit_config(V& v, C& c) {
  auto& o = c.ocp;
  v.object("horizon", [&] {
    v.number("sample_time_s", o.sample_time_s, both(positive(), below(limits::kMinSampleTimeS)));
    v.integer("num_steps", o.num_steps, both(at_least(3), above(limits::kMaxNumSteps)));
    v.integer("pinned_steps", o.pinned_steps, at_least(1));
  });
  v.object("integrator", [&] {
    v.enumeration("method", o.integrator, parse_integrator);
    v.integer("substeps", o.substeps, both(at_least(1), above(limits::kMaxSubsteps)));
  });
  v.object("vehicle", [&] {
    auto& p = o.vehicle;
    v.number("length_m", p.length_m, positive());
    v.number("width_m", p.width_m, positive());
    v.number("lf_m", p.lf_m, positive());
    v.number("lr_m", p.lr_m, positive());
    v.number("mass_kg", p.mass_kg, positive());
    v.number("yaw_inertia_kgm2", p.yaw_inertia_kgm2, positive());
    v.number("cornering_stiffness_front_npr", p.cornering_stiffness_front_npr, positive());
    v.number("cornering_stiffness_rear_npr", p.cornering_stiffness_rear_npr, positive());
    v.number("max_steer_rad", p.max_steer_rad, open_interval(0.0, 1.5));
    v.number("dynamic_speed_floor_mps", p.dynamic_speed_floor_mps, positive());
  });
  v.object("costs", [&] {
    v.object("drive", [&] {
      v.number("weight", o.drive.weight, non_negative());
      v.number("desired_speed_fraction", o.drive.desired_speed_fraction, [](double f) {
        return f > 0.0 && f <= 1.0 ? std::string()
                                   : "must lie in (0, 1], got " + internal::format_number(f);
      });
    });
    v.object("comfort", [&] {
      v.number("weight_accel", o.comfort.weight_accel, non_negative());
      v.number("weight_lat_accel", o.comfort.weight_lat_accel, non_negative());
      v.number("weight_jerk", o.comfort.weight_jerk, non_negative());
      v.range("accel_range_mps2", o.comfort.accel_range_mps2);
      v.range("lat_accel_range_mps2", o.comfort.lat_accel_range_mps2);
      v.range("jerk_range_mps3", o.comfort.jerk_range_mps3);
      v.number("weight_range", o.comfort.weight_range, non_negative());
    });
    v.object("mpcc", [&] {
      v.number("weight_e_lon", o.mpcc.weight_e_lon, non_negative());
      v.number("weight_e_lat", o.mpcc.weight_e_lat, non_negative());
      v.number("weight_progress", o.mpcc.weight_progress, non_negative());
    });
    v.object("collision", [&] {
      v.number("weight", o.collision_weight, non_negative());
      v.number("sigma_floor_m", o.collision_sigma_floor_m, positive());
    });
    v.number("steering_rate_weight", o.steering_rate_weight, non_negative());
  });
  v.object("limits", [&] {
    v.number("accel_min_mps2", o.accel_min_mps2, negative());
    v.number("accel_max_mps2", o.accel_max_mps2, positive());
    v.number("lat_accel_max_mps2", o.lat_accel_max_mps2, positive());
    v.number("max_progress_mps", o.max_progress_mps, positive());
    v.number("corridor_half_width_m", o.corridor_half_width_m, positive());
    v.number("max_lag_m", o.max_lag_m, positive());
  });
  v.object("safety", [&] {
    v.number("risk_alpha", o.risk_alpha, open_interval(0.0, 0.5));
    v.number("standstill_gap_m", o.standstill_gap_m, non_negative());
    v.number("ellipse_epsilon_m", o.ellipse_epsilon_m, non_negative());
    v.number("slack_weight", o.safety_slack_weight, positive());
    v.object("ego_stop", [&] { visit_stop(v, o.ego_stop); });
    v.object("object_stop", [&] { visit_stop(v, c.object_stop); });
  });
  v.object("solver", [&] {
    auto& s = c.solver;
    v.number("time_budget_s", s.time_budget_s,
             both(non_negative(), above(limits::kMaxTimeBudgetS)));
    v.enumeration("budget_mode", s.budget_mode, parse_budget_mode);
    v.integer("max_iterations", s.max_iterations, both(at_least(1), above(limits::kMaxIterations)));
    v.number("tolerance", s.tolerance, positive());
    v.number("constraint_tolerance", s.constraint_tolerance, positive());
    v.boolean("exact_hessian", s.exact_hessian);
    v.integer("print_level", s.print_level, at_least(0));
  });
  v.object("ipopt", [&] {
    auto& p = c.ipopt;
    v.number("iterations_per_s", p.iterations_per_s, positive());
    v.choice("mu_strategy", p.mu_strategy, kMuStrategies);
    v.number("cold_mu_init", p.cold_mu_init, positive());
    v.number("warm_mu_init", p.warm_mu_init, positive());
    v.boolean("warm_start", p.warm_start);
    v.number("warm_bound_push", p.warm_bound_push, positive());
    v.number("constr_mult_init_max", p.constr_mult_init_max, non_negative());
    v.number("acceptable_tolerance", p.acceptable_tolerance, positive());
    v.integer("acceptable_iterations", p.acceptable_iterations, at_least(0));
    v.number("acceptable_constraint_tolerance", p.acceptable_constraint_tolerance, positive());
    v.number("complementarity_tolerance", p.complementarity_tolerance, positive());
    v.choice("nlp_scaling_method", p.nlp_scaling_method, kScalingMethods);
    v.integer("mumps_mem_percent", p.mumps_mem_percent, at_least(0));
    v.integer("max_soc", p.max_soc, at_least(0));
    v.integer("min_refinement_steps", p.min_refinement_steps, at_least(0));
    v.integer("mumps_scaling", p.mumps_scaling, closed_interval(-2, 77));
    v.integer("mumps_pivot_order", p.mumps_pivot_order, closed_interval(0, 7));
    v.integer("mumps_node_amalgamation", p.mumps_node_amalgamation, at_least(0));
    v.boolean("mumps_trace", p.mumps_trace);
    v.text("options_file", p.options_file, readable_file);
  });
  v.object("slsqp", [&] {
    auto& p = c.slsqp;
    v.number("iterations_per_s", p.iterations_per_s, positive());
    v.number("ftol_rel", p.ftol_rel, non_negative());
    v.number("xtol_rel", p.xtol_rel, non_negative());
    v.number("slack_scale", p.slack_scale, positive());
    v.integer("evaluations_per_iteration", p.evaluations_per_iteration, at_least(1));
  });
  v.object("ceres", [&] {
    auto& p = c.ceres;
    v.number("iterations_per_s", p.iterations_per_s, positive());
    v.boolean("curvature_residuals", p.curvature_residuals);
    v.number("initial_penalty", p.initial_penalty, positive());
    v.number("penalty_growth", p.penalty_growth, greater_than_one());
    v.number("max_penalty", p.max_penalty, positive());
    v.number("violation_decrease", p.violation_decrease, open_interval(0.0, 1.0));
    v.integer("max_outer_iterations", p.max_outer_iterations, at_least(1));
    v.boolean("bounds_as_constraints", p.bounds_as_constraints);
    v.choice("linear_solver", p.linear_solver, kCeresLinearSolvers);
    v.number("function_tolerance", p.function_tolerance, positive());
    v.number("gradient_tolerance", p.gradient_tolerance, positive());
    v.number("parameter_tolerance", p.parameter_tolerance, positive());
  });
  v.object("riccati_ipm", [&] {
    auto& p = c.riccati_ipm;
    v.number("iterations_per_s", p.iterations_per_s, positive());
    v.number("cold_mu_init", p.cold_mu_init, positive());
    v.number("warm_mu_init", p.warm_mu_init, positive());
    v.boolean("warm_start", p.warm_start);
    v.number("warm_bound_push", p.warm_bound_push, positive());
    v.number("acceptable_tolerance", p.acceptable_tolerance, positive());
    v.integer("acceptable_iterations", p.acceptable_iterations, at_least(0));
    v.number("acceptable_constraint_tolerance", p.acceptable_constraint_tolerance, positive());
    v.number("complementarity_tolerance", p.complementarity_tolerance, positive());
    v.choice("nlp_scaling_method", p.nlp_scaling_method, kRiccatiScalingMethods);
    v.integer("max_soc", p.max_soc, at_least(0));
    v.integer("max_refinement_steps", p.max_refinement_steps, at_least(0));
  });
  v.object("sensor", [&] {
    auto& s = c.sensor;
    v.number("range_m", s.range_m, both(positive(), above(limits::kMaxSensorRangeM)));
    v.number("sigma_position_m", s.sigma_position_m, sigma());
    v.number("sigma_speed_mps", s.sigma_speed_mps, sigma());
    v.number("ego_sigma_position_m", s.ego_sigma_position_m, sigma());
    v.number("ego_sigma_speed_mps", s.ego_sigma_speed_mps, sigma());
    v.number("visibility_step_m", s.visibility_step_m,
             both(positive(), below(limits::kMinVisibilityStepM)));
    v.unsigned_integer("seed", s.seed);
  });
  v.object("prediction", [&] {
    v.number("sigma_growth_mps", c.prediction.sigma_growth_mps, sigma());
    v.number("near_route_m", c.prediction.near_route_m, positive());
  });
  v.object("decision", [&] {
    auto& d = c.decision;
    v.number("existence_threshold", d.existence_threshold, probability());
    v.number("min_branch_weight", d.min_branch_weight, probability());
    v.number("comfort_decel_mps2", d.comfort_decel_mps2, positive());
    v.number("time_headway_s", d.time_headway_s, non_negative());
    v.number("crossing_stop_threshold", d.crossing_stop_threshold, probability());
  });
  v.object("loop", [&] {
    auto& l = c.loop;
    v.enumeration("planner", l.planner, parse_planner);
    v.enumeration("planner_model", l.planner_model, parse_vehicle_model);
    v.optional_enumeration("sim_model", l.sim_model, parse_vehicle_model);
    v.choice("solver", l.solver, solver_backend_names());
    v.number("duration_s", l.duration_s, both(positive(), above(limits::kMaxDurationS)));
    v.number("initial_time_budget_s", l.initial_time_budget_s,
             both(positive(), above(limits::kMaxTimeBudgetS)));
    v.integer("dynamic_substeps", l.dynamic_substeps,
              both(at_least(1), above(limits::kMaxSubsteps)));
  });
}

// Reads present keys over the defaults already in the config. Each object is
// visited twice: once to collect its key set (checked before any value is
// read, so a misspelt key is reported as such), once to read.
class ConfigReader {
 public:
  ConfigReader(const json& root, const std::string& file, const std::string& base)
      : file_(file), frame_{&root, base, false, {}} {}

  void read(RunConfig& c) {
    run_object([&] { visit_config(*this, c); });
  }

  template <class Body>
  void object(const char* key, Body body) {
    if (collect(key)) return;
    const json* child = find(key);
    if (child == nullptr) return;
    Frame saved = std::move(frame_);
    frame_ = {child, internal::pointer_child(saved.path, key), false, {}};
    run_object(body);
    frame_ = std::move(saved);
  }

  void number(const char* key, double& out, const Check& check) {
    if (collect(key)) return;
    if (const json* j = find(key)) out = internal::read_number(*j, file_, path(key), check);
  }

  void integer(const char* key, int& out, const Check& check) {
    if (collect(key)) return;
    if (const json* j = find(key)) out = internal::read_int(*j, file_, path(key), check);
  }

  void unsigned_integer(const char* key, std::uint64_t& out) {
    if (collect(key)) return;
    if (const json* j = find(key)) out = internal::read_uint64(*j, file_, path(key));
  }

  void boolean(const char* key, bool& out) {
    if (collect(key)) return;
    if (const json* j = find(key)) out = internal::read_bool(*j, file_, path(key));
  }

  /// A string; `check` returns why it is not acceptable, or "".
  void text(const char* key, std::string& out,
            const std::function<std::string(const std::string&)>& check) {
    if (collect(key)) return;
    const json* j = find(key);
    if (j == nullptr) return;
    std::string value = internal::read_string(*j, file_, path(key));
    const std::string error = check(value);
    if (!error.empty()) internal::fail(file_, path(key), error);
    out = std::move(value);
  }

  void choice(const char* key, std::string& out, const std::vector<std::string>& choices) {
    if (collect(key)) return;
    if (const json* j = find(key)) out = internal::read_choice(*j, file_, path(key), choices);
  }

  template <class E, class Parse>
  void enumeration(const char* key, E& out, Parse parse) {
    if (collect(key)) return;
    if (const json* j = find(key)) out = parse_enum(*j, key, parse);
  }

  template <class E, class Parse>
  void optional_enumeration(const char* key, std::optional<E>& out, Parse parse) {
    if (collect(key)) return;
    const json* j = find(key);
    if (j == nullptr) return;
    if (j->is_null()) {
      out.reset();
    } else {
      out = parse_enum(*j, key, parse);
    }
  }

  /// A [lo, hi] pair with lo < hi.
  void range(const char* key, double (&out)[2]) {
    if (collect(key)) return;
    const json* j = find(key);
    if (j == nullptr) return;
    const std::string p = path(key);
    if (!j->is_array() || j->size() != 2) {
      internal::fail(
          file_, p,
          std::string("expected a [lo, hi] pair, got ") +
              (j->is_array() ? "an array of " + std::to_string(j->size()) : j->type_name()));
    }
    const double lo = internal::read_number((*j)[0], file_, internal::pointer_child(p, 0),
                                            internal::any_finite());
    const double hi = internal::read_number((*j)[1], file_, internal::pointer_child(p, 1),
                                            internal::any_finite());
    if (!(lo < hi)) {
      internal::fail(file_, p,
                     "needs lo < hi, got [" + internal::format_number(lo) + ", " +
                         internal::format_number(hi) + "]");
    }
    out[0] = lo;
    out[1] = hi;
  }

 private:
  struct Frame {
    const json* j;
    std::string path;
    bool collecting;
    std::vector<std::string> keys;
  };

  template <class Body>
  void run_object(Body&& body) {
    frame_.collecting = true;
    body();
    internal::check_keys(*frame_.j, file_, frame_.path, frame_.keys);
    frame_.collecting = false;
    body();
  }

  bool collect(const char* key) {
    if (frame_.collecting) frame_.keys.emplace_back(key);
    return frame_.collecting;
  }

  const json* find(const char* key) const {
    const auto it = frame_.j->find(key);
    return it == frame_.j->end() ? nullptr : &*it;
  }

  std::string path(const char* key) const { return internal::pointer_child(frame_.path, key); }

  template <class Parse>
  auto parse_enum(const json& j, const char* key, Parse parse) {
    const std::string text = internal::read_string(j, file_, path(key));
    try {
      return parse(text);
    } catch (const std::invalid_argument& e) {
      internal::fail(file_, path(key), e.what());
    }
  }

  const std::string& file_;
  Frame frame_;
};

class ConfigWriter {
 public:
  explicit ConfigWriter(json* root) : current_(root) {}

  template <class Body>
  void object(const char* key, Body body) {
    json* saved = current_;
    current_ = &((*current_)[key] = json::object());
    body();
    current_ = saved;
  }
  void number(const char* key, const double& v, const Check&) { (*current_)[key] = v; }
  void integer(const char* key, const int& v, const Check&) { (*current_)[key] = v; }
  void unsigned_integer(const char* key, const std::uint64_t& v) { (*current_)[key] = v; }
  void boolean(const char* key, const bool& v) { (*current_)[key] = v; }
  template <class Check>
  void text(const char* key, const std::string& v, const Check&) {
    (*current_)[key] = v;
  }
  void choice(const char* key, const std::string& v, const std::vector<std::string>&) {
    (*current_)[key] = v;
  }
  template <class E, class Parse>
  void enumeration(const char* key, const E& v, Parse) {
    (*current_)[key] = std::string(to_string(v));
  }
  template <class E, class Parse>
  void optional_enumeration(const char* key, const std::optional<E>& v, Parse) {
    (*current_)[key] = v ? json(std::string(to_string(*v))) : json(nullptr);
  }
  void range(const char* key, const double (&v)[2]) {
    (*current_)[key] = json::array({v[0], v[1]});
  }

 private:
  json* current_;
};

// Where a field named in an IsValid() message lives in the file, relative to
// the config object.
std::string ocp_field_path(const std::string& field) {
  static const std::vector<std::pair<std::string, std::string>> kPaths = {
      {"sample_time_s", "horizon/sample_time_s"},
      {"num_steps", "horizon/num_steps"},
      {"pinned_steps", "horizon/pinned_steps"},
      {"integrator", "integrator/method"},
      {"substeps", "integrator/substeps"},
      {"drive", "costs/drive"},
      {"comfort", "costs/comfort"},
      {"mpcc", "costs/mpcc"},
      {"collision_weight", "costs/collision/weight"},
      {"collision_sigma_floor_m", "costs/collision/sigma_floor_m"},
      {"steering_rate_weight", "costs/steering_rate_weight"},
      {"accel_min_mps2", "limits/accel_min_mps2"},
      {"accel_max_mps2", "limits/accel_max_mps2"},
      {"lat_accel_max_mps2", "limits/lat_accel_max_mps2"},
      {"max_progress_mps", "limits/max_progress_mps"},
      {"corridor_half_width_m", "limits/corridor_half_width_m"},
      {"max_lag_m", "limits/max_lag_m"},
      {"risk_alpha", "safety/risk_alpha"},
      {"standstill_gap_m", "safety/standstill_gap_m"},
      {"ego_stop", "safety/ego_stop"},
      {"ellipse_epsilon_m", "safety/ellipse_epsilon_m"},
      {"safety_slack_weight", "safety/slack_weight"},
      {"vehicle", "vehicle"},
  };
  const std::string head = field.substr(0, field.find('.'));
  for (const auto& [name, path] : kPaths) {
    if (name != head) continue;
    if (head.size() == field.size()) return path;
    std::string rest = field.substr(head.size() + 1);
    for (char& ch : rest) {
      if (ch == '.') ch = '/';
    }
    return path + "/" + rest;
  }
  return "";
}

// The first word of an IsValid() message is the field it is about.
std::string first_word(const std::string& message) { return message.substr(0, message.find(' ')); }

}  // namespace

RunConfig config_from_json(const nlohmann::json& config, const std::string& file,
                           const std::string& base_path) {
  RunConfig c;
  ConfigReader(config, file, base_path).read(c);

  // Relations between fields (each field's own range is checked above).
  const OcpOptions& o = c.ocp;
  if (2 * o.pinned_steps >= o.num_steps) {
    internal::fail(file, base_path + "/horizon/pinned_steps",
                   "needs 2 * pinned_steps < num_steps, got pinned_steps " +
                       std::to_string(o.pinned_steps) + " and num_steps " +
                       std::to_string(o.num_steps));
  }
  // An explicit step of the dynamic bicycle must lie inside the integrator's
  // stability interval for its stiffest lateral mode (models.h), or the discrete
  // dynamics are expansive at low speed.
  const bool dynamic = c.loop.planner_model == VehicleModelKind::kDynamic ||
                       c.loop.sim_model == VehicleModelKind::kDynamic;
  if (dynamic && o.sample_time_s > 0.0 && o.vehicle.IsValid(nullptr)) {
    const double rate = DynamicBicycle{o.vehicle}.stiffest_lateral_rate_per_s();
    const int needed = stable_substeps(o.integrator, o.sample_time_s, rate);
    const int used = std::max(o.substeps, c.loop.dynamic_substeps);
    if (used < needed) {
      char figures[96];
      std::snprintf(figures, sizeof figures, "%.1f 1/s, and a step h with h * rate > %.3f", rate,
                    stability_limit(o.integrator));
      internal::fail(file, base_path + "/loop/dynamic_substeps",
                     "needs >= " + std::to_string(needed) + " substeps of " +
                         std::string(to_string(o.integrator)) + " per sample_time_s " +
                         internal::format_number(o.sample_time_s) +
                         " s with the dynamic model: its lateral dynamics at standstill have the "
                         "rate " +
                         figures + " makes the discrete dynamics expansive; got " +
                         std::to_string(used));
    }
  }
  // The structs' own validation, as a backstop for rules added there later.
  std::string error;
  if (!o.IsValid(&error)) {
    const std::string field = ocp_field_path(first_word(error));
    internal::fail(file, field.empty() ? base_path : base_path + "/" + field, error);
  }
  if (c.ceres.max_penalty < c.ceres.initial_penalty) {
    internal::fail(file, base_path + "/ceres/max_penalty",
                   "needs max_penalty >= initial_penalty, got " +
                       internal::format_number(c.ceres.max_penalty) + " and " +
                       internal::format_number(c.ceres.initial_penalty));
  }
  if (!c.solver.IsValid(&error)) {
    internal::fail(file, base_path + "/solver/" + first_word(error), error);
  }
  return c;
}

nlohmann::json config_to_json(const RunConfig& config) {
  json root = json::object();
  ConfigWriter writer(&root);
  visit_config(writer, config);
  return root;
}

}  // namespace dtmpc
