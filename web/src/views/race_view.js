// Backend race: every available backend of the server's registry solves the
// same planning problems — those of one closed loop driven by the reference
// backend (the first; Ipopt) — in the iterations budget mode or with a budget
// chosen per backend. Per replan (the player's index) and over the run the
// tables show what the server computed (eval/solution_race.h): status, solve
// time, budget, whether the real-time budget t_pin was met, the evaluator's
// verdict, the weighted cost per family, the largest constraint violation and
// the plan's distance from the reference's plan. Nothing is computed here;
// backends and cost families come from the data, so a new backend of the
// registry appears without a change to this page.
import uPlot from '../vendor/uPlot.esm.js';
import { el } from './view.js';
import { GroupView } from './group_view.js';
import { fmt } from '../lib/format.js';
import { SERIES_COLORS } from '../lib/colors.js';

const ratio = (a, n) => (Number.isFinite(a) && Number.isFinite(n) ? `${a} / ${n}` : '—');

export class RaceView extends GroupView {
  static panel = { name: 'race', tab: 'Backend race' };

  constructor(app, root) {
    super(app, root, '/api/race');
    this.mode = el('select', { 'data-testid': 'race-budget-mode' },
      el('option', { value: 'wall_clock' }, 'wall-clock budget (real time)'),
      el('option', { value: 'iterations' }, 'iterations budget (deterministic)'));
    this.budgets = el('div', { class: 'row' });
    this.inputs = new Map(); // backend -> its budget input
    this.note = el('div', { class: 'muted', 'data-testid': 'race-note' });
    this.table = el('table', { class: 'grid', 'data-testid': 'race-table' });
    this.summary = el('table', { class: 'grid', 'data-testid': 'race-summary' });
    root.append(
      el('div', { class: 'muted' }, 'One closed loop of the reference backend on the editor\'s scenario; at every replan each other backend solves the same problem (same state, pinned inputs and perception). Give a slower backend more time to see its solution, not its time-out.'),
      el('div', { class: 'row' }, 'budget', this.mode),
      this.budgets,
      el('div', { class: 'row' }, el('button', { type: 'button', 'data-testid': 'race-start', onclick: () => this.start() }, 'start race')),
      this.note, el('h4', {}, 'this replan'), this.table, el('h4', {}, 'over the run'), this.summary,
      (this.plotBox = el('div')));
  }

  /** One budget field per available backend of the registry (empty: the scenario's). */
  async init(info) {
    const backends = ((info && info.backends) || []).filter((b) => b.available !== false)
      .map((b) => (typeof b === 'string' ? b : b.name));
    this.inputs.clear();
    this.budgets.replaceChildren('budget per solve [s]:', ...backends.map((name) => {
      const input = el('input', { type: 'number', min: '0', step: 'any', size: 5, placeholder: 'scenario', 'data-budget': name });
      this.inputs.set(name, input);
      return el('label', {}, `${name} `, input);
    }));
  }

  start() {
    const time = {};
    for (const [name, input] of this.inputs) {
      const v = input.value.trim();
      if (v !== '') time[name] = Number(v);
    }
    return super.start({ budget_mode: this.mode.value, ...(Object.keys(time).length ? { time_budget_s: time } : {}) });
  }

  render(frame) {
    const run = this.runs()[0];
    if (!run) return;
    const backends = run.raceBackends || [];
    const raced = run.race.filter(Boolean);
    if (raced.length === 0) {
      this.note.textContent = `${run.label}: ${run.state}, waiting for the first raced replan`;
      return;
    }
    // the player's replan when it shows the race's run, else the newest raced one
    const want = frame.run === run ? frame.index : raced[raced.length - 1].index;
    let rep = null;
    for (const r of raced) if (r.index <= want) rep = r;
    rep = rep || raced[0];
    const ref = rep.reference || backends[0];
    const entry = (b) => rep.entries.find((e) => e.backend === b) || null;
    const head = (extra = () => null) => el('tr', {}, el('th', {}, ''),
      ...backends.map((b) => el('th', { 'data-backend': b, class: extra(b) }, b === ref ? `${b} (reference)` : b)));
    const row = (name, f, attrs = {}) => el('tr', { 'data-row': name, ...attrs }, el('th', {}, name),
      ...backends.map((b) => { const e = entry(b); return el('td', { 'data-backend': b }, e ? f(e) : '—'); }));
    const families = Object.keys((rep.entries[0] && rep.entries[0].verdict && rep.entries[0].verdict.cost_by_family) || {});
    this.note.textContent = `${run.label}: ${run.state} · replan ${rep.index + 1} of ${run.count} (t = ${fmt(rep.t_s, 2, 's')}) · real-time budget t_pin = ${fmt(rep.realtime_budget_s * 1e3, 0, 'ms')}`;
    this.table.replaceChildren(
      head((b) => { const e = entry(b); return e && e.met_realtime_budget ? 'met' : null; }),
      row('status', (e) => `${e.status}${e.accepted ? '' : ' (rejected)'}`),
      row('solve [ms]', (e) => fmt(e.solve_ms, 1)),
      row('iterations', (e) => String(e.iterations ?? '—')),
      row('budget', (e) => (e.iteration_budget > 0 ? `${e.iteration_budget} it` : fmt(e.time_budget_s * 1e3, 0, 'ms'))),
      row('met real-time budget', (e) => el('span', { class: e.met_realtime_budget ? 'status-ok' : 'status-bad', 'data-met': String(e.met_realtime_budget) },
        e.met_realtime_budget ? '✓ yes' : '✗ no')),
      row('verdict', (e) => (e.verdict ? e.verdict.label : '—')),
      row('cost J (weighted)', (e) => fmt(e.verdict && e.verdict.total_cost, 3)),
      ...families.map((f) => row(`cost: ${f}`, (e) => fmt(e.verdict && e.verdict.cost_by_family[f], 3))),
      row('max violation', (e) => fmt(e.verdict && e.verdict.max_violation, 2)),
      row(`plan distance to ${ref} [m]`, (e) => fmt(e.plan_distance_m, 3)));
    const st = new Map((run.raceStandings || []).map((s) => [s.backend, s]));
    const srow = (name, f) => el('tr', { 'data-row': name }, el('th', {}, name),
      ...backends.map((b) => el('td', { 'data-backend': b }, st.has(b) ? f(st.get(b)) : '—')));
    const sfamilies = st.size ? Object.keys(st.values().next().value.cost_by_family_mean || {}) : [];
    this.summary.replaceChildren(head(),
      srow('accepted', (s) => ratio(s.accepted, s.replans)),
      srow('met real-time budget', (s) => ratio(s.met_budget, s.replans)),
      srow('solve median / max [ms]', (s) => `${fmt(s.solve_ms_median, 1)} / ${fmt(s.solve_ms_max, 1)}`),
      srow(`replans it and ${ref} both accepted`, (s) => String(s.common_replans)),
      srow('mean cost J on those', (s) => fmt(s.total_cost_mean, 3)),
      srow(`${ref}'s mean cost J on the same`, (s) => fmt(s.reference_total_cost_mean, 3)),
      ...sfamilies.map((f) => srow(`mean cost: ${f}`, (s) => fmt(s.cost_by_family_mean[f], 3))),
      srow('max violation (accepted plans)', (s) => fmt(s.max_violation, 2)),
      srow(`plan distance to ${ref} median / max [m]`, (s) => `${fmt(s.plan_distance_median_m, 3)} / ${fmt(s.plan_distance_max_m, 3)}`));
    this.plot(raced, backends);
  }

  /** Solve time per raced replan and backend. */
  plot(raced, backends) {
    const t = raced.map((r) => r.t_s);
    const data = [t, ...backends.map((b) => raced.map((r) => { const e = r.entries.find((x) => x.backend === b); return e && Number.isFinite(e.solve_ms) ? e.solve_ms : null; }))];
    const sig = backends.join();
    if (!this.u || this.sig !== sig) {
      if (this.u) this.u.destroy();
      this.sig = sig;
      this.u = new uPlot({ width: Math.max(300, this.root.clientWidth - 10), height: 200, scales: { x: { time: false } },
        axes: [{ label: 't [s]' }, { label: 'solve [ms]' }],
        series: [{ label: 't' }, ...backends.map((b, i) => ({ label: b, stroke: SERIES_COLORS[i % SERIES_COLORS.length], spanGaps: true, points: { show: true, size: 4 } }))],
        cursor: { sync: { key: 'dtmpc-time' } } }, data, this.plotBox);
    } else this.u.setData(data);
  }
}
