import test from 'node:test';
import assert from 'node:assert/strict';
import { readRunLog, branchColumns, layoutIndex, constraintFamily, readWorld } from '../../src/lib/schema.js';
import { fakeLog } from '../support/fake_run.mjs';

test('layout strings map names to columns (kinematic and dynamic)', () => {
  assert.deepEqual(layoutIndex('x,y,psi,v,s'), { x: 0, y: 1, psi: 2, v: 3, s: 4 });
  assert.equal(layoutIndex('x,y,psi,v,v_y,r,s').s, 6);
  assert.equal(constraintFamily('follow:phantom'), 'follow');
  assert.equal(constraintFamily('visibility'), 'visibility');
});

test('branch columns: absolute time, inputs, jerk and lateral acceleration', () => {
  const b = { states: [[0, 0, 0, 10, 0], [1, 0, 0.1, 10, 1], [2, 0, 0.2, 10, 2]], inputs: [[0, 1, 0], [0, 2, 0]] };
  const c = branchColumns(b, 'x,y,psi,v,s', 'delta,a,s_dot', 5, 0.1);
  assert.deepEqual(Array.from(c.t).map((v) => +v.toFixed(9)), [5, 5.1, 5.2]);
  assert.deepEqual(Array.from(c.a), [1, 2, 2]); // the last state holds the last input
  assert.ok(Math.abs(c.jerk[0] - 10) < 1e-9); // (2 - 1) / 0.1
  assert.ok(Number.isNaN(c.jerk[1]));
  assert.ok(Math.abs(c.alat[0] - 10) < 1e-9); // v psi_dot = 10 * 0.1 / 0.1
});

test('run log reader normalises records and keeps the raw ones', () => {
  const log = readRunLog(fakeLog(3));
  assert.equal(log.records.length, 3);
  const r = log.records[2];
  assert.equal(r.index, 2);
  assert.equal(r.branches.length, 2);
  assert.equal(r.margins['follow:phantom'], 0); // min over the stages: 2 - 2
  assert.equal(r.dmin, 1.5);
  assert.equal(r.solver.solveMs, 22);
  assert.equal(r.tPin, 0.2);
  assert.equal(r.raw.decision, 'existence: brake=0.5 go=0.5');
  assert.throws(() => readRunLog({}), /no "steps" array/);
  assert.throws(() => readRunLog({ steps: [{}] }), /no numeric t_s/);
});

test('world reader reads the record names only: constants from the world or the config, nothing invented', () => {
  const w = readWorld(null, { horizon: { sample_time_s: 0.05, num_steps: 40, pinned_steps: 3 }, vehicle: { length_m: 6, width_m: 2 } });
  assert.equal(w.ts, 0.05);
  assert.equal(w.N, 40);
  assert.equal(w.k, 3);
  assert.equal(w.ego.length, 6);
  assert.deepEqual(w.ego.offsets, []); // the covering circles come from world.ego only
  assert.equal(w.ego.radius, null);
  const named = readWorld({ ego: { circle_offsets_m: [-1.5, 0, 1.5], circle_radius_m: 1.2 }, routes: [{ id: 'r', centerline: [[0, 0], [1, 0]] }] }, null);
  assert.deepEqual(named.ego.offsets, [-1.5, 0, 1.5]);
  assert.equal(named.ego.radius, 1.2);
  assert.deepEqual(named.routes[0].centerline, [], 'only centerline_m is a centre line');
  assert.equal(named.ts, null);
});
