// The paper's qualitative claims as checks on closed-loop runs (claims.h).

#include "dtmpc/results/claims.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "dtmpc/ocp/ocp_problem.h"
#include "dtmpc/plot/format.h"

namespace dtmpc {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string f2(double v) { return std::isfinite(v) ? plot::format_fixed(v, 2) : "—"; }

std::string planner_pair(const std::string& what, double dt, double cv, const std::string& unit) {
  return what + " " + f2(dt) + " vs " + f2(cv) + " " + unit;
}

double initial_speed(const RunResult& r) {
  return r.initial_ego.size() > StateIndex::kV ? r.initial_ego[StateIndex::kV] : kNaN;
}

}  // namespace

std::vector<std::string> claim_run_overrides(double time_budget_s) {
  return {"solver.time_budget_s=" + plot::format_number(time_budget_s, 6),
          "solver.budget_mode=iterations"};
}

ClaimCheck phantom_comfort_claim(const RunResult& dt, const RunResult& cv,
                                 const std::string& figure) {
  const RunSummary& d = dt.summary;
  const RunSummary& c = cv.summary;
  ClaimCheck out;
  out.claim = dt.scenario + ": DT-MPC reacts more comfortably than the conventional planner";
  out.paper = "Sec. VII-C, " + figure;
  out.measured = planner_pair("max decel", d.max_decel_mps2, c.max_decel_mps2, "m/s²") + "; " +
                 planner_pair("min speed", d.min_speed_mps, c.min_speed_mps, "m/s") + "; " +
                 planner_pair("max |jerk|", d.max_abs_jerk_mps3, c.max_abs_jerk_mps3, "m/s³");
  out.passed = d.max_decel_mps2 < c.max_decel_mps2 && d.min_speed_mps > c.min_speed_mps;
  return out;
}

ClaimCheck phantom_safety_claim(const RunResult& dt, const RunResult& cv,
                                const std::string& figure) {
  const RunSummary& d = dt.summary;
  const RunSummary& c = cv.summary;
  ClaimCheck out;
  out.claim = dt.scenario + ": without compromising safety (equally safe)";
  out.paper = "Sec. VII-C, " + figure;
  out.measured =
      "collisions " + std::to_string(d.collisions) + " vs " + std::to_string(c.collisions) +
      "; fallback ticks " + std::to_string(d.fallback_steps) + " vs " +
      std::to_string(c.fallback_steps) + "; " +
      planner_pair("min chance margin", d.min_chance_margin_m, c.min_chance_margin_m, "m");
  auto safe = [](const RunSummary& s) {
    return s.collisions == 0 && s.fallback_steps == 0 &&
           s.min_chance_margin_m >= -kClaimMarginTolerance;
  };
  out.passed = safe(d) && safe(c);
  return out;
}

ClaimCheck postponed_decision_claim(const RunResult& dt, const std::string& figure) {
  int replans = 0, two_branch = 0;
  double prefix_gap = 0.0;
  for (const PlannerStep& p : dt.steps) {
    ++replans;
    int positive = 0;
    for (double w : p.plan.weights) positive += w > 0.0 ? 1 : 0;
    if (p.solved && positive >= 2) ++two_branch;
    const Plan& plan = p.plan;
    const int shared = std::min(plan.layout.safety_end(), plan.layout.num_steps);
    for (int m = 1; m < plan.num_branches(); ++m) {
      for (int i = 0; i <= shared; ++i) {
        const double dx = plan.state(m, i)[StateIndex::kX] - plan.state(0, i)[StateIndex::kX];
        const double dy = plan.state(m, i)[StateIndex::kY] - plan.state(0, i)[StateIndex::kY];
        prefix_gap = std::max(prefix_gap, std::hypot(dx, dy));
      }
    }
  }
  ClaimCheck out;
  out.claim = dt.scenario +
              ": the decision is postponed (both branches feasible, identical on the shared "
              "prefix 0..2k)";
  out.paper = "Sec. VII-B, " + figure;
  out.measured = std::to_string(two_branch) + " of " + std::to_string(replans) +
                 " replans accepted with 2 weighted branches; largest branch distance on "
                 "0..2k " +
                 plot::format_number(prefix_gap, 3) + " m";
  out.passed = replans > 0 && two_branch == replans && prefix_gap < 1e-6;
  return out;
}

ClaimCheck obstacle_safety_claim(const RunResult& dt, const std::string& figure) {
  const RunSummary& s = dt.summary;
  ClaimCheck out;
  out.claim = dt.scenario + ": no collision, sufficient distance from all obstacles";
  out.paper = "Sec. VII-B, " + figure;
  out.measured = "collisions " + std::to_string(s.collisions) + "; min true gap " +
                 f2(s.min_true_gap_m) + " m; fallback ticks " + std::to_string(s.fallback_steps);
  out.passed = s.collisions == 0 && s.min_true_gap_m > 0.0;
  return out;
}

ClaimCheck obstacle_speed_loss_claim(const RunResult& dt, const RunResult& cv,
                                     const std::string& figure) {
  const double loss_dt = initial_speed(dt) - dt.summary.min_speed_mps;
  const double loss_cv = initial_speed(cv) - cv.summary.min_speed_mps;
  ClaimCheck out;
  out.claim = dt.scenario + ": less speed loss than the conventional planner";
  out.paper = "abstract; scenario of Sec. VII-B, " + figure;
  out.measured = planner_pair("v(0) − min v", loss_dt, loss_cv, "m/s") + "; " +
                 planner_pair("distance", dt.summary.distance_travelled_m,
                              cv.summary.distance_travelled_m, "m") +
                 "; conventional collisions " + std::to_string(cv.summary.collisions);
  out.passed = loss_dt < loss_cv;
  return out;
}

double braking_onset_s(const RunResult& run, double merge_s_m) {
  for (const Tick& t : run.ticks) {
    if (t.accel_mps2 < -kClaimBrakingOnset) return t.s_m - merge_s_m;
  }
  return kNaN;
}

ClaimCheck fov_claim(const std::vector<const RunResult*>& runs, const std::vector<double>& ranges,
                     double merge_s_m) {
  ClaimCheck out;
  out.claim =
      "limited field of view: a longer sensor range gives earlier and gentler deceleration "
      "(monotone)";
  out.paper = "Sec. VII-A, Fig. 8";
  bool ok = !runs.empty() && runs.size() == ranges.size();
  double prev_onset = kNaN, prev_decel = kNaN;
  for (size_t i = 0; i < runs.size() && i < ranges.size(); ++i) {
    const double onset = braking_onset_s(*runs[i], merge_s_m);
    const double decel = runs[i]->summary.max_decel_mps2;
    out.measured += (i ? "; " : "") + plot::format_number(ranges[i], 4) + " m: onset " +
                    plot::format_fixed(onset, 1) + " m, max decel " + f2(decel) + " m/s²";
    if (!std::isfinite(onset)) ok = false;
    if (i > 0) {
      if (std::isfinite(onset) && std::isfinite(prev_onset) && onset > prev_onset) ok = false;
      if (decel > prev_decel + kClaimDecelTolerance) ok = false;
    }
    prev_onset = onset;
    prev_decel = decel;
  }
  out.passed = ok;
  return out;
}

ClaimCheck right_of_way_proceeds_claim(const RunResult& dt, double merge_s_m) {
  int kept = 0;
  double first = kNaN, last = kNaN;
  for (size_t i = 0; i < dt.steps.size() && i < dt.contexts.size(); ++i) {
    const PlannerStep& p = dt.steps[i];
    if (!p.scene.yield_stop_s) continue;
    if (dt.contexts[i].ego_s_m >= merge_s_m) continue;
    double w = 0.0;
    for (const ManeuverBranch& b : p.scene.maneuvers) {
      if (b.name == "yield") w = b.weight;
    }
    if (w <= 0.0) continue;
    ++kept;
    if (std::isnan(first)) first = p.time_s;
    last = p.time_s;
  }
  const double end_s = dt.ticks.empty() ? kNaN : dt.ticks.back().s_m;
  ClaimCheck out;
  out.claim = dt.scenario + ": proceeds while keeping a yield option";
  out.paper = "Sec. VII-D";
  out.measured = "yield constraint with weight > 0 on " + std::to_string(kept) +
                 " replans before the merge point (t = " + plot::format_fixed(first, 1) + "–" +
                 plot::format_fixed(last, 1) + " s); final s − s_MP " +
                 plot::format_fixed(end_s - merge_s_m, 1) + " m; min speed " +
                 f2(dt.summary.min_speed_mps) + " m/s; collisions " +
                 std::to_string(dt.summary.collisions);
  out.passed = kept > 0 && end_s > merge_s_m && dt.summary.collisions == 0;
  return out;
}

ClaimCheck right_of_way_comfort_claim(const RunResult& dt, const RunResult& cv) {
  const RunSummary& d = dt.summary;
  const RunSummary& c = cv.summary;
  ClaimCheck out;
  out.claim = dt.scenario + ": more comfortable than the conventional planner";
  out.paper = "abstract, Sec. VII-D";
  out.measured = planner_pair("max decel", d.max_decel_mps2, c.max_decel_mps2, "m/s²") + "; " +
                 planner_pair("min speed", d.min_speed_mps, c.min_speed_mps, "m/s") + "; " +
                 planner_pair("max |jerk|", d.max_abs_jerk_mps3, c.max_abs_jerk_mps3, "m/s³");
  out.passed = d.max_decel_mps2 < c.max_decel_mps2;
  return out;
}

ClaimCheck table2_claim(const std::vector<BenchRow>& rows) {
  std::map<std::string, std::pair<double, double>> by_scenario;  // kinematic, dynamic avg [ms]
  std::vector<std::string> order;
  for (const BenchRow& r : rows) {
    if (r.bench.label != "table2") continue;
    if (!by_scenario.count(r.bench.scenario)) {
      by_scenario[r.bench.scenario] = {kNaN, kNaN};
      order.push_back(r.bench.scenario);
    }
    if (r.bench.model == "kinematic") by_scenario[r.bench.scenario].first = r.avg_ms;
    if (r.bench.model == "dynamic") by_scenario[r.bench.scenario].second = r.avg_ms;
  }
  ClaimCheck out;
  out.claim = "Table II: the dynamic model costs about twice the kinematic one";
  out.paper = "Table II, tab:cpu_times (ratios 2.17 / 2.17 / 2.17)";
  bool ok = !order.empty();
  for (size_t i = 0; i < order.size(); ++i) {
    const auto [kin, dyn] = by_scenario[order[i]];
    const double ratio = dyn / kin;
    out.measured +=
        (i ? "; " : "") + order[i] + " " + f2(dyn) + " / " + f2(kin) + " ms = " + f2(ratio);
    if (!(ratio >= kClaimRatioLow && ratio <= kClaimRatioHigh)) ok = false;
  }
  if (order.empty()) out.measured = "no Table II rows";
  out.measured += " (about twice: within [" + plot::format_number(kClaimRatioLow, 3) + ", " +
                  plot::format_number(kClaimRatioHigh, 3) + "]; wall clock, machine shared)";
  out.passed = ok;
  return out;
}

}  // namespace dtmpc
