#include "dtmpc/eval/solution_race.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "dtmpc/core/percentile.h"
#include "dtmpc/runlog/run_log.h"
#include "dtmpc/ocp/plan_distance.h"
#include "dtmpc/planner/replan_deadline.h"
#include "dtmpc/planner/replan_record.h"
#include "dtmpc/solvers/backend_registry.h"

namespace dtmpc {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const BackendInfo& available_backend(const std::string& name, const char* role) {
  const BackendInfo* b = find_solver_backend(name);
  if (!b) {
    std::string names;
    for (const std::string& n : solver_backend_names()) names += (names.empty() ? "" : ", ") + n;
    throw std::invalid_argument(std::string("race ") + role + ": unknown backend '" + name +
                                "' (backends: " + names + ")");
  }
  if (!b->available) {
    throw std::invalid_argument(std::string("race ") + role + ": backend '" + name +
                                "' is not available: " + b->unavailable_reason);
  }
  return *b;
}

/// `scenario` solved by `backend` with its race budget.
std::unique_ptr<Scenario> scenario_for(const Scenario& scenario, const std::string& backend,
                                       const std::map<std::string, double>& budgets) {
  auto s = std::make_unique<Scenario>(scenario);
  s->config.loop.solver = backend;
  if (const auto it = budgets.find(backend); it != budgets.end()) {
    s->config.solver.time_budget_s = it->second;
  }
  return s;
}

/// What the loop would have done with a replan whose request carried a fault.
PlannerStep not_attempted(const PlannerStep& reference) {
  PlannerStep step;
  step.time_s = reference.time_s;
  step.x0 = reference.x0;
  step.pinned = reference.pinned;
  step.summary.status = SolveStatus::kNotRun;
  step.summary.message = reference.note;
  step.note = reference.note;
  return step;
}

nlohmann::json num(double v) { return log_number(v); }

}  // namespace

struct SolutionRace::Rival {
  std::string backend;
  std::unique_ptr<Scenario> scenario;  ///< outlives the planner, which keeps a reference
  std::unique_ptr<Planner> planner;
};

struct SolutionRace::Tally {
  std::string backend;
  int replans = 0, solved = 0, accepted = 0, met_budget = 0, common = 0;
  std::vector<double> solve_ms;
  std::array<double, kNumCostFamilies> cost_sum{};
  double total_cost_sum = 0.0, reference_cost_sum = 0.0;
  double max_violation = kNaN;
  std::vector<double> distances;
};

SolutionRace::SolutionRace(const Scenario& scenario, RaceOptions options)
    : realtime_config_(scenario.config) {
  for (const auto& [name, budget] : options.time_budget_s) {
    if (!(budget > 0.0) || !std::isfinite(budget)) {
      throw std::invalid_argument("race budget of '" + name + "' must be a positive number of s");
    }
  }
  if (options.reference.empty()) {
    for (const BackendInfo& b : solver_backends()) {
      if (b.available) {
        options.reference = b.name;
        break;
      }
    }
    if (options.reference.empty()) throw std::invalid_argument("race: no backend is available");
  }
  available_backend(options.reference, "reference");
  if (options.rivals.empty()) {
    for (const BackendInfo& b : solver_backends()) {
      if (b.available && b.name != options.reference) options.rivals.push_back(b.name);
    }
  }
  reference_ = options.reference;
  loop_scenario_ = scenario_for(scenario, reference_, options.time_budget_s);
  std::vector<std::string> names = {reference_};
  for (const std::string& r : options.rivals) {
    available_backend(r, "rival");
    if (std::find(names.begin(), names.end(), r) != names.end()) {
      throw std::invalid_argument("race: backend '" + r + "' is listed twice");
    }
    names.push_back(r);
    auto rival = std::make_unique<Rival>();
    rival->backend = r;
    rival->scenario = scenario_for(scenario, r, options.time_budget_s);
    rival->planner = std::make_unique<Planner>(
        *rival->scenario, make_solver(r, backend_options(rival->scenario->config)));
    rivals_.push_back(std::move(rival));
  }
  for (const auto& [name, budget] : options.time_budget_s) {
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      throw std::invalid_argument("race budget for '" + name + "', which is not in the race");
    }
  }
  for (const std::string& n : names) {
    Tally t;
    t.backend = n;
    tallies_.push_back(std::move(t));
  }
  names_ = std::move(names);
}

SolutionRace::~SolutionRace() = default;

RaceReplan SolutionRace::race(const RunResult& run, int index) {
  const PlannerStep& ref = run.steps.at(index);
  const Perception& perception = run.contexts.at(index).perception;
  RaceReplan out;
  out.index = index;
  out.time_s = ref.time_s;
  out.realtime_budget_s = Planner::time_budget_s(realtime_config_, !attempted_);
  const bool attempt = ref.summary.ran();
  attempted_ = attempted_ || attempt;
  out.entries.push_back({reference_, ref, false, 0.0});
  for (const std::unique_ptr<Rival>& r : rivals_) {
    RaceEntry e;
    e.backend = r->backend;
    if (!attempt) {
      e.step = not_attempted(ref);
    } else {
      try {
        e.step = r->planner->replan(ref.time_s, ref.x0, ref.pinned, perception);
      } catch (const std::exception& ex) {
        e.step = not_attempted(ref);
        e.step.summary.status = SolveStatus::kNumericalError;
        e.step.note = e.step.summary.message = std::string("planner threw: ") + ex.what();
      }
      enforce_replan_deadline(r->scenario->config, &e.step);
    }
    out.entries.push_back(std::move(e));
  }
  for (size_t b = 0; b < out.entries.size(); ++b) {
    RaceEntry& e = out.entries[b];
    const PlannerStep& s = e.step;
    const double wall_s = s.summary.wall_time_s + s.setup_ms * 1e-3;
    e.met_realtime_budget = s.solved && wall_s <= out.realtime_budget_s;
    e.plan_distance_m =
        s.summary.ran() && ref.summary.ran() ? plan_position_distance_m(ref.plan, s.plan) : kNaN;
    Tally& t = tallies_[b];
    ++t.replans;
    if (s.summary.ran()) {
      ++t.solved;
      t.solve_ms.push_back(s.summary.wall_time_s * 1e3);
    }
    if (s.solved) {
      ++t.accepted;
      const double v = s.evaluation.max_violation_overall();
      t.max_violation = std::isnan(t.max_violation) ? v : std::max(t.max_violation, v);
    }
    if (e.met_realtime_budget) ++t.met_budget;
    if (s.solved && ref.solved && !std::isnan(e.plan_distance_m)) {
      t.distances.push_back(e.plan_distance_m);
    }
    if (s.solved && ref.solved) {
      ++t.common;
      for (int f = 0; f < kNumCostFamilies; ++f) t.cost_sum[f] += s.evaluation.cost_by_family[f];
      t.total_cost_sum += s.evaluation.total_cost;
      t.reference_cost_sum += ref.evaluation.total_cost;
    }
  }
  return out;
}

std::vector<RaceStanding> SolutionRace::standings() const {
  std::vector<RaceStanding> out;
  for (const Tally& t : tallies_) {
    RaceStanding s;
    s.backend = t.backend;
    s.replans = t.replans;
    s.solved = t.solved;
    s.accepted = t.accepted;
    s.met_budget = t.met_budget;
    s.solve_ms_median = percentile(t.solve_ms, 0.5);
    s.solve_ms_max =
        t.solve_ms.empty() ? 0.0 : *std::max_element(t.solve_ms.begin(), t.solve_ms.end());
    s.common_replans = t.common;
    for (int f = 0; f < kNumCostFamilies; ++f) {
      s.cost_by_family_mean[f] = t.common > 0 ? t.cost_sum[f] / t.common : kNaN;
    }
    s.total_cost_mean = t.common > 0 ? t.total_cost_sum / t.common : kNaN;
    s.reference_total_cost_mean = t.common > 0 ? t.reference_cost_sum / t.common : kNaN;
    s.max_violation = t.max_violation;
    s.plan_distance_median_m = t.distances.empty() ? kNaN : percentile(t.distances, 0.5);
    s.plan_distance_max_m =
        t.distances.empty() ? kNaN : *std::max_element(t.distances.begin(), t.distances.end());
    out.push_back(s);
  }
  return out;
}

nlohmann::json race_replan_to_json(const RaceReplan& replan, const std::string& reference,
                                   double tolerance) {
  nlohmann::json entries = nlohmann::json::array();
  for (const RaceEntry& e : replan.entries) {
    const PlannerStep& s = e.step;
    nlohmann::json viol = nlohmann::json::object();
    for (int f = 0; f < kNumConstraintFamilies; ++f) {
      viol[std::string(to_string(static_cast<ConstraintFamily>(f)))] =
          s.summary.ran() ? num(s.evaluation.max_violation[f]) : nlohmann::json();
    }
    nlohmann::json verdict = verdict_to_json(judge_replan(s, tolerance));
    if (!s.summary.ran()) {
      // nothing was solved: no cost and no violation to show (not zeros)
      for (const char* key : {"total_cost", "max_violation", "min_collision_distance"}) {
        verdict[key] = nullptr;
      }
      for (auto& [family, value] : verdict["cost_by_family"].items()) value = nullptr;
    }
    entries.push_back(
        {{"backend", e.backend},
         {"status", std::string(to_string(s.summary.status))},
         {"accepted", s.solved},
         {"note", s.note},
         {"solve_ms", s.summary.ran() ? num(s.summary.wall_time_s * 1e3) : nlohmann::json()},
         {"setup_ms", s.summary.ran() ? num(s.setup_ms) : nlohmann::json()},
         {"iterations", s.summary.iterations},
         {"time_budget_s", num(s.time_budget_s)},
         {"iteration_budget", s.iteration_budget},
         {"met_realtime_budget", e.met_realtime_budget},
         {"plan_distance_m", num(e.plan_distance_m)},
         {"max_violation_by_family", viol},
         {"verdict", verdict}});
  }
  return {{"index", replan.index},
          {"t_s", num(replan.time_s)},
          {"realtime_budget_s", num(replan.realtime_budget_s)},
          {"reference", reference},
          {"entries", entries}};
}

nlohmann::json race_standings_to_json(const std::vector<RaceStanding>& standings) {
  nlohmann::json out = nlohmann::json::array();
  for (const RaceStanding& s : standings) {
    nlohmann::json cost = nlohmann::json::object();
    for (int f = 0; f < kNumCostFamilies; ++f) {
      cost[std::string(to_string(static_cast<CostFamily>(f)))] = num(s.cost_by_family_mean[f]);
    }
    out.push_back({{"backend", s.backend},
                   {"replans", s.replans},
                   {"solved", s.solved},
                   {"accepted", s.accepted},
                   {"met_budget", s.met_budget},
                   {"solve_ms_median", num(s.solve_ms_median)},
                   {"solve_ms_max", num(s.solve_ms_max)},
                   {"common_replans", s.common_replans},
                   {"cost_by_family_mean", cost},
                   {"total_cost_mean", num(s.total_cost_mean)},
                   {"reference_total_cost_mean", num(s.reference_total_cost_mean)},
                   {"max_violation", num(s.max_violation)},
                   {"plan_distance_median_m", num(s.plan_distance_median_m)},
                   {"plan_distance_max_m", num(s.plan_distance_max_m)}});
  }
  return out;
}

}  // namespace dtmpc
