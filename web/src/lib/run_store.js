// Columnar storage of one run's replans, appended as they arrive (live) or all
// at once (recorded file). Views read columns; nothing here draws.
import { readRecord, readWorld, constraintFamily, marginByConstraint } from './schema.js';
import { ScenarioDraft } from './draft.js';

/** A growable Float64 column (amortised doubling; NaN for missing values). */
export class Column {
  constructor(capacity = 64) {
    this.data = new Float64Array(capacity);
    this.length = 0;
  }
  push(v) {
    if (this.length === this.data.length) {
      const d = new Float64Array(this.data.length * 2);
      d.set(this.data);
      this.data = d;
    }
    this.data[this.length++] = typeof v === 'number' ? v : NaN;
  }
  view() {
    return this.data.subarray(0, this.length);
  }
  /** A plain array view (uPlot wants arrays with null for gaps). */
  toArray() {
    const out = new Array(this.length);
    for (let i = 0; i < this.length; ++i) out[i] = Number.isFinite(this.data[i]) ? this.data[i] : null;
    return out;
  }
}

/**
 * One run: its world, its replan records by index (each the record object as the
 * server or the file gave it: the run-log schema's names) and per-replan columns
 * (t_s, solver.solve_ms, ... of every record, for the time plots).
 */
export class Run {
  constructor({ id, label = '', planner = '', backend = '', model = '', scenario = '', world = null,
    config = null, group = null, raceBackends = null } = {}) {
    this.id = id;
    this.label = label;
    this.planner = planner;
    this.backend = backend;
    this.model = model;
    this.scenario = scenario;
    this.group = group;
    this.config = config;
    // a race (docs/dashboard.md): its backends (the reference first), one
    // comparison per replan index as the server computed it, the standings so far
    this.raceBackends = raceBackends;
    this.race = [];
    this.raceStandings = null;
    this.worldRaw = world;
    this.world = readWorld(world, config);
    this.records = [];
    this.state = 'running';
    this.summary = null;
    this.version = 0; // bumped on every change; views redraw when it moves
    this.duplicates = 0;
    // per replan, named after the record's field: t_s, solver.solve_ms, solver.iterations,
    // t_pin_s (in ms), verdict.min_collision_distance, min_clearance_m, accepted (1/0) and
    // the replan-to-page latency (the receiving wall clock minus emitted_unix_ms)
    this.cols = { t_s: new Column(), solve_ms: new Column(), iterations: new Column(), t_pin_ms: new Column(),
      min_collision_distance: new Column(), min_clearance_m: new Column(), accepted: new Column(),
      latency_ms: new Column() };
    this.weightCols = new Map(); // maneuver -> Column
    this.marginCols = new Map(); // constraint label -> Column
    this.ticks = []; // executed history, in time order
    this.lastTickT = -Infinity;
    this.edits = []; // edits applied from the current instant (addEdit), in order
  }

  /**
   * Appends an edit applied from the current instant (the `edit` event, a log's
   * "edits" entry: index, before_replan, t_s, patch, undo_of, warm_start,
   * pinned_inputs, world, config), in its own names; its world is read by
   * readWorld (the run's world until then if the edit carries none). Replans from
   * before_replan on are read with its world. An edit whose index is already
   * present is a duplicate (dropped).
   */
  addEdit(raw) {
    const index = Number.isInteger(raw.index) ? raw.index : this.edits.length;
    if (index < this.edits.length) {
      this.duplicates += 1;
      return false;
    }
    const before = Number.isInteger(raw.before_replan) ? raw.before_replan : this.records.length;
    this.edits.push({
      ...raw,
      index,
      before_replan: before,
      patch: Array.isArray(raw.patch) ? raw.patch : [],
      undo_of: Number.isInteger(raw.undo_of) ? raw.undo_of : null,
      world: raw.world ? readWorld(raw.world, raw.config) : this.worldFor(before),
    });
    this.version += 1;
    return true;
  }

  /** The world replan `index` was planned in: the run's, or that of the last edit before it. */
  worldFor(index) {
    let w = this.world;
    for (const e of this.edits) if (e.before_replan <= index) w = e.world;
    return w;
  }

  /** The edit applied just before replan `index` (the last one, if several), or null. */
  editBefore(index) {
    let found = null;
    for (const e of this.edits) if (e.before_replan === index) found = e;
    return found;
  }

  /** Still producing replans (running or paused on the server). */
  get active() {
    return this.state === 'running' || this.state === 'paused';
  }

  get count() {
    return this.records.length;
  }

  get last() {
    return this.records[this.records.length - 1] || null;
  }

  _column(map, key) {
    let c = map.get(key);
    if (!c) {
      c = new Column();
      for (let i = 0; i < this.records.length; ++i) c.push(NaN); // back-fill earlier replans
      map.set(key, c);
    }
    return c;
  }

  /**
   * Appends a raw record. Records arrive in index order; a record whose index is
   * already present is a duplicate (reconnect) and is dropped and counted.
   * `receivedMs` (wall clock) gives the replan-to-page latency with emitted_unix_ms.
   */
  add(raw, receivedMs = NaN) {
    const idx = Number.isInteger(raw.index) ? raw.index : this.records.length;
    if (idx < this.records.length) {
      this.duplicates += 1;
      return false;
    }
    if (idx > this.records.length) {
      throw new Error(`run ${this.id}: replan ${idx} arrived after ${this.records.length - 1} (a gap)`);
    }
    const r = readRecord(raw);
    const margins = marginByConstraint(r);
    const weights = r.weights || {};
    // new maneuvers / constraint labels get a column back-filled for earlier replans
    for (const name of Object.keys(weights)) this._column(this.weightCols, name);
    for (const label of Object.keys(margins)) this._column(this.marginCols, label);
    this.records.push(r);
    const c = this.cols;
    const solver = r.solver || {};
    const verdict = r.verdict || {};
    c.t_s.push(r.t_s);
    c.solve_ms.push(solver.solve_ms);
    c.iterations.push(solver.iterations);
    c.t_pin_ms.push(typeof r.t_pin_s === 'number' ? r.t_pin_s * 1e3 : NaN);
    c.min_collision_distance.push(verdict.min_collision_distance);
    c.min_clearance_m.push(r.min_clearance_m);
    c.accepted.push(r.accepted ? 1 : 0);
    c.latency_ms.push(r.emitted_unix_ms ? receivedMs - r.emitted_unix_ms : NaN);
    for (const [name, col] of this.weightCols) col.push(weights[name]);
    for (const [label, col] of this.marginCols) col.push(margins[label]);
    for (const tick of r.ticks || []) this._addTick(tick);
    this.version += 1;
    return true;
  }

  _addTick(tick) {
    if (!(tick.t_s > this.lastTickT)) return;
    this.ticks.push(tick);
    this.lastTickT = tick.t_s;
  }

  /** A recorded run's trajectory rows become the executed history. */
  setTrajectory(rows) {
    for (const row of rows) this._addTick(row);
    this.version += 1;
  }

  /** Index of the last replan with t <= time (0 if none). */
  indexAtTime(time) {
    const t = this.cols.t_s.view();
    let lo = 0;
    let hi = t.length - 1;
    if (hi < 0 || time <= t[0]) return 0;
    if (time >= t[hi]) return hi;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (t[mid] <= time) lo = mid;
      else hi = mid;
    }
    return lo;
  }

  /** Families present among the margin labels ("follow", "visibility", ...). */
  marginFamilies() {
    return [...new Set([...this.marginCols.keys()].map(constraintFamily))];
  }

  /** One `race` event: replan data.index's comparison and the standings so far. */
  addRace(data) {
    if (!Number.isInteger(data.index) || data.index < 0) throw new Error(`run ${this.id}: race event without an index`);
    this.race[data.index] = data;
    if (Array.isArray(data.standings)) this.raceStandings = data.standings;
    if (!this.raceBackends && Array.isArray(data.entries)) this.raceBackends = data.entries.map((e) => e.backend);
    this.version += 1;
  }

  setState(state, summary) {
    this.state = state;
    if (summary) this.summary = summary;
    this.version += 1;
  }
}

/**
 * The page's shared state: all runs it knows, by id, with change listeners (run
 * list, race, compare); the scenario draft every panel edits or starts runs from
 * (draft.js); and named selections of runs (the runs a compare or race started),
 * so that panels share them through the hub, never through each other's fields.
 */
export class RunHub {
  constructor() {
    this.runs = new Map();
    this.listeners = new Set();
    this.replansReceived = 0;
    this.draft = new ScenarioDraft();
    this.selections = new Map(); // name -> [run id]
    this.selectionVersion = 0;
  }
  on(fn) {
    this.listeners.add(fn);
    return () => this.listeners.delete(fn);
  }
  _emit(kind, run) {
    for (const fn of this.listeners) fn(kind, run);
  }
  get(id) {
    return this.runs.get(String(id));
  }
  ensure(meta) {
    const id = String(meta.id);
    let run = this.runs.get(id);
    if (!run) {
      run = new Run({ ...meta, id });
      this.runs.set(id, run);
      this._emit('run', run);
    }
    return run;
  }
  addReplan(runId, raw, receivedMs) {
    const run = this.runs.get(String(runId)) || this.ensure({ id: runId });
    const added = run.add(raw, receivedMs);
    if (added) {
      this.replansReceived += 1;
      this._emit('replan', run);
    }
    return added;
  }
  addEdit(runId, raw) {
    const run = this.runs.get(String(runId)) || this.ensure({ id: runId });
    const added = run.addEdit(raw);
    if (added) this._emit('edit', run);
    return added;
  }
  addRace(runId, data) {
    const run = this.runs.get(String(runId));
    if (!run) throw new Error(`race event of unknown run ${runId}`);
    run.addRace(data);
    this._emit('race', run);
  }
  setState(runId, state, summary) {
    const run = this.runs.get(String(runId));
    if (!run) return;
    run.setState(state, summary);
    this._emit('state', run);
  }
  /** Names the runs of a selection (e.g. 'compare': the runs a compare started). */
  select(name, ids) {
    this.selections.set(name, ids.map(String));
    this.selectionVersion += 1;
    this._emit('selection', null);
  }
  /** Run ids of a selection ([] if none). */
  selection(name) {
    return this.selections.get(name) || [];
  }
  /** Runs started by one compare/race request, in arrival order. */
  group(group) {
    return [...this.runs.values()].filter((r) => r.group === group);
  }
}
