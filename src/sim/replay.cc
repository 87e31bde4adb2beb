#include "dtmpc/sim/replay.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>

#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/closed_loop_run.h"

namespace dtmpc {
namespace {

using nlohmann::json;

int integer_member(const json& j, const char* key, const std::string& at, const std::string& label,
                   int min) {
  if (!j.contains(key) || !j[key].is_number_integer() || j[key].get<long long>() < min ||
      j[key].get<long long>() > 1000000000) {
    throw ScenarioError(label, at + "/" + key, "expected an integer >= " + std::to_string(min));
  }
  return j[key].get<int>();
}

}  // namespace

ReplayedRun replay_run_log(const nlohmann::json& log, const std::string& label) {
  if (!log.is_object() || !log.contains("steps") || !log["steps"].is_array()) {
    throw ScenarioError(label, "/steps", "not a dtmpc run log: no \"steps\" array");
  }
  if (!log.contains("document") || !log["document"].is_object()) {
    throw ScenarioError(label, "/document",
                        "missing: the log does not record the scenario document its run started "
                        "from (written by an older dtmpc); it cannot be replayed");
  }
  const json edits = log.value("edits", json::array());
  if (!edits.is_array()) throw ScenarioError(label, "/edits", "expected an array");
  const int steps = static_cast<int>(log["steps"].size());
  auto scenario = std::make_shared<const Scenario>(
      scenario_from_json(log["document"], builtin_defaults(), label, kBuiltInDefaults));
  ClosedLoopRun loop(scenario);
  size_t next = 0;
  int previous_boundary = 0;
  auto apply_due = [&] {
    while (next < edits.size()) {
      const std::string at = "/edits/" + std::to_string(next);
      const json& e = edits[next];
      if (!e.is_object()) throw ScenarioError(label, at, "expected an edit object");
      const int before = integer_member(e, "before_replan", at, label, 0);
      if (before < previous_boundary || before > steps) {
        throw ScenarioError(label, at + "/before_replan",
                            "out of order: edits are applied at replan boundaries " +
                                std::to_string(previous_boundary) + ".." + std::to_string(steps));
      }
      if (before != loop.replans()) return;
      if (!e.contains("patch")) throw ScenarioError(label, at + "/patch", "missing");
      PreparedEdit edit;
      try {
        edit = prepare_edit(loop.scenario(), loop.document(), e["patch"], label);
      } catch (const ScenarioError& err) {
        throw ScenarioError(label, at + err.path, err.reason);
      }
      if (e.contains("undo_of") && e["undo_of"].is_number_integer()) {
        edit.undo_of = e["undo_of"].get<int>();
      }
      loop.apply(std::move(edit));
      previous_boundary = before;
      ++next;
    }
  };
  while (loop.replans() < steps) {
    apply_due();
    if (loop.done()) break;
    loop.replan();
  }
  apply_due();
  const bool early = !loop.done();
  ReplayedRun out{scenario, loop.result()};
  out.run.stopped_early = early;
  return out;
}

nlohmann::json read_run_log(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path, "", std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ScenarioError(path, "", std::string("read error: ") + std::strerror(errno));
  try {
    return json::parse(text.str());
  } catch (const json::parse_error& e) {
    throw ScenarioError(path, "",
                        "not a JSON run log: parse error at byte " + std::to_string(e.byte) + " (" +
                            e.what() + ")");
  }
}

}  // namespace dtmpc
