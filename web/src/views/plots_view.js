// Plots (uPlot, one synchronized cursor): every chart's x axis is simulation time
// in seconds, so the path–time diagram, the horizon profiles of the current
// replan and the per-replan histories share one cursor, and a vertical line marks
// the player's instant in all of them.
import uPlot from '../vendor/uPlot.esm.js';
import { View, el, download } from './view.js';
import { alignOnGrid } from '../lib/align.js';
import { maneuverColor, withAlpha, SERIES_COLORS } from '../lib/colors.js';
import { EQUATIONS, constraintEquation } from '../lib/equations.js';
import { normalQuantile } from '../lib/geometry.js';
import { toCsv } from '../lib/csv.js';
import { planColumns } from '../lib/schema.js';

const SYNC_KEY = 'dtmpc-time';
const HISTORY_S = 3; // executed history shown left of a horizon plot
const HISTORY_MS = 250; // throttle of the per-replan history charts during a live run

/** One uPlot chart with a title, equation label, PNG/CSV export and a marker. */
class Chart {
  constructor(parent, { id, title, eq, yLabel, view }) {
    this.id = id;
    this.title = title;
    this.view = view; // the PlotsView that owns the chart
    this.box = el('div', { class: 'plot', 'data-plot': id });
    const tools = el('span', { class: 'tools' },
      el('button', { type: 'button', onclick: () => this.exportPng(), title: 'download PNG' }, 'PNG'),
      el('button', { type: 'button', onclick: () => this.exportCsv(), title: 'download CSV' }, 'CSV'));
    this.box.append(el('h3', {}, title, el('span', { class: 'eq', title: eq ? eq.name : '' }, eq ? eq.label : ''), tools));
    this.body = el('div');
    this.box.append(this.body);
    parent.append(this.box);
    this.yLabel = yLabel;
    this.u = null;
    this.shape = []; // per series: what a change of needs addSeries/delSeries
    this.bandShape = '[]';
    this.xRange = null;
  }

  width() {
    return Math.max(300, this.box.clientWidth - 4);
  }

  /** Sets the chart's series and data. A chart out of view keeps its old data
   *  (the view redraws it when it scrolls in). */
  set(series, data, opts = {}) {
    if (!this.visible && !this.force && this.u) return;
    this.draw(series, data, opts);
  }

  /**
   * Creates the uPlot chart once; afterwards a changed series set is reconciled in
   * place (delSeries/addSeries from the first series that differs, bands replaced)
   * and colours are read through functions, so a new replan — whose branch
   * opacities follow the weights — or a new run never rebuilds the chart's DOM
   * (rebuilding ten charts cost ~80 ms of a frame).
   */
  draw(series, data, { bands = [], xRange = null, yRange = null, axes2 = null } = {}) {
    this.xRange = xRange;
    this.yRange = yRange;
    this.strokes = series.map((s) => s.stroke);
    this.bandFills = bands.map((b) => b.fill);
    const shape = series.map((s) => JSON.stringify([s.label, s.scale, s.dash, s.width]));
    const bandShape = JSON.stringify(bands.map((b) => b.series));
    if (!this.u) {
      this.create(series, data, bands, axes2);
    } else {
      if (shape.length !== this.shape.length || shape.some((v, i) => v !== this.shape[i])) {
        let first = 0;
        while (first < shape.length && first < this.shape.length && shape[first] === this.shape[first]) first += 1;
        for (let i = this.u.series.length - 1; i > first; --i) this.u.delSeries(i);
        for (let i = first; i < series.length; ++i) this.u.addSeries(this.seriesOpts(series[i]), i + 1);
      }
      if (bandShape !== this.bandShape) {
        this.u.delBand(null);
        for (const b of bands) this.u.addBand(this.bandOpts(b));
      }
      this.u.setData(data, true);
    }
    this.shape = shape;
    this.bandShape = bandShape;
    this.data = data;
    this.series = series;
  }

  /** uPlot options of one series: its stroke is the current one of its index. */
  seriesOpts(s) {
    const chart = this;
    return { spanGaps: true, width: 1.5, points: { show: false }, ...s, stroke: (u, i) => chart.strokes[i - 1] };
  }

  bandOpts(b) {
    const chart = this;
    return { ...b, fill: (u, i) => chart.bandFills[i] };
  }

  create(series, data, bands, axes2) {
    const chart = this;
    const axes = [{ label: 't [s]' }, { label: this.yLabel, size: 56 }];
    if (axes2) axes.push({ scale: axes2.scale, label: axes2.label, side: 1, grid: { show: false }, size: 50 });
    const scales = {
      x: { time: false, range: (u, lo, hi) => (chart.xRange ? chart.xRange : [lo, hi]) },
      y: { range: (u, lo, hi) => (chart.yRange ? chart.yRange : uPlot.rangeNum(lo, hi, 0.1, true)) },
    };
    if (axes2) scales[axes2.scale] = { range: (u, lo, hi) => uPlot.rangeNum(Math.min(0, lo), hi, 0.1, true) };
    this.u = new uPlot({
      width: this.width(),
      height: 190,
      scales,
      axes,
      series: [{ label: 't [s]' }, ...series.map((s) => this.seriesOpts(s))],
      bands: bands.map((b) => this.bandOpts(b)),
      cursor: { sync: { key: SYNC_KEY }, drag: { x: false, y: false } },
      legend: { live: true },
      hooks: { draw: [() => chart.redrawMarker()] },
    }, data, this.body);
    // the player's instant: a DOM line over the plot, moved without redrawing the canvas
    this.marker = el('div', { class: 'instant' });
    this.markerStyle = null;
    this.u.over.appendChild(this.marker);
  }

  /** Moves the player's-instant line to the current replan's time. */
  redrawMarker() {
    const rec = this.view.app.player.record;
    if (!this.u || !this.marker) return;
    const x = rec ? this.u.valToPos(rec.t_s, 'x') : -10;
    // plot width from uPlot's own box (canvas px): reading the DOM's would force a layout
    const width = this.u.bbox.width / (window.devicePixelRatio || 1);
    const inside = Number.isFinite(x) && x >= 0 && x <= width;
    const style = inside ? `translateX(${x.toFixed(1)}px)` : 'none';
    if (style === this.markerStyle) return;
    this.markerStyle = style;
    this.marker.style.display = inside ? '' : 'none';
    if (inside) this.marker.style.transform = style;
  }

  /** Follows the container's width (the height is fixed): a change of height
   *  only (a legend row more) redraws nothing. */
  resize() {
    if (!this.u) return;
    const width = this.width();
    if (width === this.u.width) return;
    this.u.setSize({ width, height: 190 });
  }

  /** The chart as PNG, brought up to the player's instant first (null if never drawn). */
  pngBlob() {
    this.view.drawAll();
    if (!this.u) return Promise.resolve(null);
    return new Promise((resolve) => this.u.ctx.canvas.toBlob(resolve, 'image/png'));
  }

  async exportPng() {
    const b = await this.pngBlob();
    if (b) download(`${this.id}.png`, b, 'image/png');
  }

  csv() {
    this.view.drawAll();
    if (!this.data) return '';
    return toCsv(['t_s', ...this.series.map((s) => s.label)], this.data);
  }

  exportCsv() {
    download(`${this.id}.csv`, this.csv(), 'text/csv');
  }
}

export class PlotsView extends View {
  static panel = { name: 'plots', area: 'plots' };

  constructor(app, root) {
    super(app, root);
    this.charts = {};
    const defs = [
      ['st', 'path–time s–t: branches and occupancy', EQUATIONS.st, 's [m]'],
      ['speed', 'speed v per branch', EQUATIONS.speed, 'v [m/s]'],
      ['accel', 'acceleration a per branch', EQUATIONS.accel, 'a [m/s²]'],
      ['alat', 'lateral acceleration v·ψ̇ per branch', EQUATIONS.alat, 'a_lat [m/s²]'],
      ['jerk', 'jerk per branch', EQUATIONS.jerk, 'j [m/s³]'],
      ['executed', 'executed history', EQUATIONS.speed, 'v [m/s], a [m/s²]'],
      ['weights', 'maneuver weights over time', EQUATIONS.weights, 'w'],
      ['margins', 'chance-constraint margins (≥ 0 holds)', EQUATIONS.follow, 'margin [m]'],
      ['clearance', 'circle–ellipse distance D (> 1 clear)', EQUATIONS.clearance, 'D'],
      ['solver', 'solver time per replan vs t_pin budget', EQUATIONS.solver, 'ms'],
    ];
    for (const [id, title, eq, y] of defs) this.charts[id] = new Chart(root, { id, title, eq, yLabel: y, view: this });
    // charts scrolled out of view are not drawn; they catch up when they scroll in
    const io = new IntersectionObserver((entries) => {
      let appeared = false;
      for (const e of entries) {
        const c = Object.values(this.charts).find((x) => x.box === e.target);
        if (!c) continue;
        if (e.isIntersecting && !c.visible) appeared = true;
        c.visible = e.isIntersecting;
      }
      if (appeared) {
        this.lastRunId = null; // redraw everything once
        this.invalidate();
      }
    });
    for (const c of Object.values(this.charts)) {
      c.visible = true; // until the observer says otherwise
      io.observe(c.box);
    }
    this.lastRunVersion = null;
    this.lastIndex = null;
    this.lastRunId = null;
    this.lastHistories = -Infinity;
    this.historiesDue = false;
    this.historyTimer = null;
    new ResizeObserver(() => { for (const c of Object.values(this.charts)) c.resize(); }).observe(root);
  }

  render(frame) {
    const { run, record } = frame;
    if (!run || !record) {
      this.error(run ? 'no replan yet' : '');
      return;
    }
    if (run.id !== this.lastRunId && this.deferredRun !== run.id && !this.drawingAll) {
      // another run (a restart after an edit, a new selection): the scene draws
      // its plan in this frame, the plots follow in the next one, so the first
      // new plan is painted without waiting for ten charts (one frame, 16 ms)
      this.deferredRun = run.id;
      requestAnimationFrame(() => this.invalidate());
      return;
    }
    this.deferredRun = null;
    // the first replan after an edit from the current instant: likewise, the scene first
    const afterEdit = run.editBefore(frame.index) ? `${run.id}:${frame.index}` : null;
    if (afterEdit && this.deferredEdit !== afterEdit && this.lastIndex !== frame.index) {
      this.deferredEdit = afterEdit;
      requestAnimationFrame(() => this.invalidate());
      return;
    }
    const runChanged = run.id !== this.lastRunId || run.version !== this.lastRunVersion;
    const indexChanged = frame.index !== this.lastIndex || run.id !== this.lastRunId;
    const errors = [];
    if (indexChanged || runChanged) this.horizon(run, record, frame.world, errors);
    // the per-replan histories redraw at most every HISTORY_MS while replans stream in
    // (a new run or a finished one redraws at once)
    const now = performance.now();
    if (runChanged) this.historiesDue = true;
    if (this.historiesDue) {
      const wait = run.id === this.lastRunId && run.active ? this.lastHistories + HISTORY_MS - now : 0;
      if (wait <= 0) {
        this.histories(run, errors);
        this.historiesDue = false;
        this.lastHistories = now;
        this.historyErrors = errors.slice();
      } else if (!this.historyTimer) {
        this.historyTimer = setTimeout(() => { this.historyTimer = null; this.invalidate(); }, wait);
      }
    }
    if (!runChanged) errors.push(...(this.historyErrors || []));
    for (const c of Object.values(this.charts)) c.redrawMarker();
    this.lastRunId = run.id;
    this.lastRunVersion = run.version;
    this.lastIndex = frame.index;
    this.error(errors.join('; '));
  }

  /** Charts that show the current replan's horizon (plus recent history), in the
   *  world that replan was planned in. */
  horizon(run, rec, world, errors) {
    const ts = world.sample_time_s;
    const N = world.num_steps;
    const xRange = [Math.max(0, rec.t_s - HISTORY_S), rec.t_s + N * ts];
    const ticks = this.ticksUntil(run, rec.t_s);
    const hist = (field) => ({ t: ticks.map((r) => r.t_s), y: ticks.map((r) => r[field]) });
    const branches = rec.plan.branches;
    const columns = planColumns(rec, world);
    const bseries = branches.map((b) => ({
      label: b.maneuver, stroke: withAlpha(maneuverColor(b.maneuver), 0.35 + 0.65 * b.weight), width: 2,
    }));
    const histSeries = { label: 'executed', stroke: '#111', width: 2 };
    const col = (name) => columns.map((c) => ({ t: c.t, y: c[name] || [] }));

    // s–t with occupancy bands: s ± half-extent along the ego route
    const q = normalQuantile(1 - world.risk_alpha);
    const bandSeries = [];
    const bandData = [];
    const bands = [];
    let base = 1 + 1 + branches.length; // x, executed, branches
    const objects = rec.perception.objects;
    rec.predictions.forEach((p, j) => {
      const t = p.s_m.map((_, i) => rec.t_s + i * ts);
      const half = p.s_m.map((_, i) => (Array.isArray(p.ellipse_m[i]) ? p.ellipse_m[i][0] : q * p.sigma_lon_m[i]));
      const obj = objects.find((o) => o.id === p.id);
      const color = SERIES_COLORS[(j + 3) % SERIES_COLORS.length];
      bandSeries.push({ label: `${p.id} upper`, stroke: withAlpha(color, 0.6), width: 1 },
        { label: `${p.id} lower`, stroke: withAlpha(color, 0.6), width: 1 });
      bandData.push({ t, y: p.s_m.map((s, i) => s + half[i]) }, { t, y: p.s_m.map((s, i) => s - half[i]) });
      const pe = obj ? obj.existence_probability : 1;
      bands.push({ series: [base, base + 1], fill: withAlpha(color, pe < 1 ? 0.1 + 0.3 * pe : 0.3) });
      base += 2;
    });
    if (objects.length > 0 && rec.predictions.length === 0) errors.push('record has no predictions: no occupancy bands');
    this.charts.st.set([histSeries, ...bseries, ...bandSeries],
      alignOnGrid([hist('s_m'), ...col('s'), ...bandData], ts), { bands, xRange });
    this.charts.speed.set([histSeries, ...bseries], alignOnGrid([hist('v_mps'), ...col('v')], ts), { xRange });
    this.charts.accel.set([histSeries, ...bseries], alignOnGrid([hist('a_mps2'), ...col('a')], ts), { xRange });
    this.charts.alat.set(bseries, alignOnGrid(col('a_lat'), ts), { xRange });
    this.charts.jerk.set(bseries, alignOnGrid(col('jerk'), ts), { xRange });
  }

  ticksUntil(run, t) {
    const out = [];
    for (const r of run.ticks) {
      if (r.t_s > t + 1e-9) break;
      out.push(r);
    }
    return out;
  }

  /** Charts over the whole run, one point per replan (or tick). */
  histories(run, errors) {
    const ts = run.world.sample_time_s;
    const t = run.cols.t_s.toArray();
    const end = t.length ? t[t.length - 1] : 1;
    const xRange = [0, Math.max(end, ts)];
    const ticks = run.ticks;
    this.charts.executed.set([
      { label: 'v [m/s]', stroke: '#1565c0' }, { label: 'a [m/s²]', stroke: '#c62828' },
    ], alignOnGrid([{ t: ticks.map((r) => r.t_s), y: ticks.map((r) => r.v_mps) },
      { t: ticks.map((r) => r.t_s), y: ticks.map((r) => r.a_mps2) }], ts), { xRange });

    const wNames = [...run.weightCols.keys()];
    this.charts.weights.set(wNames.map((n) => ({ label: n, stroke: maneuverColor(n), width: 2 })),
      [t, ...wNames.map((n) => run.weightCols.get(n).toArray())], { xRange, yRange: [0, 1.05] });

    const labels = [...run.marginCols.keys()];
    const itype = (run.world.intersections[0] || {}).type;
    const zero = t.map(() => 0);
    this.charts.margins.set([
      { label: 'zero', stroke: '#000', width: 1, dash: [4, 4] },
      ...labels.map((l, i) => ({ label: `${l} (${constraintEquation(l, itype).label})`, stroke: SERIES_COLORS[i % SERIES_COLORS.length] })),
    ], [t, zero, ...labels.map((l) => run.marginCols.get(l).toArray())], { xRange });
    if (labels.length === 0) errors.push('no active chance constraint in this run');

    this.charts.clearance.set([
      { label: 'D min (circle–ellipse)', stroke: '#6a1b9a', width: 2 },
      { label: 'D = 1', stroke: '#000', width: 1, dash: [4, 4] },
      { label: 'min clearance [m]', stroke: '#00897b', scale: 'm' },
    ], [t, run.cols.min_collision_distance.toArray(), t.map(() => 1), run.cols.min_clearance_m.toArray()], { xRange, axes2: { scale: 'm', label: 'clearance [m]' } });

    const tpin = run.cols.t_pin_ms.toArray();
    const tpinFallback = run.world.pinned_steps * run.world.sample_time_s * 1e3;
    this.charts.solver.set([
      { label: 'solve [ms]', stroke: '#1565c0', paths: () => null, points: { show: true, size: 5, fill: '#1565c0' } },
      { label: 't_pin budget [ms]', stroke: '#c62828', width: 1.5, dash: [6, 3] },
      { label: 'iterations', stroke: '#ef6c00', scale: 'it', width: 1 },
    ], [t, run.cols.solve_ms.toArray(), tpin.map((v) => (v === null ? tpinFallback : v)), run.cols.iterations.toArray()],
    { xRange, axes2: { scale: 'it', label: 'iterations' } });
  }

  /** Brings every chart up to the player's instant, also those out of view (export). */
  drawAll() {
    if (this.drawingAll) return;
    this.drawingAll = true;
    const charts = Object.values(this.charts);
    for (const c of charts) c.force = true;
    try {
      this.lastRunId = null;
      this.render(this.app.player.frame());
    } finally {
      for (const c of charts) c.force = false;
      this.drawingAll = false;
    }
  }

  /** CSV of every chart (for the export view). */
  csvOf(id) {
    return this.charts[id] ? this.charts[id].csv() : '';
  }

  exports() {
    return Object.values(this.charts).map((c) => ({ id: c.id, title: c.title, png: () => c.pngBlob(), csv: () => c.csv() }));
  }
}
