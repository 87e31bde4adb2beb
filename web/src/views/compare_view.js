// DT vs conventional: the same scenario run by both planners, overlaid — the
// paper's Fig. 7 (speed and acceleration over time) as a live view.
import uPlot from '../vendor/uPlot.esm.js';
import { el } from './view.js';
import { GroupView } from './group_view.js';
import { alignOnGrid } from '../lib/align.js';
import { fmt } from '../lib/format.js';
import { layoutRow } from '../lib/schema.js';

const COLORS = { dt: '#1565c0', conventional: '#c62828' };

export class CompareView extends GroupView {
  static panel = { name: 'compare', tab: 'DT vs conventional' };

  constructor(app, root) {
    super(app, root, '/api/compare');
    this.startBtn = el('button', { type: 'button', 'data-testid': 'compare-start', onclick: () => this.start() },
      'run DT and conventional');
    this.table = el('table', { class: 'grid', 'data-testid': 'compare-table' });
    this.plotBox = el('div');
    root.append(el('div', { class: 'muted' }, 'Both planners on the editor\'s current scenario (from t = 0); speed and acceleration overlaid (paper Fig. 7).'),
      el('div', { class: 'row' }, this.startBtn), this.table, this.plotBox);
    this.u = null;
  }

  render() {
    const runs = this.runs();
    if (runs.length === 0) return;
    const rows = runs.map((r) => {
      const s = r.summary || {};
      const last = r.last;
      return el('tr', { 'data-planner': r.planner },
        el('td', {}, el('a', { href: '#', onclick: (e) => { e.preventDefault(); this.app.selectRun(r.id); } }, `${r.planner || r.label}`)),
        el('td', {}, r.state), el('td', {}, String(r.count)),
        el('td', {}, fmt(last ? layoutRow(last.ego_measured, last.plan && last.plan.state_layout).v : NaN, 2)),
        el('td', {}, fmt(s.min_speed_mps, 2)), el('td', {}, fmt(s.max_decel_mps2, 2)),
        el('td', {}, s.collisions === undefined ? '—' : String(s.collisions)));
    });
    this.table.replaceChildren(el('tr', {}, ...['planner', 'state', 'replans', 'v now', 'v min', 'max decel', 'collisions'].map((h) => el('th', {}, h))), ...rows);
    const ts = runs[0].world.sample_time_s;
    const series = [];
    const cols = [];
    for (const r of runs) {
      const c = COLORS[r.planner] || '#555';
      series.push({ label: `v ${r.planner}`, stroke: c, width: 2 }, { label: `a ${r.planner}`, stroke: c, width: 1, dash: [4, 3], scale: 'a' });
      cols.push({ t: r.ticks.map((x) => x.t_s), y: r.ticks.map((x) => x.v_mps) }, { t: r.ticks.map((x) => x.t_s), y: r.ticks.map((x) => x.a_mps2) });
    }
    const data = alignOnGrid(cols, ts);
    const sig = series.map((s) => s.label).join();
    if (!this.u || this.sig !== sig) {
      if (this.u) this.u.destroy();
      this.sig = sig;
      const app = this.app;
      this.u = new uPlot({ width: Math.max(300, this.root.clientWidth - 10), height: 220,
        scales: { x: { time: false }, a: {} },
        axes: [{ label: 't [s]' }, { label: 'v [m/s]' }, { scale: 'a', side: 1, label: 'a [m/s²]', grid: { show: false } }],
        series: [{ label: 't' }, ...series.map((s) => ({ spanGaps: true, points: { show: false }, ...s }))],
        cursor: { sync: { key: 'dtmpc-time' } },
        hooks: { draw: [(u) => { const rec = app.player.record; if (!rec) return; const x = u.valToPos(rec.t_s, 'x', true); u.ctx.fillStyle = 'rgba(0,0,0,.5)'; u.ctx.fillRect(x, u.bbox.top, 1, u.bbox.height); }] },
      }, data, this.plotBox);
    } else {
      this.u.setData(data);
    }
  }
}
