// Readers of the run-log schema (`dtmpc run --out`, `GET /api/runs/{id}/log`) and
// of the SSE events (`run`, `replan`, `run_state`). One replan record is the
// output of step_to_json (src/runlog/run_log.cc); docs/schema/run_log.schema.json
// is its JSON Schema and docs/dashboard.md "Event schema" names every field.
//
// The page keeps every record as the JSON object the server or the file gave and
// the views read the record's own field names (`rec.t_s`, `rec.solver.solve_ms`,
// `rec.perception.objects[i].x_m`, `rec.predictions[j].ellipse_m[i]`, ...). The
// readers here check the record and never invent data: a field the record lacks
// reads as undefined/null and the view that needs it says so on its error line.
//
// The quantities the page derives all live in this file (docs/dashboard.md
// "Derived on the page"): the columns of a branch (planColumns: absolute times,
// the layout's state and input columns, lateral acceleration, jerk), a row of a
// layout by its names (layoutRow: ego_measured), the smallest margin per
// constraint label (marginByConstraint) and the world's constants filled in
// from the config where the world lacks them (readWorld).

const DEFAULT_STATE_LAYOUT = 'x,y,psi,v,s';
const DEFAULT_INPUT_LAYOUT = 'delta,a,s_dot';

/** Column index of each name in a layout string such as "x,y,psi,v,s". */
export function layoutIndex(layout) {
  const names = String(layout || DEFAULT_STATE_LAYOUT).split(',').map((s) => s.trim());
  const out = {};
  names.forEach((n, i) => (out[n] = i));
  return out;
}

const finite = (v) => (typeof v === 'number' && Number.isFinite(v) ? v : null);
const num = (v) => (typeof v === 'number' ? v : v === null || v === undefined ? NaN : Number(v));

/** One row (e.g. ego_measured) keyed by the layout's names: {x, y, psi, v, s, ...}; NaN where missing. */
export function layoutRow(row, layout) {
  const out = {};
  const r = Array.isArray(row) ? row : [];
  for (const [name, i] of Object.entries(layoutIndex(layout))) out[name] = num(r[i]);
  return out;
}

/** Family of a chance-constraint label: "follow:phantom" -> "follow". */
export function constraintFamily(label) {
  const l = String(label);
  const i = l.indexOf(':');
  return i < 0 ? l : l.slice(0, i);
}

/**
 * One branch as columns over the horizon, keyed by the names of the state and
 * input layouts (x, y, psi, v, s, ...; delta, a, s_dot) plus three derived ones:
 * t, the absolute simulation time of each support point (t0 + i ts); a_lat, the
 * lateral acceleration v psi_dot; jerk, the finite difference of a (as in
 * eq:cost_comfort_terms). Input i acts on [t_i, t_i+1]; the last state holds the
 * last input.
 */
export function branchColumns(branch, stateLayout, inputLayout, t0, ts) {
  const si = layoutIndex(stateLayout);
  const ui = layoutIndex(inputLayout || DEFAULT_INPUT_LAYOUT);
  const states = branch.states || [];
  const inputs = branch.inputs || [];
  const n = states.length;
  const c = {};
  for (const name of ['t', 'a_lat', 'jerk', ...Object.keys(si), ...Object.keys(ui)]) c[name] = new Float64Array(n);
  for (let i = 0; i < n; ++i) {
    const r = states[i];
    c.t[i] = t0 + i * ts;
    for (const [name, j] of Object.entries(si)) c[name][i] = num(r[j]);
    const u = inputs[Math.min(i, inputs.length - 1)];
    for (const [name, j] of Object.entries(ui)) c[name][i] = u ? num(u[j]) : NaN;
  }
  const psi = c.psi || new Float64Array(n).fill(NaN);
  const v = c.v || new Float64Array(n).fill(NaN);
  const a = c.a || new Float64Array(n).fill(NaN);
  for (let i = 0; i < n; ++i) {
    const j = Math.min(n - 1, i + 1);
    const k = j === i ? Math.max(0, i - 1) : i;
    const dt = (j - k) * ts;
    let dpsi = psi[j] - psi[k];
    dpsi = Math.atan2(Math.sin(dpsi), Math.cos(dpsi));
    c.a_lat[i] = dt > 0 ? (v[i] * dpsi) / dt : 0;
    c.jerk[i] = i + 1 < inputs.length ? (a[i + 1] - a[i]) / ts : NaN;
  }
  return c;
}

const columnCache = new WeakMap();

/**
 * The columns of every branch of a record's plan (branchColumns, in the order of
 * plan.branches), with the sample time of `world` (readWorld); computed once
 * per record.
 */
export function planColumns(record, world) {
  let cols = columnCache.get(record);
  if (!cols) {
    const plan = record.plan || {};
    cols = (plan.branches || []).map((b) =>
      branchColumns(b, plan.state_layout, plan.input_layout, record.t_s, world.sample_time_s));
    columnCache.set(record, cols);
  }
  return cols;
}

/** The smallest margin_m of each chance-constraint label over the record's support points. */
export function marginByConstraint(record) {
  const margins = {};
  for (const m of record.chance_margins || []) {
    const v = finite(m.margin_m);
    if (v === null) continue;
    const key = m.constraint;
    margins[key] = key in margins ? Math.min(margins[key], v) : v;
  }
  return margins;
}

/**
 * The world block (world_to_json: static geometry and constants) in its own
 * names. Lists the world lacks read as empty; the constants it lacks (a world
 * built before the run started) are taken from the config (horizon, safety,
 * sensor, vehicle), else null.
 */
export function readWorld(world, config) {
  const w = world || {};
  const cfg = (path) => {
    let o = config;
    for (const p of path) o = o && o[p];
    return finite(o);
  };
  const egoW = w.ego || {};
  return {
    ...w,
    routes: (w.routes || []).map((r) => ({ ...r, centerline_m: r.centerline_m || [] })),
    occluders: (w.occluders || []).map((o) => ({ ...o, polygon_m: o.polygon_m || [] })),
    intersections: w.intersections || [],
    agents: w.agents || [],
    ego: {
      ...egoW,
      length_m: finite(egoW.length_m) ?? cfg(['vehicle', 'length_m']),
      width_m: finite(egoW.width_m) ?? cfg(['vehicle', 'width_m']),
      // the covering circles of eq:collision_ellipse as the world gives them (EgoCircles::covering)
      circle_offsets_m: Array.isArray(egoW.circle_offsets_m) ? egoW.circle_offsets_m : [],
      circle_radius_m: finite(egoW.circle_radius_m),
    },
    sample_time_s: finite(w.sample_time_s) ?? cfg(['horizon', 'sample_time_s']),
    num_steps: finite(w.num_steps) ?? cfg(['horizon', 'num_steps']),
    pinned_steps: finite(w.pinned_steps) ?? cfg(['horizon', 'pinned_steps']),
    risk_alpha: finite(w.risk_alpha) ?? cfg(['safety', 'risk_alpha']),
    quantile: finite(w.quantile),
    ellipse_epsilon_m: finite(w.ellipse_epsilon_m) ?? cfg(['safety', 'ellipse_epsilon_m']),
    sensor_range_m: finite(w.sensor_range_m) ?? cfg(['sensor', 'range_m']),
  };
}

/**
 * Checks one replan record (the `replan` event data or `steps[i]` of a log) and
 * returns it as it is. Throws with a reason when it is not a record.
 */
export function readRecord(raw) {
  if (!raw || typeof raw !== 'object') throw new Error('replan record is not an object');
  if (finite(raw.t_s) === null) throw new Error('replan record has no numeric t_s');
  if (!Number.isInteger(raw.index)) throw new Error(`replan record at t_s = ${raw.t_s} has no integer index`);
  return raw;
}

/** Reads a whole run log (a parsed `dtmpc run --out` file). Throws with a reason. */
export function readRunLog(json) {
  if (!json || typeof json !== 'object' || !Array.isArray(json.steps)) {
    throw new Error('not a dtmpc run log: it has no "steps" array');
  }
  return {
    schema: json.schema || 'dtmpc.run/1',
    scenario: json.scenario,
    planner: json.planner,
    model: json.model,
    backend: json.solver ?? (json.world && json.world.backend),
    config: json.config,
    world: readWorld(json.world, json.config),
    records: json.steps.map((s) => readRecord(s)),
    trajectory: json.trajectory || [],
    summary: json.summary || null,
    raw: json,
  };
}
