// Edit-from-the-current-instant benchmark phase (render_bench.mjs --only now): a run of
// `scenario` streams live (realtime_factor 0.25: its 16 s last long enough for 20 edits) and
// is the editor's run, so
// each edit applies from its current instant (POST /api/runs/{id}/edit: same run, the
// warm start kept). Obstacle `agent` is moved in the editor's s field, alternately
// `shiftM` closer and back, `count` times, each after a pause that falls at a different
// point of the replan period (the run may be waiting between replans or inside a solve
// when the edit arrives). Each edit is timed from its `change` event to the end of the
// animation frame that drew the replan it preceded (page clock, performance.now() ms;
// the server's emitted_unix_ms stamps converted with performance.timeOrigin):
//   to_post     change event -> fetch(POST .../edit) called
//   post        the POST's round trip (the strict loader, the patch, queued; 202 written)
//   to_applied  POST sent -> the edit applied by the run's thread (its `edit` event
//               serialized): at once when the run waits between replans, after the
//               solve in progress otherwise; includes rebuilding world, sensor, planner
//   replan      setup_ms + solve_ms of the replan after the edit (warm-started)
//   to_emitted  edit applied -> that replan's record serialized, minus `replan`
//               (perception, serialization)
//   to_worker   emitted -> parsed by the page's event worker
//   to_main     worker -> the RunHub on the main thread
//   to_drawn    RunHub -> end of the scene's drawing of it (or of a later replan: the first
//               frame that shows the edit's effect, when frames skipped a replan)
//   to_painted  the rest of that frame (a message posted from it runs once it is painted)
// ms (the total) ends when that frame is painted; server_ms = that replan serialized
// minus the POST sent (what the server does: validate, queue, wait for the boundary,
// apply, replan); page_ms = ms - server_ms.
export async function editNowStages(page, apiPost, count, { scenario = 's_shape_two_groups', agent = 'b2', shiftM = 3, settleMs = 600,
  realtimeFactor = 0.25 } = {}) {
  const setup = await page.evaluate(async ([name, agentId]) => {
    const app = window.dtmpc;
    const ed = app.views.editor;
    await ed.load(name);
    const restart = document.querySelector('[data-testid=restart-each-edit]');
    if (restart.checked) restart.click();
    const index = app.hub.draft.doc.agents.findIndex((a) => a.id === agentId);
    return { doc: app.hub.draft.doc, index, s0: app.hub.draft.doc.agents[index].s_m };
  }, [scenario, agent]);
  if (setup.index < 0) throw new Error(`${scenario} has no agent ${agent}`);
  // the editor's run, at real time (the bench's server runs others as fast as they solve)
  const started = await apiPost('/api/runs', { document: setup.doc, realtime_factor: realtimeFactor, label: 'bench (edit from now)' });
  if (started.status !== 201) throw new Error(`POST /api/runs: ${started.status} ${started.text}`);
  const runId = String(started.json.run_id);
  const periodMs = await page.evaluate(async ([id, factor]) => {
    const app = window.dtmpc;
    app.views.editor.started({ body: { run_id: id } });
    await new Promise((resolve) => {
      const f = () => { const r = app.hub.get(id); if (r && r.count >= 3 && app.player.runId === id) resolve(); else setTimeout(f, 20); };
      f();
    });
    // the stamps of the edit in flight (`watch`: the replan index it precedes, once its `edit`
    // event has come); the hooks only record times. "drawn" is the first frame that shows that
    // replan or a later one (a frame may skip replans when the run catches up).
    const hooks = { watch: null, marks: {} };
    const mark = (key) => { if (hooks.marks[key] === undefined) hooks.marks[key] = performance.now(); };
    app.hub.on((kind, run) => {
      if (kind === 'replan' && run.id === id && hooks.watch !== null && run.count - 1 >= hooks.watch) mark('main');
    });
    const scene = app.views.scene;
    const render = scene.render.bind(scene);
    scene.render = (frame) => {
      render(frame);
      if (!frame.run || frame.run.id !== id || !frame.record || hooks.watch === null) return;
      if (frame.record.index < hooks.watch || hooks.marks.drawn !== undefined) return;
      mark('drawn');
      hooks.marks.drawnIndex = frame.record.index;
      const ch = new MessageChannel();
      ch.port1.onmessage = () => mark('painted');
      ch.port2.postMessage(0);
    };
    app.hub.on((kind, run) => {
      if (kind === 'edit' && run.id === id) hooks.watch = run.edits[run.edits.length - 1].before_replan;
    });
    app.nowHooks = hooks;
    const w = app.hub.get(id).world;
    return (1000 * w.pinned_steps * w.sample_time_s) / factor; // wall-clock ms between paced replans
  }, [runId, realtimeFactor]);
  const rows = [];
  for (let i = 0; i < count; ++i) {
    // a pause that lands at a different phase of the replan period each time
    await page.waitForTimeout(settleMs + Math.round(((i * 0.37) % 1) * periodMs));
    const row = await page.evaluate(async ([id, index, value, i]) => {
      const app = window.dtmpc;
      const run = app.hub.get(id);
      if (!run.active) {
        return { error: `run ${id} ended (${run.state}, ${run.count} replans, t = ${run.last && run.last.t_s} s) before edit ${i}; ` +
          `the editor: ${document.querySelector('[data-testid=editor-status]').textContent}` };
      }
      const edits = run.edits.length;
      app.nowHooks.watch = null;
      app.nowHooks.marks = {};
      performance.clearResourceTimings();
      const input = document.querySelector(`[data-field="/agents/${index}/s_m"]`);
      input.value = String(value);
      const t0 = performance.now();
      input.dispatchEvent(new Event('change'));
      const e = await new Promise((resolve, reject) => {
        const until = performance.now() + 20000;
        const f = () => {
          const r = app.hub.get(id);
          const ed = r.edits[edits];
          const m = app.nowHooks.marks;
          if (ed && m.painted !== undefined) resolve(ed);
          else if (performance.now() > until) {
            reject(new Error(`edit ${i}: no replan drawn after it (run ${r.state}, ${r.edits.length} edits, ${r.count} replans, ` +
              `marks ${JSON.stringify(app.nowHooks.marks)}, player ${app.player.runId}/${app.player.index}); ` +
              `the editor: ${document.querySelector('[data-testid=editor-status]').textContent}`));
          }
          else setTimeout(f, 5);
        };
        f();
      });
      const m = app.nowHooks.marks;
      const r = run.records[e.before_replan];
      const post = performance.getEntriesByType('resource').find((x) => x.name.endsWith(`/api/runs/${id}/edit`) && x.startTime >= t0);
      const at = (wallMs) => wallMs - performance.timeOrigin;
      const replan = r.solver.setup_ms + r.solver.solve_ms;
      const applied = at(e.emitted_unix_ms);
      const emitted = at(r.emitted_unix_ms);
      const worker = at(r.emitted_unix_ms + run.cols.latency_ms.view()[e.before_replan]);
      const postStart = post ? post.startTime : NaN;
      return {
        edit: e.index,
        before_replan: e.before_replan,
        warm_start_kept: Boolean(e.warm_start && e.warm_start.kept),
        iterations: r.solver.iterations,
        drawn_replan: m.drawnIndex, // the replan the frame showed (a later one when frames skipped)
        ms: m.painted - t0,
        server_ms: emitted - postStart,
        replan_ms: replan,
        stages: {
          to_post: postStart - t0,
          post: post ? post.responseEnd - post.startTime : NaN,
          to_applied: applied - postStart,
          replan,
          to_emitted: emitted - applied - replan,
          to_worker: worker - emitted,
          to_main: m.main - worker,
          to_drawn: m.drawn - m.main,
          to_painted: m.painted - m.drawn,
        },
      };
    }, [runId, setup.index, i % 2 === 0 ? setup.s0 - shiftM : setup.s0, i]);
    if (row.error) throw new Error(row.error);
    row.page_ms = row.ms - row.server_ms;
    rows.push(row);
  }
  await apiPost(`/api/runs/${runId}/stop`, {});
  return rows;
}
