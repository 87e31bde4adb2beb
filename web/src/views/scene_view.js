// Scene: top-down Canvas 2D drawing of one replan — lanes and centerlines,
// occluders and the visible region, the ego with its three circles, perceived
// objects with their occupancy ellipses (with and without eps) and existence
// probabilities, ground truth (phantoms!), the pinned path, the shared prefix C,
// every branch (colour per maneuver, opacity by weight) and the Z-plan with its
// stop-position mean and quantile band. Pan (drag), zoom (wheel), follow-ego.
import { View, el } from './view.js';
import { ViewTransform } from '../lib/transform.js';
import { Polyline } from '../lib/route.js';
import { boxCorners, covarianceEllipse, readCovariance, normalQuantile, visibilityPolygon,
  pointInPolygon, ellipseDistance, distanceToPolyline } from '../lib/geometry.js';
import { maneuverColor, withAlpha } from '../lib/colors.js';
import { EQUATIONS } from '../lib/equations.js';
import { fmt } from '../lib/format.js';
import { bindSceneInput } from './scene_input.js';
import { layoutRow, planColumns } from '../lib/schema.js';

/** The ego's measured state of a record, by the names of its state layout (x, y, psi, v, s). */
const egoOf = (record) => layoutRow(record.ego_measured, record.plan && record.plan.state_layout);

export class SceneView extends View {
  static panel = { name: 'scene', area: 'scene' };

  constructor(app, root) {
    super(app, root);
    const check = (id, label, checked = false) => el('label', {}, el('input', { type: 'checkbox', id, checked }), ` ${label}`);
    root.prepend(
      el('div', { class: 'toolbar' }, check('follow-ego', 'follow ego', true),
        el('button', { id: 'fit-scene', type: 'button' }, 'fit'),
        check('edit-mode', 'edit scene'), check('teach-mode', 'teaching mode'),
        el('span', { class: 'legend', id: 'scene-legend' })),
      el('div', { class: 'canvas-wrap' }, el('canvas', { id: 'scene-canvas', 'data-testid': 'scene' }),
        el('div', { id: 'tooltip', class: 'tooltip', hidden: true, 'data-testid': 'tooltip' }),
        el('div', { id: 'scene-status', class: 'scene-status', hidden: true, 'data-testid': 'scene-status' })));
    this.canvas = root.querySelector('canvas');
    this.ctx = this.canvas.getContext('2d');
    this.tooltip = root.querySelector('#tooltip');
    this.status = root.querySelector('#scene-status'); // a failed replan says so over the scene
    this.tf = new ViewTransform({ scale: 9 });
    this.follow = root.querySelector('#follow-ego');
    this.teach = root.querySelector('#teach-mode');
    this.editMode = root.querySelector('#edit-mode');
    this.routeCache = new WeakMap();
    this.visCache = new WeakMap(); // record -> its visible region (drawVisible)
    this.hits = [];
    this.fittedRun = null;
    this.drag = null;
    this.hover = null;
    this.lastDrawn = null; // geometry of the last drawing, for tests: {ego, branches}
    root.querySelector('#fit-scene').addEventListener('click', () => {
      this.follow.checked = false;
      this.fitToRun(this.app.player.run);
      this.invalidate();
    });
    for (const c of [this.follow, this.teach, this.editMode]) c.addEventListener('change', () => this.invalidate());
    bindSceneInput(this);
    // the canvas size, kept from the observer: reading clientWidth every frame could force a layout
    this.size = { w: this.canvas.clientWidth, h: this.canvas.clientHeight };
    new ResizeObserver((entries) => {
      const r = entries[entries.length - 1].contentRect;
      this.size = { w: r.width, h: r.height };
      this.invalidate();
    }).observe(this.canvas);
  }

  key(frame) {
    const hub = this.app.hub;
    return `${super.key(frame)}|${this.tf.scale}|${this.tf.cx}|${this.tf.cy}|${this.size.w}x${this.size.h}|${this.follow.checked}|${this.editMode.checked}|${hub.draft.version}|${hub.selectionVersion}`;
  }

  routes(world) {
    let r = this.routeCache.get(world);
    if (!r) {
      r = new Map();
      for (const route of world.routes) {
        if (route.centerline_m.length >= 2) r.set(route.id, { spec: route, line: new Polyline(route.centerline_m) });
      }
      this.routeCache.set(world, r);
    }
    return r;
  }

  egoRoute(world) {
    const rs = this.routes(world);
    return (rs.get(world.ego.route) || rs.values().next().value || null);
  }

  fitToRun(run) {
    if (!run) return;
    const xs = [];
    const ys = [];
    for (const r of run.world.routes) for (const p of r.centerline_m) { xs.push(p[0]); ys.push(p[1]); }
    for (const o of run.world.occluders) for (const p of o.polygon_m) { xs.push(p[0]); ys.push(p[1]); }
    if (xs.length === 0) return;
    this.tf.fit(Math.min(...xs), Math.min(...ys), Math.max(...xs), Math.max(...ys));
  }

  render(frame) {
    const { run, record } = frame;
    const cv = this.canvas;
    const dpr = window.devicePixelRatio || 1;
    const { w, h } = this.size;
    if (cv.width !== Math.round(w * dpr) || cv.height !== Math.round(h * dpr)) {
      cv.width = Math.round(w * dpr);
      cv.height = Math.round(h * dpr);
    }
    this.tf.resize(w, h);
    const g = this.ctx;
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.fillStyle = '#eef1f4'; // opaque, so the exported PNG has the background too
    g.fillRect(0, 0, w, h);
    this.hits = [];
    const errors = [];
    const draft = this.app.hub.draft;
    const editing = this.editMode.checked;
    // Editing from the current instant (draft.live): the run goes on drawing, with the
    // handles where the agents are now; editing a start (restart from t = 0): the draft's world.
    const editingStart = editing && !this.liveEdit();
    const world = editingStart && draft.world ? draft.world : frame.world || (run ? run.world : null);
    if (!world) {
      g.fillStyle = '#68717d';
      g.fillText('no run yet: start one in the scenario editor, or open a run log', 12, 20);
      this.error('');
      return;
    }
    if (run && this.fittedRun !== run.id) {
      this.fittedRun = run.id;
      if (!this.follow.checked) this.fitToRun(run);
    }
    const ego = record ? egoOf(record) : null;
    if (ego && this.follow.checked && Number.isFinite(ego.x)) {
      this.tf.follow(ego.x, ego.y, ego.psi, Math.min(25, w / this.tf.scale / 4));
    }
    this.drawRoutes(g, world);
    this.drawOccluders(g, world);
    if (record && !editingStart) {
      if (world.routes.length === 0) errors.push('world has no routes: lanes not drawn');
      this.drawVisible(g, world, record);
      this.drawTruth(g, world, record);
      this.drawObjects(g, world, record, errors);
      this.drawZPlan(g, world, record, errors);
      this.drawPlan(g, world, record);
      this.drawFallback(g, record);
      this.drawEgo(g, world, record);
      this.drawOverlayRuns(g, world, run, record);
    }
    this.showStatus(record && !editingStart ? record : null);
    if (editing) this.drawEditHandles(g);
    this.drawScaleBar(g, w, h);
    this.error(errors.join('; '));
  }

  exports() {
    return [{ id: 'scene', title: 'scene', png: () => new Promise((resolve) => this.canvas.toBlob(resolve, 'image/png')) }];
  }

  path(g, xs, ys, from = 0, to = xs.length) {
    g.beginPath();
    for (let i = from; i < to; ++i) {
      const [px, py] = this.tf.toScreen(xs[i], ys[i]);
      if (i === from) g.moveTo(px, py);
      else g.lineTo(px, py);
    }
  }

  poly(g, pts, close = true) {
    g.beginPath();
    pts.forEach(([x, y], i) => {
      const [px, py] = this.tf.toScreen(x, y);
      if (i === 0) g.moveTo(px, py);
      else g.lineTo(px, py);
    });
    if (close) g.closePath();
  }

  hit(eq, value, test) {
    this.hits.push({ eq, value, test });
  }

  drawRoutes(g, world) {
    for (const { spec, line } of this.routes(world).values()) {
      const { left, right } = line.borders(spec.lane_half_width_m);
      this.poly(g, [...left, ...right.reverse()]);
      g.fillStyle = '#dde2e8';
      g.fill();
      g.strokeStyle = '#b7bec8';
      g.lineWidth = 1;
      g.stroke();
      this.path(g, line.x, line.y);
      g.setLineDash([6, 6]);
      g.strokeStyle = '#9aa3ad';
      g.stroke();
      g.setLineDash([]);
      this.hit(EQUATIONS.route, `route ${spec.id}: ${fmt(line.length, 1, 'm')}, v_max ${fmt(spec.speed_limit_mps, 2, 'm/s')}`,
        (x, y) => distanceToPolyline(x, y, line.x, line.y) <= spec.lane_half_width_m);
    }
  }

  drawOccluders(g, world) {
    for (const o of world.occluders) {
      if (o.polygon_m.length < 3) continue;
      this.poly(g, o.polygon_m);
      g.fillStyle = 'rgba(96, 74, 60, 0.75)';
      g.fill();
      this.hit(EQUATIONS.occluder, `occluder ${o.id}`, (x, y) => pointInPolygon(x, y, o.polygon_m));
    }
  }

  drawVisible(g, world, record) {
    const ego = egoOf(record);
    if (!Number.isFinite(ego.x)) return;
    let vis = this.visCache.get(record);
    if (!vis) {
      const polys = world.occluders.map((o) => o.polygon_m).filter((p) => p.length >= 3);
      vis = visibilityPolygon(ego.x, ego.y, world.sensor_range_m, polys, 240);
      this.visCache.set(record, vis);
    }
    this.poly(g, vis);
    g.fillStyle = 'rgba(255, 214, 0, 0.08)';
    g.fill();
    g.strokeStyle = 'rgba(200, 160, 0, 0.5)';
    g.lineWidth = 1;
    g.stroke();
    const route = this.egoRoute(world);
    const sVis = record.visible_until_s_m;
    if (route && typeof sVis === 'number') {
      this.tick(g, route, sVis, '#c89f00', 's_vis');
      this.hit(EQUATIONS.visible, `s_vis = ${fmt(sVis, 1, 'm')}`, (x, y) => this.nearS(route, sVis, x, y));
    }
    const sMp = record.yield_stop_s_m;
    if (route && typeof sMp === 'number') {
      this.tick(g, route, sMp, '#b3261e', 's_MP');
      this.hit(EQUATIONS.yield, `yield stop s_MP = ${fmt(sMp, 1, 'm')}`, (x, y) => this.nearS(route, sMp, x, y));
    }
  }

  nearS(route, s, x, y) {
    const p = route.line.toCartesian(s, 0);
    return Math.hypot(p.x - x, p.y - y) < route.spec.lane_half_width_m + 6 / this.tf.scale;
  }

  tick(g, route, s, color, label) {
    const hw = route.spec.lane_half_width_m + 0.5;
    const a = route.line.toCartesian(s, hw);
    const b = route.line.toCartesian(s, -hw);
    this.poly(g, [[a.x, a.y], [b.x, b.y]], false);
    g.strokeStyle = color;
    g.lineWidth = 3;
    g.stroke();
    const [px, py] = this.tf.toScreen(a.x, a.y);
    g.fillStyle = color;
    g.fillText(label, px + 3, py - 3);
  }

  drawTruth(g, world, record) {
    for (const a of record.truth.agents) {
      if (!Number.isFinite(a.x_m)) continue;
      // the truth carries the pose; the size is the world's (agents' spec), else a car's
      const spec = world.agents.find((s) => s.id === a.id) || {};
      const pts = boxCorners(a.x_m, a.y_m, a.heading_rad, spec.length_m ?? 4.5, spec.width_m ?? 1.8);
      const real = a.real !== false;
      this.poly(g, pts);
      if (real) {
        g.fillStyle = 'rgba(55, 60, 68, 0.55)';
        g.fill();
      } else {
        g.setLineDash([3, 3]);
        g.strokeStyle = '#8e24aa';
        g.lineWidth = 1.5;
        g.stroke();
        g.setLineDash([]);
        const [px, py] = this.tf.toScreen(a.x_m, a.y_m);
        g.fillStyle = '#8e24aa';
        g.fillText('phantom (not real)', px + 6, py + 14);
      }
      this.hit(EQUATIONS.truth, `truth ${a.id}: ${real ? 'real' : 'PHANTOM'}, v = ${fmt(a.speed_mps, 2, 'm/s')}`,
        (x, y) => pointInPolygon(x, y, pts));
    }
  }

  ellipseAt(g, cx, cy, a, b, angle) {
    const [px, py] = this.tf.toScreen(cx, cy);
    g.beginPath();
    g.ellipse(px, py, Math.max(0.5, a * this.tf.scale), Math.max(0.5, b * this.tf.scale), -angle, 0, 2 * Math.PI);
  }

  /** The occupancy ellipse of object o at the replan: from its prediction's first
   *  support point when the record has it, else from the perceived covariance. */
  objectEllipse(world, record, o) {
    const pred = record.predictions.find((p) => p.id === o.id);
    const eps = world.ellipse_epsilon_m;
    if (pred && Array.isArray(pred.ellipse_m[0]) && Number.isFinite(pred.x_m[0])) {
      const [a, b] = pred.ellipse_m[0];
      return { x: pred.x_m[0], y: pred.y_m[0], a, b, angle: pred.heading_rad[0], aEps: a + eps, bEps: b + eps,
        source: 'prediction' };
    }
    if (o.covariance_m2) {
      const q = normalQuantile(1 - world.risk_alpha);
      const e = covarianceEllipse(readCovariance(o.covariance_m2), q);
      return { x: o.x_m, y: o.y_m, a: e.a, b: e.b, angle: e.angle, aEps: e.a + eps, bEps: e.b + eps, source: 'covariance' };
    }
    return null;
  }

  drawObjects(g, world, record, errors) {
    let missing = 0;
    for (const o of record.perception.objects) {
      if (!Number.isFinite(o.x_m)) continue;
      const color = '#e65100';
      const pts = boxCorners(o.x_m, o.y_m, o.heading_rad, o.length_m, o.width_m);
      this.poly(g, pts);
      g.strokeStyle = color;
      g.lineWidth = 2;
      g.stroke();
      let e = null;
      try {
        e = this.objectEllipse(world, record, o);
      } catch (err) {
        errors.push(`object ${o.id}: ${err.message}`);
      }
      if (e) {
        this.ellipseAt(g, e.x, e.y, e.aEps, e.bEps, e.angle);
        g.setLineDash([4, 3]);
        g.strokeStyle = withAlpha('#e65100', 0.7);
        g.lineWidth = 1;
        g.stroke();
        g.setLineDash([]);
        this.ellipseAt(g, e.x, e.y, e.a, e.b, e.angle);
        g.fillStyle = withAlpha('#ff9800', 0.25);
        g.fill();
        g.strokeStyle = color;
        g.stroke();
        const ee = { x: e.x, y: e.y, a: e.aEps, b: e.bEps, angle: e.angle };
        this.hit(EQUATIONS.ellipseEps, `${o.id}: ε-inflated semi-axes ${fmt(e.aEps)} × ${fmt(e.bEps)} m (ε = ${fmt(world.ellipse_epsilon_m)} m)`,
          (x, y) => ellipseDistance(x, y, ee) <= 1 && ellipseDistance(x, y, e) > 1);
        this.hit(EQUATIONS.ellipse, `${o.id}: semi-axes σ_x = ${fmt(e.a)} m, σ_y = ${fmt(e.b)} m (${e.source})`,
          (x, y) => ellipseDistance(x, y, e) <= 1);
      } else {
        missing += 1;
      }
      // predicted ellipses over the safety range 0..2k
      const pred = record.predictions.find((p) => p.id === o.id);
      if (pred) {
        const until = Math.min(record.plan.shared_until_index, pred.x_m.length - 1);
        for (let i = 1; i <= until; ++i) {
          const ax = pred.ellipse_m[i];
          if (!Array.isArray(ax) || !Number.isFinite(pred.x_m[i])) continue;
          this.ellipseAt(g, pred.x_m[i], pred.y_m[i], ax[0], ax[1], pred.heading_rad[i]);
          g.strokeStyle = withAlpha('#e65100', 0.25);
          g.stroke();
        }
      }
      const [px, py] = this.tf.toScreen(o.x_m, o.y_m);
      g.fillStyle = '#bf360c';
      g.font = '12px system-ui, sans-serif';
      g.fillText(`${o.id} P=${fmt(o.existence_probability, 2)}`, px + 6, py - 8);
      this.hit(EQUATIONS.existence, `${o.id}: existence probability P = ${fmt(o.existence_probability, 3)}, v = ${fmt(o.speed_mps, 2, 'm/s')}`,
        (x, y) => pointInPolygon(x, y, pts));
    }
    if (missing) errors.push(`${missing} object(s) without covariance or prediction: ellipse not drawn`);
  }

  drawZPlan(g, world, record, errors) {
    const z = record.z_plan;
    if (!z) return;
    if (Array.isArray(z.path) && z.path.length > 1) {
      this.poly(g, z.path, false);
      g.setLineDash([2, 4]);
      g.strokeStyle = '#c62828';
      g.lineWidth = 2;
      g.stroke();
      g.setLineDash([]);
      const xs = z.path.map((p) => p[0]);
      const ys = z.path.map((p) => p[1]);
      this.hit(EQUATIONS.zplan, `Z-plan from step ${z.start_index}: stop at ${fmt(z.stop_s_m, 2, 'm')}, σ = ${fmt(z.stop_sigma_m, 3, 'm')}`,
        (x, y) => distanceToPolyline(x, y, xs, ys) < 4 / this.tf.scale);
    }
    const route = this.egoRoute(world);
    if (!route || !Number.isFinite(z.stop_s_m)) return;
    const q = normalQuantile(1 - world.risk_alpha);
    const sig = Number.isFinite(z.stop_sigma_m) ? z.stop_sigma_m : 0;
    const lo = z.stop_s_m - q * sig;
    const hi = z.stop_s_m + q * sig;
    const hw = route.spec.lane_half_width_m;
    const band = [];
    const n = 8;
    for (let i = 0; i <= n; ++i) { const p = route.line.toCartesian(lo + ((hi - lo) * i) / n, hw); band.push([p.x, p.y]); }
    for (let i = n; i >= 0; --i) { const p = route.line.toCartesian(lo + ((hi - lo) * i) / n, -hw); band.push([p.x, p.y]); }
    this.poly(g, band);
    g.fillStyle = 'rgba(198, 40, 40, 0.22)';
    g.fill();
    this.tick(g, route, z.stop_s_m, '#c62828', 'stop μ');
    this.hit(EQUATIONS.stopBand, `stop position μ = ${fmt(z.stop_s_m, 2, 'm')}, band ±${fmt(q * sig, 3, 'm')} (φ⁻¹(1−α) = ${fmt(q, 3)}, σ = ${fmt(sig, 3, 'm')})`,
      (x, y) => pointInPolygon(x, y, band));
  }

  drawPlan(g, world, record) {
    const k = record.plan.pinned_steps;
    const c = record.plan.shared_until_index;
    const branches = record.plan.branches;
    const columns = planColumns(record, world);
    const drawn = [];
    // branches first (beyond 2k), then C and the pinned part on top
    branches.forEach((b, j) => {
      const col = columns[j];
      const color = maneuverColor(b.maneuver);
      // a rejected replan's plan is not executed: drawn faint and dashed
      const alpha = record.accepted ? 0.25 + 0.75 * Math.max(0, Math.min(1, b.weight)) : 0.3;
      this.path(g, col.x, col.y, Math.min(c, col.x.length - 1), col.x.length);
      g.strokeStyle = withAlpha(color, alpha);
      g.lineWidth = 3;
      if (!record.accepted) g.setLineDash([6, 4]);
      g.stroke();
      g.setLineDash([]);
      drawn.push({ maneuver: b.maneuver, color, alpha, screen: this.sampleScreen(col, c) });
      const xs = Array.from(col.x.subarray(c));
      const ys = Array.from(col.y.subarray(c));
      const vEnd = col.v[col.v.length - 1];
      this.hit(EQUATIONS.branch, `branch ${b.maneuver}: w = ${fmt(b.weight, 3)}, v(end) = ${fmt(vEnd, 2, 'm/s')}, s(end) = ${fmt(col.s[col.s.length - 1], 1, 'm')}`,
        (x, y) => distanceToPolyline(x, y, xs, ys) < 5 / this.tf.scale);
    });
    if (columns[0]) {
      const col = columns[0];
      this.path(g, col.x, col.y, k, Math.min(c + 1, col.x.length));
      g.strokeStyle = '#111';
      g.lineWidth = 5;
      g.stroke();
      this.hit(EQUATIONS.shared, `shared prefix C: support points ${k}..${c} (k = ${k})`,
        (x, y) => distanceToPolyline(x, y, Array.from(col.x.subarray(k, c + 1)), Array.from(col.y.subarray(k, c + 1))) < 5 / this.tf.scale);
      this.path(g, col.x, col.y, 0, Math.min(k + 1, col.x.length));
      g.strokeStyle = '#9e9e9e';
      g.lineWidth = 5;
      g.stroke();
      this.hit(EQUATIONS.pinned, `pinned inputs: ${k} steps (${fmt(k * world.sample_time_s, 2, 's')})`,
        (x, y) => distanceToPolyline(x, y, Array.from(col.x.subarray(0, k + 1)), Array.from(col.y.subarray(0, k + 1))) < 5 / this.tf.scale);
    }
    this.lastBranches = drawn;
  }

  /** The ticks this replan's period executed from the fallback (the Z-plan's
   *  full braking after a failed or late solve): a thick red path. */
  drawFallback(g, record) {
    const ticks = (record.ticks || []).filter((t) => t.fallback && Number.isFinite(t.x_m));
    if (ticks.length === 0) return;
    const pts = ticks.map((t) => [t.x_m, t.y_m]);
    if (pts.length === 1) pts.push(pts[0]);
    this.poly(g, pts, false);
    g.strokeStyle = '#d50000';
    g.lineWidth = 6;
    g.stroke();
    const xs = pts.map((p) => p[0]);
    const ys = pts.map((p) => p[1]);
    this.hit(EQUATIONS.zplan, `fallback executed: ${ticks.length} tick(s) of the Z-plan (full braking) from t = ${fmt(ticks[0].t_s, 2, 's')}`,
      (x, y) => distanceToPolyline(x, y, xs, ys) < 5 / this.tf.scale);
  }

  /** The DOM line over the scene: empty for an accepted replan; a rejected one
   *  names the solver's status and says that the fallback is executed. */
  showStatus(record) {
    if (!this.status) return;
    let text = '';
    if (record && !record.accepted) {
      const s = record.solver || {};
      const fb = (record.ticks || []).filter((t) => t.fallback).length;
      text = `replan ${record.index + 1} failed (${record.note || s.status || 'not accepted'}${s.status && record.note !== s.status ? `, ${s.status}` : ''}): ` +
        `its plan (dashed) is not executed; ${fb ? `the fallback (Z-plan, red) drives ${fb} tick(s)` : 'the last accepted plan continues'}`;
    }
    if (this.status.textContent !== text) this.status.textContent = text;
    this.status.hidden = text === '';
  }

  /** Screen points of a branch beyond index `from` (exposed for pixel tests). */
  sampleScreen(col, from) {
    const out = [];
    for (let i = from; i < col.x.length; ++i) out.push(this.tf.toScreen(col.x[i], col.y[i]));
    return out;
  }

  drawEgo(g, world, record) {
    const e = egoOf(record);
    if (!Number.isFinite(e.x)) return;
    const te = record.truth.ego;
    if (te && Number.isFinite(te.x_m)) {
      this.poly(g, boxCorners(te.x_m, te.y_m, te.psi_rad, world.ego.length_m, world.ego.width_m));
      g.strokeStyle = 'rgba(13, 71, 161, 0.5)';
      g.setLineDash([2, 2]);
      g.lineWidth = 1;
      g.stroke();
      g.setLineDash([]);
    }
    const pts = boxCorners(e.x, e.y, e.psi, world.ego.length_m, world.ego.width_m);
    this.poly(g, pts);
    g.fillStyle = '#1565c0';
    g.fill();
    const c = Math.cos(e.psi);
    const s = Math.sin(e.psi);
    g.strokeStyle = '#ffffff';
    g.lineWidth = 1;
    const offsets = world.ego.circle_offsets_m;
    const radius = world.ego.circle_radius_m;
    for (const o of offsets) {
      this.ellipseAt(g, e.x + o * c, e.y + o * s, radius, radius, 0);
      g.stroke();
    }
    const [px, py] = this.tf.toScreen(e.x, e.y);
    this.lastEgo = { x: px, y: py };
    this.hit(EQUATIONS.ego, `ego: v = ${fmt(e.v, 2, 'm/s')}, s = ${fmt(e.s, 2, 'm')}, circles r = ${fmt(radius, 2, 'm')} at ${offsets.map((o) => fmt(o, 2)).join(', ')} m`,
      (x, y) => offsets.some((o) => Math.hypot(x - (e.x + o * c), y - (e.y + o * s)) <= radius));
  }

  /** DT vs conventional: the other runs of the comparison at the same instant
   *  (their executed path and ego pose), as outlines over this run's scene. */
  drawOverlayRuns(g, world, run, record) {
    const ids = this.app.hub.selection('compare');
    if (!ids.includes(run.id)) return;
    for (const id of ids) {
      const other = this.app.hub.get(id);
      if (!other || other.id === run.id || other.ticks.length === 0) continue;
      const ticks = other.ticks.filter((t) => t.t_s <= record.t_s + 1e-9);
      if (ticks.length === 0) continue;
      const color = other.planner === 'conventional' ? '#c62828' : '#1565c0';
      this.poly(g, ticks.map((t) => [t.x_m, t.y_m]), false);
      g.strokeStyle = withAlpha(color, 0.6);
      g.lineWidth = 2;
      g.stroke();
      const t = ticks[ticks.length - 1];
      const pts = boxCorners(t.x_m, t.y_m, t.psi_rad, world.ego.length_m, world.ego.width_m);
      this.poly(g, pts);
      g.setLineDash([5, 3]);
      g.strokeStyle = color;
      g.stroke();
      g.setLineDash([]);
      const [px, py] = this.tf.toScreen(t.x_m, t.y_m);
      g.fillStyle = color;
      g.fillText(`${other.planner} ego (v = ${fmt(t.v_mps, 2)} m/s)`, px - 20, py + 22);
      this.hit(EQUATIONS.speed, `${other.planner} run at t = ${fmt(t.t_s, 2, 's')}: v = ${fmt(t.v_mps, 2, 'm/s')}, s = ${fmt(t.s_m, 1, 'm')}`,
        (x, y) => pointInPolygon(x, y, pts));
    }
  }

  /** The run the draft's edits apply to from its current instant, if the player shows it. */
  liveEdit() {
    const draft = this.app.hub.draft;
    const run = draft.live && this.app.hub.get(draft.live);
    return run && run.active && this.app.player.runId === run.id ? run : null;
  }

  /** The edit handles: where the agents are now when editing from the current instant. */
  editHandles() {
    const run = this.liveEdit();
    const now = run && run.last ? (run.last.truth || {}).agents || [] : null;
    return this.app.hub.draft.handles(now);
  }

  drawEditHandles(g) {
    for (const h of this.editHandles()) {
      const [px, py] = this.tf.toScreen(h.x, h.y);
      g.beginPath();
      if (h.kind === 'agent') {
        if (h.box) { this.poly(g, h.box); g.fillStyle = h.real ? 'rgba(55,60,68,0.6)' : 'rgba(142,36,170,0.35)'; g.fill(); }
        g.beginPath();
        g.arc(px, py, 7, 0, 2 * Math.PI);
        g.fillStyle = h.real ? '#37474f' : '#8e24aa';
        g.fill();
        g.fillStyle = '#000';
        g.fillText(h.label, px + 9, py - 9);
      } else if (h.kind === 'ego') {
        if (h.box) { this.poly(g, h.box); g.fillStyle = '#1565c0'; g.fill(); }
      } else {
        g.rect(px - 5, py - 5, 10, 10);
        g.fillStyle = '#ffb300';
        g.fill();
        g.strokeStyle = '#000';
        g.stroke();
      }
    }
  }

  drawScaleBar(g, w, h) {
    const target = 100 / this.tf.scale;
    const mag = 10 ** Math.floor(Math.log10(target));
    const len = [1, 2, 5, 10].map((m) => m * mag).find((v) => v >= target) || target;
    const px = len * this.tf.scale;
    g.fillStyle = '#333';
    g.fillRect(12, h - 16, px, 3);
    g.font = '11px system-ui, sans-serif';
    g.fillText(`${len} m`, 12, h - 20);
  }
}
