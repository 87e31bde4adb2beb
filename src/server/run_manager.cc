#include "dtmpc/server/run_manager.h"

#include <chrono>
#include <ctime>
#include <deque>

#include "dtmpc/commonroad/run_judge.h"
#include "dtmpc/runlog/run_log.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/server/replan_event.h"
#include "dtmpc/sim/closed_loop.h"
#include "dtmpc/sim/closed_loop_run.h"

namespace dtmpc::server {

const char* to_string(RunState state) {
  switch (state) {
    case RunState::kRunning:
      return "running";
    case RunState::kPaused:
      return "paused";
    case RunState::kStopped:
      return "stopped";
    case RunState::kFinished:
      return "finished";
    case RunState::kFailed:
      return "failed";
  }
  return "unknown";
}

struct RunManager::Run {
  int id = 0;
  RunSpec spec;
  std::thread thread;
  std::atomic<bool> stop{false};
  std::atomic<bool> ended{false};

  mutable std::mutex mutex;
  std::condition_variable cv;
  RunState state = RunState::kRunning;
  bool pause = false;
  int replans = 0;
  double t_s = 0.0;
  double cpu_ms = 0.0;  ///< CPU time of the run's worker thread so far
  std::string error;
  std::optional<std::string> log_text;
  nlohmann::json summary;
  nlohmann::json race_replans = nlohmann::json::array();  ///< a race's comparisons
  nlohmann::json race_standings = nlohmann::json::array();

  // Edits (guarded by mutex). `current`: the scenario in force (the last applied edit's);
  // `base`/`base_document`: after the last accepted edit, what the next is checked against;
  // `undo`: the accepted edits an undo can take back, newest last, with the state before each.
  std::shared_ptr<const Scenario> current;
  std::shared_ptr<const Scenario> base;
  nlohmann::json base_document;
  struct Undoable {
    int edit = 0;
    std::shared_ptr<const Scenario> scenario_before;
    nlohmann::json document_before;
  };
  std::vector<Undoable> undo;
  std::deque<PreparedEdit> pending;
  int edits_accepted = 0;
  int edits_applied = 0;

  /// Fields of `run` and `run_state` events and of GET /api/runs.
  nlohmann::json describe() const {
    std::lock_guard lock(mutex);
    const RunConfig& c = (current ? current : spec.scenario)->config;
    nlohmann::json j = {{"run_id", id},
                        {"label", spec.label},
                        {"kind", spec.kind},
                        {"group", spec.group},
                        {"scenario", spec.scenario->name},
                        {"planner", std::string(dtmpc::to_string(c.loop.planner))},
                        {"backend", c.loop.solver},
                        {"model", std::string(dtmpc::to_string(c.loop.planner_model))},
                        {"state", server::to_string(state)},
                        {"replans", replans},
                        {"t_s", log_number(t_s)},
                        {"duration_s", c.loop.duration_s},
                        {"realtime_factor", spec.realtime_factor},
                        {"log_available", log_text.has_value()},
                        {"cpu_ms", log_number(cpu_ms)},
                        {"edits", edits_applied}};
    if (!error.empty()) j["error"] = error;
    if (spec.race) j["race_backends"] = spec.race->backends();
    return j;
  }
};

namespace {

bool is_active(RunState s) { return s == RunState::kRunning || s == RunState::kPaused; }

/// CPU time [ms] of the calling thread (the planner's work, unaffected by
/// other processes' load).
double thread_cpu_ms() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

}  // namespace

RunManager::RunManager(std::shared_ptr<SseBroadcaster> events, RunManagerOptions options)
    : events_(std::move(events)),
      lanes_(std::make_shared<PlannerLanes>(options.planner_lanes)),
      options_(options) {}

RunManager::~RunManager() { shutdown(SteadyClock::now() + std::chrono::seconds(5)); }

RunManager::Started RunManager::start(std::vector<RunSpec> specs, std::optional<int> replaces) {
  std::lock_guard lock(mutex_);
  if (shut_down_) throw CapacityError("the server is shutting down");
  std::shared_ptr<Run> replaced;
  if (replaces) {
    const auto it = runs_.find(*replaces);
    if (it != runs_.end()) replaced = it->second;
  }
  std::size_t active = 0;
  for (const auto& [id, run] : runs_) {
    std::lock_guard run_lock(run->mutex);
    if (is_active(run->state) && run != replaced) ++active;
  }
  if (active + specs.size() > options_.max_active_runs) {
    throw CapacityError("too many active runs (" + std::to_string(active) + " of at most " +
                        std::to_string(options_.max_active_runs) +
                        "); stop one or wait until one has finished");
  }
  std::string group;
  if (specs.size() > 1 || (!specs.empty() && specs.front().kind != "run")) {
    group = specs.front().kind + "-" + std::to_string(next_group_++);
  }
  std::vector<int> ids;
  for (RunSpec& spec : specs) {
    auto run = std::make_shared<Run>();
    run->id = next_id_++;
    run->spec = std::move(spec);
    if (run->spec.group.empty()) run->spec.group = group;
    if (run->spec.label.empty()) {
      const RunConfig& c = run->spec.scenario->config;
      run->spec.label = run->spec.scenario->name + " (" +
                        std::string(dtmpc::to_string(c.loop.planner)) + ", " + c.loop.solver + ")";
    }
    runs_[run->id] = run;
    ids.push_back(run->id);
  }
  if (replaced) {
    {
      std::lock_guard run_lock(replaced->mutex);
      replaced->stop = true;
    }
    replaced->cv.notify_all();
    lanes_->wake_all();
  }
  // Start the threads only once every run is registered (a race's `run`
  // events then come before any of its replans, in id order).
  for (int id : ids) {
    const std::shared_ptr<Run>& run = runs_.at(id);
    run->thread = std::thread(&RunManager::execute, events_, lanes_, run);
  }
  evict_ended_locked();
  return {ids, group};
}

void RunManager::execute(std::shared_ptr<SseBroadcaster> events,
                         std::shared_ptr<PlannerLanes> lanes, std::shared_ptr<Run> run) {
  const Scenario& scenario = *run->spec.scenario;
  const double factor = run->spec.realtime_factor;
  auto publish_state = [&](const nlohmann::json& extra) {
    nlohmann::json j = run->describe();
    for (const auto& [k, v] : extra.items()) j[k] = v;
    events->publish("run_state", run->id, j.dump());
  };
  {
    nlohmann::json j = run->describe();
    j["world"] = world_to_json(scenario, scenario.config);
    j["config"] = config_to_json(scenario.config);
    events->publish("run", run->id, j.dump());
  }
  const auto cancelled = [&] { return run->stop.load(); };
  bool holding = false;
  // Pacing origin: wall time at which simulated time 0 would have been, moved
  // on by the time spent paused.
  SteadyClock::time_point origin = SteadyClock::now();

  // Between replans, without a lane: pause while asked to, keep the pacing. An accepted edit
  // ends the wait at once (paused or not: a paused run makes that one replan). False when the
  // run is to stop.
  auto wait_between_replans = [&](double sim_time_s) {
    std::unique_lock lock(run->mutex);
    for (;;) {
      if (run->stop) return false;
      if (!run->pending.empty()) return true;
      if (run->pause) {
        if (run->state != RunState::kPaused) {
          run->state = RunState::kPaused;
          lock.unlock();
          publish_state(nlohmann::json::object());
          lock.lock();
          continue;
        }
        const SteadyClock::time_point paused_at = SteadyClock::now();
        run->cv.wait(lock, [&] { return run->stop || !run->pause || !run->pending.empty(); });
        origin += SteadyClock::now() - paused_at;
        continue;
      }
      if (run->state == RunState::kPaused) {
        run->state = RunState::kRunning;
        lock.unlock();
        publish_state({{"resumed", true}});
        lock.lock();
        continue;
      }
      if (factor <= 0.0) return true;
      const auto due = origin + std::chrono::duration_cast<SteadyClock::duration>(
                                    std::chrono::duration<double>(sim_time_s / factor));
      if (run->cv.wait_until(
              lock, due, [&] { return run->stop.load() || run->pause || !run->pending.empty(); })) {
        continue;
      }
      return true;
    }
  };

  RunResult result;
  bool have_result = false;
  std::string error;
  try {
    ClosedLoopRun loop(run->spec.scenario);
    bool stopped = false;
    holding = lanes->acquire(cancelled);
    if (holding) {
      origin = SteadyClock::now();
      while (!loop.done()) {
        // the edits accepted since the last replan, applied at this boundary
        for (;;) {
          PreparedEdit edit;
          {
            std::lock_guard lock(run->mutex);
            if (run->pending.empty()) break;
            edit = std::move(run->pending.front());
            run->pending.pop_front();
          }
          const AppliedEdit& applied = loop.apply(std::move(edit));
          events->publish("edit", run->id, replan_event_data(run->id, edit_to_json(applied)));
          std::lock_guard lock(run->mutex);
          run->current = loop.scenario_ptr();
          run->edits_applied = applied.index + 1;
        }
        if (loop.done()) break;  // an edit may have shortened the run
        loop.replan();
        const RunResult& r = loop.run();
        const int i = loop.replans() - 1;
        const SteadyClock::time_point made = SteadyClock::now();
        events->publish("replan", run->id, replan_event_data(run->id, step_to_json(r, i)), made);
        if (run->spec.race) {
          // the rivals solve this replan's problem while the lane is held
          SolutionRace& race = *run->spec.race;
          nlohmann::json comparison = race_replan_to_json(
              race.race(r, i), race.reference(), scenario.config.solver.constraint_tolerance);
          nlohmann::json standings = race_standings_to_json(race.standings());
          nlohmann::json event = {{"run_id", run->id}};
          for (auto& [k, v] : comparison.items()) event[k] = v;
          event["standings"] = standings;
          events->publish("race", run->id, event.dump());
          std::lock_guard lock(run->mutex);
          run->race_replans.push_back(std::move(comparison));
          run->race_standings = std::move(standings);
        }
        const ReplanContext& c = r.contexts[i];
        const double t =
            c.num_ticks > 0 ? r.ticks[c.first_tick + c.num_ticks - 1].time_s : r.steps[i].time_s;
        {
          std::lock_guard lock(run->mutex);
          run->replans = i + 1;
          run->t_s = t;
          run->cpu_ms = thread_cpu_ms();
        }
        lanes->release();
        holding = false;
        if (!wait_between_replans(t) || !(holding = lanes->acquire(cancelled))) {
          stopped = true;
          break;
        }
      }
      result = loop.result();
      result.stopped_early = stopped && !loop.done();
      commonroad::judge_commonroad(loop.scenario(), &result);
      have_result = true;
    }
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (holding) lanes->release();

  nlohmann::json extra = nlohmann::json::object();
  {
    std::lock_guard lock(run->mutex);
    run->pending.clear();  // accepted, but the run ended before its next replan
    if (!error.empty()) {
      run->state = RunState::kFailed;
      run->error = error;
    } else if (!have_result || result.stopped_early) {
      run->state = RunState::kStopped;
    } else {
      run->state = RunState::kFinished;
    }
    run->cpu_ms = thread_cpu_ms();
    if (have_result) {
      run->summary = summary_to_json(result.summary);
      run->log_text = run_log_text(scenario, result);
      extra["summary"] = run->summary;
      if (run->spec.race) extra["race_standings"] = run->race_standings;
    }
  }
  publish_state(extra);
  events->mark_run_finished(run->id);
  run->ended = true;
}

RunManager::EditAccepted RunManager::edit(int id, EditRequest request,
                                          const std::function<void(const Scenario&)>& check) {
  std::shared_ptr<Run> run;
  {
    std::lock_guard lock(mutex_);
    const auto it = runs_.find(id);
    if (it == runs_.end()) throw EditRefused(404, "no run " + std::to_string(id));
    run = it->second;
  }
  if (run->spec.race) {
    throw EditRefused(409, "run " + std::to_string(id) +
                               " is a backend race, which compares the backends on the scenario "
                               "it started with: start a race of the edited scenario instead");
  }
  // Prepared outside the run's lock against a snapshot of its base; queued only if no other edit
  // was accepted meanwhile (else prepared again against the new base).
  for (int attempt = 0;; ++attempt) {
    std::shared_ptr<const Scenario> base;
    nlohmann::json base_document;
    std::optional<Run::Undoable> undone;
    int accepted = 0;
    {
      std::lock_guard lock(run->mutex);
      if (!is_active(run->state) || run->stop) {
        throw EditRefused(409, "run " + std::to_string(id) +
                                   " has ended: an edit applies from the current instant of an "
                                   "active run; restart from t = 0 with the edited scenario");
      }
      if (!run->base) {
        run->base = run->spec.scenario;
        run->base_document = scenario_to_json(*run->base);
      }
      base = run->base;
      base_document = run->base_document;
      accepted = run->edits_accepted;
      if (request.undo) {
        if (run->undo.empty()) {
          throw EditRefused(409, "run " + std::to_string(id) + " has no edit to undo");
        }
        undone = run->undo.back();
      }
    }
    PreparedEdit prepared;
    if (undone) {
      prepared = prepare_edit(*base, base_document,
                              nlohmann::json::diff(base_document, undone->document_before));
      prepared.undo_of = undone->edit;
    } else if (request.patch) {
      prepared = prepare_edit(*base, base_document, *request.patch);
    } else if (request.edited) {
      prepared = prepare_edit_to(*base, base_document, *request.edited);
    } else {
      throw EditRefused(400, "an edit needs a patch, an edited scenario or an undo");
    }
    if (check) check(*prepared.scenario);
    {
      std::lock_guard lock(run->mutex);
      if (run->edits_accepted != accepted && attempt < 3) continue;
      if (run->edits_accepted != accepted) {
        throw EditRefused(409, "run " + std::to_string(id) +
                                   " is being edited by another request; send the edit again");
      }
      if (!is_active(run->state) || run->stop) {
        throw EditRefused(409, "run " + std::to_string(id) + " has ended");
      }
      EditAccepted out{run->edits_accepted, prepared.patch, prepared.undo_of, prepared.continuity};
      if (undone) {
        run->undo.pop_back();
      } else {
        run->undo.push_back({out.edit, base, base_document});
      }
      run->base = prepared.scenario;
      run->base_document = prepared.document;
      ++run->edits_accepted;
      run->pending.push_back(std::move(prepared));
      run->cv.notify_all();
      return out;
    }
  }
}

std::optional<nlohmann::json> RunManager::edit_document(int id) const {
  std::shared_ptr<Run> run;
  {
    std::lock_guard lock(mutex_);
    const auto it = runs_.find(id);
    if (it == runs_.end()) return std::nullopt;
    run = it->second;
  }
  std::lock_guard lock(run->mutex);
  return nlohmann::json{
      {"run_id", id},
      {"document", run->base ? run->base_document : scenario_to_json(*run->spec.scenario)},
      {"edits_accepted", run->edits_accepted},
      {"edits_applied", run->edits_applied},
      {"undoable", run->undo.size()},
      {"active", is_active(run->state) && !run->stop}};
}

int RunManager::reserve_id() {
  std::lock_guard lock(mutex_);
  return next_id_++;
}

RunManager::ControlResult RunManager::control(int id, Control what) {
  std::shared_ptr<Run> run;
  {
    std::lock_guard lock(mutex_);
    const auto it = runs_.find(id);
    if (it == runs_.end()) return ControlResult::kUnknown;
    run = it->second;
  }
  {
    std::lock_guard lock(run->mutex);
    if (!is_active(run->state)) {
      // stopping a run that has already ended asks for what is already true
      return what == Control::kStop ? ControlResult::kAlreadyEnded : ControlResult::kEnded;
    }
    switch (what) {
      case Control::kPause:
        run->pause = true;
        break;
      case Control::kResume:
        run->pause = false;
        break;
      case Control::kStop:
        run->stop = true;
        break;
    }
  }
  run->cv.notify_all();
  if (what == Control::kStop) lanes_->wake_all();
  return ControlResult::kOk;
}

nlohmann::json RunManager::list() const {
  std::lock_guard lock(mutex_);
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [id, run] : runs_) out.push_back(run->describe());
  return out;
}

std::optional<std::string> RunManager::log(int id, bool* found) const {
  std::shared_ptr<Run> run;
  {
    std::lock_guard lock(mutex_);
    const auto it = runs_.find(id);
    *found = it != runs_.end();
    if (!*found) return std::nullopt;
    run = it->second;
  }
  std::lock_guard lock(run->mutex);
  return run->log_text;
}

std::optional<nlohmann::json> RunManager::race(int id, bool* found) const {
  std::shared_ptr<Run> run;
  {
    std::lock_guard lock(mutex_);
    const auto it = runs_.find(id);
    *found = it != runs_.end();
    if (!*found) return std::nullopt;
    run = it->second;
  }
  if (!run->spec.race) return std::nullopt;
  std::lock_guard lock(run->mutex);
  return nlohmann::json{{"run_id", id},
                        {"reference", run->spec.race->reference()},
                        {"backends", run->spec.race->backends()},
                        {"replans", run->race_replans},
                        {"standings", run->race_standings}};
}

std::size_t RunManager::active_runs() const {
  std::lock_guard lock(mutex_);
  std::size_t n = 0;
  for (const auto& [id, run] : runs_) n += run->ended ? 0 : 1;
  return n;
}

void RunManager::evict_ended_locked() {
  std::size_t ended = 0;
  for (const auto& [id, run] : runs_) ended += run->ended ? 1 : 0;
  for (auto it = runs_.begin(); it != runs_.end() && ended > options_.max_retained_runs;) {
    if (it->second->ended) {
      if (it->second->thread.joinable()) it->second->thread.join();
      it = runs_.erase(it);
      --ended;
    } else {
      ++it;
    }
  }
}

int RunManager::shutdown(SteadyClock::time_point deadline) {
  std::map<int, std::shared_ptr<Run>> runs;
  {
    std::lock_guard lock(mutex_);
    shut_down_ = true;
    runs = runs_;
  }
  for (const auto& [id, run] : runs) {
    run->stop = true;
    { std::lock_guard lock(run->mutex); }
    run->cv.notify_all();
  }
  lanes_->wake_all();
  int detached = 0;
  for (const auto& [id, run] : runs) {
    while (!run->ended && SteadyClock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (!run->thread.joinable()) continue;
    if (run->ended) {
      run->thread.join();
    } else {
      run->thread.detach();
      ++detached;
    }
  }
  return detached;
}

}  // namespace dtmpc::server
