// The schema readers on a log written by dtmpc itself: the build's sample run log
// (`dtmpc run phantom_cleared --deterministic`, schema dtmpc.run/2; tests/CMakeLists.txt writes
// it and CTest passes its path as DTMPC_SAMPLE_RUN).
import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { readRunLog } from '../../src/lib/schema.js';
import { RunHub } from '../../src/lib/run_store.js';
import { loadRecordedRun } from '../../src/lib/player.js';

const file = process.env.DTMPC_SAMPLE_RUN;
if (!file) throw new Error('DTMPC_SAMPLE_RUN is not set: run this through ctest (the build writes the sample run log)');
const json = JSON.parse(fs.readFileSync(file, 'utf8'));

test('the sample log reads: world, records, perception, truth, predictions', () => {
  const log = readRunLog(json);
  assert.equal(log.schema, 'dtmpc.run/2');
  assert.ok(log.world.routes.length >= 1 && log.world.routes[0].centerline.length >= 2, 'route centerline');
  assert.equal(log.world.ego.offsets.length, 3);
  assert.equal(log.world.k, json.world.pinned_steps);
  const r0 = log.records[0];
  assert.equal(r0.index, 0);
  assert.equal(r0.branches.length, 2, 'phantom_cleared starts with two branches');
  assert.equal(r0.branches[0].cols.t.length, json.world.num_steps + 1);
  assert.ok(r0.objects.length === 1 && r0.objects[0].id === 'phantom' && Array.isArray(r0.objects[0].cov));
  assert.ok(Math.abs(r0.objects[0].p - 0.5) < 1e-9);
  const phantomTruth = r0.truth.agents.find((a) => a.id === 'phantom');
  assert.equal(phantomTruth.real, false);
  const pred = r0.predictions.find((p) => p.id === 'phantom');
  assert.equal(pred.samples.length, json.world.num_steps + 1);
  const s0 = pred.samples[0];
  assert.ok(Number.isFinite(s0.x) && Array.isArray(s0.axes) && s0.axes[0] >= s0.axes[1]);
  assert.equal(typeof s0.near, 'boolean');
  // near_route is written as 1/0: a 0 must read as false
  assert.equal(pred.samples.some((q) => !q.near), json.steps[0].predictions[0].near_route.includes(0));
  assert.ok(r0.tPin > 0 && r0.verdict && typeof r0.verdict.label === 'string');
  assert.ok(r0.ticks.length > 0);
});

test('the sample log plays: ticks, columns and margins per label', () => {
  const hub = new RunHub();
  const run = loadRecordedRun(hub, json);
  assert.equal(run.count, json.steps.length);
  assert.equal(run.ticks.length, json.trajectory.length);
  assert.ok([...run.marginCols.keys()].some((l) => l.startsWith('follow:') || l === 'visibility'));
  assert.deepEqual([...run.weightCols.keys()].sort(), [...new Set(json.steps.flatMap((s) => Object.keys(s.weights)))].sort());
});
