// Playback: play / pause / step / scrub any replan of the selected run (running
// or finished), at real time, faster, or at the solver's own pace; keyboard:
// space (play/pause), left/right (step), shift+arrows (10 steps), Home/End, L (live).
// Edits applied from the current instant are marked on the timeline (the slider)
// at the replan they preceded; a mark's title says what it changed and whether the
// warm start was kept, and a click seeks to that replan.
import { View, el } from './view.js';
import { RATES } from '../lib/player.js';
import { fmt } from '../lib/format.js';
import { layoutRow } from '../lib/schema.js';
import { postJson, errorList } from '../lib/api.js';

export class PlaybackView extends View {
  static panel = { name: 'playback', area: 'playback' };

  constructor(app, root) {
    super(app, root);
    const p = app.player;
    this.playBtn = el('button', { type: 'button', 'data-testid': 'play', onclick: () => p.toggle() }, '▶ play');
    this.slider = el('input', { type: 'range', min: 0, max: 0, value: 0, step: 1, 'data-testid': 'scrub',
      oninput: () => p.seek(Number(this.slider.value)) });
    this.rate = el('select', { 'data-testid': 'rate', onchange: () => p.setRate(this.rate.value === 'solver' ? 'solver' : Number(this.rate.value)) },
      RATES.map((r) => el('option', { value: String(r), selected: r === 1 }, r === 'solver' ? 'solver pace' : `${r}× real time`)));
    this.liveBtn = el('button', { type: 'button', 'data-testid': 'live', onclick: () => p.goLive() }, '● live');
    this.info = el('span', { 'data-testid': 'replan-info' });
    // the server's run (not the page's playback): pause / resume / stop it
    this.runPause = el('button', { type: 'button', 'data-testid': 'run-pause', onclick: () => this.control(this.app.player.run.state === 'paused' ? 'resume' : 'pause') }, 'pause run');
    this.runStop = el('button', { type: 'button', 'data-testid': 'run-stop', onclick: () => this.control('stop') }, 'stop run');
    this.numbers = el('div', { class: 'muted', 'data-testid': 'replan-numbers' });
    this.marks = el('div', { class: 'edit-marks', 'data-testid': 'edit-marks' });
    this.editNote = el('div', { class: 'muted', 'data-testid': 'edit-note' });
    this.marksKey = null;
    root.append(
      el('div', { class: 'row' },
        el('button', { type: 'button', title: 'first (Home)', onclick: () => p.seek(0) }, '|◀'),
        el('button', { type: 'button', title: 'step back (←)', 'data-testid': 'step-back', onclick: () => p.step(-1) }, '◀'),
        this.playBtn,
        el('button', { type: 'button', title: 'step (→)', 'data-testid': 'step-fwd', onclick: () => p.step(1) }, '▶|'),
        el('div', { class: 'track' }, this.slider, this.marks), this.rate, this.liveBtn),
      el('div', { class: 'row' }, this.info, el('span', { class: 'spacer' }), this.runPause, this.runStop),
      this.numbers, this.editNote);
    document.addEventListener('keydown', (ev) => this.key_(ev));
  }

  key_(ev) {
    const t = ev.target;
    if (t && (t.tagName === 'INPUT' || t.tagName === 'SELECT' || t.tagName === 'TEXTAREA' || t.tagName === 'BUTTON')) {
      if (!(t === this.slider && ev.key === ' ')) return; // the slider steps by itself
    }
    const p = this.app.player;
    const n = ev.shiftKey ? 10 : 1;
    if (ev.key === ' ') p.toggle();
    else if (ev.key === 'ArrowRight') p.step(n);
    else if (ev.key === 'ArrowLeft') p.step(-n);
    else if (ev.key === 'Home') p.seek(0);
    else if (ev.key === 'End') p.seek(Infinity);
    else if (ev.key === 'l' || ev.key === 'L') p.goLive();
    else return;
    ev.preventDefault();
  }

  async control(what) {
    const run = this.app.player.run;
    if (!run) return;
    const r = await postJson(`/api/runs/${encodeURIComponent(run.id)}/${what}`, {});
    this.error(r.ok ? '' : `${what} run ${run.id}: ${errorList(r.body).map((e) => e.message).join('; ')}`);
  }

  render(frame) {
    const { run, record, player } = frame;
    const serverRun = !!(run && this.app.info && !run.log);
    this.runPause.hidden = this.runStop.hidden = !serverRun || !run.active;
    if (run) this.runPause.textContent = run.state === 'paused' ? 'resume run' : 'pause run';
    const n = run ? run.count : 0;
    this.slider.max = String(Math.max(0, n - 1));
    this.slider.value = String(frame.index);
    this.playBtn.textContent = player.playing ? '⏸ pause' : '▶ play';
    this.liveBtn.disabled = !run || !run.active;
    this.liveBtn.classList.toggle('active', player.followLive);
    this.drawMarks(run, n);
    if (!record) {
      this.info.textContent = run ? `${run.label}: waiting for the first replan` : 'no run selected';
      this.numbers.textContent = '';
      this.root.dataset.index = '';
      return;
    }
    this.root.dataset.index = String(record.index);
    this.info.textContent = `replan ${record.index + 1} / ${n} · t = ${fmt(record.t_s, 2, 's')} · ${run.state}${player.followLive ? ' · live' : ''}`;
    const s = record.solver || {};
    const ego = layoutRow(record.ego_measured, record.plan && record.plan.state_layout);
    const w = Object.entries(record.weights || {}).map(([k, v]) => `${k} ${fmt(v, 3)}`).join(', ');
    this.numbers.textContent = `v = ${fmt(ego.v, 3, 'm/s')} · s = ${fmt(ego.s, 2, 'm')} · weights ${w || '—'} · ` +
      `${s.name || ''} ${s.status || ''} ${fmt(s.solve_ms, 1, 'ms')}, ${s.iterations ?? '—'} it` +
      `${record.accepted ? '' : ` · REJECTED (${record.note}), fallback`}`;
    const e = run.editBefore(record.index);
    this.editNote.textContent = e ? `the first replan after edit ${e.index} (t = ${fmt(e.t_s, 2, 's')}): ${markText(e)}` : '';
  }

  /** One mark per edit of `run` over the slider of `n` replans, at the replan it preceded. */
  drawMarks(run, n) {
    const edits = run ? run.edits : [];
    const key = `${run ? run.id : '-'}|${edits.length}|${n}`;
    if (key === this.marksKey) return;
    this.marksKey = key;
    this.marks.replaceChildren(...edits.map((e) => {
      const f = n > 1 ? Math.min(1, e.before_replan / (n - 1)) : 0;
      const kept = e.warm_start && e.warm_start.kept;
      const mark = el('button', { type: 'button', class: `edit-mark${kept ? '' : ' cold'}`, 'data-edit': e.index,
        'data-replan': e.before_replan, title: `edit ${e.index} at t = ${fmt(e.t_s, 2, 's')} (before replan ${e.before_replan + 1}): ${markText(e)}`,
        onclick: () => this.app.player.seek(e.before_replan) });
      mark.style.left = `calc(8px + (100% - 16px) * ${f})`; // CSSOM: the page's CSP refuses style attributes
      return mark;
    }));
  }
}

/** What an edit changed and kept, in words (the marks' titles and the edit note). */
function markText(e) {
  const ops = e.patch.map((op) => `${op.op} ${op.path}${'value' in op && typeof op.value !== 'object' ? ` = ${op.value}` : ''}`);
  const shown = ops.slice(0, 3).join(', ') + (ops.length > 3 ? `, … (${ops.length} operations)` : '');
  const ws = e.warm_start ? (e.warm_start.kept ? 'warm start kept' : `warm start invalidated: ${e.warm_start.reason}`) : '';
  const pi = e.pinned_inputs && !e.pinned_inputs.kept ? ` · pinned inputs replaced: ${e.pinned_inputs.reason}` : '';
  return `${e.undo_of !== null ? `undo of edit ${e.undo_of}: ` : ''}${shown || 'no change'} · ${ws}${pi}`;
}
