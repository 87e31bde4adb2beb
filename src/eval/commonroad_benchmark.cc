// The CommonRoad benchmark (eval/commonroad_benchmark.h).

#include "dtmpc/eval/commonroad_benchmark.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "dtmpc/campaign/worker_pool.h"
#include "dtmpc/commonroad/import.h"
#include "dtmpc/commonroad/judge.h"
#include "dtmpc/commonroad/solution.h"
#include "dtmpc/io/atomic_file.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/closed_loop.h"

namespace dtmpc {

namespace fs = std::filesystem;
using nlohmann::json;

const std::vector<std::string> kBenchmarkCategories = {
    "solved",         "refused",    "crashed",
    "timeout",        "rear-ended", "hit ahead",
    "left the road",  "infeasible", "stopped short of the goal",
    "missed the goal"};

namespace {

std::string fixed(double v, int digits = 2) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// Where the ego's run ended along its route relative to the goal: the
// smallest route position of the goal's regions (nullopt without a
// position), sought near the route's end, where the import ends it (a lap
// passes the goal at its start too).
std::optional<double> goal_start_s(const Scenario& s) {
  if (!s.goal) return std::nullopt;
  const Route& route = *s.route(s.ego.route).route;
  std::optional<double> best;
  auto see = [&](const Eigen::Vector2d& p) {
    const FrenetPoint f = route.cartesian_to_frenet(p.x(), p.y(), route.length(), 200.0);
    best = best ? std::min(*best, f.s) : f.s;
  };
  for (const GoalState& g : s.goal->states) {
    for (const auto& poly : g.polygons) {
      for (const Eigen::Vector2d& p : poly) see(p);
    }
    for (const auto& c : g.circles) see(c.centre);
  }
  return best;
}

json failure(const BenchmarkScenario& sc, const std::string& status, const std::string& category,
             const std::string& reason) {
  return {{"name", sc.name},      {"file", sc.file},  {"status", status},
          {"category", category}, {"reason", reason}, {"imported", false}};
}

}  // namespace

json BenchmarkConfig::to_json() const {
  json files = json::array();
  for (const BenchmarkScenario& s : scenarios)
    files.push_back({{"name", s.name}, {"file", s.file}});
  return {{"scenarios", files},
          {"planner", planner},
          {"overrides", overrides},
          {"timeout_s", timeout_s}};
}

BenchmarkConfig BenchmarkConfig::from_json(const json& j, const std::string& label) {
  try {
    BenchmarkConfig c;
    for (const json& s : j.at("scenarios")) {
      c.scenarios.push_back({s.at("name").get<std::string>(), s.at("file").get<std::string>()});
    }
    c.planner = j.at("planner").get<std::string>();
    c.overrides = j.at("overrides").get<std::vector<std::string>>();
    c.timeout_s = j.at("timeout_s").get<double>();
    return c;
  } catch (const json::exception& e) {
    throw std::runtime_error(label + ": not a benchmark record: " + e.what());
  }
}

std::vector<BenchmarkScenario> benchmark_scenarios(const std::vector<std::string>& paths) {
  std::vector<std::string> files;
  for (const std::string& path : paths) {
    std::error_code ec;
    const fs::path p(path);
    if (fs::is_regular_file(p, ec)) {
      files.push_back(fs::absolute(p).lexically_normal().string());
    } else if (fs::is_directory(p, ec)) {
      std::vector<std::string> in;
      for (const fs::directory_entry& e : fs::directory_iterator(p, ec)) {
        if (e.path().extension() == ".xml" && e.is_regular_file(ec)) {
          in.push_back(fs::absolute(e.path()).lexically_normal().string());
        }
      }
      if (in.empty()) throw std::runtime_error(path + ": a folder without .xml files");
      std::sort(in.begin(), in.end());
      files.insert(files.end(), in.begin(), in.end());
    } else {
      throw std::runtime_error(path + ": no such file or folder");
    }
  }
  std::vector<BenchmarkScenario> out;
  std::set<std::string> seen, names;
  for (const std::string& f : files) {
    if (!seen.insert(f).second) continue;
    const std::string stem = fs::path(f).stem().string();
    std::string name = stem;
    for (int n = 2; names.count(name); ++n) name = stem + "~" + std::to_string(n);
    names.insert(name);
    out.push_back({name, f});
  }
  return out;
}

json run_benchmark_scenario(const BenchmarkScenario& sc, const BenchmarkConfig& config,
                            const std::string& solution_file) {
  const auto t0 = std::chrono::steady_clock::now();
  auto wall = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  commonroad::Document doc;
  Scenario scenario;
  json rec = {{"name", sc.name}, {"file", sc.file}};
  // Import: a refusal names the file, the line and the reason.
  try {
    doc = commonroad::read_document(sc.file);
    rec["version"] = doc.version;
    rec["benchmark_id"] = doc.benchmark_id;
    rec["planning_problems"] = doc.planning_problems.size();
    rec["obstacles"] = doc.obstacles.size();
    const commonroad::ImportResult imported = commonroad::import_document(doc, {});
    std::vector<std::string> overrides = {"loop.planner=\"" + config.planner + "\""};
    overrides.insert(overrides.end(), config.overrides.begin(), config.overrides.end());
    scenario = scenario_from_json(imported.scenario, builtin_defaults(), sc.file, kBuiltInDefaults,
                                  overrides);
    scenario.config.solver.budget_mode = BudgetMode::kIterations;
    scenario.commonroad->import_warnings = imported.warnings;
    rec["warnings"] = imported.warnings.size();
    rec["agents"] = scenario.agents.size();
    rec["planning_problem"] = scenario.commonroad->planning_problem_id;
  } catch (const commonroad::ImportError& e) {
    json r = failure(sc, "refused", "refused", e.what());
    r.update(rec);
    r["imported"] = false;
    r["has_planning_problem"] =
        !(rec.contains("planning_problems") && rec["planning_problems"] == 0);
    r["wall_s"] = wall();
    return r;
  } catch (const ScenarioError& e) {
    json r = failure(sc, "refused", "refused", e.what());
    r.update(rec);
    r["imported"] = false;
    r["has_planning_problem"] = true;
    r["wall_s"] = wall();
    return r;
  }
  rec["imported"] = true;
  rec["has_planning_problem"] = true;
  try {
    const RunResult run = run_closed_loop(scenario);
    const commonroad::Solution solution = commonroad::make_solution(scenario, run, "SM1", "KS");
    const commonroad::VehicleParameters& vp = commonroad::kEgoVehicle;
    const auto obstacles = commonroad::judge_obstacles(doc, solution.states, vp);
    const auto road = commonroad::judge_road(doc, solution.states, vp);
    const auto ks = commonroad::judge_ks(solution.states, scenario.commonroad->time_step_s, vp);
    const RunSummary& s = run.summary;
    const bool goal = s.goal_reached.value_or(false);
    rec["collision_free"] = obstacles.collision_free;
    rec["collision_note"] = obstacles.note;
    if (!obstacles.collision_free) {
      rec["collided_with"] = obstacles.obstacle;
      rec["collision_time_step"] = obstacles.time_step;
      rec["from_behind"] = obstacles.from_behind;
    }
    rec["goal_reached"] = goal;
    rec["goal_note"] = s.goal_note;
    rec["ks_feasible"] = ks.feasible;
    rec["ks_note"] = ks.note;
    rec["on_road"] = road.on_road;
    rec["road_note"] = road.note;
    rec["min_gap_m"] = finite_or_null(obstacles.min_gap_m);
    rec["max_decel_mps2"] = s.max_decel_mps2;
    rec["max_steering_rate_radps"] = ks.max_abs_steering_rate_radps;
    rec["solve_ms_median"] = s.solve_ms_median;
    rec["solve_ms_max"] = s.solve_ms_max;
    rec["replans"] = s.replans;
    rec["solver_failures"] = s.solver_failures;
    rec["fallback_steps"] = s.fallback_steps;
    rec["distance_m"] = s.distance_travelled_m;
    rec["final_speed_mps"] = s.final_speed_mps;
    rec["time_steps"] = solution.states.size();
    std::string category = "solved", reason;
    if (!obstacles.collision_free) {
      category = obstacles.from_behind ? "rear-ended" : "hit ahead";
      reason = obstacles.note;
    } else if (!road.on_road) {
      category = "left the road";
      reason = road.note;
    } else if (!ks.feasible) {
      category = "infeasible";
      reason = ks.note;
    } else if (!goal) {
      const std::optional<double> start = goal_start_s(scenario);
      const double end_s = run.ticks.empty() ? scenario.ego.s_m : run.ticks.back().s_m;
      category = start && end_s < *start ? "stopped short of the goal" : "missed the goal";
      reason = s.goal_note;
      if (category == "stopped short of the goal") {
        reason = "ended " + fixed(*start - end_s, 1) + " m before the goal along the route at " +
                 fixed(s.final_speed_mps) + " m/s; " + reason;
      }
    }
    rec["status"] = category == "solved" ? "solved" : "failed";
    rec["category"] = category;
    rec["reason"] = reason;
    if (category == "solved" && !solution_file.empty()) {
      write_file_atomically(solution_file, commonroad::solution_xml(solution));
      rec["solution"] = fs::path(solution_file).filename().string();
    }
  } catch (const std::exception& e) {
    rec["status"] = "crashed";
    rec["category"] = "crashed";
    rec["reason"] = std::string("the run threw: ") + e.what();
  }
  rec["wall_s"] = wall();
  return rec;
}

json benchmark_summary(const BenchmarkConfig& config, const std::vector<json>& records) {
  json by = json::object();
  for (const std::string& c : kBenchmarkCategories) by[c] = 0;
  int with_pp = 0, imported = 0, solved = 0, crashes = 0, timeouts = 0;
  json rows = json::array();
  for (const json& r : records) {
    const std::string cat = r.value("category", "crashed");
    by[cat] = by.value(cat, 0) + 1;
    with_pp += r.value("has_planning_problem", true) ? 1 : 0;
    imported += r.value("imported", false) ? 1 : 0;
    solved += cat == "solved" ? 1 : 0;
    crashes += cat == "crashed" ? 1 : 0;
    timeouts += cat == "timeout" ? 1 : 0;
    json row = {{"name", r.value("name", "?")}, {"category", cat}};
    for (const char* k :
         {"version", "obstacles", "collision_free", "goal_reached", "ks_feasible", "on_road",
          "min_gap_m", "max_decel_mps2", "solve_ms_median", "solve_ms_max"}) {
      if (r.contains(k)) row[k] = r[k];
    }
    // The reason names the file without its folder (the summary is shared).
    std::string reason = r.value("reason", "");
    const std::string folder = fs::path(r.value("file", "")).parent_path().string() + "/";
    for (std::size_t at; folder.size() > 1 && (at = reason.find(folder)) != std::string::npos;) {
      reason.erase(at, folder.size());
    }
    if (!reason.empty()) row["reason"] = reason;
    rows.push_back(std::move(row));
  }
  const int n = static_cast<int>(records.size());
  return {{"planner", config.planner},
          {"scenarios", n},
          {"with_planning_problem", with_pp},
          {"imported", imported},
          {"import_rate", n > 0 ? static_cast<double>(imported) / n : 0.0},
          {"solved", solved},
          {"solve_rate", with_pp > 0 ? static_cast<double>(solved) / with_pp : 0.0},
          {"crashes", crashes},
          {"timeouts", timeouts},
          {"by_category", by},
          {"rows", rows}};
}

std::string benchmark_summary_md(const json& summary) {
  std::ostringstream out;
  const int n = summary.value("scenarios", 0);
  auto pct = [](double r) { return fixed(100.0 * r, 1) + " %"; };
  out << "| planner | scenarios | with a planning problem | imported | solved | solve rate | "
         "crashes | timeouts |\n|---|---|---|---|---|---|---|---|\n"
      << "| " << summary.value("planner", "?") << " | " << n << " | "
      << summary.value("with_planning_problem", 0) << " | " << summary.value("imported", 0) << " ("
      << pct(summary.value("import_rate", 0.0)) << ") | " << summary.value("solved", 0) << " | "
      << pct(summary.value("solve_rate", 0.0)) << " | " << summary.value("crashes", 0) << " | "
      << summary.value("timeouts", 0) << " |\n\n";
  out << "| category | scenarios |\n|---|---|\n";
  for (const std::string& c : kBenchmarkCategories) {
    out << "| " << c << " | " << summary["by_category"].value(c, 0) << " |\n";
  }
  out << "\n| scenario | format | obstacles | result | collision-free | goal | KS-feasible | "
         "on road | min gap m | max decel m/s^2 | solve ms median / max |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto yn = [](const json& row, const char* k) -> std::string {
    if (!row.contains(k)) return "-";
    return row[k].get<bool>() ? "yes" : "no";
  };
  auto num = [](const json& row, const char* k, int digits) -> std::string {
    if (!row.contains(k) || row[k].is_null()) return "-";
    return fixed(row[k].get<double>(), digits);
  };
  for (const json& row : summary["rows"]) {
    out << "| " << row.value("name", "?") << " | " << row.value("version", "-") << " | "
        << (row.contains("obstacles") ? std::to_string(row["obstacles"].get<int>()) : "-") << " | "
        << row.value("category", "?") << " | " << yn(row, "collision_free") << " | "
        << yn(row, "goal_reached") << " | " << yn(row, "ks_feasible") << " | " << yn(row, "on_road")
        << " | " << num(row, "min_gap_m", 2) << " | " << num(row, "max_decel_mps2", 2) << " | "
        << num(row, "solve_ms_median", 1) << " / " << num(row, "solve_ms_max", 1) << " |\n";
  }
  return out.str();
}

BenchmarkStore::BenchmarkStore(std::string directory, const BenchmarkConfig& config)
    : directory_(std::move(directory)) {
  std::error_code ec;
  fs::create_directories(fs::path(directory_) / "scenarios", ec);
  if (ec) throw std::runtime_error("cannot create " + directory_ + ": " + ec.message());
  fs::create_directories(fs::path(directory_) / "solutions", ec);
  const std::string file = (fs::path(directory_) / "benchmark.json").string();
  const json mine = config.to_json();
  if (fs::exists(file, ec)) {
    const json theirs = read_json_file(file);
    if (theirs != mine) {
      throw std::runtime_error(directory_ +
                               " holds another benchmark (its benchmark.json differs: other "
                               "files, planner, overrides or timeout); choose another --out");
    }
  } else {
    write_file_atomically(file, mine.dump(1) + "\n");
  }
}

BenchmarkConfig BenchmarkStore::read_config(const std::string& directory) {
  const std::string file = (fs::path(directory) / "benchmark.json").string();
  return BenchmarkConfig::from_json(read_json_file(file), file);
}

std::string BenchmarkStore::record_path(const BenchmarkScenario& s) const {
  return (fs::path(directory_) / "scenarios" / (s.name + ".json")).string();
}
std::string BenchmarkStore::solution_path(const BenchmarkScenario& s) const {
  return (fs::path(directory_) / "solutions" / (s.name + ".xml")).string();
}
bool BenchmarkStore::done(const BenchmarkScenario& s) const {
  std::error_code ec;
  return fs::is_regular_file(record_path(s), ec);
}
json BenchmarkStore::read(const BenchmarkScenario& s) const {
  return read_json_file(record_path(s));
}
void BenchmarkStore::write(const BenchmarkScenario& s, const json& record) const {
  write_file_atomically(record_path(s), record.dump(1) + "\n");
}

json run_benchmark(const BenchmarkConfig& config, const BenchmarkStore& store,
                   const BenchmarkRunOptions& options) {
  const std::string& directory = store.directory();
  std::vector<std::size_t> chosen;
  for (std::size_t i = 0; i < config.scenarios.size(); ++i) {
    if (options.chunk && static_cast<int>(i) / options.chunk_size != *options.chunk) continue;
    chosen.push_back(i);
  }
  std::vector<std::size_t> missing;
  for (std::size_t i : chosen) {
    if (!store.done(config.scenarios[i])) missing.push_back(i);
  }
  if (options.progress) {
    *options.progress << "  " << chosen.size() - missing.size() << " of " << chosen.size()
                      << " scenarios already done; running " << missing.size() << "\n";
  }
  auto job = [&](std::size_t k) {
    const BenchmarkScenario& sc = config.scenarios[missing[k]];
    store.write(sc, run_benchmark_scenario(sc, config, store.solution_path(sc)));
    return 0;
  };
  auto on_end = [&](std::size_t k, const WorkerEnd& end) -> std::string {
    const BenchmarkScenario& sc = config.scenarios[missing[k]];
    if (!(end.kind == WorkerEnd::Kind::kExited && end.code == 0 && store.done(sc))) {
      // The worker died or hung: that is the scenario's outcome.
      const bool timeout = end.kind == WorkerEnd::Kind::kTimedOut;
      json r = failure(sc, timeout ? "timeout" : "crashed", timeout ? "timeout" : "crashed",
                       "the worker " + end.text());
      r["has_planning_problem"] = true;
      r["wall_s"] = end.wall_s;
      store.write(sc, r);
    }
    const json r = store.read(sc);
    std::string line = "  " + sc.name + ": " + r.value("category", "?");
    const std::string reason = r.value("reason", "");
    if (!reason.empty()) line += " (" + reason + ")";
    return line + "\n";
  };
  WorkerPoolOptions pool;
  pool.jobs = options.jobs;
  pool.timeout_s = config.timeout_s;
  pool.progress = options.progress;
  run_in_workers(missing.size(), job, on_end, pool);
  std::vector<json> records;
  for (std::size_t i : options.chunk ? chosen : [&] {
         std::vector<std::size_t> all(config.scenarios.size());
         for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
         return all;
       }()) {
    if (store.done(config.scenarios[i])) records.push_back(store.read(config.scenarios[i]));
  }
  const json summary = benchmark_summary(config, records);
  if (!options.chunk) {
    write_file_atomically((fs::path(directory) / "summary.json").string(), summary.dump(1) + "\n");
    write_file_atomically((fs::path(directory) / "summary.md").string(),
                          benchmark_summary_md(summary));
  }
  return summary;
}

}  // namespace dtmpc
