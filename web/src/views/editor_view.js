// Scenario editor: pick a scenario, edit agents, occluders and configuration in
// this panel or by dragging in the scene (edit mode); both edit the RunHub's
// scenario draft (lib/draft.js), and this panel reacts to its changes. Every edit
// is validated by the server's strict loader and an invalid one is refused with
// the loader's message next to the field its JSON pointer names. With replan live
// on, a valid edit applies from the current instant of the editor's run while it
// is active (POST /api/runs/{id}/edit: same run, t goes on, the warm start kept
// or said to be invalidated), and undo takes the last edit back; otherwise — the
// run has ended, or "every edit restarts" is chosen — it restarts the run from
// t = 0 (POST /api/runs), as the restart button does. Replan live off: validation
// only (POST /api/validate).
// CommonRoad scenarios (.xml) are in the picker too: the server converts them
// with the CommonRoad importer (as `dtmpc run FILE.xml`), and the editor edits
// that converted JSON scenario; saving writes JSON (the panel says so).
import { View, el, download } from './view.js';
import { getJson, postJson, errorList } from '../lib/api.js';
import { nearestPointer } from '../lib/pointer.js';
import { layoutRow } from '../lib/schema.js';

/** Config fields of the side panel: [pointer below /config, label, unit, kind]. */
const CONFIG_FIELDS = [
  ['sensor', 'range_m', 'sensor range', 'm'],
  ['sensor', 'sigma_position_m', 'σ position (objects)', 'm'],
  ['sensor', 'sigma_speed_mps', 'σ speed (objects)', 'm/s'],
  ['sensor', 'ego_sigma_position_m', 'σ position (ego)', 'm'],
  ['prediction', 'sigma_growth_mps', 'σ growth (prediction)', 'm/s'],
  ['safety', 'risk_alpha', 'risk α', ''],
  ['safety', 'ellipse_epsilon_m', 'ellipse ε', 'm'],
  ['costs/drive', 'weight', 'w drive', ''],
  ['costs/comfort', 'weight_accel', 'w accel', ''],
  ['costs/comfort', 'weight_lat_accel', 'w lat. accel', ''],
  ['costs/comfort', 'weight_jerk', 'w jerk', ''],
  ['costs/mpcc', 'weight_e_lat', 'w e_lat', ''],
  ['costs/collision', 'weight', 'w collision', ''],
];

export class EditorView extends View {
  static panel = { name: 'editor', tab: 'Scenario editor' };

  constructor(app, root) {
    super(app, root);
    this.draft = app.hub.draft; // the shared scenario draft (draft.js): this panel is its form
    this.fields = new Map(); // pointer -> {box, errorEl}
    this.runId = null; // the run this editor started last
    this.undoDocs = []; // the last valid document before each edit of that run an undo can take back
    this.validateTimer = null;
    this.validating = 0;
    this.info = null;
    // picking a scenario plans it at once when replan live is on
    this.select = el('select', { 'data-testid': 'scenario-select',
      onchange: () => this.load(this.select.value, { start: this.liveBox.checked }) });
    this.liveBox = el('input', { type: 'checkbox', checked: true, 'data-testid': 'live-replan' });
    this.restartBox = el('input', { type: 'checkbox', 'data-testid': 'restart-each-edit',
      onchange: () => this.bindLive() });
    this.undoBtn = el('button', { type: 'button', 'data-testid': 'undo-edit', disabled: true, onclick: () => this.undo() }, 'undo last edit');
    this.status = el('div', { class: 'muted', 'data-testid': 'editor-status' });
    this.origin = el('div', { class: 'note', 'data-testid': 'scenario-origin', hidden: true });
    this.form = el('div');
    this.saveName = el('input', { type: 'text', 'data-testid': 'save-name', size: 18 });
    root.append(
      el('div', { class: 'row' }, 'scenario', this.select,
        el('button', { type: 'button', onclick: () => this.load(this.draft.name) }, 'reload')),
      el('div', { class: 'note' }, el('label', {}, this.liveBox, ' replan live: '),
        'a valid edit applies from the current instant: the run goes on from the ego\'s state and time with the edited world ' +
        '(once it has ended, an edit restarts it from t = 0). ',
        el('label', {}, this.restartBox, ' every edit restarts from t = 0')),
      el('div', { class: 'row' },
        el('button', { type: 'button', 'data-testid': 'run-edited', onclick: () => this.startRun() }, 'restart from t = 0'),
        this.undoBtn,
        el('button', { type: 'button', onclick: () => this.draft.addAgent(this.egoNowS()) }, '+ agent'),
        el('button', { type: 'button', onclick: () => this.draft.addOccluder() }, '+ occluder')),
      this.origin, this.status, this.form,
      el('fieldset', {}, el('legend', {}, 'save'),
        el('div', { class: 'row' },
          el('button', { type: 'button', 'data-testid': 'download-scenario', onclick: () => this.downloadDoc() }, 'download JSON'),
          'as', this.saveName,
          el('button', { type: 'button', 'data-testid': 'store-scenario', onclick: () => this.store(false) }, 'store on server')),
        (this.saveStatus = el('div', { class: 'muted', 'data-testid': 'save-status' }))));
    // what this panel does on each change of the draft (by this form or the scene's handles)
    this.draft.on((c) => {
      if (c.kind === 'loaded') this.rebuild();
      else if (c.kind === 'field') this.scheduleValidate();
      else if (c.kind === 'list') { this.rebuild(); this.scheduleValidate(); }
      else if (c.kind === 'drop') { this.rebuild(); this.scheduleValidate(100); } // drags are coalesced
    });
    // the editor's run: its edits as they are applied, its end
    app.hub.on((kind, run) => {
      if (!run || run.id !== this.runId) return;
      if (kind === 'edit') this.showApplied(run, run.edits[run.edits.length - 1]);
      else if (kind === 'state' && !run.active) {
        this.draft.setLive(null);
        this.undoDocs = [];
        this.undoBtn.disabled = true;
      }
    });
  }

  /** The last valid document (what runs start from). */
  get doc() {
    return this.draft.doc;
  }

  async init(info) {
    this.info = info;
    if (!info) {
      this.status.textContent = 'the editor needs `dtmpc serve` (this page was opened without the server)';
      return;
    }
    const r = await getJson('/api/scenarios?details=1');
    if (!r.ok) {
      this.error(`GET /api/scenarios: ${errorList(r.body).map((e) => e.message).join('; ')}`);
      return;
    }
    const entries = r.body.map((s) => (typeof s === 'string' ? { name: s } : s));
    const names = entries.map((e) => e.name);
    this.select.replaceChildren(...entries.map((e) => el('option', { value: e.name, 'data-format': e.format || 'json' },
      e.format === 'commonroad' ? `${e.name} (CommonRoad ${e.version ? `${e.version} ` : ''}.xml)`
        : e.source === 'user' ? `${e.name} (saved)` : e.name)));
    const first = names.includes(info.default_scenario) ? info.default_scenario : names[0];
    this.select.value = first;
    await this.load(first, { start: false });
  }

  async load(name, { start = false } = {}) {
    if (!name) return;
    const r = await getJson(`/api/scenarios/${encodeURIComponent(name)}`);
    if (!r.ok) {
      this.error(`load ${name}: ${errorList(r.body).map((e) => e.message).join('; ')}`);
      return;
    }
    this.select.value = name;
    this.saveName.value = `${name}_edited`;
    this.saveStatus.textContent = '';
    delete this.saveStatus.dataset.state;
    this.showOrigin(r.body);
    this.error('');
    this.draft.load(name, r.body); // rebuilds the form (listener above)
    this.bindLive(); // another scenario: its edits do not apply to the run of the previous one
    if (start) await this.startRun();
  }

  /** Where the document came from; a CommonRoad file is edited as its conversion. */
  showOrigin(body) {
    if (body.format !== 'commonroad') {
      this.origin.hidden = true;
      this.origin.replaceChildren();
      return;
    }
    const warnings = body.import_warnings || [];
    this.origin.hidden = false;
    this.origin.dataset.format = 'commonroad';
    this.origin.replaceChildren(
      `CommonRoad scenario ${body.file || `${body.name}.xml`}, converted by the CommonRoad importer ` +
      '(as `dtmpc run FILE.xml` and `dtmpc import-commonroad`): this editor edits the converted JSON scenario, ' +
      'and saving writes JSON, never the .xml.',
      warnings.length ? el('details', {}, el('summary', {}, `${warnings.length} import warning(s)`),
        el('pre', {}, warnings.join('\n'))) : ' The import gave no warning.');
  }

  rebuild() {
    this.fields.clear();
    const d = this.draft.working;
    const parts = [];
    parts.push(el('fieldset', {}, el('legend', {}, 'scenario'),
      this.errorSlot(''),
      this.numberField('/duration_s', 'duration', 's', this.draft.effective.duration_s)));
    const routes = this.draft.world.routes.map((r) => r.id);
    (d.agents || []).forEach((a, i) => {
      const base = `/agents/${i}`;
      parts.push(el('fieldset', { 'data-agent': a.id }, el('legend', {}, `agent ${a.id}`),
        this.errorSlot(base),
        this.textField(`${base}/id`, 'id'),
        this.selectField(`${base}/route`, 'route', routes),
        this.numberField(`${base}/s_m`, 's (along route)', 'm'),
        this.numberField(`${base}/d_m`, 'd (across route)', 'm', 0),
        this.numberField(`${base}/speed_mps`, 'speed', 'm/s'),
        this.checkField(`${base}/real`, 'real (not a phantom)', true),
        this.numberField(`${base}/existence_probability`, 'existence probability', '', 1),
        this.numberField(`${base}/resolved_at_s`, 'phantom resolved at', 's'),
        el('button', { type: 'button', onclick: () => this.draft.removeAt('agents', i) }, 'remove agent')));
    });
    (d.occluders || []).forEach((o, i) => {
      parts.push(el('fieldset', {}, el('legend', {}, `occluder ${o.id}`),
        this.errorSlot(`/occluders/${i}`),
        this.textField(`/occluders/${i}/id`, 'id'),
        el('div', { class: 'muted' }, `${(o.polygon || []).length} vertices — drag them in the scene (edit scene)`),
        this.errorSlot(`/occluders/${i}/polygon`),
        el('button', { type: 'button', onclick: () => this.draft.removeAt('occluders', i) }, 'remove occluder')));
    });
    const cfg = [];
    const info = this.info || {};
    const backends = (info.backends || []).map((b) => (typeof b === 'string' ? b : b.name));
    cfg.push(this.selectField('/config/loop/planner', 'planner', info.planners || ['dt', 'conventional'], 'dt'));
    cfg.push(this.selectField('/config/loop/planner_model', 'model', info.models || ['kinematic'], 'kinematic'));
    cfg.push(this.selectField('/config/loop/solver', 'backend', backends.length ? backends : ['ipopt'], 'ipopt'));
    for (const [group, key, label, unit] of CONFIG_FIELDS) cfg.push(this.numberField(`/config/${group}/${key}`, label, unit));
    parts.push(el('fieldset', {}, el('legend', {}, 'configuration'), this.errorSlot('/config'), ...cfg));
    this.form.replaceChildren(...parts);
  }

  shown(pointer, fallback) {
    return this.draft.shown(pointer, fallback);
  }

  errorSlot(pointer) {
    const errorEl = el('div', { class: 'field-error', 'data-error-for': pointer });
    const box = el('div', { class: 'field' }, errorEl);
    this.fields.set(pointer, { box, errorEl });
    return box;
  }

  field(pointer, label, input, unit) {
    const errorEl = el('div', { class: 'field-error', 'data-error-for': pointer });
    const box = el('div', { class: 'field', 'data-pointer': pointer },
      el('label', {}, unit ? `${label} [${unit}]` : label), input, errorEl);
    this.fields.set(pointer, { box, errorEl });
    return box;
  }

  numberField(pointer, label, unit, fallback) {
    const v = this.shown(pointer, fallback);
    const input = el('input', { type: 'number', step: 'any', value: v === undefined || v === null ? '' : String(v),
      'data-field': pointer });
    input.addEventListener('change', () => {
      const raw = input.value.trim();
      this.draft.edit(pointer, raw === '' ? undefined : Number(raw));
    });
    return this.field(pointer, label, input, unit);
  }

  textField(pointer, label) {
    const input = el('input', { type: 'text', value: String(this.shown(pointer, '') ?? ''), 'data-field': pointer });
    input.addEventListener('change', () => this.draft.edit(pointer, input.value));
    return this.field(pointer, label, input);
  }

  checkField(pointer, label, fallback) {
    const input = el('input', { type: 'checkbox', checked: this.shown(pointer, fallback) !== false, 'data-field': pointer });
    input.addEventListener('change', () => this.draft.edit(pointer, input.checked));
    return this.field(pointer, label, input);
  }

  selectField(pointer, label, options, fallback) {
    const v = this.shown(pointer, fallback);
    const opts = options.includes(v) || v === undefined ? options : [...options, v];
    const input = el('select', { 'data-field': pointer }, opts.map((o) => el('option', { value: o, selected: o === v }, o)));
    input.addEventListener('change', () => this.draft.edit(pointer, input.value));
    return this.field(pointer, label, input);
  }

  /** Validates now (a committed field), or after `delayMs` (drags are coalesced). */
  scheduleValidate(delayMs = 0) {
    clearTimeout(this.validateTimer);
    this.validateTimer = null;
    if (delayMs > 0) this.validateTimer = setTimeout(() => this.validate(), delayMs);
    else this.validate();
  }

  /**
   * Validates the draft with the server's strict loader. With "replan live" on,
   * that is POST /api/runs itself (it loads the document with the same loader, plus
   * the dashboard's run limits), so a valid edit costs one round trip to its new
   * run; otherwise POST /api/validate. On success the draft becomes the document;
   * a refusal changes nothing (no run started or stopped) and shows each message
   * at the field its JSON pointer names.
   */
  async validate() {
    const draft = this.draft.snapshot();
    const before = this.draft.doc;
    this.validating += 1;
    this.status.textContent = 'validating…';
    const live = this.liveBox.checked;
    const target = live ? this.liveTarget() : null;
    let r;
    try {
      if (!live) r = await postJson('/api/validate', draft);
      else if (target) {
        r = await this.postEdit(target, { document: draft });
        // the run ended meanwhile: the edit restarts it from t = 0
        if (r.status === 409) r = await this.postRun(draft);
      } else r = await this.postRun(draft);
    } catch (e) {
      this.validating -= 1;
      this.error(`validate: ${e.message}`);
      return false;
    }
    this.validating -= 1;
    this.clearErrors();
    if (r.ok) {
      this.draft.accept(draft);
      this.status.dataset.state = 'valid';
      this.error('');
      if (r.status === 202) this.edited(target, r, before);
      else if (live) this.started(r);
      else this.status.textContent = 'valid';
      return true;
    }
    if (r.status !== 422 && r.status !== 400) {
      // not a verdict on the document (e.g. 429: too many runs): say so, keep the draft
      this.status.textContent = `not run (${r.status}): ${errorList(r.body).map((e) => e.message).join('; ')}`;
      this.status.dataset.state = 'error';
      return false;
    }
    this.showErrors(r);
    return false;
  }

  /** The loader's messages next to their fields (pointers into the document). */
  showErrors(r) {
    const errs = errorList(r.body);
    this.status.textContent = `refused (${r.status}): the run was not changed`;
    this.status.dataset.state = 'invalid';
    const unplaced = [];
    const known = new Set(this.fields.keys());
    for (const e0 of errs) {
      // POST /api/runs names pointers into its body: {"document": ...}
      const e = { ...e0, pointer: (e0.pointer || '').replace(/^\/document(?=\/|$)/, '') };
      const at = nearestPointer(e.pointer, known);
      if (at === null) {
        unplaced.push(`${e.pointer || '(document)'}: ${e.message}`);
        continue;
      }
      const f = this.fields.get(at);
      f.box.classList.add('invalid');
      f.errorEl.textContent = (f.errorEl.textContent ? f.errorEl.textContent + '\n' : '') +
        (at === e.pointer ? e.message : `${e.pointer}: ${e.message}`);
    }
    this.error(unplaced.join('\n'));
  }

  clearErrors() {
    for (const f of this.fields.values()) {
      f.box.classList.remove('invalid');
      f.errorEl.textContent = '';
    }
  }

  /**
   * POST /api/runs of `doc` from t = 0 (the server validates it first). The
   * editor's previous run is named in "replaces": the server stops it only once
   * the new run is valid and started, and hands the new run its planner lane at
   * once if it is inside a replan (no wait for that replan; run_manager.h).
   */
  postRun(doc) {
    const label = `${this.draft.name}${JSON.stringify(doc) === JSON.stringify(this.draft.loaded ?? null) ? '' : ' (edited)'}`;
    const body = { document: doc, label };
    const prev = this.runId && this.app.hub.get(this.runId);
    if (prev && prev.active && /^\d+$/.test(prev.id)) body.replaces = Number(prev.id);
    return postJson('/api/runs', body);
  }

  /** A run of the editor's document was started (201, the previous one stopped
   *  by the server): follow it; the next edits apply from its current instant. */
  started(r) {
    this.runId = String(r.body.run_id);
    this.runScenario = this.draft.name;
    this.undoDocs = [];
    this.undoBtn.disabled = true;
    this.status.textContent = `valid: run ${this.runId} started from t = 0 with this scenario`;
    this.status.dataset.edit = '';
    this.bindLive();
    this.app.follow(this.runId);
    return this.runId;
  }

  /** Edits apply from the current instant of the editor's run when it runs the draft's
   *  scenario and "every edit restarts" is off (draft.live); else they restart from t = 0. */
  bindLive() {
    const own = this.runId && this.runScenario === this.draft.name && !this.restartBox.checked;
    this.draft.setLive(own ? this.runId : null);
  }

  /** The run the draft's edits apply to while it is active on the server, or null. */
  liveTarget() {
    const run = this.draft.live && this.app.hub.get(this.draft.live);
    return run && run.active && !run.log && /^\d+$/.test(run.id) ? run : null;
  }

  /** The ego's position now along its route (the live run's newest replan), or undefined. */
  egoNowS() {
    const run = this.liveTarget();
    return run && run.last ? layoutRow(run.last.ego_measured, run.last.plan && run.last.plan.state_layout).s : undefined;
  }

  postEdit(run, body) {
    return postJson(`/api/runs/${encodeURIComponent(run.id)}/edit`, body);
  }

  /** What an edit keeps, in words: "warm start kept · pinned inputs kept" or why not. */
  static continuity(e) {
    const w = e.warm_start || {};
    const p = e.pinned_inputs || {};
    const ws = w.kept ? (w.multipliers_kept === false ? 'warm start kept (multipliers dropped)' : 'warm start kept')
      : `warm start invalidated (${w.reason || '?'})`;
    const pi = p.kept ? 'pinned inputs kept' : `pinned inputs replaced (${p.reason || '?'})`;
    return `${ws} · ${pi}`;
  }

  /** An edit (202) was accepted for `run`: it applies at the run's next replan boundary. */
  edited(run, r, before) {
    const e = r.body;
    if (e.undo_of === null || e.undo_of === undefined) this.undoDocs.push(before);
    this.undoBtn.disabled = this.undoDocs.length === 0;
    this.status.dataset.state = 'valid';
    this.status.dataset.edit = String(e.edit);
    this.status.dataset.warmStart = e.warm_start && e.warm_start.kept ? 'kept' : 'invalidated';
    this.status.textContent = `${e.undo_of !== null && e.undo_of !== undefined ? `undo of edit ${e.undo_of}` : `edit ${e.edit}`} ` +
      `of run ${run.id} accepted: it applies at the next replan, the run goes on · ${EditorView.continuity(e)}`;
    // its `edit` event may have come before this answer
    const applied = run.edits.find((x) => x.index === e.edit);
    if (applied) this.showApplied(run, applied);
  }

  /** The server applied edit `e` of the editor's run (its `edit` event). */
  showApplied(run, e) {
    if (!e) return;
    this.status.dataset.applied = String(e.index);
    this.status.textContent = `edit ${e.index}${e.undo_of !== null ? ` (undo of edit ${e.undo_of})` : ''} applied at ` +
      `t = ${e.t_s.toFixed(2)} s, before replan ${e.before_replan + 1} of run ${run.id} (same run, t goes on) · ${EditorView.continuity(e)}`;
  }

  /** Takes the last edit of the editor's run back (the server applies its inverse from now). */
  async undo() {
    const run = this.liveTarget();
    if (!run || this.undoDocs.length === 0) return;
    const r = await this.postEdit(run, { undo: true });
    if (r.status !== 202) {
      this.error(`undo: ${errorList(r.body).map((e) => e.message).join('; ')}`);
      return;
    }
    this.error('');
    this.draft.restore(this.undoDocs.pop());
    this.edited(run, r, null);
  }

  /** Starts the (last valid) document from t = 0; stops the editor's previous run. */
  async startRun() {
    if (!this.doc) return null;
    const r = await this.postRun(this.doc);
    if (!r.ok) {
      this.error(`start run: ${errorList(r.body).map((e) => `${e.pointer || ''} ${e.message}`).join('; ')}`);
      return null;
    }
    return this.started(r);
  }

  downloadDoc() {
    if (!this.doc) return;
    download(`${this.saveName.value || this.draft.name}.json`, JSON.stringify(this.doc, null, 2) + '\n');
  }

  /** Stores the document under the user scenario directory; never overwrites silently. */
  async store(overwrite) {
    const name = this.saveName.value.trim();
    if (!name || !this.doc) return;
    const r = await postJson(`/api/scenarios/${encodeURIComponent(name)}`, { document: this.doc, overwrite });
    if (r.status === 201 || r.status === 200) {
      this.saveStatus.textContent = `stored as ${name}` + (r.body && r.body.path ? ` (${r.body.path})` : '');
      this.saveStatus.dataset.state = 'stored';
      const names = [...this.select.options].map((o) => o.value);
      if (!names.includes(name)) this.select.append(el('option', { value: name }, name));
    } else if (r.status === 409) {
      this.saveStatus.dataset.state = 'exists';
      if (window.confirm(`A scenario named "${name}" exists. Overwrite it?`)) await this.store(true);
      else this.saveStatus.textContent = `not stored: "${name}" exists (choose another name)`;
    } else {
      this.saveStatus.dataset.state = 'error';
      this.saveStatus.textContent = `not stored: ${errorList(r.body).map((e) => `${e.pointer || ''} ${e.message}`).join('; ')}`;
    }
  }
}
