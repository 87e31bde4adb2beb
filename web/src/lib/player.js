// The one player abstraction of the page (cf. Foxglove Studio's players): a
// source — a live SSE stream or a recorded run-log file — fills the RunHub; the
// Player keeps the playback cursor (which run, which replan) and advances it on
// each animation frame. Every view draws the Player's current frame, so the scene
// and all plots always show the same instant. Nothing here touches the DOM.

/** Playback rates: a number multiplies real time (t_s per step of simulation
 *  time per wall second); 'solver' shows each replan for its own solve time. */
export const RATES = [0.25, 0.5, 1, 2, 5, 10, 'solver'];

export class Player {
  constructor(hub) {
    this.hub = hub;
    this.runId = null;
    this.index = 0;
    this.playing = false;
    this.rate = 1;
    this.followLive = true; // track the newest replan of a running run
    this.simTime = 0; // playback clock (s of simulation time)
    this.solverAcc = 0; // ms shown of the current replan in 'solver' mode
    this.lastNow = null;
    this.version = 0; // bumped on every cursor change
    this.listeners = new Set();
  }

  get run() {
    return this.runId === null ? null : this.hub.get(this.runId);
  }

  get record() {
    const run = this.run;
    return run && run.count > 0 ? run.records[Math.min(this.index, run.count - 1)] : null;
  }

  /** What a view needs to draw one instant (world: the one that replan was
   *  planned in — an edit from the current instant may have changed it). */
  frame() {
    const run = this.run;
    const record = this.record;
    return { run, index: this.index, record, world: record ? run.worldFor(record.index) : run ? run.world : null, player: this };
  }

  on(fn) {
    this.listeners.add(fn);
    return () => this.listeners.delete(fn);
  }

  _changed() {
    this.version += 1;
    for (const fn of this.listeners) fn(this);
  }

  select(runId, { live = true } = {}) {
    this.runId = runId === null ? null : String(runId);
    this.followLive = live;
    this.playing = false;
    const run = this.run;
    this.index = run && live ? Math.max(0, run.count - 1) : 0;
    this.simTime = this.record ? this.record.t_s : 0;
    this._changed();
  }

  seek(index) {
    const run = this.run;
    if (!run || run.count === 0) return;
    const i = Math.max(0, Math.min(run.count - 1, Math.round(index)));
    this.followLive = false;
    if (i !== this.index) {
      this.index = i;
      this.simTime = run.records[i].t_s;
      this.solverAcc = 0;
    }
    this._changed();
  }

  step(delta) {
    this.pause();
    this.seek(this.index + delta);
  }

  play() {
    const run = this.run;
    if (!run || run.count === 0) return;
    if (this.index >= run.count - 1 && !run.active) this.seek(0); // replay from start
    this.followLive = false;
    this.playing = true;
    this.lastNow = null;
    this._changed();
  }

  pause() {
    if (!this.playing) return;
    this.playing = false;
    this._changed();
  }

  toggle() {
    if (this.playing) this.pause();
    else this.play();
  }

  setRate(rate) {
    if (!RATES.includes(rate)) throw new Error(`unknown playback rate ${rate}`);
    this.rate = rate;
    this.solverAcc = 0;
    this._changed();
  }

  goLive() {
    this.playing = false;
    this.followLive = true;
    const run = this.run;
    if (run) this.index = Math.max(0, run.count - 1);
    this._changed();
  }

  /**
   * Advances the cursor to wall time nowMs (performance.now()). Returns true if
   * the cursor moved. Called once per animation frame by the app.
   */
  tick(nowMs) {
    const run = this.run;
    const last = this.lastNow;
    this.lastNow = nowMs;
    if (!run || run.count === 0) return false;
    if (this.followLive) {
      const newest = run.count - 1;
      if (newest !== this.index) {
        this.index = newest;
        this.simTime = run.records[newest].t_s;
        this._changed();
        return true;
      }
      return false;
    }
    if (!this.playing || last === null) return false;
    const dtMs = Math.max(0, Math.min(250, nowMs - last)); // a hidden tab does not jump
    const before = this.index;
    if (this.rate === 'solver') {
      this.solverAcc += dtMs;
      while (this.index < run.count - 1) {
        const ms = (run.records[this.index].solver || {}).solve_ms;
        const hold = Number.isFinite(ms) ? Math.max(ms, 1) : 1;
        if (this.solverAcc < hold) break;
        this.solverAcc -= hold;
        this.index += 1;
      }
      this.simTime = run.records[this.index].t_s;
    } else {
      this.simTime += (dtMs / 1000) * this.rate;
      this.index = run.indexAtTime(this.simTime);
    }
    if (this.index >= run.count - 1) {
      this.index = run.count - 1;
      if (!run.active) this.playing = false; // the end of a finished run
      else this.simTime = Math.min(this.simTime, run.records[this.index].t_s + 1); // wait for data
    }
    if (this.index !== before || !this.playing) this._changed();
    return this.index !== before;
  }
}

/** Loads a parsed run log into the hub as one finished run; returns the run. */
export function loadRecordedRun(hub, log, { id, label } = {}) {
  const raw = log;
  if (!raw || !Array.isArray(raw.steps)) throw new Error('not a dtmpc run log: it has no "steps" array');
  const run = hub.ensure({
    id: id ?? `file:${raw.scenario || 'run'}:${hub.runs.size}`,
    label: label ?? `${raw.scenario || 'run'} (file)`,
    planner: raw.planner, backend: raw.solver, model: raw.model, scenario: raw.scenario,
    world: raw.world, config: raw.config,
  });
  run.log = raw;
  for (const e of raw.edits || []) hub.addEdit(run.id, e); // before the replans they precede
  raw.steps.forEach((s, i) => hub.addReplan(run.id, { index: i, ...s }, NaN));
  run.setTrajectory(raw.trajectory || []);
  hub.setState(run.id, 'finished', raw.summary);
  return run;
}
