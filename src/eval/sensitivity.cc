// The sensitivity study (dtmpc/eval/sensitivity.h).

#include "dtmpc/eval/sensitivity.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "dtmpc/commonroad/import.h"
#include "dtmpc/core/percentile.h"
#include "dtmpc/io/atomic_file.h"
#include "dtmpc/io/strict_json.h"
#include "dtmpc/plot/figure.h"
#include "dtmpc/plot/format.h"
#include "dtmpc/plot/palette.h"
#include "dtmpc/plot/table.h"

namespace dtmpc {
namespace {

using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<std::string> strings(const json& j, const std::string& file,
                                 const std::string& pointer) {
  if (!j.is_array()) internal::fail(file, pointer, "must be an array of strings");
  std::vector<std::string> out;
  for (size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_string() || j[i].get<std::string>().empty()) {
      internal::fail(file, internal::pointer_child(pointer, i), "must be a non-empty string");
    }
    out.push_back(j[i].get<std::string>());
  }
  return out;
}

/// Median of the finite values (NaN: none).
double finite_median(const std::vector<double>& v) { return median(finite_values(v)); }

std::string f2(double v) { return std::isfinite(v) ? plot::format_fixed(v, 2) : "—"; }

json outcome_json(const SensitivityOutcome& o) {
  return {{"max_decel_mps2", o.max_decel_mps2},           {"min_speed_mps", o.min_speed_mps},
          {"min_chance_margin_m", o.min_chance_margin_m}, {"collisions", o.collisions},
          {"fallback_ticks", o.fallback_ticks},           {"solver_failures", o.solver_failures}};
}

}  // namespace

SensitivitySpec read_sensitivity_spec(const std::string& file) {
  const json doc = read_json_file(file);
  internal::check_keys(doc, file, "", {"scenarios", "seeds", "set", "cells"});
  SensitivitySpec s;
  if (!doc.contains("scenarios")) internal::fail(file, "/scenarios", "is required");
  s.scenarios = strings(doc.at("scenarios"), file, "/scenarios");
  if (s.scenarios.empty()) internal::fail(file, "/scenarios", "needs at least one scenario");
  if (doc.contains("seeds")) {
    const json& n = doc.at("seeds");
    if (!n.is_number_integer() || n.get<int>() < 1 || n.get<int>() > kMaxSensitivitySeeds) {
      internal::fail(file, "/seeds",
                     "must be an integer in [1, " + std::to_string(kMaxSensitivitySeeds) + "]");
    }
    s.seeds = n.get<int>();
  }
  if (doc.contains("set")) s.set = strings(doc.at("set"), file, "/set");
  if (!doc.contains("cells")) internal::fail(file, "/cells", "is required");
  const json& cells = doc.at("cells");
  if (!cells.is_array() || cells.empty()) {
    internal::fail(file, "/cells", "must be a non-empty array");
  }
  std::set<std::string> labels;
  for (size_t i = 0; i < cells.size(); ++i) {
    const std::string p = internal::pointer_child("/cells", i);
    internal::check_keys(cells[i], file, p, {"label", "set"});
    SensitivityCell c;
    if (!cells[i].contains("label") || !cells[i].at("label").is_string() ||
        cells[i].at("label").get<std::string>().empty()) {
      internal::fail(file, p + "/label", "is required: a non-empty string");
    }
    c.label = cells[i].at("label").get<std::string>();
    if (!labels.insert(c.label).second) {
      internal::fail(file, p + "/label", "duplicate label " + c.label);
    }
    if (cells[i].contains("set")) c.set = strings(cells[i].at("set"), file, p + "/set");
    s.cells.push_back(std::move(c));
  }
  return s;
}

std::vector<std::string> sensitivity_overrides(const SensitivitySpec& spec,
                                               const SensitivityCell& cell,
                                               const std::string& planner, int seed) {
  std::vector<std::string> o = spec.set;
  o.insert(o.end(), cell.set.begin(), cell.set.end());
  o.push_back("loop.planner=" + planner);
  o.push_back("sensor.seed=" + std::to_string(seed));
  return o;
}

void check_sensitivity_spec(const SensitivitySpec& spec) {
  for (const std::string& sc : spec.scenarios) {
    for (const SensitivityCell& c : spec.cells) {
      commonroad::load_any_scenario(sc, sensitivity_overrides(spec, c, "dt", 1));
    }
  }
}

SensitivityOutcome sensitivity_outcome(const RunSummary& s) {
  return {s.max_decel_mps2, s.min_speed_mps,  s.min_chance_margin_m,
          s.collisions,     s.fallback_steps, s.solver_failures};
}

SensitivityCellSummary summarize_sensitivity_cell(const SensitivityCellResult& r) {
  if (r.dt.size() != r.conventional.size()) {
    throw std::invalid_argument("summarize_sensitivity_cell: " + std::to_string(r.dt.size()) +
                                " DT runs but " + std::to_string(r.conventional.size()) +
                                " conventional runs");
  }
  std::vector<double> d_decel, c_decel, diff, d_v, c_v, dv;
  SensitivityCellSummary out;
  out.seeds = static_cast<int>(r.dt.size());
  for (size_t s = 0; s < r.dt.size(); ++s) {
    const SensitivityOutcome& a = r.dt[s];
    const SensitivityOutcome& b = r.conventional[s];
    d_decel.push_back(a.max_decel_mps2);
    c_decel.push_back(b.max_decel_mps2);
    diff.push_back(a.max_decel_mps2 - b.max_decel_mps2);
    d_v.push_back(a.min_speed_mps);
    c_v.push_back(b.min_speed_mps);
    dv.push_back(a.min_speed_mps - b.min_speed_mps);
    out.seeds_dt_decelerates_less += a.max_decel_mps2 < b.max_decel_mps2 ? 1 : 0;
    out.collisions_dt += a.collisions;
    out.collisions_conventional += b.collisions;
    out.fallback_dt += a.fallback_ticks;
    out.fallback_conventional += b.fallback_ticks;
  }
  const auto [lo, hi] = std::minmax_element(diff.begin(), diff.end());
  out.dt_max_decel_median = finite_median(d_decel);
  out.conventional_max_decel_median = finite_median(c_decel);
  out.delta_max_decel_median = finite_median(diff);
  out.delta_max_decel_min = diff.empty() ? kNaN : *lo;
  out.delta_max_decel_max = diff.empty() ? kNaN : *hi;
  out.dt_min_speed_median = finite_median(d_v);
  out.conventional_min_speed_median = finite_median(c_v);
  out.delta_min_speed_median = finite_median(dv);
  return out;
}

SensitivityReport sensitivity_report(const std::string& scenario, const SensitivitySpec& spec,
                                     const std::vector<SensitivityCellResult>& results,
                                     const std::string& command) {
  if (results.size() > spec.cells.size()) {
    throw std::invalid_argument("sensitivity_report: more results than cells");
  }
  SensitivityReport report;
  report.stem = std::filesystem::path(scenario).stem().string();
  json records = json::array();
  plot::Table t({"#", "cell", "set", "DT max decel [m/s²]", "conv. max decel [m/s²]",
                 "Δ max decel, median [min, max]", "seeds DT < conv.", "DT min v [m/s]",
                 "conv. min v [m/s]", "Δ min v, median", "collisions DT / conv.",
                 "fallback ticks DT / conv."});
  plot::Figure fig;
  fig.set_title(report.stem + ": DT-MPC − conventional, max deceleration per seed")
      .set_x_label("cell (table row #)")
      .set_y_label("Δ max decel", "m/s²")
      .set_x_range(-0.5, static_cast<double>(results.size()) - 0.5)
      .set_legend(plot::LegendPosition::kTopRight);
  // Separated by NaN, so only the markers are drawn.
  plot::Series dots{.label = "one seed",
                    .color = std::string(plot::okabe_ito::kBlue),
                    .width = 1.0,
                    .markers = true};
  plot::Series medians{.label = "median",
                       .color = std::string(plot::okabe_ito::kVermillion),
                       .width = 2.0,
                       .markers = true};
  for (size_t c = 0; c < results.size(); ++c) {
    const SensitivityCellResult& r = results[c];
    const SensitivityCellSummary m = summarize_sensitivity_cell(r);
    for (size_t s = 0; s < r.dt.size(); ++s) {
      const SensitivityOutcome& a = r.dt[s];
      const SensitivityOutcome& b = r.conventional[s];
      dots.x.push_back(static_cast<double>(c));
      dots.y.push_back(a.max_decel_mps2 - b.max_decel_mps2);
      dots.x.push_back(kNaN);
      dots.y.push_back(kNaN);
      records.push_back({{"cell", spec.cells[c].label},
                         {"seed", s + 1},
                         {"dt", outcome_json(a)},
                         {"conventional", outcome_json(b)}});
    }
    medians.x.push_back(static_cast<double>(c));
    medians.y.push_back(m.delta_max_decel_median);
    std::string set;
    for (const std::string& s : spec.cells[c].set) set += (set.empty() ? "" : ", ") + s;
    t.add_row({std::to_string(c), spec.cells[c].label, set.empty() ? "—" : "`" + set + "`",
               f2(m.dt_max_decel_median), f2(m.conventional_max_decel_median),
               f2(m.delta_max_decel_median) + " [" + f2(m.delta_max_decel_min) + ", " +
                   f2(m.delta_max_decel_max) + "]",
               std::to_string(m.seeds_dt_decelerates_less) + " / " + std::to_string(m.seeds),
               f2(m.dt_min_speed_median), f2(m.conventional_min_speed_median),
               f2(m.delta_min_speed_median),
               std::to_string(m.collisions_dt) + " / " + std::to_string(m.collisions_conventional),
               std::to_string(m.fallback_dt) + " / " + std::to_string(m.fallback_conventional)});
  }
  fig.add_horizontal_line(0.0, "no difference");
  fig.add_line(std::move(dots));
  fig.add_line(std::move(medians));
  std::string md = (results.size() < spec.cells.size()
                        ? "**Partial: " + std::to_string(results.size()) + " of " +
                              std::to_string(spec.cells.size()) + " cells done.** "
                        : std::string()) +
                   "Scenario `" + scenario + "`, " + std::to_string(spec.seeds) +
                   " seeds per cell (sensor.seed = 1.." + std::to_string(spec.seeds) +
                   "), produced by `" + command + "`. Every run also has `";
  for (size_t i = 0; i < spec.set.size(); ++i) md += (i ? ", " : "") + spec.set[i];
  md +=
      "`. Δ = DT-MPC − conventional on the same seed; negative Δ max decel and positive Δ min "
      "v favour DT-MPC.\n\n" +
      t.to_markdown();
  report.json =
      json({{"scenario", scenario}, {"command", command}, {"runs", records}}).dump(1) + "\n";
  report.markdown = std::move(md);
  report.svg = fig.to_svg(720, 420);
  return report;
}

void write_sensitivity_report(const std::string& out_dir, const SensitivityReport& report) {
  const std::filesystem::path dir(out_dir);
  write_file_atomically((dir / (report.stem + ".json")).string(), report.json);
  write_file_atomically((dir / (report.stem + ".md")).string(), report.markdown);
  plot::write_svg_atomically((dir / (report.stem + ".svg")).string(), report.svg);
}

void run_sensitivity(const SensitivitySpec& spec, const std::string& out_dir,
                     const std::string& command, const SensitivityProgress& progress) {
  const int total = static_cast<int>(spec.scenarios.size() * spec.cells.size()) * spec.seeds * 2;
  int done = 0;
  for (const std::string& sc : spec.scenarios) {
    std::vector<SensitivityCellResult> results(spec.cells.size());
    for (size_t c = 0; c < spec.cells.size(); ++c) {
      for (int seed = 1; seed <= spec.seeds; ++seed) {
        for (const char* planner : {"dt", "conventional"}) {
          const RunResult r = run_closed_loop(commonroad::load_any_scenario(
              sc, sensitivity_overrides(spec, spec.cells[c], planner, seed)));
          (std::string(planner) == "dt" ? results[c].dt : results[c].conventional)
              .push_back(sensitivity_outcome(r.summary));
          ++done;
        }
        if (progress.on_seed) {
          progress.on_seed(done, total, sc, spec.cells[c], seed, results[c].dt.back(),
                           results[c].conventional.back());
        }
      }
      // The cells done so far, rewritten after each: a study stopped early keeps them.
      write_sensitivity_report(
          out_dir, sensitivity_report(
                       sc, spec,
                       std::vector<SensitivityCellResult>(results.begin(), results.begin() + c + 1),
                       command));
      if (progress.on_written) {
        progress.on_written(sc, static_cast<int>(c) + 1, static_cast<int>(spec.cells.size()));
      }
    }
  }
}

}  // namespace dtmpc
