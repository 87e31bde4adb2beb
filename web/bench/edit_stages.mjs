// Edit-to-first-plan benchmark phase (render_bench.mjs --only edit): the phantom of
// phantom_cleared is moved in the editor's s field, alternately 5 m closer and back,
// and each edit is timed from its `change` event to the end of the scene's first
// drawing of the new run's replan 0, with the stages in between (page clock,
// performance.now() ms; server wall-clock stamps converted with timeOrigin):
//   to_post      change event -> fetch(POST /api/runs) called (the editor's validation timer)
//   post         the POST's round trip (strict loader, run registered, 201 written)
//   to_handler   response end -> the editor has followed the new run
//   server_start 201 -> replan 0 serialized (emitted_unix_ms), minus the replan's own
//                setup_ms + solve_ms: the run's start on the server (waiting for a
//                planner lane, scenario, planner, first perception)
//   replan       setup_ms + solve_ms of replan 0 (the "1 replan" of the target)
//   to_worker    emitted -> parsed by the page's event worker (network, worker)
//   to_main      worker -> the RunHub on the main thread (postMessage, main-thread work)
//   to_drawn     RunHub -> end of the scene's drawing (waiting for the animation frame)
//   to_painted   the rest of that frame: the other views' drawing, style, layout and paint
//                (a message posted from the frame runs after it has been committed)
// ms (the total) ends when that frame is painted; beyond_replan_ms = ms - replan is
// what the target's 50 ms bound applies to.
import { quantile } from '../src/lib/format.js';

/** Runs `count` edits on `page` (the dashboard, connected); returns one row per edit. */
export async function editStages(page, count, { settleMs = 500, scenario = 'phantom_cleared' } = {}) {
  await page.evaluate(async (name) => {
    const app = window.dtmpc;
    const ed = app.views.editor;
    if (app.hub.draft.name !== name) await ed.load(name);
    // this phase measures the restart from t = 0 (edit_now_stages.mjs: from the current instant)
    const restart = document.querySelector('[data-testid=restart-each-edit]');
    if (!restart.checked) restart.click();
    if (app.benchHooks) return;
    // stamps of the stages, keyed by run id; the hooks only record times
    const marks = new Map();
    const mark = (id, key) => {
      const m = marks.get(String(id)) || {};
      if (m[key] === undefined) m[key] = performance.now();
      marks.set(String(id), m);
    };
    app.hub.on((kind, run) => {
      if (kind === 'run') mark(run.id, 'run_event');
      if (kind === 'replan' && run.count === 1) mark(run.id, 'main');
    });
    const started = ed.started.bind(ed);
    ed.started = (r) => { mark(r.body.run_id, 'handler'); return started(r); };
    const scene = app.views.scene;
    const render = scene.render.bind(scene);
    scene.render = (frame) => {
      render(frame);
      if (!frame.run || !frame.record || frame.index !== 0) return;
      const id = frame.run.id;
      if ((marks.get(String(id)) || {}).drawn !== undefined) return;
      mark(id, 'drawn');
      performance.mark('dtmpc-first-plan-drawn'); // the trace finds its frame (render_bench)
      const ch = new MessageChannel();
      ch.port1.onmessage = () => mark(id, 'painted');
      ch.port2.postMessage(0);
    };
    app.benchHooks = { marks };
  }, scenario);
  const rows = [];
  for (let i = 0; i < count; ++i) {
    const row = await page.evaluate(async (i) => {
      const app = window.dtmpc;
      const ed = app.views.editor;
      const before = ed.runId;
      const prev = before && app.hub.get(before);
      const prevActive = Boolean(prev && prev.active);
      performance.clearResourceTimings();
      const input = document.querySelector('[data-field="/agents/0/s_m"]');
      input.value = String(i % 2 === 0 ? 24.5 : 29.5);
      const t0 = performance.now();
      input.dispatchEvent(new Event('change'));
      const id = await new Promise((resolve) => {
        const f = () => {
          const id = ed.runId;
          const m = id && id !== before && app.benchHooks.marks.get(id);
          if (m && m.painted !== undefined) resolve(id);
          else setTimeout(f, 5);
        };
        f();
      });
      const m = app.benchHooks.marks.get(id);
      const r = app.hub.get(id).records[0];
      const post = performance.getEntriesByType('resource').find((e) => e.name.endsWith('/api/runs') && e.startTime >= t0);
      const at = (wallMs) => wallMs - performance.timeOrigin;
      const replan = r.solver.setup_ms + r.solver.solve_ms;
      const emitted = at(r.emitted_unix_ms);
      const worker = at(r.emitted_unix_ms + app.hub.get(id).cols.latency_ms.view()[0]);
      return {
        prev_active: prevActive,
        ms: m.painted - t0,
        replan_ms: replan,
        setup_ms: r.solver.setup_ms,
        solve_ms: r.solver.solve_ms,
        stages: {
          to_post: post ? post.startTime - t0 : NaN,
          post: post ? post.responseEnd - post.startTime : NaN,
          to_handler: post ? m.handler - post.responseEnd : NaN,
          server_start: emitted - (post ? post.responseEnd : m.handler) - replan,
          to_worker: worker - emitted,
          to_main: m.main - worker,
          to_drawn: m.drawn - m.main,
          to_painted: m.painted - m.drawn,
        },
        run_event_after_handler: m.run_event - m.handler,
      };
    }, i);
    row.beyond_replan_ms = row.ms - row.replan_ms;
    rows.push(row);
    await page.waitForTimeout(settleMs);
  }
  return rows;
}

/** Median / p95 / max of one field over the rows. */
export function summarize(rows, get) {
  const v = rows.map(get).filter(Number.isFinite);
  return { n: v.length, median: quantile(v, 0.5), p95: quantile(v, 0.95), max: v.length ? Math.max(...v) : NaN };
}
