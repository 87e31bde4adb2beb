// Backend race: the same scenario planned by Ipopt, SLSQP and Ceres side by
// side; per backend its status, solve time, iterations and the shared
// evaluator's verdict at the player's replan, plus solve time per replan.
import uPlot from '../vendor/uPlot.esm.js';
import { el } from './view.js';
import { GroupView } from './group_view.js';
import { fmt, quantile } from '../lib/format.js';
import { SERIES_COLORS } from '../lib/colors.js';

export const RACE_BACKENDS = ['ipopt', 'slsqp', 'ceres'];

/** One short verdict string from whatever the evaluator attached to a record. */
export function verdictText(rec) {
  const v = rec && rec.verdict;
  if (v === null || v === undefined) {
    if (!rec) return '—';
    return rec.accepted ? 'accepted' : `rejected${rec.note ? `: ${rec.note}` : ''}`;
  }
  if (typeof v === 'string') return v;
  if (v.label) return v.label;
  if ('ok' in v) return v.ok ? 'ok' : `violated${v.reason ? `: ${v.reason}` : ''}`;
  return JSON.stringify(v);
}

export class RaceView extends GroupView {
  static panel = { name: 'race', tab: 'Backend race' };

  constructor(app, root) {
    super(app, root, '/api/race');
    root.append(el('div', { class: 'muted' }, 'Ipopt, SLSQP and Ceres on the editor\'s current scenario; the table shows the player\'s replan index in every run.'),
      el('div', { class: 'row' }, el('button', { type: 'button', 'data-testid': 'race-start', onclick: () => this.start() }, 'start race')),
      (this.table = el('table', { class: 'grid', 'data-testid': 'race-table' })), (this.plotBox = el('div')));
  }

  start() {
    return super.start({ backends: RACE_BACKENDS });
  }

  render(frame) {
    const runs = this.runs();
    if (runs.length === 0) return;
    const idx = frame.index;
    const cells = (f) => runs.map((r) => el('td', {}, f(r, r.records[Math.min(idx, r.count - 1)])));
    const row = (name, f) => el('tr', {}, el('th', {}, name), ...cells(f));
    this.table.replaceChildren(
      el('tr', {}, el('th', {}, ''), ...runs.map((r) => el('th', { 'data-backend': r.backend }, r.backend || r.label))),
      row('run state', (r) => `${r.state} (${r.count} replans)`),
      row('status', (r, rec) => (rec ? rec.solver.status || '—' : '—')),
      row('solve [ms]', (r, rec) => fmt(rec && rec.solver.solveMs, 1)),
      row('iterations', (r, rec) => (rec && rec.solver.iterations !== null ? String(rec.solver.iterations) : '—')),
      row('verdict', (r, rec) => verdictText(rec)),
      row('median solve [ms]', (r) => fmt(quantile(r.cols.solveMs.view(), 0.5), 1)),
      row('collisions', (r) => (r.summary ? String(r.summary.collisions) : '—')));
    const longest = runs.reduce((a, r) => (r.count > a.count ? r : a), runs[0]);
    const data = [longest.cols.t.toArray(), ...runs.map((r) => { const a = r.cols.solveMs.toArray(); while (a.length < longest.count) a.push(null); return a.slice(0, longest.count); })];
    const sig = runs.map((r) => r.backend).join();
    if (!this.u || this.sig !== sig) {
      if (this.u) this.u.destroy();
      this.sig = sig;
      this.u = new uPlot({ width: Math.max(300, this.root.clientWidth - 10), height: 200, scales: { x: { time: false } },
        axes: [{ label: 't [s]' }, { label: 'solve [ms]' }],
        series: [{ label: 't' }, ...runs.map((r, i) => ({ label: r.backend || r.label, stroke: SERIES_COLORS[i], spanGaps: true, points: { show: true, size: 4 } }))],
        cursor: { sync: { key: 'dtmpc-time' } } }, data, this.plotBox);
    } else this.u.setData(data);
  }
}
