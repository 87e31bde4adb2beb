// Readers of the run-log schema (`dtmpc run --out`, `GET /api/runs/{id}/log`) and
// of the SSE events (`run`, `replan`, `run_state`). One replan record is the
// output of step_to_json (src/runlog/run_log.cc); docs/schema/run_log.schema.json
// is its JSON Schema and docs/dashboard.md "Event schema" names every field.
// The readers read those names only and never invent data: a field the record
// lacks reads as undefined/null/NaN and the view that needs it says so on its
// error line. The only quantities derived here are branchColumns' (absolute
// times, lateral acceleration, jerk: docs/dashboard.md "Derived on the page").

const DEFAULT_STATE_LAYOUT = 'x,y,psi,v,s';

/** Column index of each name in a layout string such as "x,y,psi,v,s". */
export function layoutIndex(layout) {
  const names = String(layout || DEFAULT_STATE_LAYOUT).split(',').map((s) => s.trim());
  const out = {};
  names.forEach((n, i) => (out[n] = i));
  return out;
}

const finite = (v) => (typeof v === 'number' && Number.isFinite(v) ? v : null);
const num = (v) => (typeof v === 'number' ? v : v === null || v === undefined ? NaN : Number(v));

/** Family of a chance-constraint label: "follow:phantom" -> "follow". */
export function constraintFamily(label) {
  const l = String(label);
  const i = l.indexOf(':');
  return i < 0 ? l : l.slice(0, i);
}

/**
 * One branch as columns over the horizon. t is the absolute simulation time of
 * each support point (t_replan + i t_s); accel and steering come from the inputs
 * (input i acts on [t_i, t_i+1]); the lateral acceleration a_lat = v psi_dot and
 * the jerk (finite difference of a, as in eq:cost_comfort_terms) are derived here.
 */
export function branchColumns(branch, stateLayout, inputLayout, t0, ts) {
  const si = layoutIndex(stateLayout);
  const ui = layoutIndex(inputLayout || 'delta,a,s_dot');
  const states = branch.states || [];
  const inputs = branch.inputs || [];
  const n = states.length;
  const col = () => new Float64Array(n);
  const c = { t: col(), x: col(), y: col(), psi: col(), v: col(), s: col(), a: col(), delta: col(),
    alat: col(), jerk: col() };
  for (let i = 0; i < n; ++i) {
    const r = states[i];
    c.t[i] = t0 + i * ts;
    c.x[i] = num(r[si.x]);
    c.y[i] = num(r[si.y]);
    c.psi[i] = num(r[si.psi]);
    c.v[i] = num(r[si.v]);
    c.s[i] = num(r[si.s]);
    const u = inputs[Math.min(i, inputs.length - 1)];
    c.a[i] = u ? num(u[ui.a]) : NaN;
    c.delta[i] = u ? num(u[ui.delta]) : NaN;
  }
  for (let i = 0; i < n; ++i) {
    const j = Math.min(n - 1, i + 1);
    const k = j === i ? Math.max(0, i - 1) : i;
    const dt = (j - k) * ts;
    let dpsi = c.psi[j] - c.psi[k];
    dpsi = Math.atan2(Math.sin(dpsi), Math.cos(dpsi));
    c.alat[i] = dt > 0 ? (c.v[i] * dpsi) / dt : 0;
    c.jerk[i] = i + 1 < inputs.length ? (c.a[i + 1] - c.a[i]) / ts : NaN;
  }
  return c;
}

/** Reads the world block (static geometry and constants) tolerantly. */
export function readWorld(world, config) {
  const w = world || {};
  const h = (config && config.horizon) || {};
  const veh = (config && config.vehicle) || {};
  const egoW = w.ego || {};
  const length = finite(egoW.length_m) ?? finite(veh.length_m);
  const width = finite(egoW.width_m) ?? finite(veh.width_m);
  // The covering circles of eq:collision_ellipse as the world gives them (EgoCircles::covering).
  const offsets = Array.isArray(egoW.circle_offsets_m) ? egoW.circle_offsets_m : [];
  const radius = finite(egoW.circle_radius_m);
  const cfg = (path, fallback = null) => {
    let o = config;
    for (const p of path) o = o && o[p];
    return finite(o) ?? fallback;
  };
  return {
    raw: w,
    routes: (w.routes || []).map((r) => ({
      id: r.id,
      speedLimit: finite(r.speed_limit_mps),
      halfWidth: finite(r.lane_half_width_m),
      centerline: r.centerline_m || [],
    })),
    occluders: (w.occluders || []).map((o) => ({ id: o.id, polygon: o.polygon_m || [] })),
    intersections: w.intersections || [],
    agents: w.agents || [],
    ego: { route: egoW.route, length, width, offsets, radius },
    ts: finite(w.sample_time_s) ?? finite(h.sample_time_s),
    N: finite(w.num_steps) ?? finite(h.num_steps),
    k: finite(w.pinned_steps) ?? finite(h.pinned_steps),
    riskAlpha: finite(w.risk_alpha) ?? cfg(['safety', 'risk_alpha']),
    quantile: finite(w.quantile),
    epsilon: finite(w.ellipse_epsilon_m) ?? cfg(['safety', 'ellipse_epsilon_m']),
    sensorRange: finite(w.sensor_range_m) ?? cfg(['sensor', 'range_m']),
    planner: w.planner, model: w.model, backend: w.backend,
  };
}

function readObjects(perception) {
  const objs = (perception && perception.objects) || [];
  return objs.map((o) => ({
    id: o.id,
    x: num(o.x_m), y: num(o.y_m),
    psi: num(o.heading_rad),
    v: num(o.speed_mps),
    cov: o.covariance_m2 ?? null,
    p: num(o.existence_probability),
    route: o.route, group: o.group,
    length: num(o.length_m), width: num(o.width_m),
    raw: o,
  }));
}

function readTruth(truth) {
  const t = truth || {};
  const agents = (t.agents || []).map((a) => ({
    id: a.id, x: num(a.x_m), y: num(a.y_m), psi: num(a.heading_rad),
    v: num(a.speed_mps), real: a.real !== false,
    length: num(a.length_m), width: num(a.width_m), raw: a,
  }));
  const e = t.ego || null;
  const ego = e && { x: num(e.x_m), y: num(e.y_m), psi: num(e.psi_rad), v: num(e.v_mps) };
  return { ego, agents };
}

/** Predictions: columnar per object ({id, s_m: [...], ellipse_m: [[a, b], ...]}) as
 *  step_to_json writes them; sigma_lon_m, sigma_lat_m and ellipse_m are the ReplanRecord's. */
function readPredictions(pred) {
  return (pred || []).map((p) => {
    const n = Math.max(...['s_m', 'x_m', 'sigma_lon_m'].map((k) => (Array.isArray(p[k]) ? p[k].length : 0)));
    const at = (k, i) => (Array.isArray(p[k]) ? p[k][i] : undefined);
    const samples = [];
    for (let i = 0; i < n; ++i) {
      samples.push({ index: i, s: num(at('s_m', i)), d: num(at('d_m', i)), sigmaLon: num(at('sigma_lon_m', i)),
        sigmaLat: num(at('sigma_lat_m', i)), x: num(at('x_m', i)), y: num(at('y_m', i)),
        psi: num(at('heading_rad', i)), near: at('near_route', i) === undefined ? true : Boolean(at('near_route', i)),
        axes: at('ellipse_m', i) || null });
    }
    return { id: p.id, p: num(p.existence_probability), length: num(p.length_m), width: num(p.width_m), samples };
  });
}

/**
 * Normalises one replan record (the `replan` event data or `steps[i]` of a log).
 * `world` is the result of readWorld. Keeps the raw record as `.raw`.
 */
export function readRecord(raw, world, fallbackIndex) {
  if (!raw || typeof raw !== 'object') throw new Error('replan record is not an object');
  const t = finite(raw.t_s);
  if (t === null) throw new Error('replan record has no numeric t_s');
  const plan = raw.plan || {};
  const ts = world.ts;
  const branches = (plan.branches || []).map((b) => ({
    maneuver: b.maneuver,
    weight: finite(b.weight) ?? 0,
    cols: branchColumns(b, plan.state_layout, plan.input_layout, t, ts),
  }));
  const margins = {};
  for (const m of raw.chance_margins || []) {
    const v = finite(m.margin_m);
    if (v === null) continue;
    const key = m.constraint;
    margins[key] = key in margins ? Math.min(margins[key], v) : v;
  }
  let dmin = null;
  for (const c of raw.collision_distance || []) {
    const v = finite(c.min_distance);
    if (v !== null) dmin = dmin === null ? v : Math.min(dmin, v);
  }
  const solver = raw.solver || {};
  const si = layoutIndex(plan.state_layout);
  const em = raw.ego_measured || [];
  return {
    raw,
    index: Number.isInteger(raw.index) ? raw.index : fallbackIndex,
    t,
    accepted: raw.accepted !== false,
    note: raw.note || '',
    ego: { x: num(em[si.x]), y: num(em[si.y]), psi: num(em[si.psi]), v: num(em[si.v]), s: num(em[si.s]) },
    k: finite(plan.pinned_steps) ?? world.k,
    sharedUntil: finite(plan.shared_until_index) ?? 2 * world.k,
    branches,
    weights: raw.weights || {},
    decision: raw.decision ?? '',
    margins,
    dmin,
    minClearance: finite(raw.min_clearance_m),
    visibleUntil: finite(raw.visible_until_s_m),
    yieldStop: finite(raw.yield_stop_s_m),
    zPlan: raw.z_plan || null,
    solver: {
      name: solver.name, status: solver.status, iterations: finite(solver.iterations),
      solveMs: finite(solver.solve_ms), variables: finite(solver.variables),
      constraints: finite(solver.constraints), objective: finite(solver.objective),
    },
    tPin: finite(raw.t_pin_s),
    emittedMs: finite(raw.emitted_unix_ms),
    objects: readObjects(raw.perception),
    truth: readTruth(raw.truth),
    predictions: readPredictions(raw.predictions),
    ticks: raw.ticks || [],
    verdict: raw.verdict ?? null,
    runId: raw.run_id,
  };
}

/** Reads a whole run log (a parsed `dtmpc run --out` file). Throws with a reason. */
export function readRunLog(json) {
  if (!json || typeof json !== 'object' || !Array.isArray(json.steps)) {
    throw new Error('not a dtmpc run log: it has no "steps" array');
  }
  const world = readWorld(json.world, json.config);
  const records = json.steps.map((s, i) => readRecord(s, world, i));
  return {
    schema: json.schema || 'dtmpc.run/1',
    scenario: json.scenario,
    planner: json.planner,
    model: json.model,
    backend: json.solver ?? (json.world && json.world.backend),
    config: json.config,
    world,
    records,
    trajectory: json.trajectory || [],
    summary: json.summary || null,
    raw: json,
  };
}
