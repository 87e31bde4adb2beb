// Browser tests of the dashboard: Debian's chromium (playwright-core) against a
// real `dtmpc serve --port 0`. One server and one browser for the whole file;
// the tests run in order and share the page. Nothing is skipped: a missing
// chromium or dtmpc fails with the command that installs or builds it.
import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { launch, newPage } from '../support/browser.mjs';
import { startServer, api, REPO } from '../support/server.mjs';
import { fmt } from '../../src/lib/format.js';

let server;
let browser;
let page;
const T = 120000; // generous: the machine is shared
// The build's sample run log (dtmpc run --deterministic; CTest passes its path).
const sampleRunFile = () => {
  if (!process.env.DTMPC_SAMPLE_RUN) throw new Error('DTMPC_SAMPLE_RUN is not set: run this through ctest');
  return process.env.DTMPC_SAMPLE_RUN;
};

const app = (fn, arg) => page.evaluate(fn, arg);
async function waitFor(fn, arg, what, timeout = T) {
  try {
    await page.waitForFunction(fn, arg, { timeout, polling: 100 });
  } catch (e) {
    throw new Error(`timed out waiting for ${what}: ${e.message.split('\n')[0]}`);
  }
}
async function runLog(id) {
  const r = await api(server.url, 'GET', `/api/runs/${id}/log`);
  assert.equal(r.status, 200, `GET /api/runs/${id}/log: ${r.text.slice(0, 200)}`);
  return r.json;
}
const waitFinished = (id) => waitFor((id) => { const r = window.dtmpc.hub.get(id); return r && r.state === 'finished'; }, String(id), `run ${id} to finish`);

test.before(async () => {
  server = await startServer({ scenario: 'phantom_cleared', args: ['--realtime-factor', '0'] });
  browser = await launch({ width: 1400, height: 1000 });
  page = await newPage(browser.context);
});

test.after(async () => {
  if (browser) await browser.close();
  if (server) {
    const code = await server.stop();
    assert.equal(code, 0, `dtmpc serve exit status ${code}:\n${server.output()}`);
  }
});

test('the page loads without console errors and counts the replans that arrive', async () => {
  await page.goto(server.url);
  // the default run (phantom_cleared, 10 replans) is in the late joiner's history
  await waitFor(() => Number(document.querySelector('#replan-count').textContent) >= 10, null, '10 replans');
  const { shown, inHub, conn } = await app(() => ({
    shown: Number(document.querySelector('#replan-count').textContent),
    inHub: [...window.dtmpc.hub.runs.values()].reduce((a, r) => a + r.count, 0),
    conn: document.querySelector('#conn').textContent,
  }));
  assert.equal(shown, inHub);
  assert.match(conn, /^live/);
  assert.deepEqual(page.problems, []);
});

test('the canvas shows the ego and both branches where the event puts them', async () => {
  // the iterations budget: the plans do not depend on how fast this machine (or an instrumented
  // build's planner) solves — under ASan the wall-clock budget left no two accepted branches
  const r = await api(server.url, 'POST', '/api/runs', { scenario: 's_shape_two_groups', label: 'pixels',
    overrides: { 'solver.budget_mode': 'iterations' } });
  assert.equal(r.status, 201, r.text);
  const id = String(r.json.run_id);
  await app((id) => window.dtmpc.follow(id), id);
  await waitFinished(id);
  // the first accepted replan whose branch ends are more than 2 m apart (from the
  // event data; a rejected replan's plan is drawn faint and dashed, as not executed)
  const k = await app((id) => {
    const run = window.dtmpc.hub.get(id);
    return run.records.findIndex((r) => {
      const c = window.dtmpc.schema.planColumns(r, run.worldFor(r.index));
      return r.accepted && c.length === 2 && Math.hypot(c[0].x.at(-1) - c[1].x.at(-1), c[0].y.at(-1) - c[1].y.at(-1)) > 2;
    });
  }, id);
  assert.ok(k >= 0, 'no replan of s_shape_two_groups with diverging branches');
  await app(([id, k]) => {
    const a = window.dtmpc;
    a.selectRun(id);
    a.player.seek(k);
    a.views.scene.follow.checked = false;
    const cols = a.schema.planColumns(a.player.record, a.player.frame().world);
    const xs = cols.flatMap((c) => Array.from(c.x));
    const ys = cols.flatMap((c) => Array.from(c.y));
    a.views.scene.tf.fit(Math.min(...xs), Math.min(...ys), Math.max(...xs), Math.max(...ys), 40);
    a.views.scene.invalidate();
  }, [id, k]);
  // the scene has drawn this instant with this transform (a loaded machine may skip frames)
  await waitFor(() => { const a = window.dtmpc; return a.views.scene.drawnKey !== null && a.views.scene.drawnKey === a.views.scene.key(a.player.frame()); }, null, 'the scene to draw the fitted replan');
  const check = await app(() => {
    const a = window.dtmpc;
    const rec = a.player.record;
    const tf = a.views.scene.tf;
    const g = a.views.scene.canvas.getContext('2d');
    const dpr = window.devicePixelRatio || 1;
    const px = (x, y) => Array.from(g.getImageData(Math.floor(x * dpr), Math.floor(y * dpr), 1, 1).data); // the pixel whose area holds (x, y)
    const ego = a.schema.layoutRow(rec.ego_measured, rec.plan.state_layout);
    const [ex, ey] = tf.toScreen(ego.x, ego.y); // from ego_measured of the event
    const cols = a.schema.planColumns(rec, a.player.frame().world);
    const branches = rec.plan.branches.map((b, j) => ({ maneuver: b.maneuver, weight: b.weight,
      pts: Array.from(cols[j].x, (x, i) => tf.toScreen(x, cols[j].y[i])) }));
    const segDist = (p, a, b) => { const dx = b[0] - a[0], dy = b[1] - a[1]; const l = dx * dx + dy * dy; let t = l ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l : 0; t = Math.max(0, Math.min(1, t)); return Math.hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy); };
    const out = [];
    branches.forEach((b, m) => {
      let chosen = null;
      // midpoints of the drawn segments (a support point at a polyline's end lies
      // on the stroke's butt end, half outside it)
      for (let i = b.pts.length - 1; i > rec.plan.shared_until_index && !chosen; --i) {
        const p = [(b.pts[i][0] + b.pts[i - 1][0]) / 2, (b.pts[i][1] + b.pts[i - 1][1]) / 2];
        if (p[0] < 5 || p[1] < 5 || p[0] > tf.width - 5 || p[1] > tf.height - 5) continue;
        const far = branches.every((o, n) => n === m || o.pts.every((q, j) => j === 0 || segDist(p, o.pts[j - 1], q) > 6));
        if (far && Math.hypot(p[0] - ex, p[1] - ey) > 30) chosen = p;
      }
      out.push({ maneuver: b.maneuver, weight: b.weight, at: chosen, rgba: chosen ? px(chosen[0], chosen[1]) : null });
    });
    return { ego: px(ex, ey), egoAt: [ex, ey], branches: out, colors: rec.plan.branches.map((b) => a.views.scene.lastBranches.find((d) => d.maneuver === b.maneuver).color) };
  });
  // the ego body is #1565c0
  const [r0, g0, b0] = check.ego;
  assert.ok(Math.abs(r0 - 0x15) < 20 && Math.abs(g0 - 0x65) < 20 && Math.abs(b0 - 0xc0) < 20, `ego pixel ${check.ego} at ${check.egoAt}`);
  assert.equal(check.branches.length, 2, 'two maneuver branches in s_shape_two_groups');
  const hex = (c) => [1, 3, 5].map((i) => parseInt(c.slice(i, i + 2), 16));
  for (const [m, b] of check.branches.entries()) {
    assert.ok(b.at, `branch ${b.maneuver}: no support point clear of the other branch on screen`);
    assert.ok(b.weight > 0.05, `branch ${b.maneuver} weight ${b.weight}`);
    // the pixel is the branch colour blended over a grey background: its
    // deviation from grey points towards that colour, not the other's
    const dev = b.rgba.slice(0, 3).map((v) => v - (b.rgba[0] + b.rgba[1] + b.rgba[2]) / 3);
    const score = (c) => { const h = hex(c); const mean = (h[0] + h[1] + h[2]) / 3; return h.reduce((a, v, i) => a + (v - mean) * dev[i], 0); };
    const own = score(check.colors[m]);
    const other = score(check.colors[1 - m]);
    assert.equal(b.rgba[3], 255, `branch ${b.maneuver}: pixel ${b.rgba} is not opaque`);
    assert.ok(Math.hypot(...dev) > 30, `branch ${b.maneuver}: pixel ${b.rgba} at ${b.at} is background`);
    assert.ok(own > other, `branch ${b.maneuver}: pixel ${b.rgba} is closer to the other branch's colour`);
  }
});

test('scrubbing to replan k shows replan k\'s numbers', async () => {
  const id = await app(() => [...window.dtmpc.hub.runs.values()].find((r) => r.scenario === 'phantom_cleared' && r.state === 'finished' && !r.log).id);
  await app((id) => window.dtmpc.selectRun(id), id);
  const log = await runLog(id);
  const k = 3;
  await page.locator('[data-testid=scrub]').fill(String(k));
  await waitFor((k) => document.querySelector('#playback').dataset.index === String(k), k, `the playback at replan ${k}`);
  await page.locator('#tabs button[data-tab=teach]').click();
  await page.waitForTimeout(200);
  const shown = await app(() => ({
    info: document.querySelector('[data-testid=replan-info]').textContent,
    numbers: document.querySelector('[data-testid=replan-numbers]').textContent,
    decision: document.querySelector('[data-testid=decision-summary]').textContent,
  }));
  const step = log.steps[k];
  assert.match(shown.info, new RegExp(`^replan ${k + 1} / ${log.steps.length} · t = ${step.t_s.toFixed(2)} s`));
  assert.ok(shown.numbers.includes(`v = ${step.ego_measured[3].toFixed(3)} m/s`), shown.numbers);
  assert.ok(shown.numbers.includes(`${step.solver.solve_ms.toFixed(1)} ms, ${step.solver.iterations} it`), shown.numbers);
  assert.equal(shown.decision, step.decision);
});

test('a recorded run log (dtmpc run --out) plays in the same views', async () => {
  const file = sampleRunFile();
  const log = JSON.parse(fs.readFileSync(file, 'utf8'));
  await page.locator('#open-log').setInputFiles(file);
  await waitFor(() => window.dtmpc.player.run && window.dtmpc.player.run.label === 'sample_run.json', null, 'the file run');
  await page.locator('[data-testid=rate]').selectOption('10');
  await page.locator('[data-testid=play]').click();
  await waitFor((n) => document.querySelector('#playback').dataset.index === String(n - 1) && !window.dtmpc.player.playing, log.steps.length, 'playback to the last replan');
  const k = 2;
  await page.locator('[data-testid=scrub]').fill(String(k));
  await waitFor((k) => document.querySelector('#playback').dataset.index === String(k), k, `replan ${k}`);
  const numbers = await page.locator('[data-testid=replan-numbers]').textContent();
  assert.ok(numbers.includes(`v = ${log.steps[k].ego_measured[3].toFixed(3)} m/s`), numbers);
});

test('a failed replan shows as such, with the fallback in the scene', async () => {
  // the sample log with replan k marked as the closed loop writes a rejected
  // solve: accepted false, a note, and its period's ticks from the fallback
  const log = JSON.parse(fs.readFileSync(sampleRunFile(), 'utf8'));
  const k = 3;
  log.steps[k].accepted = false;
  log.steps[k].note = 'test: solver failed';
  for (const t of log.steps[k].ticks) t.fallback = true;
  assert.ok(log.steps[k].ticks.length > 0, 'sample replan has ticks');
  await page.locator('#open-log').setInputFiles({ name: 'failed_replan.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(log)) });
  await waitFor(() => window.dtmpc.player.run && window.dtmpc.player.run.label === 'failed_replan.json', null, 'the file run');
  const status = page.locator('[data-testid=scene-status]');
  await page.locator('[data-testid=scrub]').fill(String(k - 1));
  await waitFor((k) => document.querySelector('#playback').dataset.index === String(k), k - 1, `replan ${k - 1}`);
  assert.equal(await status.isHidden(), true, 'an accepted replan shows no failure');
  await page.locator('[data-testid=scrub]').fill(String(k));
  await waitFor(() => !document.querySelector('[data-testid=scene-status]').hidden, null, 'the failure line');
  const text = await status.textContent();
  assert.match(text, new RegExp(`^replan ${k + 1} failed \\(test: solver failed`));
  assert.match(text, new RegExp(`fallback \\(Z-plan, red\\) drives ${log.steps[k].ticks.length} tick`));
  assert.match(await page.locator('[data-testid=replan-numbers]').textContent(), /REJECTED \(test: solver failed\), fallback/);
});

test('export: the run log as the server has it, a plot as CSV, the scene as PNG', async () => {
  const id = await app(() => [...window.dtmpc.hub.runs.values()].find((r) => r.scenario === 'phantom_cleared' && r.state === 'finished' && !r.log).id);
  await app((id) => window.dtmpc.selectRun(id), id);
  const expected = await api(server.url, 'GET', `/api/runs/${id}/log`);
  await page.locator('#tabs button[data-tab=export]').click();
  const read = async (what) => {
    const [d] = await Promise.all([page.waitForEvent('download'), page.locator(what).click()]);
    return fs.readFileSync(await d.path());
  };
  assert.equal((await read('[data-testid=export-run]')).toString('utf8'), expected.text, 'byte-identical run log');
  const csv = (await read('[data-export-csv=speed]')).toString('utf8').split('\n');
  assert.match(csv[0], /^t_s,executed,/);
  assert.ok(csv.length > 60, `${csv.length} CSV lines`);
  const png = await read('[data-export-png=scene]');
  assert.equal(png.subarray(1, 4).toString('latin1'), 'PNG');
});

test('an invalid edit (negative sigma) shows the loader\'s message at that field and changes nothing', async () => {
  await page.locator('#tabs button[data-tab=editor]').click();
  await waitFor(() => window.dtmpc.views.editor.doc && window.dtmpc.hub.draft.name === 'phantom_cleared', null, 'the editor to load phantom_cleared');
  const before = await app(() => ({ runs: window.dtmpc.hub.runs.size, runId: window.dtmpc.views.editor.runId, doc: JSON.stringify(window.dtmpc.views.editor.doc) }));
  const pointer = '/config/sensor/sigma_position_m';
  const input = page.locator(`[data-field="${pointer}"]`);
  await input.fill('-0.5');
  await input.dispatchEvent('change');
  await waitFor(() => document.querySelector('[data-testid=editor-status]').dataset.state === 'invalid', null, 'the edit to be refused');
  const draft = await app(() => window.dtmpc.hub.draft.working);
  const expected = await api(server.url, 'POST', '/api/validate', draft);
  assert.equal(expected.status, 422);
  const err = expected.json.errors.find((e) => e.pointer === pointer);
  assert.ok(err, `the loader names ${pointer}: ${expected.text}`);
  const shown = await page.locator(`[data-error-for="${pointer}"]`).textContent();
  assert.equal(shown, err.message);
  await page.waitForTimeout(1000);
  const after = await app(() => ({ runs: window.dtmpc.hub.runs.size, runId: window.dtmpc.views.editor.runId, doc: JSON.stringify(window.dtmpc.views.editor.doc) }));
  assert.deepEqual(after, before, 'no run started, the document unchanged');
  await input.fill('0.2');
  await input.dispatchEvent('change');
  await waitFor(() => document.querySelector('[data-testid=editor-status]').dataset.state === 'valid', null, 'the restored value to validate');
});

test('moving the phantom 5 m closer changes the next plan', async () => {
  // the restart path: every edit restarts the run from t = 0 (the box is left checked for
  // the following tests, which start runs of their own)
  await page.locator('[data-testid=restart-each-edit]').check();
  // the restored (valid) edit above restarted the run or edited it: that is the baseline
  await waitFor(() => { const e = window.dtmpc.views.editor; const r = e.runId && window.dtmpc.hub.get(e.runId); return r && r.count >= 1; }, null, 'the baseline run');
  const base = await app(() => window.dtmpc.views.editor.runId);
  const s0 = await app(() => window.dtmpc.views.editor.doc.agents.find((a) => a.id === 'phantom').s_m);
  const input = page.locator('[data-field="/agents/0/s_m"]');
  await input.fill(String(s0 - 5));
  // the charts are kept across runs (a rebuild of ten uPlot charts made the frame that
  // draws the first new plan cost ~80 ms): tag each instance and look for the tags after
  await app(() => { for (const [id, c] of Object.entries(window.dtmpc.views.plots.charts)) if (c.u) c.u.dtmpcTag = id; });
  const t0 = Date.now();
  await input.dispatchEvent('change');
  await waitFor((base) => { const e = window.dtmpc.views.editor; const r = e.runId && e.runId !== base && window.dtmpc.hub.get(e.runId); return r && r.count >= 1 && window.dtmpc.player.runId === r.id; }, base, 'the edited run\'s first replan');
  const ms = Date.now() - t0;
  const edited = await app(() => window.dtmpc.views.editor.runId);
  // the plots follow the new run a frame after the scene, in the same chart instances
  await waitFor((id) => window.dtmpc.views.plots.lastRunId === id, edited, 'the plots to draw the edited run');
  const charts = await app(() => {
    const a = window.dtmpc;
    const rec = a.player.record;
    return { tags: Object.entries(a.views.plots.charts).filter(([, c]) => c.u).map(([id, c]) => [id, c.u.dtmpcTag]),
      speedSeries: a.views.plots.charts.speed.u.series.slice(1).map((x) => x.label), branches: rec.plan.branches.map((b) => b.maneuver) };
  });
  for (const [id, tag] of charts.tags) assert.equal(tag, id, `chart ${id} was re-created for the new run`);
  assert.deepEqual(charts.speedSeries, ['executed', ...charts.branches], 'the speed chart shows the new run\'s branches');
  const [a, b] = [await runLogFirst(base), await runLogFirst(edited)];
  assert.ok(Math.abs(a.phantomS - b.phantomS - 5) < 1e-3, `phantom at s = ${a.phantomS} m, then ${b.phantomS} m`);
  let maxDs = 0;
  for (const [m, br] of a.plan.branches.entries()) {
    const other = b.plan.branches.find((x) => x.maneuver === br.maneuver) || b.plan.branches[m];
    for (const [i, st] of br.states.entries()) maxDs = Math.max(maxDs, Math.abs(st[4] - other.states[i][4]));
  }
  assert.ok(maxDs > 0.05, `the first plans differ by only ${maxDs} m in s`);
  console.log(`# edit to first new replan in the page: ${ms} ms; first plans differ by up to ${maxDs.toFixed(2)} m in s`);
});

/** First replan of a run as the page holds it: its plan and the phantom's true s. */
async function runLogFirst(id) {
  await waitFor((id) => window.dtmpc.hub.get(id) && window.dtmpc.hub.get(id).count >= 1, String(id), `run ${id}`);
  return app((id) => {
    const rec = window.dtmpc.hub.get(id).records[0];
    const truth = rec.truth.agents.find((x) => x.id === 'phantom');
    return { plan: rec.plan, phantomS: truth ? truth.s_m : null };
  }, String(id));
}

test('a saved scenario loads in dtmpc run, and saving again never overwrites silently', async () => {
  const name = `webtest_saved_${process.pid}`;
  await page.locator('[data-testid=save-name]').fill(name);
  await page.locator('[data-testid=store-scenario]').click();
  await waitFor(() => document.querySelector('[data-testid=save-status]').dataset.state === 'stored', null, 'the scenario to be stored');
  const file = path.join(server.scenarioDir, `${name}.json`);
  assert.ok(fs.existsSync(file), `${file} written`);
  const saved = fs.readFileSync(file, 'utf8');
  assert.deepEqual(JSON.parse(saved), await app(() => window.dtmpc.views.editor.doc));
  const out = execFileSync(server.bin, ['run', file, '--quiet'], { encoding: 'utf8', timeout: T });
  assert.match(out, /replans\s+\d+/);
  page.once('dialog', (d) => d.dismiss());
  await page.locator('[data-testid=store-scenario]').click();
  await waitFor(() => document.querySelector('[data-testid=save-status]').dataset.state === 'exists', null, 'the 409 answer');
  assert.equal(fs.readFileSync(file, 'utf8'), saved, 'the stored file is unchanged');
});

test('the race table shows cost, violation and plan distance for every registered backend', async () => {
  const info = await api(server.url, 'GET', '/api/info');
  const backends = info.json.backends.filter((b) => b.available).map((b) => b.name);
  assert.ok(backends.length >= 2, `available backends: ${backends}`);
  await page.locator('#tabs button[data-tab=race]').click();
  // one budget field per backend of the registry, none named by the page
  assert.deepEqual(await app(() => [...document.querySelectorAll('[data-budget]')].map((i) => i.dataset.budget)), backends);
  await page.locator('[data-testid=race-start]').click(); // wall-clock budgets of the scenario: quick replans
  await waitFor((n) => {
    const ids = window.dtmpc.views.race.ids;
    const r = ids.length === 1 && window.dtmpc.hub.get(ids[0]);
    return r && r.race.filter(Boolean).length >= 2 &&
      document.querySelectorAll('[data-testid=race-table] th[data-backend]').length === n;
  }, backends.length, 'two raced replans');
  const id = await app(() => window.dtmpc.views.race.ids[0]);
  // the player shows the race's own run (the reference's loop); pin replan 1 and stop the race
  // (its next replan boundary frees the planner lane for the tests after this one)
  await app((id) => { window.dtmpc.selectRun(id); window.dtmpc.player.seek(1); }, id);
  const stop = await api(server.url, 'POST', `/api/runs/${id}/stop`, {});
  assert.equal(stop.status, 200, stop.text);
  await waitFor(() => document.querySelector('[data-testid=race-note]').textContent.includes('replan 2 of'), null, 'the race table at replan 2');
  const read = (sel) => app((sel) => Object.fromEntries([...document.querySelectorAll(`${sel} tr[data-row]`)].map((tr) =>
    [tr.dataset.row, Object.fromEntries([...tr.querySelectorAll('td')].map((td) => [td.dataset.backend, td.textContent]))])), sel);
  const table = await read('[data-testid=race-table]');
  const header = await app(() => [...document.querySelectorAll('[data-testid=race-table] th[data-backend]')].map((th) => th.dataset.backend));
  assert.deepEqual(header, backends, 'every available backend, the reference first');
  const number = /^-?\d+(\.\d+)?(e[-+]?\d+)?$/;
  const distanceRow = `plan distance to ${backends[0]} [m]`;
  const families = Object.keys(table).filter((k) => k.startsWith('cost: '));
  assert.ok(families.length >= 4, `cost families: ${Object.keys(table)}`);
  for (const rowName of ['cost J (weighted)', 'max violation', distanceRow, ...families]) {
    assert.ok(table[rowName], `row ${rowName} in ${Object.keys(table)}`);
    for (const b of backends) assert.match(table[rowName][b], number, `${rowName} of ${b}`);
  }
  assert.equal(table[distanceRow][backends[0]], '0.000');
  for (const b of backends) assert.match(table['met real-time budget'][b], /^(✓ yes|✗ no)$/);
  // the page shows the server's numbers (it computes none)
  const race = await api(server.url, 'GET', `/api/runs/${id}/race`);
  assert.equal(race.status, 200, race.text);
  const rep = race.json.replans[1];
  for (const e of rep.entries) {
    assert.equal(table[distanceRow][e.backend], fmt(e.plan_distance_m, 3));
    assert.equal(table['solve [ms]'][e.backend], fmt(e.solve_ms, 1));
  }
  const summary = await read('[data-testid=race-summary]');
  for (const b of backends) {
    assert.match(summary.accepted[b], /^\d+ \/ \d+$/);
    assert.match(summary['met real-time budget'][b], /^\d+ \/ \d+$/);
  }
  await waitFor((id) => { const r = window.dtmpc.hub.get(id); return r && !r.active; }, id, 'the stopped race');
});

test('DT vs conventional: both planners on the same scenario, overlaid', async () => {
  await page.locator('#tabs button[data-tab=compare]').click();
  await page.locator('[data-testid=compare-start]').click();
  await waitFor(() => {
    const ids = window.dtmpc.views.compare.ids;
    return ids.length === 2 && ids.every((id) => { const r = window.dtmpc.hub.get(id); return r && r.state === 'finished'; });
  }, null, 'the two compared runs to finish');
  const got = await app(() => {
    const a = window.dtmpc;
    const runs = a.views.compare.ids.map((id) => a.hub.get(id));
    return { planners: runs.map((r) => r.planner).sort(), scenarios: runs.map((r) => r.scenario),
      rows: [...document.querySelectorAll('[data-testid=compare-table] tr[data-planner]')].map((tr) => tr.dataset.planner).sort(),
      series: a.views.compare.u ? a.views.compare.u.series.slice(1).map((s) => s.label) : [] };
  });
  assert.deepEqual(got.planners, ['conventional', 'dt']);
  assert.equal(got.scenarios[0], got.scenarios[1]);
  assert.deepEqual(got.rows, ['conventional', 'dt']);
  for (const l of ['v dt', 'v conventional', 'a dt', 'a conventional']) assert.ok(got.series.includes(l), `${l} in ${got.series}`);
});

test('a reconnect resumes the stream without gaps or duplicates', async () => {
  const r = await api(server.url, 'POST', '/api/runs', { scenario: 'phantom_cleared', realtime_factor: 1, label: 'reconnect' });
  assert.equal(r.status, 201, r.text);
  const id = String(r.json.run_id);
  await waitFor((id) => { const r = window.dtmpc.hub.get(id); return r && r.count >= 2; }, id, 'two replans');
  const conn0 = await app(() => window.dtmpc.live.connections);
  for (let n = 1; n <= 2; ++n) {
    await app(() => window.dtmpc.live.reconnect());
    await waitFor((c) => window.dtmpc.live.connections >= c && window.dtmpc.live.connected, conn0 + n, `reconnection ${n}`);
    await page.waitForTimeout(300);
  }
  await waitFinished(id);
  const log = await runLog(id);
  const got = await app((id) => {
    const r = window.dtmpc.hub.get(id);
    return { indices: r.records.map((x) => x.index), times: r.records.map((x) => x.t_s), dup: r.duplicates,
      liveDup: window.dtmpc.live.duplicates, connections: window.dtmpc.live.connections, errors: window.dtmpc.live.errors };
  }, id);
  assert.ok(got.connections >= conn0 + 2, `reconnected ${got.connections - conn0} times`);
  assert.deepEqual(got.indices, log.steps.map((_, i) => i));
  assert.deepEqual(got.times, log.steps.map((s) => s.t_s));
  assert.equal(got.dup, 0, 'no replan arrived twice');
  assert.equal(got.liveDup, 0, 'the server resent nothing the page had');
});

test('the scenario picker lists the CommonRoad .xml scenarios of both formats; picking one plans its conversion', async () => {
  await page.locator('#tabs button[data-tab=editor]').click();
  const name = 'ZAM_Tutorial-1_1_T-1';
  const xml = path.join(REPO, 'scenarios/commonroad', `${name}.xml`);
  const options = await app(() => [...document.querySelectorAll('[data-testid=scenario-select] option')]
    .map((o) => ({ value: o.value, format: o.dataset.format, text: o.textContent })));
  const files = fs.readdirSync(path.dirname(xml)).filter((f) => f.endsWith('.xml')).map((f) => f.slice(0, -4)).sort();
  assert.deepEqual(options.filter((o) => o.format === 'commonroad').map((o) => o.value).sort(), files);
  assert.match(options.find((o) => o.value === name).text, /CommonRoad 2020a \.xml/);
  assert.match(options.find((o) => o.value === 'DEU_A9-3_1_T-1').text, /CommonRoad 2018b \.xml/);
  const before = await app(() => window.dtmpc.views.editor.runId);
  await page.locator('[data-testid=scenario-select]').selectOption(name);
  await waitFor(([name, before]) => {
    const a = window.dtmpc;
    const r = a.hub.draft.name === name && a.views.editor.runId !== before && a.hub.get(a.views.editor.runId);
    return r && r.count >= 1 && a.player.runId === r.id;
  }, [name, before], `the first replan of ${name}`);
  assert.match(await page.locator('[data-testid=scenario-origin]').textContent(),
    new RegExp(`^CommonRoad scenario ${name}\\.xml, converted by the CommonRoad importer.*saving writes JSON`));
  // the editor's document is the importer's conversion, as `dtmpc import-commonroad` writes it
  const converted = JSON.parse(execFileSync(server.bin, ['import-commonroad', xml], { encoding: 'utf8', timeout: T, stdio: ['ignore', 'pipe', 'ignore'] }));
  assert.deepEqual(await app(() => window.dtmpc.views.editor.doc), converted);
  const id = await app(() => window.dtmpc.views.editor.runId);
  await waitFinished(id);
  const log = await runLog(id);
  assert.equal(log.scenario, converted.name);
  assert.deepEqual(log.world.agents.map((a) => a.id), converted.agents.map((a) => a.id));
  assert.ok('goal_reached' in log.summary, `a CommonRoad run is judged at its goal: ${Object.keys(log.summary)}`);
  // saving writes JSON (never the .xml), and that file runs in the CLI
  const saveAs = `webtest_commonroad_${process.pid}`;
  await page.locator('[data-testid=save-name]').fill(saveAs);
  await page.locator('[data-testid=store-scenario]').click();
  await waitFor(() => document.querySelector('[data-testid=save-status]').dataset.state === 'stored', null, 'the converted scenario to be stored');
  const file = path.join(server.scenarioDir, `${saveAs}.json`);
  assert.deepEqual(JSON.parse(fs.readFileSync(file, 'utf8')), converted);
  assert.ok(!fs.existsSync(path.join(server.scenarioDir, `${saveAs}.xml`)));
});

test('an obstacle dragged in front of the ego mid-run: the next replan (same run, t goes on) plans around it, and the log replays', async () => {
  await page.locator('#tabs button[data-tab=editor]').click();
  await page.locator('[data-testid=restart-each-edit]').uncheck();
  // s_shape_free with a 1 m box parked beyond the sensor's range, in the iterations budget
  const doc = JSON.parse(fs.readFileSync(path.join(REPO, 'scenarios/s_shape_free.json'), 'utf8'));
  doc.name = `webtest_box_${process.pid}`;
  doc.duration_s = 8;
  doc.config.solver = { budget_mode: 'iterations', time_budget_s: 2.0 };
  doc.agents = [{ id: 'box', route: 's_road', s_m: 150, d_m: 0.8, speed_mps: 0, length_m: 1, width_m: 1, behavior: { type: 'static' } }];
  const saved = await api(server.url, 'POST', `/api/scenarios/${doc.name}`, { document: doc });
  assert.equal(saved.status, 201, saved.text);
  // the run is paused from the page at its third replan (the server runs as fast as it solves);
  // a paused run applies an edit at once, as one replan
  await app(() => {
    const a = window.dtmpc;
    let sent = false;
    a.hub.on((kind, run) => {
      if (sent || kind !== 'replan' || run.id !== a.views.editor.runId || run.count < 3) return;
      sent = true;
      fetch(`/api/runs/${run.id}/pause`, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: '{}' });
    });
  });
  await app((name) => window.dtmpc.views.editor.load(name, { start: true }), doc.name);
  await waitFor((name) => { const a = window.dtmpc; const r = a.hub.draft.name === name && a.views.editor.runId && a.hub.get(a.views.editor.runId);
    return r && r.state === 'paused' && a.player.runId === r.id; }, doc.name, 'the box run to pause');
  const id = await app(() => window.dtmpc.views.editor.runId);
  const before = await app((id) => window.dtmpc.hub.get(id).count, id);
  // the counterfactual: the same document without the edit (the iterations budget: the same
  // run up to the edit); its plan of replan `before`, where the box will be
  const baseRun = await api(server.url, 'POST', '/api/runs', { document: doc, label: 'box, not edited', realtime_factor: 0 });
  assert.equal(baseRun.status, 201, baseRun.text);
  await waitFinished(String(baseRun.json.run_id));
  const base = await runLog(baseRun.json.run_id);
  assert.ok(base.steps.length > before, `the unedited run has ${base.steps.length} replans, the edited one paused after ${before}`);
  // edit mode, the whole road in view; the box is dragged to 15 m in front of the ego, 0.8 m
  // to the side where the unedited plan passes there (so the ego must change its line)
  await page.locator('#follow-ego').uncheck();
  await page.locator('#fit-scene').click();
  await page.locator('#edit-mode').check();
  const drag = await app(([id, plan]) => {
    const a = window.dtmpc;
    const scene = a.views.scene;
    const run = a.hub.get(id);
    const line = a.hub.draft.lines.get('s_road');
    const egoS = a.schema.layoutRow(run.last.ego_measured, run.last.plan.state_layout).s;
    const s = egoS + 15;
    const states = plan.branches[0].states;
    let j = 0;
    for (let i = 1; i < states.length; ++i) if (Math.abs(states[i][4] - s) < Math.abs(states[j][4] - s)) j = i;
    const baseD = line.toFrenet(states[j][0], states[j][1]).d;
    const side = baseD < 0 ? -1 : 1;
    const h = scene.editHandles().find((x) => x.kind === 'agent' && x.id === 'box');
    const target = line.toCartesian(s, 0.8 * side);
    const r = scene.canvas.getBoundingClientRect();
    const [fx, fy] = scene.tf.toScreen(h.x, h.y);
    const [tx, ty] = scene.tf.toScreen(target.x, target.y);
    return { from: [r.left + fx, r.top + fy], to: [r.left + tx, r.top + ty], egoS, side, baseD };
  }, [id, base.steps[before].plan]);
  await page.mouse.move(...drag.from);
  await page.mouse.down();
  await page.mouse.move((drag.from[0] + drag.to[0]) / 2, (drag.from[1] + drag.to[1]) / 2, { steps: 4 });
  await page.mouse.move(...drag.to, { steps: 4 });
  await page.mouse.up();
  await waitFor(([id, n]) => { const r = window.dtmpc.hub.get(id); return r.edits.length === 1 && r.count > n; }, [id, before], 'the replan after the edit');
  const got = await app(([id, basePlan]) => {
    const a = window.dtmpc;
    const run = a.hub.get(id);
    const e = run.edits[0];
    const rec = run.records[e.before_replan];
    const prev = run.records[e.before_replan - 1];
    const line = a.hub.draft.lines.get('s_road');
    const box = rec.truth.agents.find((x) => x.id === 'box');
    // a plan's lateral offset where it passes the box (the support point whose s is nearest)
    const at = (states) => {
      let j = 0;
      for (let i = 1; i < states.length; ++i) if (Math.abs(states[i][4] - box.s_m) < Math.abs(states[j][4] - box.s_m)) j = i;
      return { d: line.toFrenet(states[j][0], states[j][1]).d, ds: states[j][4] - box.s_m };
    };
    const boxD = line.toFrenet(box.x_m, box.y_m).d;
    return { editorRun: a.views.editor.runId, playerRun: a.player.runId, edit: { before: e.before_replan, t: e.t_s, warm: e.warm_start.kept, patch: e.patch },
      rec: { index: rec.index, t: rec.t_s, accepted: rec.accepted, passes: rec.plan.branches.map((b) => at(b.states)), seen: rec.perception.objects.map((o) => o.id) },
      prev: { t: prev.t_s }, base: basePlan.branches.map((b) => at(b.states)), box: { s: box.s_m, d: boxD },
      marks: [...document.querySelectorAll('[data-testid=edit-marks] .edit-mark')].map((m) => m.dataset.replan),
      status: document.querySelector('[data-testid=editor-status]').textContent };
  }, [id, base.steps[before].plan]);
  assert.equal(got.editorRun, id, 'the same run: no restart');
  assert.equal(got.playerRun, id);
  const paths = got.edit.patch.map((op) => op.path);
  assert.ok(paths.includes('/agents/0/s_m') && paths.every((p) => ['/agents/0/s_m', '/agents/0/d_m'].includes(p)), `the patch: ${paths}`);
  assert.equal(got.edit.warm, true, 'the warm start is kept');
  assert.equal(got.edit.before, before, 'applied at once: the run was paused between replans');
  assert.ok(Math.abs(got.rec.t - got.edit.t) < 1e-9 && got.rec.t > got.prev.t && got.rec.t > 0, `t goes on: ${got.prev.t} -> ${got.rec.t}`);
  assert.ok(Math.abs(got.box.s - (drag.egoS + 15)) < 1.5, `the box at s = ${got.box.s} m, the ego was at ${drag.egoS} m`);
  assert.deepEqual(got.rec.seen, ['box'], 'the box is perceived');
  assert.equal(got.rec.accepted, true);
  // the 1 m box stands on the unedited plan's side (its centre at |d| ~ 0.8 m): the edited plan
  // passes it with its centre more than 0.5 + 0.9 m (the box's and the ego's half widths) from
  // the box's, where the unedited plan would have gone through it
  assert.ok(drag.side * got.box.d > 0.5, `the box at d = ${got.box.d} m`);
  // Each branch passes the box or stops short of it (its nearest support point, and so all of
  // them, at least the box's and the ego's half lengths before it): which one the planner
  // chooses depends on the ego's speed at the replan the page's pause reached, which the
  // machine's load decides. Either way it plans around the box the unedited plan runs into.
  for (const [m, p] of got.rec.passes.entries()) {
    if (p.ds <= -(0.5 + 2.25)) continue;  // stops short
    assert.ok(Math.abs(p.ds) < 1, `branch ${m} reaches the box: its nearest support point is ${p.ds} m from it`);
    assert.ok(Math.abs(got.box.d - p.d) > 1.4, `branch ${m} passes the box (d = ${got.box.d} m) at d = ${p.d} m`);
  }
  for (const p of got.base) assert.ok(Math.abs(got.box.d - p.d) < 1.4, `the unedited plan passes at d = ${p.d} m: the box would not be in its way`);
  console.log(`# the box dragged to s = ${got.box.s.toFixed(1)} m, d = ${got.box.d.toFixed(2)} m before replan ${before} ` +
    `(t = ${got.rec.t.toFixed(2)} s): the edited plan passes it at d = ${got.rec.passes.map((p) => p.d.toFixed(2))} m, the unedited at ${got.base.map((p) => p.d.toFixed(2))} m`);
  assert.deepEqual(got.marks, [String(got.edit.before)], 'the edit is marked on the timeline');
  assert.match(got.status, /^edit 0 applied at t = .* \(same run, t goes on\) · warm start kept · pinned inputs kept/);
  // undo: the box goes back (edit 1, the undo of edit 0); then the run finishes
  await page.locator('[data-testid=undo-edit]').click();
  await waitFor((id) => window.dtmpc.hub.get(id).edits.length === 2, id, 'the undo to apply');
  assert.equal(await app((id) => window.dtmpc.hub.get(id).edits[1].undo_of, id), 0);
  assert.equal(await app(() => window.dtmpc.hub.draft.doc.agents[0].s_m), 150, 'the editor shows the document before the edit');
  assert.equal((await api(server.url, 'POST', `/api/runs/${id}/resume`, {})).status, 200);
  await page.locator('#edit-mode').uncheck();
  await waitFinished(id);
  // the run's log replays exactly (`dtmpc run --replay`), and its replans' plans are the log's
  const log = await runLog(id);
  assert.equal(log.edits.length, 2);
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'dtmpc-replay-'));
  try {
    const file = path.join(dir, 'edited.json');
    const out = path.join(dir, 'replayed.json');
    fs.writeFileSync(file, JSON.stringify(log));
    const text = execFileSync(server.bin, ['run', '--replay', file, '--out', out], { encoding: 'utf8', timeout: T });
    assert.match(text, /replay reproduces the log: \d+ replan records identical apart from their timing fields/);
    const replayed = JSON.parse(fs.readFileSync(out, 'utf8'));
    assert.equal(replayed.steps.length, log.steps.length);
    for (const [i, s] of log.steps.entries()) {
      assert.deepEqual(replayed.steps[i].plan, s.plan, `replan ${i}: the replay's plan is the log's`);
      assert.deepEqual(replayed.steps[i].truth, s.truth, `replan ${i}: the replay's world is the log's`);
    }
    assert.deepEqual(replayed.edits.map((e) => [e.before_replan, e.patch]), log.edits.map((e) => [e.before_replan, e.patch]));
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
});

test('no console error or uncaught exception during the session', () => {
  // chromium logs every 4xx answer of fetch(); the refused edit (422) and the
  // refused overwrite (409) are the page working as intended (stopping the
  // editor's previous run, which may have just finished, is idempotent: 200)
  const expected = /^console\.error: Failed to load resource: the server responded with a status of (422 .*\/api\/(validate|runs)|409 .*\/api\/scenarios\/webtest_saved_)/;
  assert.deepEqual(page.problems.filter((p) => !expected.test(p)), []);
});
