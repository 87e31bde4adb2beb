// Inputs found by the libFuzzer target tests/fuzz/fuzz_scenario_loader.cc that the loader did not
// reject with a clear error; each now gets a ScenarioError naming the file, pointer and reason.

#include <gtest/gtest.h>

#include "dtmpc/scenario/scenario_loader.h"

#include "scenario/scenario_test_util.h"

namespace dtmpc {
namespace {

// An override that is not JSON is kept as a plain string; one with a byte that is not UTF-8 made
// the error message's quoting (nlohmann::json::dump) throw json::type_error 316 instead.
TEST(FuzzFindings, OverrideThatIsNotUtf8IsAScenarioError) {
  const std::string bad = "solver.budget_mode=itera\x8aions";
  try {
    (void)scenario_from_json(testing::minimal_scenario(), builtin_defaults(), "s.json",
                             kBuiltInDefaults, {bad});
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file, "s.json");
    EXPECT_EQ(e.path, "/config");
    EXPECT_NE(e.reason.find("not valid UTF-8"), std::string::npos) << e.reason;
    // The override is quoted with U+FFFD for the bad byte, so the message is itself UTF-8.
    EXPECT_NE(e.reason.find("itera\xEF\xBF\xBDions"), std::string::npos) << e.reason;
    EXPECT_NO_THROW((void)nlohmann::json(std::string(e.what())).dump());
  }
}

// A bad byte in the key part too (the unknown-key message quotes the key).
TEST(FuzzFindings, OverrideKeyThatIsNotUtf8IsAScenarioError) {
  EXPECT_THROW((void)scenario_from_json(testing::minimal_scenario(), builtin_defaults(), "s.json",
                                        kBuiltInDefaults, {"solver.\xff=1"}),
               ScenarioError);
}

}  // namespace
}  // namespace dtmpc
