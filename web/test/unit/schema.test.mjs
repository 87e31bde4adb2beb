import test from 'node:test';
import assert from 'node:assert/strict';
import { readRunLog, branchColumns, layoutIndex, layoutRow, constraintFamily, readWorld, planColumns,
  marginByConstraint } from '../../src/lib/schema.js';
import { fakeLog } from '../support/fake_run.mjs';

test('layout strings map names to columns (kinematic and dynamic)', () => {
  assert.deepEqual(layoutIndex('x,y,psi,v,s'), { x: 0, y: 1, psi: 2, v: 3, s: 4 });
  assert.equal(layoutIndex('x,y,psi,v,v_y,r,s').s, 6);
  assert.deepEqual(layoutRow([1, 2, 0.5, 7, 9], 'x,y,psi,v,s'), { x: 1, y: 2, psi: 0.5, v: 7, s: 9 });
  assert.ok(Number.isNaN(layoutRow([1], 'x,y').y), 'a missing value reads as NaN');
  assert.equal(constraintFamily('follow:phantom'), 'follow');
  assert.equal(constraintFamily('visibility'), 'visibility');
});

test('branch columns: the layout names, absolute time, inputs, jerk and lateral acceleration', () => {
  const b = { states: [[0, 0, 0, 10, 0], [1, 0, 0.1, 10, 1], [2, 0, 0.2, 10, 2]], inputs: [[0, 1, 0], [0, 2, 0]] };
  const c = branchColumns(b, 'x,y,psi,v,s', 'delta,a,s_dot', 5, 0.1);
  assert.deepEqual(Array.from(c.t).map((v) => +v.toFixed(9)), [5, 5.1, 5.2]);
  assert.deepEqual(Array.from(c.x), [0, 1, 2]);
  assert.deepEqual(Array.from(c.a), [1, 2, 2]); // the last state holds the last input
  assert.deepEqual(Array.from(c.s_dot), [0, 0, 0]);
  assert.ok(Math.abs(c.jerk[0] - 10) < 1e-9); // (2 - 1) / 0.1
  assert.ok(Number.isNaN(c.jerk[1]));
  assert.ok(Math.abs(c.a_lat[0] - 10) < 1e-9); // v psi_dot = 10 * 0.1 / 0.1
});

test('run log reader keeps the records as they are; the derived quantities come from one place', () => {
  const json = fakeLog(3);
  const log = readRunLog(json);
  assert.equal(log.records.length, 3);
  const r = log.records[2];
  assert.equal(r, json.steps[2], 'the record object itself, not a renamed copy');
  assert.equal(r.solver.solve_ms, 22);
  assert.deepEqual(marginByConstraint(r), { 'follow:phantom': 0 }); // min over the stages: 2 - 2
  const cols = planColumns(r, log.world);
  assert.equal(cols.length, 2);
  assert.equal(cols[0].t.length, r.plan.branches[0].states.length);
  assert.ok(Math.abs(cols[0].t[1] - (r.t_s + 0.1)) < 1e-12, 't from the world\'s sample time (the config\'s here)');
  assert.equal(planColumns(r, log.world), cols, 'computed once per record');
  assert.throws(() => readRunLog({}), /no "steps" array/);
  assert.throws(() => readRunLog({ steps: [{}] }), /no numeric t_s/);
  assert.throws(() => readRunLog({ steps: [{ t_s: 1 }] }), /no integer index/);
});

test('world reader keeps the world\'s names: constants from the world or the config, nothing invented', () => {
  const w = readWorld(null, { horizon: { sample_time_s: 0.05, num_steps: 40, pinned_steps: 3 }, vehicle: { length_m: 6, width_m: 2 } });
  assert.equal(w.sample_time_s, 0.05);
  assert.equal(w.num_steps, 40);
  assert.equal(w.pinned_steps, 3);
  assert.equal(w.ego.length_m, 6);
  assert.deepEqual(w.ego.circle_offsets_m, []); // the covering circles come from world.ego only
  assert.equal(w.ego.circle_radius_m, null);
  const named = readWorld({ ego: { circle_offsets_m: [-1.5, 0, 1.5], circle_radius_m: 1.2 }, routes: [{ id: 'r', centerline: [[0, 0], [1, 0]] }] }, null);
  assert.deepEqual(named.ego.circle_offsets_m, [-1.5, 0, 1.5]);
  assert.equal(named.ego.circle_radius_m, 1.2);
  assert.deepEqual(named.routes[0].centerline_m, [], 'only centerline_m is a centre line');
  assert.equal(named.sample_time_s, null);
});
