// dtmpc compare — the solver backends on one scenario: single-instance
// solves of the first replan (the same OcpProblem and initial guess for every
// backend) and closed-loop runs, every answer judged by evaluate_plan().

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dtmpc/io/atomic_file.h"
#include "dtmpc/planner/planner.h"
#include "dtmpc/sim/closed_loop.h"
#include "dtmpc/sim/sensor.h"
#include "dtmpc/sim/world.h"
#include "dtmpc/solvers/backend_registry.h"
#include "dtmpc/version.h"

#include "args.h"
#include "commands.h"
#include "run_options.h"

namespace dtmpc::cli {
namespace {

/// Single-instance horizons: the paper's N = 60 with half and twice it, so
/// that the tables show how each method grows with the problem size.
constexpr const char* kDefaultHorizons = "30,60,120";
constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

std::vector<std::string> available_backend_names() {
  std::vector<std::string> names;
  for (const BackendInfo& b : solver_backends()) {
    if (b.available) names.push_back(b.name);
  }
  return names;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// JSON has no infinity: non-finite numbers become null.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

std::string fmt(double v, int prec) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream o;
  o << std::fixed << std::setprecision(prec) << v;
  return o.str();
}
std::string sci(double v) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream o;
  o << std::scientific << std::setprecision(1) << v;
  return o.str();
}

/// One backend's solve of the first replan of `scenario` (same perception,
/// state and cold initial guess for every backend: nothing before it depends
/// on a solver).
struct InstanceResult {
  std::string backend;
  int num_steps = 0;
  PlannerStep step;
  int num_variables = 0;
  int num_constraints = 0;
};

InstanceResult solve_first_replan(const Scenario& scenario, const std::string& backend) {
  const RunConfig& cfg = scenario.config;
  World world(scenario);
  Sensor sensor(scenario, cfg.sensor);
  Planner planner(scenario, make_solver(backend, backend_options(cfg)));
  const RouteSpec& ego_route = scenario.route(scenario.ego.route);
  const Route& route = *ego_route.route;
  EgoTruth ego;
  const Eigen::Vector2d p0 = route.frenet_to_cartesian(scenario.ego.s_m, scenario.ego.d_m);
  ego.state = {p0.x(), p0.y(), route.heading(scenario.ego.s_m), scenario.ego.speed_mps};
  const VehicleModelKind sim_model = cfg.loop.sim_model.value_or(cfg.loop.planner_model);
  if (sim_model == VehicleModelKind::kDynamic) {
    ego.state.push_back(0.0);
    ego.state.push_back(scenario.ego.speed_mps * route.curvature(scenario.ego.s_m));
  }
  const double ego_s = scenario.ego.s_m;
  const Perception perception = sensor.sense(world, ego, ego_s);
  const std::vector<double> x0 = planner.mpcc_state(perception.ego_state, ego_s);
  const std::vector<double> hold = planner.hold_input(planner.mpcc_state(ego.state, ego_s));
  std::vector<double> pinned;
  for (int i = 0; i < cfg.ocp.pinned_steps; ++i)
    pinned.insert(pinned.end(), hold.begin(), hold.end());
  InstanceResult r;
  r.backend = backend;
  r.num_steps = cfg.ocp.num_steps;
  r.step = planner.replan(0.0, x0, pinned, perception);
  r.num_variables = r.step.summary.num_variables;
  r.num_constraints = r.step.summary.num_constraints;
  return r;
}

nlohmann::json evaluation_json(const OcpEvaluation& e) {
  nlohmann::json fam = nlohmann::json::object();
  for (int f = 0; f < kNumConstraintFamilies; ++f) {
    fam[std::string(to_string(static_cast<ConstraintFamily>(f)))] = number(e.max_violation[f]);
  }
  nlohmann::json cost = nlohmann::json::object();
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

nlohmann::json summary_json(const SolveSummary& s) {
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

/// One backend's single-instance solves over the horizons, smallest N first.
struct GrowthPoint {
  int num_steps = 0;
  int num_variables = 0;
  double time_ms = 0.0;
  double ms_per_iteration = kInf;
  bool usable = false;
  std::string status;
};
struct GrowthRow {
  std::string backend;
  std::vector<GrowthPoint> points;
  double exponent_time = kInf;           ///< p of t ~ N^p (both ends usable), else inf
  double exponent_per_iteration = kInf;  ///< the same for the time per iteration
};

/// log(b / a) / log(N_b / N_a), or inf when it is undefined.
double exponent(double a, double b, int na, int nb) {
  if (!(a > 0.0) || !(b > 0.0) || !std::isfinite(a) || !std::isfinite(b) || na == nb) return kInf;
  return std::log(b / a) / std::log(static_cast<double>(nb) / na);
}

/// Rows only when there are at least two horizons.
std::vector<GrowthRow> growth_rows(const std::vector<InstanceResult>& instances,
                                   const std::vector<std::string>& backends,
                                   const std::vector<int>& horizons) {
  std::vector<GrowthRow> rows;
  if (horizons.size() < 2) return rows;
  for (const std::string& b : backends) {
    GrowthRow row;
    row.backend = b;
    for (int N : horizons) {
      for (const InstanceResult& r : instances) {
        if (r.backend != b || r.num_steps != N) continue;
        const SolveSummary& s = r.step.summary;
        GrowthPoint q;
        q.num_steps = N;
        q.num_variables = r.num_variables;
        q.time_ms = s.wall_time_s * 1e3;
        if (s.iterations > 0) q.ms_per_iteration = q.time_ms / s.iterations;
        q.usable = s.usable();
        q.status = std::string(to_string(s.status));
        row.points.push_back(q);
      }
    }
    if (row.points.size() >= 2) {
      const GrowthPoint& a = row.points.front();
      const GrowthPoint& z = row.points.back();
      if (a.usable && z.usable)
        row.exponent_time = exponent(a.time_ms, z.time_ms, a.num_steps, z.num_steps);
      row.exponent_per_iteration =
          exponent(a.ms_per_iteration, z.ms_per_iteration, a.num_steps, z.num_steps);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

struct LoopResult {
  std::string backend;
  RunSummary summary;
  double cost_median = 0.0;    ///< evaluator cost of the accepted plans (inf: none)
  double max_violation = 0.0;  ///< evaluator, over the accepted plans (inf: none)
  int accepted_over_tolerance = 0;
  int accepted = 0;
  bool safe = false;
  double wall_s = 0.0;
};

}  // namespace

int compare_command(int argc, char** argv, int first) {
  ArgParser p("compare",
              "Solve SCENARIO with each solver backend: the first replan as a single instance\n"
              "(the same OcpProblem and initial guess for every backend, with a generous time\n"
              "budget, also for each --horizons N) and a closed-loop run with the configured\n"
              "budget. Costs, violations, chance margins and clearances come from the shared\n"
              "evaluator (evaluate_plan), never from a backend's own report. A run is safe when\n"
              "it has no collision and every accepted plan violates no constraint by more than\n"
              "--tolerance.");
  p.positional("SCENARIO", "scenario name (see scenarios/) or path to a scenario .json file",
               false);
  add_run_options(p);
  p.option("backends", "LIST",
           "comma-separated backends (" + join(solver_backend_names(), ", ") + ")",
           join(available_backend_names(), ","));
  p.option("json", "FILE", "write the results as JSON (atomically)");
  p.option("duration", "SECONDS", "closed-loop duration (default: the scenario's)");
  p.option("instance-budget", "SECONDS", "time budget of the single-instance solves", "10");
  p.option("horizons", "LIST",
           "horizon lengths N of the single-instance solves (default: 30,60,120 and the "
           "scenario's N: the growth of each method with the problem size)");
  p.option("tolerance", "VALUE",
           "violation above which an accepted plan makes a run unsafe (default: "
           "solver.constraint_tolerance)");
  p.flag("no-closed-loop", "only the single-instance solves");
  if (!p.parse(argc, argv, first)) return 0;
  if (p.has("solver")) throw UsageError("compare selects backends with --backends, not --solver");

  const Scenario base = load_configured_scenario(p, "phantom_cleared");
  const std::vector<std::string> backends = split(p.get("backends"));
  if (backends.empty()) throw UsageError("--backends is empty");
  for (const std::string& b : backends) {
    const BackendInfo* info = find_solver_backend(b);
    if (info == nullptr) {
      throw UsageError("unknown backend '" + b +
                       "' (expected one of: " + join(solver_backend_names(), ", ") + ")");
    }
    if (!info->available) {
      throw UsageError("backend '" + b + "' is not available: " + info->unavailable_reason);
    }
  }
  Scenario scenario = base;
  if (p.has("duration")) {
    const double d = p.get_double("duration");
    if (!(d > 0.0)) throw UsageError("--duration must be > 0");
    scenario.config.loop.duration_s = d;
  }
  const double instance_budget = p.get_double("instance-budget");
  if (!(instance_budget > 0.0)) throw UsageError("--instance-budget must be > 0");
  std::vector<int> horizons;
  for (const std::string& s : split(p.maybe("horizons").value_or(kDefaultHorizons))) {
    size_t used = 0;
    int N = 0;
    try {
      N = std::stoi(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != s.size() || N < 1) {
      throw UsageError("--horizons expects positive integers, got '" + s + "'");
    }
    if (std::find(horizons.begin(), horizons.end(), N) == horizons.end()) horizons.push_back(N);
  }
  if (horizons.empty()) throw UsageError("--horizons is empty");
  if (!p.has("horizons") && std::find(horizons.begin(), horizons.end(),
                                      scenario.config.ocp.num_steps) == horizons.end()) {
    horizons.push_back(scenario.config.ocp.num_steps);
  }
  std::sort(horizons.begin(), horizons.end());
  const double tolerance =
      p.has("tolerance") ? p.get_double("tolerance") : scenario.config.solver.constraint_tolerance;
  if (!(tolerance > 0.0)) throw UsageError("--tolerance must be > 0");

  if (auto out = p.maybe("json")) {
    // Fail before minutes of solving, not after them.
    const std::filesystem::path dir = std::filesystem::absolute(*out).parent_path();
    if (!std::filesystem::is_directory(dir)) {
      throw UsageError("--json " + *out + ": directory " + dir.string() + " does not exist");
    }
  }

  std::cout << "dtmpc compare: " << scenario.name << " (" << to_string(scenario.config.loop.planner)
            << " planner, " << to_string(scenario.config.loop.planner_model)
            << " model; closed loop " << scenario.config.loop.duration_s << " s at a "
            << scenario.config.solver.time_budget_s * 1e3 << " ms budget; instances at "
            << instance_budget << " s)\n";

  // Single instances. Progress goes to stderr: a full comparison takes
  // minutes (up to --instance-budget per instance on the dense method).
  std::fprintf(stderr, "dtmpc compare %s: %zu single instances, %zu closed loops\n",
               scenario.name.c_str(), horizons.size() * backends.size(),
               p.has("no-closed-loop") ? size_t{0} : backends.size());
  std::vector<InstanceResult> instances;
  for (int N : horizons) {
    Scenario s = scenario;
    s.config.ocp.num_steps = N;
    s.config.solver.time_budget_s = instance_budget;
    std::string error;
    if (!s.config.ocp.IsValid(&error))
      throw UsageError("--horizons " + std::to_string(N) + ": " + error);
    for (const std::string& b : backends) {
      std::fprintf(stderr, "instance N=%d %s ...", N, b.c_str());
      std::fflush(stderr);
      instances.push_back(solve_first_replan(s, b));
      const SolveSummary& sum = instances.back().step.summary;
      std::fprintf(stderr, " %s, %.1f ms\n", std::string(to_string(sum.status)).c_str(),
                   sum.wall_time_s * 1e3);
    }
  }

  // Closed loops.
  std::vector<LoopResult> loops;
  if (!p.has("no-closed-loop")) {
    for (const std::string& b : backends) {
      Scenario s = scenario;
      s.config.loop.solver = b;
      std::fprintf(stderr, "closed loop %s:", b.c_str());
      std::fflush(stderr);
      double next = 1.0;
      const auto t0 = std::chrono::steady_clock::now();
      const RunResult run = run_closed_loop(s, [&](double t, double) {
        if (t + 1e-9 < next) return;
        std::fprintf(stderr, " %.0f", t);
        std::fflush(stderr);
        next = std::floor(t) + 1.0;
      });
      LoopResult r;
      r.backend = b;
      r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      r.summary = run.summary;
      std::vector<double> costs;
      for (const PlannerStep& step : run.steps) {
        if (!step.solved) continue;
        ++r.accepted;
        costs.push_back(step.evaluation.total_cost);
        const double v = step.evaluation.max_violation_overall();
        r.max_violation = std::max(r.max_violation, v);
        if (!(v <= tolerance)) ++r.accepted_over_tolerance;
      }
      r.cost_median = costs.empty() ? kInf : median(costs);  // n/a: no plan was accepted
      if (r.accepted == 0) r.max_violation = kInf;
      r.safe = run.summary.collisions == 0 && r.accepted_over_tolerance == 0;
      std::fprintf(stderr, " s: %d replans, %d failed, %d deadline misses, %s (%.1f s wall)\n",
                   run.summary.replans, run.summary.solver_failures, run.summary.deadline_misses,
                   r.safe ? "safe" : "UNSAFE", r.wall_s);
      loops.push_back(r);
    }
  }

  // Tables (markdown).
  std::cout << "\nSingle instance (first replan, same problem and initial guess; evaluator "
               "numbers):\n\n"
            << "| N | backend | transcription n x m | status | time ms | iterations | ms / "
               "iteration | cost | max violation | min chance margin m | min clearance m |\n"
            << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const InstanceResult& r : instances) {
    const SolveSummary& s = r.step.summary;
    const OcpEvaluation& e = r.step.evaluation;
    std::cout << "| " << r.num_steps << " | " << r.backend << " | " << r.num_variables << " x "
              << r.num_constraints << " | " << to_string(s.status) << " | "
              << fmt(s.wall_time_s * 1e3, 1) << " | " << s.iterations << " | "
              << fmt(s.iterations > 0 ? s.wall_time_s * 1e3 / s.iterations : kInf, 2) << " | "
              << fmt(e.total_cost, 2) << " | " << sci(e.max_violation_overall()) << " | "
              << fmt(e.min_chance_margin_m, 2) << " | " << fmt(r.step.min_clearance_m, 2) << " |\n";
  }
  const std::vector<GrowthRow> growth = growth_rows(instances, backends, horizons);
  if (!growth.empty()) {
    std::string ns;
    for (size_t i = 0; i < horizons.size(); ++i)
      ns += (i ? " / " : "") + std::to_string(horizons[i]);
    std::cout << "\nGrowth with the horizon (single instance, N = " << ns
              << "; p: exponent of t ~ N^p from N = " << horizons.front() << " to "
              << horizons.back() << ", total time only when both solves are usable):\n\n"
              << "| backend | variables n | time ms | ms / iteration | p (time) | "
                 "p (ms / iteration) |\n"
              << "|---|---|---|---|---|---|\n";
    for (const GrowthRow& g : growth) {
      std::string n, t, it;
      for (size_t i = 0; i < g.points.size(); ++i) {
        const GrowthPoint& q = g.points[i];
        const std::string sep = i ? " / " : "";
        n += sep + std::to_string(q.num_variables);
        t += sep + fmt(q.time_ms, 1) + (q.usable ? "" : " (" + q.status + ")");
        it += sep + fmt(q.ms_per_iteration, 2);
      }
      std::cout << "| " << g.backend << " | " << n << " | " << t << " | " << it << " | "
                << fmt(g.exponent_time, 2) << " | " << fmt(g.exponent_per_iteration, 2) << " |\n";
    }
  }
  if (!loops.empty()) {
    std::cout << "\nClosed loop (" << scenario.config.loop.duration_s << " s, budget "
              << scenario.config.solver.time_budget_s * 1e3 << " ms per replan):\n\n"
              << "| backend | solve ms median / max | iterations median | cost median | "
                 "max violation | min chance margin m | min clearance m | collisions | "
                 "failed replans | deadline misses | fallback ticks | distance m | safe |\n"
              << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const LoopResult& r : loops) {
      const RunSummary& s = r.summary;
      std::cout << "| " << r.backend << " | " << fmt(s.solve_ms_median, 1) << " / "
                << fmt(s.solve_ms_max, 1) << " | " << fmt(s.iterations_median, 0) << " | "
                << fmt(r.cost_median, 2) << " | " << sci(r.max_violation) << " | "
                << fmt(s.min_chance_margin_m, 2) << " | " << fmt(s.min_clearance_m, 2) << " | "
                << s.collisions << " | " << s.solver_failures << " / " << s.replans << " | "
                << s.deadline_misses << " | " << s.fallback_steps << " | "
                << fmt(s.distance_travelled_m, 1) << " | " << (r.safe ? "yes" : "no") << " |\n";
    }
  }

  if (auto out = p.maybe("json")) {
    nlohmann::json doc;
    std::string cmd;
    for (int i = 0; i < argc; ++i) cmd += (i ? " " : "") + std::string(argv[i]);
    doc["command"] = cmd;
    doc["scenario"] = scenario.name;
    doc["planner"] = std::string(to_string(scenario.config.loop.planner));
    doc["model"] = std::string(to_string(scenario.config.loop.planner_model));
    doc["duration_s"] = scenario.config.loop.duration_s;
    doc["time_budget_s"] = scenario.config.solver.time_budget_s;
    doc["instance_budget_s"] = instance_budget;
    doc["tolerance"] = tolerance;
    doc["build"] = build_info();
    nlohmann::json inst = nlohmann::json::array();
    for (const InstanceResult& r : instances) {
      inst.push_back({{"backend", r.backend},
                      {"num_steps", r.num_steps},
                      {"solve", summary_json(r.step.summary)},
                      {"evaluation", evaluation_json(r.step.evaluation)},
                      {"min_clearance_m", number(r.step.min_clearance_m)},
                      {"accepted", r.step.solved},
                      {"note", r.step.note}});
    }
    doc["instances"] = inst;
    nlohmann::json gr = nlohmann::json::array();
    for (const GrowthRow& g : growth) {
      nlohmann::json pts = nlohmann::json::array();
      for (const GrowthPoint& q : g.points) {
        pts.push_back({{"num_steps", q.num_steps},
                       {"num_variables", q.num_variables},
                       {"time_ms", q.time_ms},
                       {"ms_per_iteration", number(q.ms_per_iteration)},
                       {"usable", q.usable},
                       {"status", q.status}});
      }
      gr.push_back({{"backend", g.backend},
                    {"points", pts},
                    {"exponent_time", number(g.exponent_time)},
                    {"exponent_per_iteration", number(g.exponent_per_iteration)}});
    }
    doc["growth"] = gr;
    nlohmann::json cl = nlohmann::json::array();
    for (const LoopResult& r : loops) {
      const RunSummary& s = r.summary;
      cl.push_back({{"backend", r.backend},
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
                    {"wall_s", r.wall_s}});
    }
    doc["closed_loop"] = cl;
    write_file_atomically(*out, doc.dump(1) + "\n");
    std::cout << "\nresults written to " << *out << "\n";
  }
  return 0;
}

}  // namespace dtmpc::cli
