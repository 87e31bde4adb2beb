// Render benchmark of the dashboard in Debian's chromium (headless), against a
// real `dtmpc serve`. Three phases on a 2-branch run (s_shape_two_groups):
//   play   the finished run played back at 10 replans/s (rate = 10 k t_s x real time)
//   scrub  a different replan every animation frame (the worst case of dragging the slider)
//   live   a run arriving live at 10 replans/s (realtime_factor = 10 k t_s), followed live;
//          also the page's replan-to-browser latency from the event's emitted_unix_ms
// Per phase: frame work (our rAF callback plus uPlot's microtask draw) and the
// rAF interval (frame time as the browser paced it), p50 / p95 / max in ms; and
// from a Chrome trace the CPU time per frame (main thread + raster; trace_frames.mjs),
// which a loaded machine inflates far less than wall-clock times.
// and the edit-to-first-plan stages: an edit that restarts the run from t = 0
// (edit_stages.mjs) and one applied from the current instant of a live run, the warm
// start kept (now: edit_now_stages.mjs).
//   node web/bench/render_bench.mjs [--seconds 8] [--height 1000] [--edits 10]
//        [--only play,scrub,live,edit,now] [--web-dir DIR] [--json out.json]
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { launch, newPage } from '../test/support/browser.mjs';
import { startServer, api } from '../test/support/server.mjs';
import { traceFrames, markedFrames } from './trace_frames.mjs';
import { editStages, summarize } from './edit_stages.mjs';
import { editNowStages } from './edit_now_stages.mjs';
import { installPerfHarness } from './perf_harness.mjs';

const a = process.argv.slice(2);
const opt = (n, d) => (a.includes(n) ? a[a.indexOf(n) + 1] : d);
const seconds = Number(opt('--seconds', '8'));
const scenario = opt('--scenario', 's_shape_two_groups');
// 1000 px shows the scene and the first row of plots; --height 2400 shows every plot
const height = Number(opt('--height', '1000'));
const edits = Number(opt('--edits', '10'));
const phases = opt('--only', 'play,scrub,live,edit,now').split(',');
const only = (name) => phases.includes(name);

// --web-dir DIR: another build of the page (e.g. an older commit's, for a comparison)
const webDir = opt('--web-dir', null);
const server = await startServer({ scenario, args: ['--no-autostart', '--realtime-factor', '0'], ...(webDir ? { webDir: path.resolve(webDir) } : {}) });
const browser = await launch({ width: 1400, height });
const results = { scenario, seconds, viewport: [1400, height], chromium: null, loadavg_before: os.loadavg(), phases: {} };
try {
  const page = await newPage(browser.context);
  results.chromium = browser.context.browser() ? browser.context.browser().version() : null;
  await page.goto(server.url);
  await page.waitForFunction(() => document.querySelector('#conn').textContent.startsWith('live'), null, { timeout: 60000 });
  await page.evaluate(installPerfHarness, 1200);
  const traced = async (fn) => {
    const { result, frames } = await traceFrames(browser.context, page, fn);
    return { ...result, trace: frames };
  };
  const start = async (body) => {
    const r = await api(server.url, 'POST', '/api/runs', body);
    if (r.status !== 201) throw new Error(`POST /api/runs: ${r.status} ${r.text}`);
    return String(r.json.run_id);
  };
  const waitState = (id, state) => page.waitForFunction(([id, s]) => { const r = window.dtmpc.hub.get(id); return r && r.state === s; }, [id, state], { timeout: 600000, polling: 200 });

  if (phases.some((p) => p !== 'edit' && p !== 'now')) {
    // play: record the run first (as fast as the solver goes)
    const rec = await start({ scenario, realtime_factor: 0, label: 'bench (recorded)' });
    await waitState(rec, 'finished');
    const info = await page.evaluate((id) => {
      const r = window.dtmpc.hub.get(id);
      const m = r.records.map((x) => x.plan.branches.length);
      return { count: r.count, k: r.world.pinned_steps, ts: r.world.sample_time_s, minBranches: Math.min(...m), maxBranches: Math.max(...m) };
    }, rec);
    results.run = info;
    const replanPeriod = info.k * info.ts; // s of simulation time between replans
    const rate = Math.round(10 * replanPeriod * 100) / 100;
    results.play_rate = rate;
    if (only('play')) results.phases.play = await traced(() => page.evaluate(async ([id, rate, seconds]) => {
      const app = window.dtmpc;
      app.selectRun(id);
      app.player.setRate(rate);
      app.player.seek(0);
      await new Promise((r) => requestAnimationFrame(r));
      window.dtmpcPerf.reset();
      const t0 = performance.now();
      app.player.play();
      const i0 = app.player.index;
      await new Promise((r) => setTimeout(r, seconds * 1000));
      const i1 = app.player.index;
      const dt = (performance.now() - t0) / 1000;
      app.player.pause();
      return { ...window.dtmpcPerf.stats(), replans_per_s: (i1 - i0) / dt, replans_shown: i1 - i0 };
    }, [rec, rate, Math.min(seconds, (info.count * replanPeriod) / rate - 0.5)]));

    if (only('scrub')) results.phases.scrub = await traced(() => page.evaluate(async ([id, seconds]) => {
      const app = window.dtmpc;
      app.selectRun(id);
      const n = app.player.run.count;
      window.dtmpcPerf.reset();
      let i = 0;
      let dir = 1;
      let frames = 0;
      const end = performance.now() + seconds * 1000;
      await new Promise((resolve) => {
        const f = () => {
          i += dir * 3;
          if (i >= n - 1 || i <= 0) { dir = -dir; i = Math.max(0, Math.min(n - 1, i)); }
          app.player.seek(i);
          frames += 1;
          if (performance.now() < end) requestAnimationFrame(f); else resolve();
        };
        requestAnimationFrame(f);
      });
      return { ...window.dtmpcPerf.stats(), seeks: frames };
    }, [rec, seconds]));

    // live at 10 replans/s
    if (only('live')) {
      const live = await start({ scenario, realtime_factor: rate, label: 'bench (live)' });
      await page.waitForFunction((id) => window.dtmpc.hub.get(id) && window.dtmpc.hub.get(id).count >= 1, live, { timeout: 60000 });
      await page.evaluate((id) => { window.dtmpc.selectRun(id); window.dtmpcPerf.reset(); }, live);
      const t0 = Date.now();
      const liveStats = await traced(async () => {
        await waitState(live, 'finished');
        return page.evaluate((id) => {
          const app = window.dtmpc;
          const r = app.hub.get(id);
          return { ...window.dtmpcPerf.stats(), replans: r.count, latency_ms: window.dtmpcPerf.latency() };
        }, live);
      });
      liveStats.replans_per_s = liveStats.replans / ((Date.now() - t0) / 1000);
      results.phases.live = liveStats;
    }
  }

  // edit -> first new plan drawn: the phantom moved in the editor (phantom_cleared),
  // timed from the change event to the end of the scene's first drawing of the new
  // run's replan 0, with the stages in between (editStages)
  if (only('edit')) {
    const { result, events } = await traceFrames(browser.context, page, () => editStages(page, edits));
    const frames = markedFrames(events, 'dtmpc-first-plan-drawn');
    results.edit = result.map((r, i) => ({ ...r, frame: frames[i] || null }));
  }
  // edit from the current instant -> the replan after it drawn (editNowStages)
  if (only('now')) {
    results.edit_now = await editNowStages(page, (p, body) => api(server.url, 'POST', p, body), edits);
  }
  if (page.problems.length) results.page_problems = page.problems;
} finally {
  await browser.close();
  await server.stop();
}
const f = (v) => (Number.isFinite(v) ? v.toFixed(2) : String(v));
const load = os.loadavg();
console.log(`render benchmark: ${scenario}, viewport 1400x${height}, chromium ${results.chromium}, ` +
  `load average before ${results.loadavg_before.map((v) => v.toFixed(2)).join(' ')}, after ${load.map((v) => v.toFixed(2)).join(' ')}`);
if (results.run) console.log(`  run: ${results.run.count} replans, ${results.run.minBranches}..${results.run.maxBranches} branches`);
for (const [name, p] of Object.entries(results.phases)) {
  console.log(`  ${name.padEnd(5)} frames ${p.frames}: work p50 ${f(p.work_p50)} p95 ${f(p.work_p95)} max ${f(p.work_max)} ms; ` +
    `frame interval p50 ${f(p.interval_p50)} p95 ${f(p.interval_p95)} max ${f(p.interval_max)} ms` +
    (p.replans_per_s ? `; ${f(p.replans_per_s)} replans/s` : ''));
  const tr = p.trace;
  console.log(`        trace, ${tr.frames} frames: frame CPU (main thread + raster) p50 ${f(tr.frame_cpu_p50)} p95 ${f(tr.frame_cpu_p95)} max ${f(tr.frame_cpu_max)} ms; ` +
    `main-thread CPU p95 ${f(tr.main_cpu_p95)} ms (wall ${f(tr.main_wall_p95)}), raster CPU p95 ${f(tr.raster_cpu_p95)} ms`);
  console.log(`        mean ms per draw (sync part): ${Object.entries(p.views).map(([k, v]) => `${k} ${f(v.mean_ms)} (${v.draws})`).join(', ')}`);
}
if (results.phases.live) {
  const lat = results.phases.live.latency_ms;
  console.log(`  replan-to-browser latency (emitted_unix_ms to the page's parse), ${lat.n} replans: median ${f(lat.median)} p95 ${f(lat.p95)} max ${f(lat.max)} ms`);
}
if (results.edit) {
  const e = results.edit;
  const st = (get) => { const s = summarize(e, get); return `median ${f(s.median)} p95 ${f(s.p95)} max ${f(s.max)}`; };
  console.log(`  edit to first new plan drawn (phantom moved, ${e.length} edits): total ${st((r) => r.ms)} ms; ` +
    `replan (setup + solve) ${st((r) => r.replan_ms)} ms; beyond the replan ${st((r) => r.beyond_replan_ms)} ms`);
  for (const k of Object.keys(e[0].stages)) console.log(`        ${k.padEnd(12)} ${st((r) => r.stages[k])} ms`);
  console.log(`        the frame that drew it (trace): CPU ${st((r) => (r.frame ? r.frame.cpu_ms : NaN))} ms, ` +
    `wall ${st((r) => (r.frame ? r.frame.wall_ms : NaN))} ms`);
  console.log(`        previous run still active at the edit: ${e.filter((r) => r.prev_active).length} of ${e.length}`);
}
if (results.edit_now) {
  const e = results.edit_now;
  const st = (get) => { const s = summarize(e, get); return `median ${f(s.median)} p95 ${f(s.p95)} max ${f(s.max)}`; };
  console.log(`  edit from the current instant to the replan after it drawn (${e.length} edits, warm start kept in ` +
    `${e.filter((r) => r.warm_start_kept).length}): total ${st((r) => r.ms)} ms; server ${st((r) => r.server_ms)} ms ` +
    `(of which the replan, setup + solve, ${st((r) => r.replan_ms)} ms); page ${st((r) => r.page_ms)} ms`);
  for (const k of Object.keys(e[0].stages)) console.log(`        ${k.padEnd(12)} ${st((r) => r.stages[k])} ms`);
  console.log(`        iterations of that replan: ${st((r) => r.iterations)}`);
}
// the file holds what the page and the server measured, not the machine's load (printed above)
if (opt('--json', null)) {
  const { loadavg_before: _load, ...saved } = results;
  fs.writeFileSync(opt('--json'), JSON.stringify(saved, null, 1) + '\n');
}
