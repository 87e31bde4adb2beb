// The replanning-time tables (bench_tables.h) and the reader of the JSON
// that `dtmpc bench --json` writes.

#include "dtmpc/results/bench_tables.h"

#include <algorithm>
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
    if (r.bench.label == "table2") continue;
    t.add_row({r.bench.label, r.bench.scenario, std::to_string(r.bench.num_steps),
               std::to_string(r.objects), std::to_string(r.variables),
               std::to_string(r.constraints), fixed(r.median_ms, 1), fixed(r.avg_ms, 1),
               fixed(r.max_ms, 1), fixed(r.iterations_median, 0), std::to_string(r.over_t_pin),
               std::to_string(r.failures)});
  }
  return t.rows() == 0 ? std::string() : t.to_markdown();
}
}  // namespace dtmpc
