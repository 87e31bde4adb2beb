// The schema readers on a log written by dtmpc itself: the build's sample run log
// (`dtmpc run phantom_cleared --deterministic`, schema dtmpc.run/2; tests/CMakeLists.txt writes
// it and CTest passes its path as DTMPC_SAMPLE_RUN).
import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { readRunLog, planColumns } from '../../src/lib/schema.js';
import { RunHub } from '../../src/lib/run_store.js';
import { loadRecordedRun } from '../../src/lib/player.js';

const file = process.env.DTMPC_SAMPLE_RUN;
if (!file) throw new Error('DTMPC_SAMPLE_RUN is not set: run this through ctest (the build writes the sample run log)');
const json = JSON.parse(fs.readFileSync(file, 'utf8'));

test('the sample log reads: world, records, perception, truth, predictions in their own names', () => {
  const log = readRunLog(json);
  assert.equal(log.schema, 'dtmpc.run/2');
  assert.ok(log.world.routes.length >= 1 && log.world.routes[0].centerline_m.length >= 2, 'route centerline');
  assert.equal(log.world.ego.circle_offsets_m.length, 3);
  assert.equal(log.world.pinned_steps, json.world.pinned_steps);
  const r0 = log.records[0];
  assert.equal(r0.index, 0);
  assert.equal(r0.plan.branches.length, 2, 'phantom_cleared starts with two branches');
  assert.equal(planColumns(r0, log.world)[0].t.length, json.world.num_steps + 1);
  const objects = r0.perception.objects;
  assert.ok(objects.length === 1 && objects[0].id === 'phantom' && Array.isArray(objects[0].covariance_m2));
  assert.ok(Math.abs(objects[0].existence_probability - 0.5) < 1e-9);
  const phantomTruth = r0.truth.agents.find((a) => a.id === 'phantom');
  assert.equal(phantomTruth.real, false);
  const pred = r0.predictions.find((p) => p.id === 'phantom');
  assert.equal(pred.s_m.length, json.world.num_steps + 1);
  assert.ok(Number.isFinite(pred.x_m[0]) && Array.isArray(pred.ellipse_m[0]) && pred.ellipse_m[0][0] >= pred.ellipse_m[0][1]);
  assert.ok(r0.t_pin_s > 0 && r0.verdict && typeof r0.verdict.label === 'string');
  assert.ok(r0.ticks.length > 0);
  // the smallest collision distance of the verdict is that of the per-support-point rows
  for (const r of log.records) {
    const rows = r.collision_distance.map((c) => c.min_distance).filter(Number.isFinite);
    if (rows.length) assert.equal(r.verdict.min_collision_distance, Math.min(...rows), `replan ${r.index}`);
  }
});

test('the sample log plays: ticks, columns and margins per label', () => {
  const hub = new RunHub();
  const run = loadRecordedRun(hub, json);
  assert.equal(run.count, json.steps.length);
  assert.equal(run.ticks.length, json.trajectory.length);
  assert.ok([...run.marginCols.keys()].some((l) => l.startsWith('follow:') || l === 'visibility'));
  assert.deepEqual([...run.weightCols.keys()].sort(), [...new Set(json.steps.flatMap((s) => Object.keys(s.weights)))].sort());
});
