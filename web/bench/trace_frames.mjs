// Frame cost from a Chrome trace (CDP Tracing), robust to a loaded machine:
// for every main-thread task that ran the animation-frame callbacks (our draw),
// its CPU time (tdur: the thread's own time, not time spent waiting for a core)
// and wall time (dur), plus the CPU time of the raster tasks (other threads)
// that ran until the next frame. A frame's cost = main CPU + raster CPU.
import { quantile } from '../src/lib/format.js';

export async function traceFrames(context, page, run) {
  const cdp = await context.newCDPSession(page);
  const events = [];
  cdp.on('Tracing.dataCollected', (d) => { for (const e of d.value) events.push(e); });
  const complete = new Promise((r) => cdp.once('Tracing.tracingComplete', r));
  await cdp.send('Tracing.start', { traceConfig: { includedCategories: ['devtools.timeline', 'toplevel', 'blink.user_timing',
    'disabled-by-default-devtools.timeline'], recordMode: 'recordAsMuchAsPossible' }, transferMode: 'ReportEvents' });
  const result = await run();
  await cdp.send('Tracing.end');
  await complete;
  await cdp.detach();
  return { result, frames: frameStats(events), events };
}

/**
 * CPU of the frames that drew a `performance.mark(name)`: for each mark, the
 * main-thread task it ran in (the animation frame, with its style, layout,
 * paint and commit) — CPU time (tdur) and wall time, ms.
 */
export function markedFrames(events, name) {
  const names = new Map();
  for (const e of events) if (e.ph === 'M' && e.name === 'thread_name') names.set(`${e.pid}:${e.tid}`, e.args.name);
  const isMain = (e) => names.get(`${e.pid}:${e.tid}`) === 'CrRendererMain';
  const tasks = events.filter((e) => e.ph === 'X' && e.name === 'ThreadControllerImpl::RunTask' && isMain(e));
  return events.filter((e) => e.name === name && isMain(e)).map((m) => {
    const t = tasks.find((x) => x.ts <= m.ts && m.ts <= x.ts + x.dur);
    return t ? { cpu_ms: (t.tdur ?? t.dur) / 1000, wall_ms: t.dur / 1000 } : { cpu_ms: NaN, wall_ms: NaN };
  });
}

export function frameStats(events) {
  const names = new Map();
  for (const e of events) if (e.ph === 'M' && e.name === 'thread_name') names.set(`${e.pid}:${e.tid}`, e.args.name);
  const isMain = (e) => names.get(`${e.pid}:${e.tid}`) === 'CrRendererMain';
  const fire = events.filter((e) => e.name === 'FireAnimationFrame' && isMain(e)).map((e) => e.ts).sort((a, b) => a - b);
  const tasks = events.filter((e) => e.ph === 'X' && e.name === 'ThreadControllerImpl::RunTask' && isMain(e))
    .sort((a, b) => a.ts - b.ts);
  const frames = [];
  let j = 0;
  for (const t of tasks) {
    while (j < fire.length && fire[j] < t.ts) j += 1;
    if (j < fire.length && fire[j] < t.ts + t.dur) frames.push({ ts: t.ts, cpu: (t.tdur ?? t.dur) / 1000, wall: t.dur / 1000, raster: 0 });
  }
  const raster = events.filter((e) => e.ph === 'X' && e.name === 'RasterTask').sort((a, b) => a.ts - b.ts);
  let k = 0;
  for (const r of raster) {
    while (k + 1 < frames.length && frames[k + 1].ts <= r.ts) k += 1;
    if (frames.length && r.ts >= frames[0].ts) frames[k].raster += (r.tdur ?? r.dur) / 1000;
  }
  const col = (f) => frames.map(f);
  const total = col((f) => f.cpu + f.raster);
  return {
    frames: frames.length,
    main_cpu_p50: quantile(col((f) => f.cpu), 0.5), main_cpu_p95: quantile(col((f) => f.cpu), 0.95),
    main_wall_p95: quantile(col((f) => f.wall), 0.95),
    raster_cpu_p95: quantile(col((f) => f.raster), 0.95),
    frame_cpu_p50: quantile(total, 0.5), frame_cpu_p95: quantile(total, 0.95), frame_cpu_max: Math.max(...total),
  };
}
