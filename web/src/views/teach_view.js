// Teaching panel: the decision-variable layout of the current replan
// (eq:parameters_homotopy_free_planning: pinned / C / one continuation per
// maneuver, with k and N) and the weights' decision function F_DT with its
// current inputs and outputs. Hovering the scene (teaching mode on) names the
// equation of each drawn element.
import { View, el } from './view.js';
import { maneuverColor } from '../lib/colors.js';
import { EQUATIONS } from '../lib/equations.js';
import { fmt } from '../lib/format.js';
import { layoutIndex, planColumns } from '../lib/schema.js';

export class TeachView extends View {
  static panel = { name: 'teach', tab: 'Teaching' };

  constructor(app, root) {
    super(app, root);
    this.body = el('div', { 'data-testid': 'teach-panel' });
    root.append(el('div', { class: 'muted' }, 'Turn on "teaching mode" above the scene and hover any drawn element: the tooltip names the paper\'s equation and shows its value.'), this.body);
  }

  render(frame) {
    const rec = frame.record;
    if (!rec) {
      this.body.replaceChildren('no replan selected');
      return;
    }
    const plan = rec.plan;
    const branches = plan.branches;
    const columns = planColumns(rec, frame.world);
    const N = columns[0] ? columns[0].t.length - 1 : frame.world.num_steps;
    const k = plan.pinned_steps;
    const c = plan.shared_until_index;
    const nx = Object.keys(layoutIndex(plan.state_layout)).length;
    const nu = Object.keys(layoutIndex(plan.input_layout)).length;
    const M = branches.length;
    const segs = [
      { name: `pinned ζ0..${k}`, short: 'pinned', n: k + 1, color: '#9e9e9e' },
      { name: `C ζ${k + 1}..${c}`, short: 'C', n: c - k, color: '#111' },
      ...branches.map((b) => ({ name: `C${b.maneuver} ζ${c + 1}..${N}`, short: `${b.maneuver} ${c + 1}..${N}`, n: N - c, color: maneuverColor(b.maneuver) })),
    ];
    const total = segs.reduce((a, s) => a + s.n, 0);
    const bar = el('div', { class: 'layout-bar', 'data-testid': 'layout-bar' },
      ...segs.map((s) => el('div', { style: `flex:${s.n};background:${s.color}`, title: `${s.name}: ${s.n} support points` }, s.short)));
    const extra = (N - 2 * k) * (nx + nu);
    const table = el('table', { class: 'grid' },
      el('tr', {}, el('th', {}, 'k (pinned steps)'), el('td', { 'data-testid': 'layout-k' }, String(k))),
      el('tr', {}, el('th', {}, 'N (support points)'), el('td', { 'data-testid': 'layout-n' }, String(N))),
      el('tr', {}, el('th', {}, 'maneuvers M'), el('td', {}, String(M))),
      el('tr', {}, el('th', {}, 'support points in ζ*'), el('td', {}, String(total))),
      el('tr', {}, el('th', {}, 'dim(x) + dim(u)'), el('td', {}, `${nx} + ${nu}`)),
      el('tr', {}, el('th', {}, 'extra per maneuver (N − 2k)(dim x + dim u)'), el('td', {}, String(extra))),
      el('tr', {}, el('th', {}, 'solver variables / constraints'), el('td', {}, `${rec.solver.variables ?? '—'} / ${rec.solver.constraints ?? '—'}`)));
    const dec = String(rec.decision || '');
    let fdt;
    if (dec.startsWith('crossing')) {
      fdt = 'F_DT (crossing): the crossing probability P of the oncoming vehicle, from S_req (eq:intersection_required_deceleration), weights the yield branch w_yield = P and the go branch w_go = 1 − P.';
    } else if (dec.startsWith('existence')) {
      fdt = 'F_DT (existence): each maneuver considers one object group; its weight is that group\'s existence probability, normalised over the maneuvers (w_A = P, w_B = 1 − P for a phantom).';
    } else {
      fdt = 'F_DT: one maneuver (no decision to make), w = 1.';
    }
    const weights = el('table', { class: 'grid', 'data-testid': 'weights-table' },
      el('tr', {}, el('th', {}, 'maneuver'), el('th', {}, 'w')),
      ...branches.map((b) => el('tr', {}, el('td', { style: `color:${maneuverColor(b.maneuver)}` }, b.maneuver), el('td', {}, fmt(b.weight, 4)))));
    this.body.replaceChildren(
      el('h4', {}, `decision variables of replan ${rec.index + 1} (index ${rec.index}; ${EQUATIONS.shared.label})`), bar, table,
      el('h4', {}, `decision function (${EQUATIONS.weights.label})`),
      el('div', {}, fdt), el('div', {}, el('code', { 'data-testid': 'decision-summary' }, dec || '—')), weights,
      el('div', { class: 'muted' }, `J* = Σ_m w_m J_total(ζ*_m) = ${fmt(rec.solver.objective, 3)} (solver objective)`));
  }
}
