// The dashboard: one RunHub, one Player, one source per origin (the live SSE
// stream when served by `dtmpc serve`, run-log files opened by the user), and
// the views, all drawn from the same frame on requestAnimationFrame — decoupled
// from when events arrive.
import { RunHub } from './lib/run_store.js';
import { Player, loadRecordedRun } from './lib/player.js';
import { LiveSource } from './lib/live_source.js';
import { getJson } from './lib/api.js';
import { quantile } from './lib/format.js';
import { el } from './views/view.js';
import { SceneView } from './views/scene_view.js';
import { PlotsView } from './views/plots_view.js';
import { PlaybackView } from './views/playback_view.js';
import { EditorView } from './views/editor_view.js';
import { CompareView } from './views/compare_view.js';
import { RaceView } from './views/race_view.js';
import { TeachView } from './views/teach_view.js';
import { ExportView } from './views/export_view.js';

const PERF_FRAMES = 1200;

class App {
  constructor() {
    this.hub = new RunHub();
    this.player = new Player(this.hub);
    this.info = null;
    this.live = null;
    this.followId = null; // a run the user asked for that has not arrived yet
    this.viewTime = {}; // per view: total ms in update() and number of draws (benchmark)
    this.perf = { work: new Float64Array(PERF_FRAMES), interval: new Float64Array(PERF_FRAMES), n: 0, last: null };
    const $ = (s) => document.querySelector(s);
    this.runSelect = $('#run-select');
    this.runInfo = $('#run-info');
    this.conn = $('#conn');
    this.count = $('#replan-count');
    this.scene = new SceneView(this, $('#scene-view'));
    this.playback = new PlaybackView(this, $('#playback'));
    this.plots = new PlotsView(this, $('#plots'));
    this.editor = new EditorView(this, $('#tab-editor'));
    this.compare = new CompareView(this, $('#tab-compare'));
    this.race = new RaceView(this, $('#tab-race'));
    this.teach = new TeachView(this, $('#tab-teach'));
    this.exporter = new ExportView(this, $('#tab-export'));
    this.views = [this.scene, this.playback, this.plots, this.teach, this.compare, this.race, this.exporter];
    this.runSelect.addEventListener('change', () => this.selectRun(this.runSelect.value));
    $('#open-log').addEventListener('change', (ev) => this.openFile(ev.target.files[0]));
    for (const b of document.querySelectorAll('#tabs button')) {
      b.addEventListener('click', () => this.showTab(b.dataset.tab));
    }
    this.hub.on((kind, run) => this.onHub(kind, run));
    this.loop = this.loop.bind(this);
    requestAnimationFrame(this.loop);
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
      this.editor.init(this.info).catch((e) => this.editor.error(`editor: ${e.message}`));
    } else {
      this.conn.textContent = 'no server: open a run log';
      this.editor.init(null);
    }
    const log = params.get('log');
    if (log) await this.openUrl(log);
  }

  connStatus(s) {
    this.conn.textContent = s.connected ? `live (${s.connections > 1 ? `reconnected ${s.connections - 1}×` : 'connected'})` : 'reconnecting…';
    this.conn.className = `pill ${s.connected ? 'ok' : 'bad'}`;
    this.conn.title = s.errors.slice(-3).join('\n');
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
    } catch (e) {
      this.scene.error(`${file.name}: ${e.message}`);
    }
  }

  async openUrl(url) {
    try {
      const r = await fetch(url);
      if (!r.ok) throw new Error(`HTTP ${r.status}`);
      this.loadLogText(await r.text(), url);
    } catch (e) {
      this.scene.error(`${url}: ${e.message}`);
    }
  }

  loadLogText(text, name) {
    const run = loadRecordedRun(this.hub, JSON.parse(text), { label: `${name}` });
    run.logText = text;
    this.selectRun(run.id);
    return run;
  }

  invalidateAll() {
    for (const v of this.views) v.invalidate();
  }

  /** Replan-to-page latency (ms) over the selected run's live replans. */
  latency() {
    const run = this.player.run;
    if (!run) return { n: 0 };
    const v = Array.from(run.cols.latencyMs.view()).filter(Number.isFinite);
    return { n: v.length, median: quantile(v, 0.5), p95: quantile(v, 0.95), max: v.length ? Math.max(...v) : NaN };
  }

  loop(now) {
    const t0 = performance.now();
    this.player.tick(now);
    const frame = this.player.frame();
    for (const v of this.views) {
      if (v === this.compare || v === this.race || v === this.teach || v === this.exporter) {
        if (v.root.hidden) continue; // panels on hidden tabs draw when shown
      }
      const tv = performance.now();
      if (v.update(frame)) {
        const st = this.viewTime[v.name] || (this.viewTime[v.name] = { ms: 0, draws: 0 });
        st.ms += performance.now() - tv;
        st.draws += 1;
      }
    }
    // only when it changed: rewriting the text every frame costs a layout and a paint per frame
    const count = String(this.hub.replansReceived);
    if (count !== this.count.textContent) this.count.textContent = count;
    const p = this.perf;
    const i = p.n % PERF_FRAMES;
    p.interval[i] = p.last === null ? NaN : now - p.last;
    p.last = now;
    p.n += 1;
    // uPlot draws in a microtask queued by setData: this one runs after it
    queueMicrotask(() => { p.work[i] = performance.now() - t0; });
    requestAnimationFrame(this.loop);
  }

  /** Frame statistics since the last reset (for the render benchmark). */
  perfStats() {
    const n = Math.min(this.perf.n, PERF_FRAMES);
    const work = Array.from(this.perf.work.subarray(0, n));
    const iv = Array.from(this.perf.interval.subarray(0, n)).filter(Number.isFinite);
    return { frames: n, work_p50: quantile(work, 0.5), work_p95: quantile(work, 0.95), work_max: Math.max(...work),
      interval_p50: quantile(iv, 0.5), interval_p95: quantile(iv, 0.95), interval_max: Math.max(...iv),
      views: Object.fromEntries(Object.entries(this.viewTime).map(([k, v]) => [k, { mean_ms: v.ms / v.draws, draws: v.draws }])) };
  }

  resetPerf() {
    this.viewTime = {};
    this.perf.n = 0;
    this.perf.last = null;
  }
}

const app = new App();
window.dtmpc = app;
app.start().catch((e) => app.scene.error(`start: ${e.message}`));
