// Campaign specs: strict parsing with file/pointer/reason errors, seeded
// factor values that depend only on (seed, label, episode, factor), and the
// episode scenario they produce.

#include "dtmpc/campaign/spec.h"

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dtmpc/scenario/scenario_loader.h"

#include <unistd.h>

namespace dtmpc {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class CampaignSpecTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dtmpc_spec_test_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const json& doc, const std::string& name = "spec.json") {
    const std::string file = (dir_ / name).string();
    std::ofstream(file) << doc.dump(1);
    return file;
  }
  static json base() {
    return {{"name", "t"},
            {"seed", 5},
            {"episodes", 4},
            {"set", {{"/duration_s", 1.0}}},
            {"factors",
             {{{"path", "/config/sensor/seed"}, {"seed", true}},
              {{"path", "/ego/speed_mps"}, {"uniform", {8.0, 11.0}}}}},
            {"scenarios",
             {{{"scenario", "phantom_cleared"},
               {"factors", {{{"path", "/config/sensor/range_m"}, {"choice", {40.0, 60.0, 80.0}}}}}},
              {{"scenario", "phantom_persistent"}, {"episodes", 2}}}}};
  }
  /// The ScenarioError of reading `doc`; fails the test if there is none.
  ScenarioError error_of(const json& doc) {
    const std::string file = write(doc);
    try {
      read_campaign_spec(file);
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.file, file);
      return e;
    }
    ADD_FAILURE() << "expected an error for " << doc.dump();
    return ScenarioError("", "", "");
  }

  fs::path dir_;
};

TEST_F(CampaignSpecTest, ReadsEntriesWithMergedSetsAndFactors) {
  const CampaignSpec spec = read_campaign_spec(write(base()));
  ASSERT_EQ(spec.entries.size(), 2u);
  EXPECT_EQ(spec.entries[0].label, "phantom_cleared");
  EXPECT_EQ(spec.entries[0].episodes, 4);
  EXPECT_EQ(spec.entries[1].episodes, 2);
  EXPECT_EQ(spec.entries[0].factors.size(), 3u);
  EXPECT_EQ(spec.entries[1].factors.size(), 2u);
  EXPECT_EQ(spec.total_episodes(), 6);
  const auto all = all_episodes(spec);
  ASSERT_EQ(all.size(), 6u);
  EXPECT_EQ(all[5].entry, 1);
  EXPECT_EQ(all[5].index, 1);
  EXPECT_EQ(all[5].global, 5);
}

TEST_F(CampaignSpecTest, FactorValuesAreSeededPerEpisodeAndLandInTheScenario) {
  const CampaignSpec spec = read_campaign_spec(write(base()));
  std::set<std::uint64_t> seeds;
  std::set<double> speeds;
  for (int e = 0; e < 4; ++e) {
    const EpisodeId id{0, e, e};
    const json f = episode_factors(spec, id);
    EXPECT_EQ(f, episode_factors(spec, id));  // a pure function of the spec
    const double v = f["/ego/speed_mps"].get<double>();
    EXPECT_GE(v, 8.0);
    EXPECT_LE(v, 11.0);
    const double range = f["/config/sensor/range_m"].get<double>();
    EXPECT_TRUE(range == 40.0 || range == 60.0 || range == 80.0);
    const Scenario sc = episode_scenario(spec, id);
    EXPECT_EQ(sc.ego.speed_mps, v);
    EXPECT_EQ(sc.config.sensor.seed, f["/config/sensor/seed"].get<std::uint64_t>());
    EXPECT_EQ(sc.config.sensor.range_m, range);
    EXPECT_EQ(sc.config.loop.duration_s, 1.0);
    // Campaigns count the time budget in solver iterations unless they say otherwise.
    EXPECT_TRUE(sc.config.solver.deterministic());
    seeds.insert(sc.config.sensor.seed);
    speeds.insert(v);
  }
  EXPECT_EQ(seeds.size(), 4u);
  EXPECT_EQ(speeds.size(), 4u);
  // Another campaign seed draws other values; the same label and index in
  // another entry order draw the same.
  json other = base();
  other["seed"] = 6;
  const CampaignSpec spec6 = read_campaign_spec(write(other, "other.json"));
  EXPECT_NE(episode_factors(spec6, {0, 0, 0}), episode_factors(spec, {0, 0, 0}));
  json swapped = base();
  std::swap(swapped["scenarios"][0], swapped["scenarios"][1]);
  const CampaignSpec spec_swapped = read_campaign_spec(write(swapped, "swapped.json"));
  EXPECT_EQ(episode_factors(spec_swapped, {1, 2, 0})["/ego/speed_mps"],
            episode_factors(spec, {0, 2, 0})["/ego/speed_mps"]);
}

TEST_F(CampaignSpecTest, ASpecMayChooseTheWallClockBudget) {
  json doc = base();
  doc["set"]["/config/solver/budget_mode"] = "wall_clock";
  const CampaignSpec spec = read_campaign_spec(write(doc));
  EXPECT_FALSE(episode_scenario(spec, {0, 0, 0}).config.solver.deterministic());
}

TEST_F(CampaignSpecTest, ErrorsNameTheFileThePointerAndTheReason) {
  json doc = base();
  doc["episode"] = 3;
  ScenarioError e = error_of(doc);
  EXPECT_EQ(e.path, "/episode");
  EXPECT_NE(std::string(e.what()).find("episodes"), std::string::npos) << e.what();

  doc = base();
  doc["episodes"] = 0;
  EXPECT_EQ(error_of(doc).path, "/episodes");

  doc = base();
  doc["scenarios"][1]["scenario"] = "no_such_scenario";
  e = error_of(doc);
  EXPECT_EQ(e.path, "/scenarios/1/scenario");
  EXPECT_NE(e.reason.find("no scenario file"), std::string::npos) << e.what();

  doc = base();
  doc["scenarios"][1]["label"] = "phantom_cleared";
  EXPECT_NE(error_of(doc).reason.find("appears twice"), std::string::npos);

  doc = base();
  doc["factors"][1]["uniform"] = {11.0, 8.0};
  EXPECT_EQ(error_of(doc).path, "/factors/1/uniform");

  doc = base();
  doc["factors"][1]["choice"] = {1.0};
  EXPECT_NE(error_of(doc).reason.find("exactly one of"), std::string::npos);

  doc = base();
  doc["factors"][1]["path"] = "ego.speed_mps";
  EXPECT_EQ(error_of(doc).path, "/factors/1/path");

  // A value the scenario loader refuses: named with the campaign's path.
  doc = base();
  doc["factors"][1]["uniform"] = {-3.0, -1.0};
  e = error_of(doc);
  EXPECT_EQ(e.path, "/scenarios/0");
  EXPECT_NE(e.reason.find("/ego/speed_mps"), std::string::npos) << e.what();

  // An unknown configuration key, caught by the loader's strictness.
  doc = base();
  doc["set"]["/config/sensor/rnage_m"] = 30.0;
  e = error_of(doc);
  EXPECT_NE(e.reason.find("rnage_m"), std::string::npos) << e.what();

  // A scene path whose parent does not exist.
  doc = base();
  doc["set"]["/agents/7/speed_mps"] = 1.0;
  EXPECT_NE(error_of(doc).reason.find("has no"), std::string::npos);

  // Syntax errors come from the strict reader, with line and column.
  const std::string file = (dir_ / "broken.json").string();
  std::ofstream(file) << "{\"name\": \"x\",\n \"episodes\": }";
  EXPECT_THROW(read_campaign_spec(file), ScenarioError);
}

TEST(CampaignSmokeSpec, ParsesAndCoversTwoScenarios) {
  const CampaignSpec spec =
      read_campaign_spec(std::string(DTMPC_TEST_SOURCE_DIR) + "/scenarios/campaigns/smoke.json");
  EXPECT_EQ(spec.entries.size(), 2u);
  EXPECT_GE(spec.total_episodes(), 20);
  EXPECT_LE(spec.total_episodes(), 60);
}

// The acceptance audits of docs/campaigns.md ("Measured"): 2,000 episodes each, deterministic
// budget mode, and every randomized value lands in the scenario within its range.
TEST(CampaignAuditSpecs, TwoThousandEpisodesPerScenarioInIterationsMode) {
  const struct {
    const char* spec;
    const char* scenario;
    double duration_s, ego_s_m, speed_lo, speed_hi, range_lo, range_hi;
  } audits[] = {
      {"audit_phantom_cleared", "phantom_cleared", 4.0, 10.0, 8.0, 11.5, 40.0, 100.0},
      {"audit_phantom_persistent", "phantom_persistent", 6.0, 10.0, 8.0, 11.5, 40.0, 100.0},
      {"audit_limited_fov", "limited_fov_intersection", 12.0, 20.0, 8.0, 13.89, 20.0, 70.0},
  };
  for (const auto& a : audits) {
    SCOPED_TRACE(a.spec);
    const CampaignSpec spec = read_campaign_spec(std::string(DTMPC_TEST_SOURCE_DIR) +
                                                 "/scenarios/campaigns/" + a.spec + ".json");
    ASSERT_EQ(spec.entries.size(), 1u);
    EXPECT_EQ(spec.entries[0].label, a.scenario);
    EXPECT_EQ(spec.total_episodes(), 2000);
    const std::vector<EpisodeId> ids = all_episodes(spec);
    for (const EpisodeId& id : {ids.front(), ids[1000], ids.back()}) {
      const Scenario s = episode_scenario(spec, id);
      EXPECT_EQ(s.config.solver.budget_mode, BudgetMode::kIterations);
      EXPECT_EQ(s.config.loop.duration_s, a.duration_s);
      EXPECT_EQ(s.ego.s_m, a.ego_s_m);
      EXPECT_GE(s.ego.speed_mps, a.speed_lo);
      EXPECT_LE(s.ego.speed_mps, a.speed_hi);
      EXPECT_GE(s.config.sensor.range_m, a.range_lo);
      EXPECT_LE(s.config.sensor.range_m, a.range_hi);
      if (!s.agents.empty()) {
        EXPECT_GE(s.agents[0].existence_probability, 0.2);
        EXPECT_LE(s.agents[0].existence_probability, 0.8);
      }
    }
  }
}

}  // namespace
}  // namespace dtmpc
