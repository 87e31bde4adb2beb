// dtmpc sensitivity — the DT-MPC vs conventional comparison of a scenario
// over a grid of configuration cells (one --set list each) and noise seeds
// (sensor.seed = 1..n), in the iterations budget mode unless the spec says
// otherwise: per cell the paired difference of the two planners' max
// deceleration and min speed per seed, a Markdown table and an SVG figure.
//
// Spec (JSON, strict: unknown keys and wrong types are errors naming the file
// and the JSON pointer; exit code 2, nothing is run):
//   {"scenarios": ["phantom_cleared", ...],    scenario names or paths
//    "seeds": 10,                              sensor.seed = 1..seeds (>= 1)
//    "set": ["key=value", ...],                for every run (optional)
//    "cells": [{"label": "...", "set": [...]}, ...]}   at least one
// Output in --out DIR, per scenario S: S.json (every run's numbers), S.md
// (the table), S.svg (the figure); each written atomically when S is done.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dtmpc/commonroad/import.h"
#include "dtmpc/io/atomic_file.h"
#include "dtmpc/plot/figure.h"
#include "dtmpc/plot/format.h"
#include "dtmpc/plot/palette.h"
#include "dtmpc/plot/table.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/closed_loop.h"

#include "args.h"
#include "commands.h"

namespace dtmpc::cli {
namespace {

using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// Seeds per cell at most (a spec is a study, not a campaign).
constexpr int kMaxSeeds = 1000;

struct Cell {
  std::string label;
  std::vector<std::string> set;
};

struct Spec {
  std::vector<std::string> scenarios;
  int seeds = 10;
  std::vector<std::string> set;
  std::vector<Cell> cells;
};

struct SpecError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] void fail(const std::string& file, const std::string& pointer,
                       const std::string& why) {
  throw SpecError(file + ": " + (pointer.empty() ? "/" : pointer) + ": " + why);
}

void check_keys(const json& j, const std::string& file, const std::string& pointer,
                const std::set<std::string>& known) {
  if (!j.is_object()) fail(file, pointer, "must be an object");
  for (const auto& [key, value] : j.items()) {
    if (key == "$comment") continue;
    if (!known.count(key)) fail(file, pointer + "/" + key, "unknown key");
  }
}

std::vector<std::string> strings(const json& j, const std::string& file,
                                 const std::string& pointer) {
  if (!j.is_array()) fail(file, pointer, "must be an array of strings");
  std::vector<std::string> out;
  for (size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_string() || j[i].get<std::string>().empty()) {
      fail(file, pointer + "/" + std::to_string(i), "must be a non-empty string");
    }
    out.push_back(j[i].get<std::string>());
  }
  return out;
}

Spec read_spec(const std::string& file) {
  const json doc = read_json_file(file);
  check_keys(doc, file, "", {"scenarios", "seeds", "set", "cells"});
  Spec s;
  if (!doc.contains("scenarios")) fail(file, "/scenarios", "is required");
  s.scenarios = strings(doc.at("scenarios"), file, "/scenarios");
  if (s.scenarios.empty()) fail(file, "/scenarios", "needs at least one scenario");
  if (doc.contains("seeds")) {
    const json& n = doc.at("seeds");
    if (!n.is_number_integer() || n.get<int>() < 1 || n.get<int>() > kMaxSeeds) {
      fail(file, "/seeds", "must be an integer in [1, " + std::to_string(kMaxSeeds) + "]");
    }
    s.seeds = n.get<int>();
  }
  if (doc.contains("set")) s.set = strings(doc.at("set"), file, "/set");
  if (!doc.contains("cells")) fail(file, "/cells", "is required");
  const json& cells = doc.at("cells");
  if (!cells.is_array() || cells.empty()) fail(file, "/cells", "must be a non-empty array");
  std::set<std::string> labels;
  for (size_t i = 0; i < cells.size(); ++i) {
    const std::string p = "/cells/" + std::to_string(i);
    check_keys(cells[i], file, p, {"label", "set"});
    Cell c;
    if (!cells[i].contains("label") || !cells[i].at("label").is_string() ||
        cells[i].at("label").get<std::string>().empty()) {
      fail(file, p + "/label", "is required: a non-empty string");
    }
    c.label = cells[i].at("label").get<std::string>();
    if (!labels.insert(c.label).second) fail(file, p + "/label", "duplicate label " + c.label);
    if (cells[i].contains("set")) c.set = strings(cells[i].at("set"), file, p + "/set");
    s.cells.push_back(std::move(c));
  }
  return s;
}

/// What one run contributes.
struct Outcome {
  double max_decel = kNaN, min_speed = kNaN, min_margin = kNaN;
  int collisions = 0, fallback = 0, failures = 0;
};

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string f2(double v) { return std::isfinite(v) ? plot::format_fixed(v, 2) : "—"; }

struct CellResult {
  std::vector<Outcome> dt, cv;  ///< per seed
};

void write_scenario(const std::string& out_dir, const std::string& scenario, const Spec& spec,
                    const std::vector<CellResult>& results, const std::string& command) {
  const std::string base = std::filesystem::path(scenario).stem().string();
  json records = json::array();
  plot::Table t({"#", "cell", "set", "DT max decel [m/s²]", "conv. max decel [m/s²]",
                 "Δ max decel, median [min, max]", "seeds DT < conv.", "DT min v [m/s]",
                 "conv. min v [m/s]", "Δ min v, median", "collisions DT / conv.",
                 "fallback ticks DT / conv."});
  plot::Figure fig;
  fig.set_title(base + ": DT-MPC − conventional, max deceleration per seed")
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
    const CellResult& r = results[c];
    std::vector<double> d_decel, c_decel, diff, d_v, c_v, dv;
    int better = 0, col_d = 0, col_c = 0, fb_d = 0, fb_c = 0;
    for (size_t s = 0; s < r.dt.size(); ++s) {
      const Outcome& a = r.dt[s];
      const Outcome& b = r.cv[s];
      d_decel.push_back(a.max_decel);
      c_decel.push_back(b.max_decel);
      diff.push_back(a.max_decel - b.max_decel);
      d_v.push_back(a.min_speed);
      c_v.push_back(b.min_speed);
      dv.push_back(a.min_speed - b.min_speed);
      better += a.max_decel < b.max_decel ? 1 : 0;
      col_d += a.collisions;
      col_c += b.collisions;
      fb_d += a.fallback;
      fb_c += b.fallback;
      dots.x.push_back(static_cast<double>(c));
      dots.y.push_back(a.max_decel - b.max_decel);
      dots.x.push_back(kNaN);
      dots.y.push_back(kNaN);
      records.push_back({{"cell", spec.cells[c].label},
                         {"seed", s + 1},
                         {"dt",
                          {{"max_decel_mps2", a.max_decel},
                           {"min_speed_mps", a.min_speed},
                           {"min_chance_margin_m", a.min_margin},
                           {"collisions", a.collisions},
                           {"fallback_ticks", a.fallback},
                           {"solver_failures", a.failures}}},
                         {"conventional",
                          {{"max_decel_mps2", b.max_decel},
                           {"min_speed_mps", b.min_speed},
                           {"min_chance_margin_m", b.min_margin},
                           {"collisions", b.collisions},
                           {"fallback_ticks", b.fallback},
                           {"solver_failures", b.failures}}}});
    }
    const auto [lo, hi] = std::minmax_element(diff.begin(), diff.end());
    medians.x.push_back(static_cast<double>(c));
    medians.y.push_back(median(diff));
    std::string set;
    for (const std::string& s : spec.cells[c].set) set += (set.empty() ? "" : ", ") + s;
    t.add_row({std::to_string(c), spec.cells[c].label, set.empty() ? "—" : "`" + set + "`",
               f2(median(d_decel)), f2(median(c_decel)),
               f2(median(diff)) + " [" + f2(diff.empty() ? kNaN : *lo) + ", " +
                   f2(diff.empty() ? kNaN : *hi) + "]",
               std::to_string(better) + " / " + std::to_string(r.dt.size()), f2(median(d_v)),
               f2(median(c_v)), f2(median(dv)),
               std::to_string(col_d) + " / " + std::to_string(col_c),
               std::to_string(fb_d) + " / " + std::to_string(fb_c)});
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
  const std::filesystem::path dir(out_dir);
  write_file_atomically(
      (dir / (base + ".json")).string(),
      json({{"scenario", scenario}, {"command", command}, {"runs", records}}).dump(1) + "\n");
  write_file_atomically((dir / (base + ".md")).string(), md);
  plot::write_svg_atomically((dir / (base + ".svg")).string(), fig.to_svg(720, 420));
}

}  // namespace

int sensitivity_command(int argc, char** argv, int first) {
  ArgParser p("sensitivity",
              "Compare DT-MPC with the conventional planner on each scenario of SPEC over its\n"
              "configuration cells and noise seeds (docs/paper-fidelity.md): per cell the\n"
              "paired differences of max deceleration and min speed, as OUT/<scenario>.md\n"
              "(table), .svg (figure) and .json (every run). Runs one at a time; progress on\n"
              "stderr.");
  p.positional("SPEC", "study spec (JSON; see src/cli/sensitivity.cc)", true);
  p.option("out", "DIR", "output directory (created)", "sensitivity");
  p.option("scenario", "NAME", "run only this scenario of the spec (e.g. one process per core)");
  p.flag("quiet", "no progress output");
  if (!p.parse(argc, argv, first)) return 0;
  const std::string spec_file = p.get("SPEC");
  Spec spec;
  try {
    spec = read_spec(spec_file);
  } catch (const std::exception& e) {
    std::cerr << "dtmpc sensitivity: " << e.what() << "\n";
    return 2;
  }
  if (const auto only = p.maybe("scenario")) {
    if (std::find(spec.scenarios.begin(), spec.scenarios.end(), *only) == spec.scenarios.end()) {
      std::cerr << "dtmpc sensitivity: --scenario " << *only << " is not in " << spec_file << "\n";
      return 2;
    }
    spec.scenarios = {*only};
  }
  const std::string out_dir = p.get("out");
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) {
    std::cerr << "dtmpc sensitivity: cannot create " << out_dir << ": " << ec.message() << "\n";
    return 2;
  }
  const bool quiet = p.has("quiet");
  // Every configuration is loaded (and so checked) before the first run.
  auto overrides = [&](const Cell& c, const char* planner, int seed) {
    std::vector<std::string> o = spec.set;
    o.insert(o.end(), c.set.begin(), c.set.end());
    o.push_back(std::string("loop.planner=") + planner);
    o.push_back("sensor.seed=" + std::to_string(seed));
    return o;
  };
  try {
    for (const std::string& sc : spec.scenarios) {
      for (const Cell& c : spec.cells) commonroad::load_any_scenario(sc, overrides(c, "dt", 1));
    }
  } catch (const std::exception& e) {
    std::cerr << "dtmpc sensitivity: " << spec_file << ": " << e.what() << "\n";
    return 2;
  }
  const int total = static_cast<int>(spec.scenarios.size() * spec.cells.size()) * spec.seeds * 2;
  int done = 0;
  const std::string command = "dtmpc sensitivity " + spec_file;
  for (const std::string& sc : spec.scenarios) {
    std::vector<CellResult> results(spec.cells.size());
    for (size_t c = 0; c < spec.cells.size(); ++c) {
      for (int seed = 1; seed <= spec.seeds; ++seed) {
        for (const char* planner : {"dt", "conventional"}) {
          const RunResult r = run_closed_loop(
              commonroad::load_any_scenario(sc, overrides(spec.cells[c], planner, seed)));
          const RunSummary& s = r.summary;
          Outcome o{s.max_decel_mps2, s.min_speed_mps,  s.min_chance_margin_m,
                    s.collisions,     s.fallback_steps, s.solver_failures};
          (std::string(planner) == "dt" ? results[c].dt : results[c].cv).push_back(o);
          ++done;
        }
        if (!quiet) {
          std::cerr << "[" << done << "/" << total << "] " << sc << " " << spec.cells[c].label
                    << " seed " << seed << ": max decel DT " << f2(results[c].dt.back().max_decel)
                    << ", conv. " << f2(results[c].cv.back().max_decel) << " m/s²\n";
        }
      }
      // The cells done so far, rewritten after each: a study stopped early keeps them.
      write_scenario(out_dir, sc, spec,
                     std::vector<CellResult>(results.begin(), results.begin() + c + 1), command);
      if (!quiet) {
        std::cerr << "wrote " << out_dir << "/" << sc << ".{md,svg,json} (" << c + 1 << " of "
                  << spec.cells.size() << " cells)\n";
      }
    }
  }
  return 0;
}

}  // namespace dtmpc::cli
