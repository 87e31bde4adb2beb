#pragma once
// Replaying a run from its log (`dtmpc run --replay LOG`): the scenario document the run started
// from (the log's "document"), its edits applied at the replan boundaries they were applied at
// ("edits": patch and before_replan, sim/scenario_edit.h), as many replans as the log has
// ("steps"). In the iterations budget mode (solver.budget_mode, part of the document) a run reads
// no clock that could change its outcome, so the replay reproduces its plans exactly: the same
// replan records apart from the timing fields (io/run_log.h replan_record_difference). In the
// wall-clock mode the replay may differ wherever a solve's iterations depended on the machine.

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "dtmpc/sim/closed_loop.h"

namespace dtmpc {

/// A replayed run and the scenario it started from (what run_log_text() needs).
struct ReplayedRun {
  std::shared_ptr<const Scenario> scenario;
  RunResult run;
};

/// The run of `log` (a parsed run log) again. The returned run has the log's number of replans
/// (fewer only if its duration ends first) and its edits; stopped_early as the log's run when
/// it was stopped before its end. Throws ScenarioError (file `label`) for a log without a
/// "document" (written before logs recorded it), a malformed "edits" entry (its pointer, e.g.
/// "/edits/1/before_replan"), an edit out of order, and for an edit or document that does not
/// load (prepare_edit: the pointer into the edit, "/edits/<i>/patch/<j>/...").
ReplayedRun replay_run_log(const nlohmann::json& log, const std::string& label = "run log");

/// Reads and parses a run log file (`dtmpc run --out`; a long run's log exceeds the scenario
/// loader's 4 MiB bound, so this reader has none). Throws ScenarioError naming the file: cannot
/// open, read error, not JSON (with the byte offset of the error).
nlohmann::json read_run_log(const std::string& path);

}  // namespace dtmpc
