// The sensitivity study (dtmpc/eval/sensitivity.h): the strict spec, the per-cell numbers of the
// table (medians of the finite values, paired differences), the report's three files and a
// one-seed study end to end in the iterations budget mode.

#include "dtmpc/eval/sensitivity.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dtmpc/io/strict_json.h"

#include <unistd.h>

namespace dtmpc {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

class SensitivityTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dtmpc_sensitivity_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& text) {
    const std::string path = (dir_ / "spec.json").string();
    std::ofstream(path) << text;
    return path;
  }
  /// The JsonError of reading `text` as a spec (fails the test if it reads).
  JsonError error_of(const std::string& text) {
    const std::string file = write(text);
    try {
      read_sensitivity_spec(file);
    } catch (const JsonError& e) {
      EXPECT_EQ(e.file, file);
      return e;
    }
    ADD_FAILURE() << "read: " << text;
    return JsonError("", "", "");
  }
  static std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  fs::path dir_;
};

/// The trimmed cells of the Markdown table row whose first cell is `first` (empty: no such row).
std::vector<std::string> row_cells(const std::string& markdown, const std::string& first) {
  std::istringstream lines(markdown);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] != '|') continue;
    std::vector<std::string> cells;
    std::istringstream parts(line.substr(1));
    for (std::string cell; std::getline(parts, cell, '|');) {
      const auto b = cell.find_first_not_of(' ');
      const auto e = cell.find_last_not_of(' ');
      cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
    }
    if (!cells.empty() && cells[0] == first) return cells;
  }
  return {};
}

SensitivityOutcome outcome(double decel, double speed, int collisions = 0, int fallback = 0) {
  SensitivityOutcome o;
  o.max_decel_mps2 = decel;
  o.min_speed_mps = speed;
  o.collisions = collisions;
  o.fallback_ticks = fallback;
  return o;
}

TEST_F(SensitivityTest, ReadsASpec) {
  const SensitivitySpec s = read_sensitivity_spec(
      write(R"({"$comment": "a study", "scenarios": ["phantom_cleared"], "seeds": 3,
                "set": ["solver.budget_mode=iterations"],
                "cells": [{"label": "paper"}, {"label": "range 30", "set": ["sensor.range_m=30"]}]})"));
  EXPECT_EQ(s.scenarios, std::vector<std::string>{"phantom_cleared"});
  EXPECT_EQ(s.seeds, 3);
  EXPECT_EQ(s.set, std::vector<std::string>{"solver.budget_mode=iterations"});
  ASSERT_EQ(s.cells.size(), 2u);
  EXPECT_EQ(s.cells[0].label, "paper");
  EXPECT_TRUE(s.cells[0].set.empty());
  EXPECT_EQ(s.cells[1].set, std::vector<std::string>{"sensor.range_m=30"});
  EXPECT_EQ(
      read_sensitivity_spec(write(R"({"scenarios": ["a"], "cells": [{"label": "x"}]})")).seeds, 10);
}

TEST_F(SensitivityTest, RefusesABadSpecNamingThePointer) {
  JsonError e = error_of(R"({"scenarios": ["a"], "cells": [{"label": "x"}, {"lable": "y"}]})");
  EXPECT_EQ(e.path, "/cells/1/lable");
  EXPECT_NE(e.reason.find("unknown key \"lable\" (did you mean \"label\"?)"), std::string::npos)
      << e.reason;
  e = error_of(R"({"scenarios": ["a"], "seed": 3, "cells": [{"label": "x"}]})");
  EXPECT_EQ(e.path, "/seed");
  e = error_of(R"({"scenarios": ["a"], "seeds": 0, "cells": [{"label": "x"}]})");
  EXPECT_EQ(e.path, "/seeds");
  EXPECT_EQ(e.reason, "must be an integer in [1, 1000]");
  e = error_of(R"({"scenarios": ["a"], "seeds": 1001, "cells": [{"label": "x"}]})");
  EXPECT_EQ(e.path, "/seeds");
  e = error_of(R"({"scenarios": [], "cells": [{"label": "x"}]})");
  EXPECT_EQ(e.path, "/scenarios");
  e = error_of(R"({"scenarios": ["a", ""], "cells": [{"label": "x"}]})");
  EXPECT_EQ(e.path, "/scenarios/1");
  e = error_of(R"({"scenarios": ["a"]})");
  EXPECT_EQ(e.path, "/cells");
  EXPECT_EQ(e.reason, "is required");
  e = error_of(R"({"scenarios": ["a"], "cells": [{"label": "x"}, {"label": "x"}]})");
  EXPECT_EQ(e.path, "/cells/1/label");
  EXPECT_EQ(e.reason, "duplicate label x");
  e = error_of(R"({"scenarios": ["a"], "cells": [{"set": ["a=1"]}]})");
  EXPECT_EQ(e.path, "/cells/0/label");
}

TEST(Sensitivity, OverridesComeInOrderSpecCellPlannerSeed) {
  SensitivitySpec spec;
  spec.set = {"solver.budget_mode=iterations"};
  const SensitivityCell cell{"c", {"sensor.range_m=30", "loop.planner=conventional"}};
  EXPECT_EQ(
      sensitivity_overrides(spec, cell, "dt", 7),
      (std::vector<std::string>{"solver.budget_mode=iterations", "sensor.range_m=30",
                                "loop.planner=conventional", "loop.planner=dt", "sensor.seed=7"}));
}

TEST(Sensitivity, SummarizesACellOverItsSeeds) {
  SensitivityCellResult r;
  // Seed 3 of DT has no max deceleration (no replan solved): left out of the medians.
  r.dt = {outcome(1.0, 5.0, 1, 2), outcome(3.0, 4.0), outcome(kNaN, 6.0, 0, 1)};
  r.conventional = {outcome(2.0, 3.0), outcome(2.5, 4.5, 2), outcome(4.0, 2.0, 0, 4)};
  const SensitivityCellSummary m = summarize_sensitivity_cell(r);
  EXPECT_EQ(m.seeds, 3);
  EXPECT_EQ(m.dt_max_decel_median, 2.0);            // of 1 and 3
  EXPECT_EQ(m.conventional_max_decel_median, 2.5);  // of 2, 2.5, 4
  EXPECT_EQ(m.delta_max_decel_median, -0.25);       // of -1 and 0.5
  EXPECT_EQ(m.delta_max_decel_min, -1.0);
  EXPECT_EQ(m.seeds_dt_decelerates_less, 1);  // seed 1 only (NaN < 4 is false)
  EXPECT_EQ(m.dt_min_speed_median, 5.0);
  EXPECT_EQ(m.conventional_min_speed_median, 3.0);
  EXPECT_EQ(m.delta_min_speed_median, 2.0);  // of 2, -0.5, 4
  EXPECT_EQ(m.collisions_dt, 1);
  EXPECT_EQ(m.collisions_conventional, 2);
  EXPECT_EQ(m.fallback_dt, 3);
  EXPECT_EQ(m.fallback_conventional, 4);

  const SensitivityCellSummary none = summarize_sensitivity_cell({});
  EXPECT_TRUE(std::isnan(none.dt_max_decel_median));
  EXPECT_TRUE(std::isnan(none.delta_max_decel_min));
  EXPECT_EQ(none.seeds, 0);
  r.conventional.pop_back();
  EXPECT_THROW(summarize_sensitivity_cell(r), std::invalid_argument);
}

TEST(Sensitivity, ReportsTheCellsDoneSoFar) {
  SensitivitySpec spec;
  spec.scenarios = {"scenarios/phantom_cleared.json"};
  spec.seeds = 2;
  spec.set = {"solver.budget_mode=iterations"};
  spec.cells = {{"paper", {}}, {"range 30", {"sensor.range_m=30"}}};
  SensitivityCellResult cell;
  cell.dt = {outcome(1.0, 5.0), outcome(2.0, 4.0)};
  cell.conventional = {outcome(3.0, 4.0), outcome(3.5, 4.5, 1)};
  const SensitivityReport partial =
      sensitivity_report(spec.scenarios[0], spec, {cell}, "dtmpc sensitivity s.json");
  EXPECT_EQ(partial.stem, "phantom_cleared");
  EXPECT_EQ(partial.markdown.rfind("**Partial: 1 of 2 cells done.** Scenario "
                                   "`scenarios/phantom_cleared.json`, 2 seeds per cell",
                                   0),
            0u)
      << partial.markdown;
  EXPECT_NE(partial.markdown.find("produced by `dtmpc sensitivity s.json`. Every run also has "
                                  "`solver.budget_mode=iterations`."),
            std::string::npos);
  // Row 0: medians 1.50 and 3.25, Δ -1.75 in [-2, -1.5], DT decelerates less on both seeds.
  EXPECT_EQ(row_cells(partial.markdown, "0"),
            (std::vector<std::string>{"0", "paper", "—", "1.50", "3.25", "-1.75 [-2.00, -1.50]",
                                      "2 / 2", "4.50", "4.25", "0.25", "0 / 1", "0 / 0"}))
      << partial.markdown;
  EXPECT_TRUE(row_cells(partial.markdown, "1").empty());
  const nlohmann::json j = nlohmann::json::parse(partial.json);
  EXPECT_EQ(j.at("command"), "dtmpc sensitivity s.json");
  ASSERT_EQ(j.at("runs").size(), 2u);
  EXPECT_EQ(j.at("runs")[1].at("seed"), 2);
  EXPECT_EQ(j.at("runs")[1].at("conventional").at("collisions"), 1);
  EXPECT_EQ(j.at("runs")[1].at("dt").at("max_decel_mps2"), 2.0);
  EXPECT_NE(partial.svg.find("<svg"), std::string::npos);
  EXPECT_NE(partial.svg.find("no difference"), std::string::npos);  // the zero line's label

  const SensitivityReport full = sensitivity_report(spec.scenarios[0], spec, {cell, cell}, "c");
  EXPECT_EQ(full.markdown.find("Partial"), std::string::npos);
  const std::vector<std::string> row1 = row_cells(full.markdown, "1");
  ASSERT_GE(row1.size(), 3u) << full.markdown;
  EXPECT_EQ(row1[1], "range 30");
  EXPECT_EQ(row1[2], "`sensor.range_m=30`");
  EXPECT_THROW(sensitivity_report(spec.scenarios[0], spec, {cell, cell, cell}, "c"),
               std::invalid_argument);
}

TEST_F(SensitivityTest, RunsAOneSeedStudyAndWritesItsFiles) {
  SensitivitySpec spec;
  spec.scenarios = {"phantom_cleared"};
  spec.seeds = 1;
  spec.set = {"solver.budget_mode=iterations", "loop.duration_s=1.2", "horizon.num_steps=24"};
  spec.cells = {{"paper", {}}};
  check_sensitivity_spec(spec);
  int seeds_seen = 0, written = 0;
  SensitivityProgress progress;
  progress.on_seed = [&](int done, int total, const std::string& scenario,
                         const SensitivityCell& cell, int seed, const SensitivityOutcome& dt,
                         const SensitivityOutcome& conventional) {
    ++seeds_seen;
    EXPECT_EQ(done, 2);
    EXPECT_EQ(total, 2);
    EXPECT_EQ(scenario, "phantom_cleared");
    EXPECT_EQ(cell.label, "paper");
    EXPECT_EQ(seed, 1);
    EXPECT_EQ(dt.collisions, 0);
    EXPECT_EQ(conventional.collisions, 0);
    EXPECT_TRUE(std::isfinite(dt.max_decel_mps2));
    EXPECT_TRUE(std::isfinite(conventional.min_speed_mps));
  };
  progress.on_written = [&](const std::string&, int cells_done, int cells) {
    ++written;
    EXPECT_EQ(cells_done, 1);
    EXPECT_EQ(cells, 1);
  };
  run_sensitivity(spec, dir_.string(), "dtmpc sensitivity test", progress);
  EXPECT_EQ(seeds_seen, 1);
  EXPECT_EQ(written, 1);
  const nlohmann::json j = nlohmann::json::parse(read(dir_ / "phantom_cleared.json"));
  ASSERT_EQ(j.at("runs").size(), 1u);
  EXPECT_EQ(j.at("scenario"), "phantom_cleared");
  const std::vector<std::string> row = row_cells(read(dir_ / "phantom_cleared.md"), "0");
  ASSERT_EQ(row.size(), 12u);
  EXPECT_EQ(row[1], "paper");
  EXPECT_EQ(row[6], "1 / 1") << "DT decelerates less than the conventional planner";
  EXPECT_TRUE(fs::exists(dir_ / "phantom_cleared.svg"));

  spec.cells[0].set = {"sensor.no_such_key=1"};
  EXPECT_THROW(check_sensitivity_spec(spec), JsonError);
}

}  // namespace
}  // namespace dtmpc
