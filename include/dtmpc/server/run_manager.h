#pragma once
// The dashboard's closed-loop runs. Each run has its own worker thread (never
// an HTTP request thread) that runs run_closed_loop() and, from its
// per-replan callback, publishes the replan record (runlog/run_log.h) as an SSE
// `replan` event: serialized once, with "run_id" and "emitted_unix_ms" (wall
// clock at serialization) spliced in front. Runs share the planner lanes
// (planner_lanes.h) replan by replan.
//
// Edits from the current instant (sim/scenario_edit.h): an edit of an active run is checked on
// the request thread against the scenario after the edits accepted before it, queued, and applied
// by the run's thread at its next replan boundary, which it reaches at once when it is waiting
// between replans or paused (a paused run makes that one replan and stays paused); during a solve,
// after that replan's ticks. It is published as an `edit` event (io/run_log.h edit_to_json) before
// the replan it precedes, and recorded in the run log. An edit accepted for a run that ends
// before its next replan is not applied (the log holds the applied ones only).
//
// Life of a run: running -> (paused <-> running) -> finished | stopped |
// failed. Pause, resume and stop act at the next replan boundary (a solve in
// progress is never interrupted; it ends within its time budget). A failing
// solve is a status in the record (accepted = false, fallback ticks), never
// an exception; an exception from the run itself (e.g. an unavailable
// backend) ends the run as `failed` with its message. Events: `run` when it
// starts, `replan` per replan, `run_state` on every state change (with the
// summary once it has ended).
//
// A race (RunSpec::race, eval/solution_race.h) is one run of the reference
// backend whose every replan is also solved by the rival backends, on the same
// worker thread while it holds the planner lane (their solves never overlap
// another run's): after each `replan` event a `race` event carries that
// replan's comparison (race_replan_to_json, with "run_id" and the
// "standings" so far); GET /api/runs/{id}/race (race()) returns them all.
//
// Pacing: a run with realtime_factor f > 0 keeps simulated time at f times
// wall time (1: real time), so a page watches it live; f = 0 runs as fast as
// the solver goes.

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "dtmpc/eval/solution_race.h"
#include "dtmpc/scenario/scenario.h"
#include "dtmpc/server/planner_lanes.h"
#include "dtmpc/server/sse_broadcaster.h"
#include "dtmpc/sim/scenario_edit.h"

namespace dtmpc::server {

struct RunSpec {
  std::shared_ptr<const Scenario> scenario;  ///< validated, with planner/backend/model applied
  std::string label;
  std::string kind = "run";      ///< "run" | "compare" | "race"
  std::string group;             ///< ties the runs of one compare/race request ("race-3"); "" alone
  double realtime_factor = 1.0;  ///< simulated seconds per wall second; 0 = as fast as possible
  /// Set for a race: its rivals solve every replan; `scenario` is then
  /// race->loop_scenario(). Used by the run's worker thread only.
  std::shared_ptr<SolutionRace> race;
};

struct RunManagerOptions {
  std::size_t max_active_runs = 6;     ///< running or paused; more are refused
  std::size_t max_retained_runs = 32;  ///< ended runs kept (state and log), oldest dropped
  int planner_lanes = 1;               ///< replans computed at the same time
};

enum class RunState { kRunning, kPaused, kStopped, kFinished, kFailed };
const char* to_string(RunState state);

/// A request the manager cannot serve now (too many active runs).
struct CapacityError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class RunManager {
 public:
  RunManager(std::shared_ptr<SseBroadcaster> events, RunManagerOptions options = {});
  ~RunManager();
  RunManager(const RunManager&) = delete;
  RunManager& operator=(const RunManager&) = delete;

  struct Started {
    std::vector<int> run_ids;
    std::string group;  ///< "" for a single run
  };
  /// Starts all `specs` (one request: a run, a compare pair or a race) and
  /// returns their ids; the runs of a compare or race get one group name
  /// ("<kind>-<n>"). Throws CapacityError if they would exceed
  /// max_active_runs (then none is started).
  ///
  /// `replaces` (the editor's restart with an edit): that run is stopped as
  /// the new ones start (an unknown or ended run is left alone) and does not
  /// count against max_active_runs. A replan it is computing still finishes
  /// first (its record is published, then it stops): the new run's first
  /// replan waits for that lane — one lane, because MUMPS (Ipopt's linear
  /// solver) is not thread-safe and solves never overlap.
  Started start(std::vector<RunSpec> specs, std::optional<int> replaces = std::nullopt);

  /// An edit of a run's scenario from the current instant: exactly one of a patch (RFC 6902, of
  /// the document edit_document() returns), a whole edited scenario (loaded by the caller), or an
  /// undo of the last edit not yet undone.
  struct EditRequest {
    std::optional<nlohmann::json> patch;
    std::shared_ptr<const Scenario> edited;
    bool undo = false;
  };
  struct EditAccepted {
    int edit = 0;          ///< the index its `edit` event and log entry will have
    nlohmann::json patch;  ///< the patch that will be applied (canonical for `edited`)
    std::optional<int> undo_of;
    ReplanContinuity continuity;
  };
  /// A refused edit: 404 unknown run, 409 ended run, a race (its rivals solve the scenario it
  /// started with) or nothing to undo. ScenarioError (422) for
  /// an edit that does not load or cannot apply from the current instant (prepare_edit).
  struct EditRefused : std::runtime_error {
    EditRefused(int status_in, const std::string& what)
        : std::runtime_error(what), status(status_in) {}
    int status;
  };
  /// Accepts an edit of active run `id` (see the file comment). `check`, when given, is called
  /// with the edited scenario before it is queued and may throw (the dashboard's run limits).
  /// Nothing changes when it throws.
  EditAccepted edit(int id, EditRequest request,
                    const std::function<void(const Scenario&)>& check = {});
  /// The scenario document of run `id` after every edit accepted so far (the base of the next
  /// patch), the number of edits accepted and of those an undo can still take back; nullopt for
  /// an unknown id.
  std::optional<nlohmann::json> edit_document(int id) const;

  enum class Control { kPause, kResume, kStop };
  /// kEnded: pause/resume of a run that has ended (refused); kAlreadyEnded:
  /// stop of a run that has ended — idempotent, nothing changes.
  enum class ControlResult { kOk, kUnknown, kEnded, kAlreadyEnded };
  ControlResult control(int id, Control what);

  /// Every retained run: id, label, kind, group, planner, backend, model,
  /// scenario, state, replans, t_s, duration_s, realtime_factor, log_available,
  /// cpu_ms (CPU time of its worker thread: replans, ticks, serialization),
  /// and error.
  nlohmann::json list() const;

  /// The run log of an ended run (run_log_text, identical to `dtmpc run
  /// --out`); nullopt with *found = false for an unknown id, with
  /// *found = true while it is still active.
  std::optional<std::string> log(int id, bool* found) const;

  /// A race's comparisons so far: {"run_id", "reference", "backends",
  /// "replans": [race_replan_to_json per replan], "standings"}; nullopt with
  /// *found = false for an unknown id, with *found = true for a run that is
  /// not a race.
  std::optional<nlohmann::json> race(int id, bool* found) const;

  std::size_t active_runs() const;

  /// A run id no run of this manager will have, for a stream whose events are published from
  /// elsewhere (`dtmpc serve --dds`: a node on the wire; ids stay one sequence on the page).
  int reserve_id();

  /// Asks every run to stop and waits for their threads until `deadline`.
  /// Threads still inside a solve then are detached (they keep what they use
  /// alive and publish nothing more). Returns how many were detached.
  int shutdown(SteadyClock::time_point deadline);

 private:
  struct Run;
  /// The worker thread's body. Static: a detached thread (shutdown) must not
  /// touch the manager; it holds shared ownership of what it uses.
  static void execute(std::shared_ptr<SseBroadcaster> events, std::shared_ptr<PlannerLanes> lanes,
                      std::shared_ptr<Run> run);
  void evict_ended_locked();

  std::shared_ptr<SseBroadcaster> events_;
  std::shared_ptr<PlannerLanes> lanes_;
  const RunManagerOptions options_;
  mutable std::mutex mutex_;
  int next_id_ = 1;
  int next_group_ = 1;
  bool shut_down_ = false;
  std::map<int, std::shared_ptr<Run>> runs_;
};

}  // namespace dtmpc::server
