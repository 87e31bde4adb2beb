// The backend comparison's Markdown tables (dtmpc/eval/compare_tables.h).

#include "dtmpc/eval/compare_tables.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "dtmpc/plot/format.h"
#include "dtmpc/plot/table.h"

namespace dtmpc {
namespace {

std::string fmt(double v, int decimals) {
  return std::isfinite(v) ? plot::format_fixed(v, decimals) : "n/a";
}

std::string sci(double v) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream o;
  o << std::scientific << std::setprecision(1) << v;
  return o.str();
}

/// "a / b / c".
template <typename T, typename F>
std::string slashed(const std::vector<T>& items, F cell) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) out += (i ? " / " : "") + cell(items[i]);
  return out;
}

std::string milliseconds(double seconds) {
  std::ostringstream o;
  o << seconds * 1e3;
  return o.str();
}

}  // namespace

std::string instance_table(const CompareResults& results) {
  plot::Table t({"N", "backend", "transcription n x m", "status", "time ms", "iterations",
                 "ms / iteration", "cost", "max violation", "min chance margin m",
                 "min clearance m"});
  for (const InstanceResult& r : results.instances) {
    const SolveSummary& s = r.step.summary;
    const OcpEvaluation& e = r.step.evaluation;
    const double per_iteration =
        s.iterations > 0 ? s.wall_time_s * 1e3 / s.iterations : std::nan("");
    t.add_row({std::to_string(r.num_steps), r.backend,
               std::to_string(r.num_variables) + " x " + std::to_string(r.num_constraints),
               std::string(to_string(s.status)), fmt(s.wall_time_s * 1e3, 1),
               std::to_string(s.iterations), fmt(per_iteration, 2), fmt(e.total_cost, 2),
               sci(e.max_violation_overall()), fmt(e.min_chance_margin_m, 2),
               fmt(r.step.min_clearance_m, 2)});
  }
  return t.to_markdown();
}

std::string growth_table(const CompareRequest& request, const CompareResults& results) {
  if (results.growth.empty()) return "";
  plot::Table t(
      {"backend", "variables n", "time ms", "ms / iteration", "p (time)", "p (ms / iteration)"});
  for (const GrowthRow& g : results.growth) {
    t.add_row(
        {g.backend,
         slashed(g.points, [](const GrowthPoint& q) { return std::to_string(q.num_variables); }),
         slashed(g.points,
                 [](const GrowthPoint& q) {
                   return fmt(q.time_ms, 1) + (q.usable ? "" : " (" + q.status + ")");
                 }),
         slashed(g.points, [](const GrowthPoint& q) { return fmt(q.ms_per_iteration, 2); }),
         fmt(g.exponent_time, 2), fmt(g.exponent_per_iteration, 2)});
  }
  const std::vector<int>& h = request.horizons;
  return "Growth with the horizon (single instance, N = " +
         slashed(h, [](int N) { return std::to_string(N); }) +
         "; p: exponent of t ~ N^p from N = " + std::to_string(h.front()) + " to " +
         std::to_string(h.back()) + ", total time only when both solves are usable):\n\n" +
         t.to_markdown();
}

std::string loop_table(const CompareRequest& request, const CompareResults& results) {
  if (results.loops.empty()) return "";
  plot::Table t({"backend", "solve ms median / max", "iterations median", "cost median",
                 "max violation", "min chance margin m", "min clearance m", "collisions",
                 "failed replans", "deadline misses", "fallback ticks", "distance m", "safe"});
  for (const LoopResult& r : results.loops) {
    const RunSummary& s = r.summary;
    t.add_row({r.backend, fmt(s.solve_ms_median, 1) + " / " + fmt(s.solve_ms_max, 1),
               fmt(s.iterations_median, 0), fmt(r.cost_median, 2), sci(r.max_violation),
               fmt(s.min_chance_margin_m, 2), fmt(s.min_clearance_m, 2),
               std::to_string(s.collisions),
               std::to_string(s.solver_failures) + " / " + std::to_string(s.replans),
               std::to_string(s.deadline_misses), std::to_string(s.fallback_steps),
               fmt(s.distance_travelled_m, 1), r.safe ? "yes" : "no"});
  }
  std::ostringstream caption;
  caption << "Closed loop (" << request.scenario.config.loop.duration_s << " s, budget "
          << milliseconds(request.scenario.config.solver.time_budget_s) << " ms per replan):\n\n";
  return caption.str() + t.to_markdown();
}

std::string compare_tables_markdown(const CompareRequest& request, const CompareResults& results) {
  std::string out =
      "\nSingle instance (first replan, same problem and initial guess; evaluator numbers):\n\n" +
      instance_table(results);
  for (const std::string& table : {growth_table(request, results), loop_table(request, results)}) {
    if (!table.empty()) out += "\n" + table;
  }
  return out;
}

}  // namespace dtmpc
