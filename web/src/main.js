// The dashboard: one RunHub (runs, the scenario draft, named run selections),
// one Player, one source per origin (the live SSE stream when served by
// `dtmpc serve`, run-log files opened by the user), and the panels of panels.js,
// all drawn from the same frame on requestAnimationFrame — decoupled from when
// events arrive. This file only wires; it knows no panel by name.
import { RunHub } from './lib/run_store.js';
import { Player, loadRecordedRun } from './lib/player.js';
import { LiveSource } from './lib/live_source.js';
import { getJson } from './lib/api.js';
import { el } from './views/view.js';
import { PANELS } from './panels.js';
import * as schema from './lib/schema.js';

class App {
  constructor(panels) {
    this.hub = new RunHub();
    this.player = new Player(this.hub);
    this.info = null;
    this.live = null;
    this.followId = null; // a run the user asked for that has not arrived yet
    const $ = (s) => document.querySelector(s);
    this.runSelect = $('#run-select');
    this.runInfo = $('#run-info');
    this.conn = $('#conn');
    this.count = $('#replan-count');
    this.errorLine = $('#app-error');
    this.views = {}; // by panel name
    for (const P of panels) this.mount(P);
    this.runSelect.addEventListener('change', () => this.selectRun(this.runSelect.value));
    $('#open-log').addEventListener('change', (ev) => this.openFile(ev.target.files[0]));
    this.hub.on((kind, run) => this.onHub(kind, run));
    this.loop = this.loop.bind(this);
    requestAnimationFrame(this.loop);
  }

  /** Creates a panel's root where its class declares it (views/view.js) and the panel. */
  mount(P) {
    const spec = P.panel;
    if (!spec || !spec.name || !(spec.tab || spec.area)) throw new Error(`${P.name}: no static panel = {name, tab | area}`);
    if (this.views[spec.name]) throw new Error(`two panels named ${spec.name}`);
    let root;
    if (spec.tab) {
      const tabs = document.querySelector('#tabs');
      const first = tabs.children.length === 0;
      tabs.append(el('button', { type: 'button', 'data-tab': spec.name, class: first ? 'active' : null,
        onclick: () => this.showTab(spec.name) }, spec.tab));
      root = el('div', { class: 'tab', id: `tab-${spec.name}`, hidden: !first });
      document.querySelector('#side').append(root);
    } else {
      root = el('section', { class: 'view', id: spec.name });
      root.style.gridArea = spec.area;
      document.querySelector('#layout').insertBefore(root, document.querySelector('#side'));
    }
    this.views[spec.name] = new P(this, root);
  }

  showTab(name) {
    for (const b of document.querySelectorAll('#tabs button')) b.classList.toggle('active', b.dataset.tab === name);
    for (const t of document.querySelectorAll('#side .tab')) t.hidden = t.id !== `tab-${name}`;
    this.invalidateAll();
  }

  async start() {
    const params = new URLSearchParams(location.search);
    try {
      const r = await getJson('/api/info');
      if (r.ok) this.info = r.body;
    } catch {
      this.info = null;
    }
    if (this.info) {
      this.live = new LiveSource(this.hub, { onStatus: (s) => this.connStatus(s), workerUrl: new URL('./lib/sse_worker.js', import.meta.url) });
      this.live.start();
    } else {
      this.conn.textContent = 'no server: open a run log';
    }
    for (const v of Object.values(this.views)) {
      Promise.resolve().then(() => v.init(this.info)).catch((e) => v.error(`${v.name}: ${e.message}`));
    }
    const log = params.get('log');
    if (log) await this.openUrl(log);
  }

  connStatus(s) {
    this.conn.textContent = s.connected ? `live (${s.connections > 1 ? `reconnected ${s.connections - 1}×` : 'connected'})` : 'reconnecting…';
    this.conn.className = `pill ${s.connected ? 'ok' : 'bad'}`;
    this.conn.title = s.errors.slice(-3).join('\n');
  }

  /** An error of the page itself (opening a file, starting), not of one panel. */
  error(text) {
    this.errorLine.textContent = text;
  }

  onHub(kind, run) {
    if (kind === 'run') {
      this.runSelect.append(el('option', { value: run.id }, this.runLabel(run)));
      if (this.followId === run.id || this.player.runId === null) this.selectRun(run.id);
    } else if (kind === 'state') {
      const opt = [...this.runSelect.options].find((o) => o.value === run.id);
      if (opt) opt.textContent = this.runLabel(run);
    }
  }

  runLabel(run) {
    return `${run.id}: ${run.label || run.scenario} · ${run.planner || '?'} · ${run.backend || '?'} · ${run.state}`;
  }

  /** Selects a run now if the page has it, or as soon as its `run` event arrives. */
  follow(id) {
    this.followId = String(id);
    if (this.hub.get(id)) this.selectRun(id);
  }

  selectRun(id) {
    const run = this.hub.get(id);
    if (!run) return;
    this.player.select(run.id, { live: run.active });
    this.runSelect.value = run.id;
    this.runInfo.textContent = `${run.scenario || ''} · ${run.planner} · ${run.model} · ${run.backend}`;
    this.invalidateAll();
  }

  async openFile(file) {
    if (!file) return;
    try {
      const text = await file.text();
      this.loadLogText(text, file.name);
      this.error('');
    } catch (e) {
      this.error(`${file.name}: ${e.message}`);
    }
  }

  async openUrl(url) {
    try {
      const r = await fetch(url);
      if (!r.ok) throw new Error(`HTTP ${r.status}`);
      this.loadLogText(await r.text(), url);
      this.error('');
    } catch (e) {
      this.error(`${url}: ${e.message}`);
    }
  }

  loadLogText(text, name) {
    const run = loadRecordedRun(this.hub, JSON.parse(text), { label: `${name}` });
    run.logText = text;
    this.selectRun(run.id);
    return run;
  }

  invalidateAll() {
    for (const v of Object.values(this.views)) v.invalidate();
  }

  /** What every panel offers to export (the export panel lists them). */
  exports() {
    return Object.values(this.views).flatMap((v) => v.exports());
  }

  /** One animation frame: the player advances, every shown panel draws its frame
   *  (a panel on a hidden tab draws when shown). The render benchmark wraps this. */
  frame(now) {
    this.player.tick(now);
    const frame = this.player.frame();
    for (const v of Object.values(this.views)) if (!v.root.hidden) v.update(frame);
    // only when it changed: rewriting the text every frame costs a layout and a paint per frame
    const count = String(this.hub.replansReceived);
    if (count !== this.count.textContent) this.count.textContent = count;
  }

  loop(now) {
    this.frame(now);
    requestAnimationFrame(this.loop);
  }
}

const app = new App(PANELS);
// the page's state for the browser tests and web/bench/, with the readers of
// the records (schema.planColumns, schema.layoutRow: the derived quantities)
app.schema = schema;
window.dtmpc = app;
app.start().catch((e) => app.error(`start: ${e.message}`));
