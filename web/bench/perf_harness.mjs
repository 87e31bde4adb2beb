// The page's frame statistics for the render benchmark, installed into a running
// dashboard by page.evaluate(installPerfHarness, frames): it wraps the app's
// frame(now) (our rAF work, plus uPlot's microtask draw, which runs after the
// microtask queued here) and every panel's update(frame) (the sync part of a
// draw), and keeps the last `frames` frames in ring buffers. Nothing of it is in
// the served page. The function is serialized into the page: it may use nothing
// from this module's scope (it imports the page's own quantile).
//   window.dtmpcPerf.stats()    frame work / interval p50 p95 max, mean ms per draw per panel
//   window.dtmpcPerf.reset()    from now on
//   window.dtmpcPerf.latency()  replan-to-page latency (ms) over the selected run's live replans
export async function installPerfHarness(frames = 1200) {
  const app = window.dtmpc;
  if (window.dtmpcPerf) return true;
  const { quantile } = await import(new URL('lib/format.js', document.baseURI).href);
  const perf = { work: new Float64Array(frames), interval: new Float64Array(frames), n: 0, last: null };
  let viewTime = {};
  const frame = app.frame.bind(app);
  app.frame = (now) => {
    const t0 = performance.now();
    frame(now);
    const i = perf.n % frames;
    perf.interval[i] = perf.last === null ? NaN : now - perf.last;
    perf.last = now;
    perf.n += 1;
    queueMicrotask(() => { perf.work[i] = performance.now() - t0; });
  };
  for (const v of Object.values(app.views)) {
    const update = v.update.bind(v);
    v.update = (f) => {
      const t = performance.now();
      const drew = update(f);
      if (drew) {
        const st = viewTime[v.name] || (viewTime[v.name] = { ms: 0, draws: 0 });
        st.ms += performance.now() - t;
        st.draws += 1;
      }
      return drew;
    };
  }
  window.dtmpcPerf = {
    stats() {
      const n = Math.min(perf.n, frames);
      const work = Array.from(perf.work.subarray(0, n));
      const iv = Array.from(perf.interval.subarray(0, n)).filter(Number.isFinite);
      return { frames: n, work_p50: quantile(work, 0.5), work_p95: quantile(work, 0.95), work_max: Math.max(...work),
        interval_p50: quantile(iv, 0.5), interval_p95: quantile(iv, 0.95), interval_max: Math.max(...iv),
        views: Object.fromEntries(Object.entries(viewTime).map(([k, v]) => [k, { mean_ms: v.ms / v.draws, draws: v.draws }])) };
    },
    reset() {
      viewTime = {};
      perf.n = 0;
      perf.last = null;
    },
    latency() {
      const run = app.player.run;
      if (!run) return { n: 0 };
      const v = Array.from(run.cols.latency_ms.view()).filter(Number.isFinite);
      return { n: v.length, median: quantile(v, 0.5), p95: quantile(v, 0.95), max: v.length ? Math.max(...v) : NaN };
    },
  };
  return true;
}
