// The scenario draft: the document the editor edits, shared by every panel
// through the RunHub (hub.draft) — the editor shows it as a form, the scene as
// draggable handles (edit mode), the DT-vs-conventional and race panels start
// their runs from its last valid document. Nothing here touches the DOM.
//
// Three documents: `loaded` as the server gave it, `working` what the fields and
// handles show (possibly invalid), `doc` the last document the server's strict
// loader accepted (what runs start from). `effective` is the server's effective
// scenario (defaults filled in): routes and shown fallbacks come from it.
//
// Listeners get one change {kind, pointer?}:
//   'loaded'  a new document (the form is rebuilt; nothing to validate)
//   'field'   one value set or cleared (validate now)
//   'list'    an agent or occluder added or removed (rebuild the form, validate)
//   'drag'    a handle moves in the scene (redraw only; `version` bumped)
//   'drop'    a handle was released (rebuild the form, validate)
//   'valid'   `doc` became the draft (the server accepted it)
//   'live'    the run the edits apply to from its current instant changed (`live`)
//
// Edits from the current instant: `live` names the active run the editor's edits
// apply to (server: POST /api/runs/{id}/edit), or null when an edit restarts the
// run from t = 0. The scene's handles then stand where the agents are now — the
// truth of that run's newest replan — shifted by what the working document moved
// them (s_m' - s_m of the last valid document: the server moves an agent by the
// same amount, sim/world.h), and a drop sets s_m so that the agent lands where it
// was dropped.
import { getPointer, setPointer } from './pointer.js';
import { readWorld } from './schema.js';
import { Polyline } from './route.js';
import { boxCorners } from './geometry.js';

const clone = (o) => JSON.parse(JSON.stringify(o));

export class ScenarioDraft {
  constructor() {
    this.name = null;
    this.loaded = null;
    this.doc = null;
    this.working = null;
    this.effective = {};
    this.world = null;
    this.lines = new Map();
    this.live = null; // run id the edits apply to from its current instant, or null
    this.version = 0; // bumped on every change (views key their drawing on it)
    this.listeners = new Set();
  }

  on(fn) {
    this.listeners.add(fn);
    return () => this.listeners.delete(fn);
  }

  _changed(change) {
    this.version += 1;
    for (const fn of this.listeners) fn(change);
  }

  /** A scenario as GET /api/scenarios/{name} answers it ({document, effective}). */
  load(name, body) {
    this.name = name;
    this.loaded = clone(body.document);
    this.doc = clone(body.document);
    this.working = clone(body.document);
    this.effective = body.effective || {};
    this._rebuildWorld();
    this._changed({ kind: 'loaded' });
  }

  /** True when the last valid document differs from the loaded one. */
  get edited() {
    return JSON.stringify(this.doc) !== JSON.stringify(this.loaded ?? null);
  }

  /** Edits apply from the current instant of run `runId` (null: they restart from t = 0). */
  setLive(runId) {
    const id = runId === null || runId === undefined ? null : String(runId);
    if (id === this.live) return;
    this.live = id;
    this._changed({ kind: 'live' });
  }

  /** Back to `doc` (an undo): the working and the last valid document become it. */
  restore(doc) {
    this.doc = clone(doc);
    this.working = clone(doc);
    this._rebuildWorld();
    this._changed({ kind: 'loaded' });
  }

  /** The server accepted `doc` (a copy of the draft taken when it was sent). */
  accept(doc) {
    this.doc = doc;
    this._changed({ kind: 'valid' });
  }

  snapshot() {
    return clone(this.working);
  }

  effectiveConfig() {
    return this.effective.config || {};
  }

  /** Value shown for a pointer: the draft's, else the effective scenario's. */
  shown(pointer, fallback) {
    const v = getPointer(this.working, pointer);
    if (v !== undefined) return v;
    const e = getPointer(this.effective, pointer);
    return e !== undefined ? e : fallback;
  }

  /** World of the draft: routes from the effective scenario, occluders from the draft. */
  _rebuildWorld() {
    const ew = this.effective.world || {};
    // in the world's names (world_to_json): the document's polygon is the world's polygon_m
    const w = { ...ew, occluders: ((this.working && this.working.occluders) || []).map((o) => ({ id: o.id, polygon_m: o.polygon })) };
    this.world = readWorld(w, this.effectiveConfig());
    this.lines = new Map();
    for (const r of this.world.routes) if (r.centerline_m.length >= 2) this.lines.set(r.id, new Polyline(r.centerline_m));
  }

  /** Sets the value at `pointer`; undefined removes the key (back to the default). */
  edit(pointer, value) {
    if (value === undefined) {
      const parts = pointer.split('/');
      const key = parts.pop();
      const parent = getPointer(this.working, parts.join('/'));
      if (parent && typeof parent === 'object') delete parent[key];
    } else {
      setPointer(this.working, pointer, value);
    }
    this._rebuildWorld();
    this._changed({ kind: 'field', pointer });
  }

  removeAt(list, i) {
    this.working[list].splice(i, 1);
    this._rebuildWorld();
    this._changed({ kind: 'list', pointer: `/${list}/${i}` });
  }

  /** A standing agent 30 m ahead of the ego on the ego's route: of its start, or
   *  of `egoNowS` (the ego's position now, for an edit from the current instant). */
  addAgent(egoNowS) {
    const route = this.world.routes[0];
    if (!route) return;
    const ego = this.working.ego || {};
    const n = (this.working.agents || []).length + 1;
    const from = Number.isFinite(egoNowS) ? egoNowS : ego.s_m || 0;
    this.working.agents = this.working.agents || [];
    this.working.agents.push({ id: `agent${n}`, route: ego.route || route.id, s_m: Math.round((from + 30) * 10) / 10, speed_mps: 0 });
    this._changed({ kind: 'list', pointer: `/agents/${n - 1}` });
  }

  /** An 8 m × 6 m occluder 25 m ahead of the ego, 8 m to its left. */
  addOccluder() {
    const ego = this.working.ego || {};
    const line = this.lines.get(ego.route) || this.lines.values().next().value;
    if (!line) return;
    const p = line.toCartesian((ego.s_m || 0) + 25, 8);
    const n = (this.working.occluders || []).length + 1;
    const r = (v) => Math.round(v * 10) / 10;
    this.working.occluders = this.working.occluders || [];
    this.working.occluders.push({ id: `occluder${n}`,
      polygon: [[r(p.x - 4), r(p.y - 3)], [r(p.x + 4), r(p.y - 3)], [r(p.x + 4), r(p.y + 3)], [r(p.x - 4), r(p.y + 3)]] });
    this._rebuildWorld();
    this._changed({ kind: 'list', pointer: `/occluders/${n - 1}` });
  }

  /**
   * Draggable handles of the scene's edit mode (world coordinates). `now`: the
   * truth agents ([{id, s_m}], s along their routes) of the live run's newest
   * replan — agents stand where they are now, plus what the working document
   * moved them, and the ego's start is not a handle; without it, at their s_m
   * (the start of a run).
   */
  handles(now = null) {
    if (!this.working || !this.world) return [];
    const out = [];
    const egoSpec = this.working.ego || {};
    const egoLine = this.lines.get(egoSpec.route);
    // the ego's start: not shown while editing from the current instant (it cannot change then)
    if (!now && egoLine && Number.isFinite(egoSpec.s_m)) {
      const p = egoLine.toCartesian(egoSpec.s_m, egoSpec.d_m || 0);
      out.push({ kind: 'ego', x: p.x, y: p.y, box: boxCorners(p.x, p.y, p.psi, this.world.ego.length_m, this.world.ego.width_m) });
    }
    const truth = new Map((now || []).map((t) => [t.id, t]));
    const valid = new Map(((this.doc && this.doc.agents) || []).map((a) => [a.id, a]));
    (this.working.agents || []).forEach((a, i) => {
      const line = this.lines.get(a.route);
      if (!line || !Number.isFinite(a.s_m)) return;
      // shift: s_m minus where the agent is shown (0 at the start of a run)
      let shift = 0;
      const t = truth.get(a.id);
      const v = valid.get(a.id);
      if (t && v && v.route === a.route && Number.isFinite(t.s_m) && Number.isFinite(v.s_m)) shift = v.s_m - t.s_m;
      const s = a.s_m - shift;
      const p = line.toCartesian(s, a.d_m || 0);
      out.push({ kind: 'agent', index: i, id: a.id, x: p.x, y: p.y, s, shift, label: a.id, real: a.real !== false,
        box: boxCorners(p.x, p.y, p.psi, a.length_m || 4.5, a.width_m || 1.8) });
    });
    (this.working.occluders || []).forEach((o, i) => {
      (o.polygon || []).forEach((v, j) => out.push({ kind: 'vertex', occluder: i, vertex: j, x: v[0], y: v[1] }));
    });
    return out;
  }

  /** A drag of handle `h` to world point (wx, wy): agents move along (s) and
   *  across (d) their route, occluder vertices anywhere (0.1 m grid).
   *  phase 'move' while dragging, 'end' on release. */
  drag(h, wx, wy, phase) {
    const r1 = (v) => Math.round(v * 10) / 10;
    let pointer = null;
    if (h.kind === 'agent') {
      const a = this.working.agents[h.index];
      const line = this.lines.get(a.route);
      const f = line.toFrenet(wx, wy);
      a.s_m = r1(Math.max(0, f.s + (h.shift || 0))); // lands at f.s now (handles())
      if (Math.abs(f.d) > 0.05 || a.d_m !== undefined) a.d_m = r1(f.d);
      pointer = `/agents/${h.index}`;
    } else if (h.kind === 'vertex') {
      this.working.occluders[h.occluder].polygon[h.vertex] = [r1(wx), r1(wy)];
      this._rebuildWorld();
      pointer = `/occluders/${h.occluder}/polygon/${h.vertex}`;
    }
    this._changed({ kind: phase === 'end' ? 'drop' : 'drag', pointer });
  }
}
