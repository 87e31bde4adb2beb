// libFuzzer target: the strict scenario loader (scenario_loader.h) with `--set` overrides, as
// `dtmpc run FILE --set KEY=VALUE...` applies them.
//
// Input: the scenario document's text, then any number of NUL-separated override strings
// ("dotted.path=value"). The text goes through parse_json_text() (size limit, duplicate keys,
// depth, overflowing numbers) and scenario_from_json() over the built-in defaults (equal to
// scenarios/defaults.json) with the overrides. A clear error is a ScenarioError whose message is
// "<file>: <pointer>: <reason>" with a file and a reason; the target aborts on a crash, a
// sanitizer finding, any other exception, or a ScenarioError without a reason.
// Seeds: every scenarios/*.json, with and without overrides (tests/fuzz/make_seeds.cc).

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "dtmpc/scenario/scenario_loader.h"

namespace {

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz_scenario_loader: %s\n", what.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const nlohmann::json defaults = dtmpc::builtin_defaults();
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t nul = input.find('\0', start);
    parts.push_back(
        input.substr(start, nul == std::string::npos ? std::string::npos : nul - start));
    if (nul == std::string::npos) break;
    start = nul + 1;
  }
  const std::vector<std::string> overrides(parts.begin() + 1, parts.end());
  try {
    const nlohmann::json doc = dtmpc::parse_json_text(parts[0], "fuzz.json");
    (void)dtmpc::scenario_from_json(doc, defaults, "fuzz.json", dtmpc::kBuiltInDefaults, overrides);
  } catch (const dtmpc::ScenarioError& e) {
    if (e.reason.empty() || e.file.empty()) {
      finding(std::string("a ScenarioError without its file or reason: ") + e.what());
    }
  } catch (const std::exception& e) {
    finding(std::string("not a ScenarioError (no file/pointer/reason): ") + e.what());
  }
  return 0;
}
