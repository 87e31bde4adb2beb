// The replanning-time tables (bench_tables.h) and the reader of the JSON
// that `dtmpc bench --json` writes.

#include "dtmpc/results/bench_tables.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>
#include <utility>

#include "dtmpc/plot/format.h"
#include "dtmpc/plot/table.h"

#include "markdown_cells.h"

namespace dtmpc {
namespace {

using plot::Table;
using results::fixed;
using results::percent;

const char* const kTable2Models[] = {"point_mass", "kinematic", "linear_kinematic", "dynamic"};
const char* const kTable2ModelNames[] = {"Point Mass", "Kinematic", "Linear Kin.", "Dynamic"};
const char* const kTable2Scenarios[] = {"s_shape_free", "s_shape_two_groups",
                                        "corner_180_two_groups"};
const char* const kTable2ScenarioNames[] = {"S-Shaped (free)", "S-Shaped", "180° Corner"};

const BenchRow* find_table2(const std::vector<BenchRow>& rows, const std::string& model,
                            const std::string& scenario) {
  for (const BenchRow& r : rows) {
    if (r.bench.label == "table2" && r.bench.model == model && r.bench.scenario == scenario) {
      return &r;
    }
  }
  return nullptr;
}

// The member `key` of rows[i]; throws naming the row and key when it is
// missing or `is_type` does not hold ("expected a <what>").
const nlohmann::json& member_at(const nlohmann::json& row, size_t i, const char* key,
                                bool (nlohmann::json::*is_type)() const noexcept,
                                const char* what) {
  if (!row.contains(key)) {
    throw std::runtime_error("rows[" + std::to_string(i) + "]: missing key \"" + key + "\"");
  }
  const nlohmann::json& v = row.at(key);
  if (!(v.*is_type)()) {
    throw std::runtime_error("rows[" + std::to_string(i) + "]/" + key + ": expected a " + what +
                             ", got " + v.type_name());
  }
  return v;
}

double number_at(const nlohmann::json& row, size_t i, const char* key) {
  return member_at(row, i, key, &nlohmann::json::is_number, "number").get<double>();
}

int int_at(const nlohmann::json& row, size_t i, const char* key) {
  const double v = number_at(row, i, key);
  if (!row.at(key).is_number_integer()) {
    throw std::runtime_error("rows[" + std::to_string(i) + "]/" + key +
                             ": expected an integer, got " + plot::format_number(v, 17));
  }
  return row.at(key).get<int>();
}

std::string string_at(const nlohmann::json& row, size_t i, const char* key) {
  return member_at(row, i, key, &nlohmann::json::is_string, "string").get<std::string>();
}

}  // namespace

std::vector<BenchRow> bench_rows_from_json(const nlohmann::json& document) {
  if (!document.is_object() || !document.contains("rows")) {
    throw std::runtime_error("expected an object with \"rows\" (as `dtmpc bench --json` writes)");
  }
  const nlohmann::json& rows = document.at("rows");
  if (!rows.is_array()) throw std::runtime_error("\"rows\" is not an array");
  std::vector<BenchRow> out;
  for (size_t i = 0; i < rows.size(); ++i) {
    const nlohmann::json& j = rows[i];
    if (!j.is_object()) throw std::runtime_error("rows[" + std::to_string(i) + "]: not an object");
    BenchRow r;
    r.bench.label = string_at(j, i, "label");
    r.bench.scenario = string_at(j, i, "scenario");
    r.bench.model = string_at(j, i, "model");
    r.bench.solver = string_at(j, i, "solver");
    r.bench.num_steps = int_at(j, i, "N");
    r.objects = int_at(j, i, "objects");
    r.replans = int_at(j, i, "replans");
    r.variables = int_at(j, i, "variables");
    r.constraints = int_at(j, i, "constraints");
    r.median_ms = number_at(j, i, "median_ms");
    r.avg_ms = number_at(j, i, "avg_ms");
    r.p95_ms = number_at(j, i, "p95_ms");
    r.max_ms = number_at(j, i, "max_ms");
    r.cold_ms = number_at(j, i, "cold_ms");
    r.iterations_median = number_at(j, i, "iterations_median");
    r.derivative_share = number_at(j, i, "derivative_share");
    r.function_share = number_at(j, i, "function_share");
    r.linear_solver_share = number_at(j, i, "linear_solver_share");
    r.kkt_factorizations_per_iteration = number_at(j, i, "kkt_factorizations_per_iteration");
    r.kkt_solves_per_iteration = number_at(j, i, "kkt_solves_per_iteration");
    // The backend-comparison keys are optional (their defaults when absent).
    if (j.contains("maneuvers")) r.bench.maneuvers = int_at(j, i, "maneuvers");
    if (j.contains("maneuvers_max")) r.maneuvers_max = int_at(j, i, "maneuvers_max");
    if (j.contains("setup_ms")) r.setup_ms = number_at(j, i, "setup_ms");
    if (j.contains("derivative_ms")) r.derivative_ms = number_at(j, i, "derivative_ms");
    if (j.contains("linear_algebra_ms")) r.linear_algebra_ms = number_at(j, i, "linear_algebra_ms");
    if (j.contains("restorations")) r.restorations = int_at(j, i, "restorations");
    r.over_t_pin = int_at(j, i, "over_t_pin");
    r.failures = int_at(j, i, "failures");
    r.collisions = int_at(j, i, "collisions");
    out.push_back(std::move(r));
  }
  return out;
}

std::string table2_markdown(const std::vector<BenchRow>& rows) {
  if (std::none_of(rows.begin(), rows.end(),
                   [](const BenchRow& r) { return r.bench.label == "table2"; })) {
    return "No Table II rows (label `table2`) in the benchmark data; `dtmpc bench` without "
           "`--only scaling` produces them.\n";
  }
  std::vector<std::string> head = {"Model"};
  std::vector<std::string> head2 = {"Model"};
  for (const char* s : kTable2ScenarioNames) {
    head.push_back(std::string(s) + " avg");
    head.push_back(std::string(s) + " max");
    head2.push_back(std::string(s) + " median");
    head2.push_back(std::string(s) + " iters");
  }
  Table times(head), medians(head2);
  for (size_t m = 0; m < std::size(kTable2Models); ++m) {
    std::vector<std::string> a = {kTable2ModelNames[m]}, b = {kTable2ModelNames[m]};
    for (const char* sc : kTable2Scenarios) {
      const BenchRow* r = find_table2(rows, kTable2Models[m], sc);
      a.push_back(r ? fixed(r->avg_ms, 2) : "—");
      a.push_back(r ? fixed(r->max_ms, 2) : "—");
      b.push_back(r ? fixed(r->median_ms, 2) : "—");
      b.push_back(r ? fixed(r->iterations_median, 0) : "—");
    }
    times.add_row(a);
    medians.add_row(b);
  }
  std::string md = "Solver times [ms] per warm replan (paper layout):\n\n" + times.to_markdown();
  md += "\nMedians [ms] and median Ipopt iterations of the same runs:\n\n" + medians.to_markdown();
  // Detail: failures, replans over t_pin and time shares.
  Table detail({"scenario", "model", "N", "variables", "replans", "cold [ms]", "p95 [ms]",
                "> t_pin", "failures", "deriv %", "MUMPS %"});
  for (const BenchRow& r : rows) {
    if (r.bench.label != "table2") continue;
    detail.add_row({r.bench.scenario, r.bench.model, std::to_string(r.bench.num_steps),
                    std::to_string(r.variables), std::to_string(r.replans), fixed(r.cold_ms, 1),
                    fixed(r.p95_ms, 1), std::to_string(r.over_t_pin), std::to_string(r.failures),
                    percent(r.derivative_share), percent(r.linear_solver_share)});
  }
  if (detail.rows() > 0) {
    md +=
        "\nPer case: NLP size, cold solve, replans slower than t_pin = k t_s, failed replans "
        "and the share of the solve time in derivative callbacks and in MUMPS:\n\n" +
        detail.to_markdown();
  }
  return md;
}

std::string scaling_markdown(const std::vector<BenchRow>& rows) {
  Table t({"case", "scenario", "N", "objects", "variables", "constraints", "median [ms]",
           "avg [ms]", "max [ms]", "iters", "> t_pin", "failures"});
  for (const BenchRow& r : rows) {
    if (r.bench.label == "table2" || r.bench.label.rfind("backends_", 0) == 0) continue;
    t.add_row({r.bench.label, r.bench.scenario, std::to_string(r.bench.num_steps),
               std::to_string(r.objects), std::to_string(r.variables),
               std::to_string(r.constraints), fixed(r.median_ms, 1), fixed(r.avg_ms, 1),
               fixed(r.max_ms, 1), fixed(r.iterations_median, 0), std::to_string(r.over_t_pin),
               std::to_string(r.failures)});
  }
  return t.rows() == 0 ? std::string() : t.to_markdown();
}

namespace {

const BenchRow* find_backend_row(const std::vector<BenchRow>& rows, const std::string& label,
                                 const std::string& scenario, const std::string& solver, int n,
                                 int m) {
  for (const BenchRow& r : rows) {
    if (r.bench.label == label && r.bench.scenario == scenario && r.bench.solver == solver &&
        r.bench.num_steps == n && r.bench.maneuvers == m) {
      return &r;
    }
  }
  return nullptr;
}

/// The factor per doubling of x between two rows: (t1 / t0)^(1 / log2(x1 / x0)).
double per_doubling(double t0, double t1, double x0, double x1) {
  if (!(t0 > 0.0) || !(t1 > 0.0) || !(x1 > x0)) return NAN;
  return std::pow(t1 / t0, 1.0 / std::log2(x1 / x0));
}

std::string ms_or_dash(double v, int decimals) { return v < 0.0 ? "—" : fixed(v, decimals); }

/// One growth table: per x (N or M) both backends' median and max, their
/// ratio and each backend's factor per doubling from the previous x.
std::string growth_table(const std::vector<BenchRow>& rows, const std::string& label,
                         const char* x_name, bool x_is_n) {
  Table t({x_name, "variables", "Ipopt median [ms]", "riccati_ipm median [ms]", "ratio",
           "Ipopt max [ms]", "riccati_ipm max [ms]", "Ipopt x/doubling", "riccati_ipm x/doubling",
           "Ipopt iters", "riccati_ipm iters"});
  std::vector<std::pair<int, int>> xs;  // (N, M) in row order
  for (const BenchRow& r : rows) {
    if (r.bench.label != label) continue;
    const std::pair<int, int> key{r.bench.num_steps, r.bench.maneuvers};
    if (std::find(xs.begin(), xs.end(), key) == xs.end()) xs.push_back(key);
  }
  const BenchRow* prev_i = nullptr;
  const BenchRow* prev_r = nullptr;
  double prev_x = 0.0;
  for (const auto& [n, m] : xs) {
    const BenchRow* ri = find_backend_row(rows, label, "s_shape_two_groups", "ipopt", n, m);
    const BenchRow* rr = find_backend_row(rows, label, "s_shape_two_groups", "riccati_ipm", n, m);
    const double x = x_is_n ? n : m;
    auto cell = [](const BenchRow* r, double BenchRow::*f, int d) {
      return r ? fixed(r->*f, d) : std::string("—");
    };
    const double ratio = ri && rr && ri->median_ms > 0.0 ? rr->median_ms / ri->median_ms : NAN;
    t.add_row(
        {x_is_n ? std::to_string(n) : std::to_string(m),
         rr ? std::to_string(rr->variables) : (ri ? std::to_string(ri->variables) : "—"),
         cell(ri, &BenchRow::median_ms, 2), cell(rr, &BenchRow::median_ms, 2), fixed(ratio, 2),
         cell(ri, &BenchRow::max_ms, 1), cell(rr, &BenchRow::max_ms, 1),
         prev_i && ri ? fixed(per_doubling(prev_i->median_ms, ri->median_ms, prev_x, x), 2) : "—",
         prev_r && rr ? fixed(per_doubling(prev_r->median_ms, rr->median_ms, prev_x, x), 2) : "—",
         cell(ri, &BenchRow::iterations_median, 0), cell(rr, &BenchRow::iterations_median, 0)});
    prev_i = ri;
    prev_r = rr;
    prev_x = x;
  }
  return t.rows() == 0 ? std::string() : t.to_markdown();
}

}  // namespace

std::string backend_comparison_markdown(const std::vector<BenchRow>& rows) {
  std::string md;
  Table pair({"scenario", "backend", "replans", "median [ms]", "max [ms]", "ratio to Ipopt",
              "iters", "setup [ms]", "derivatives [ms]", "linear algebra [ms]", "rest [ms]",
              "fact/it", "failures", "restoration", "collisions"});
  for (const BenchRow& r : rows) {
    if (r.bench.label != "backends_pair") continue;
    const BenchRow* ipopt = find_backend_row(rows, r.bench.label, r.bench.scenario, "ipopt",
                                             r.bench.num_steps, r.bench.maneuvers);
    const double ratio = ipopt && ipopt->median_ms > 0.0 ? r.median_ms / ipopt->median_ms : NAN;
    const double rest =
        r.avg_ms - r.setup_ms - r.derivative_ms - std::max(0.0, r.linear_algebra_ms);
    pair.add_row({r.bench.scenario, r.bench.solver, std::to_string(r.replans),
                  fixed(r.median_ms, 2), fixed(r.max_ms, 1), fixed(ratio, 2),
                  fixed(r.iterations_median, 0), fixed(r.setup_ms, 2), fixed(r.derivative_ms, 2),
                  ms_or_dash(r.linear_algebra_ms, 2), fixed(rest, 2),
                  fixed(r.kkt_factorizations_per_iteration, 2), std::to_string(r.failures),
                  std::to_string(r.restorations), std::to_string(r.collisions)});
  }
  if (pair.rows() > 0) {
    md +=
        "Kinematic model, M = 2, N = 60, closed loop: warm replans (the first, cold one "
        "excluded). Median and max of the whole replan (setup and solve); setup, derivatives, "
        "linear algebra and the rest are means per replan (rest: the backend's own work "
        "outside derivatives and linear algebra, and the objective and constraint values); "
        "ratio: this backend's median over Ipopt's in the same run.\n\n" +
        pair.to_markdown() + "\n";
  }
  const std::string by_n = growth_table(rows, "backends_growth_N", "N", true);
  if (!by_n.empty()) {
    md +=
        "Growth in the horizon N (kinematic, s_shape_two_groups, M = 2): medians per warm "
        "replan and the factor per doubling of N from the row above.\n\n" +
        by_n + "\n";
  }
  const std::string by_m = growth_table(rows, "backends_growth_M", "M", false);
  if (!by_m.empty()) {
    md +=
        "Growth in the maneuver branches M (kinematic, N = 60, s_shape_two_groups with its "
        "four obstacles regrouped into M hypotheses; M = 1: all real and certain): medians per "
        "warm replan and the factor per doubling of M from the row above.\n\n" +
        by_m + "\n";
  }
  Table dyn({"scenario", "Ipopt median [ms]", "Ipopt max [ms]", "Ipopt > t_pin", "Ipopt failures",
             "riccati_ipm median [ms]", "riccati_ipm max [ms]", "riccati_ipm > t_pin",
             "riccati_ipm failures", "riccati_ipm restoration"});
  double max_i = NAN, max_r = NAN;
  for (const BenchRow& r : rows) {
    if (r.bench.label != "backends_dynamic" || r.bench.solver != "ipopt") continue;
    const BenchRow* rr = find_backend_row(rows, r.bench.label, r.bench.scenario, "riccati_ipm",
                                          r.bench.num_steps, r.bench.maneuvers);
    max_i = std::isnan(max_i) ? r.max_ms : std::max(max_i, r.max_ms);
    if (rr) max_r = std::isnan(max_r) ? rr->max_ms : std::max(max_r, rr->max_ms);
    auto count = [&](int BenchRow::*f) { return rr ? std::to_string(rr->*f) : "—"; };
    dyn.add_row({r.bench.scenario, fixed(r.median_ms, 1), fixed(r.max_ms, 1),
                 std::to_string(r.over_t_pin), std::to_string(r.failures),
                 rr ? fixed(rr->median_ms, 1) : "—", rr ? fixed(rr->max_ms, 1) : "—",
                 count(&BenchRow::over_t_pin), count(&BenchRow::failures),
                 count(&BenchRow::restorations)});
  }
  if (dyn.rows() > 0) {
    dyn.add_row(
        {"**max over scenarios**", "", fixed(max_i, 1), "", "", "", fixed(max_r, 1), "", "", ""});
    md +=
        "Dynamic model, N = 60, every shipped scenario, closed loop: warm replans against the "
        "scenario's t_pin = k t_s (200 ms; 400 ms on phantom_cleared, k = 4); > t_pin counts the "
        "replans slower than it, failures the replans without a usable solution (the planner "
        "falls back), restoration those where riccati_ipm stopped where Ipopt would have entered "
        "its restoration phase.\n\n" +
        dyn.to_markdown() + "\n";
  }
  return md;
}

}  // namespace dtmpc
