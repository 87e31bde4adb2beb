import test from 'node:test';
import assert from 'node:assert/strict';
import { Polyline } from '../../src/lib/route.js';

test('Polyline arc length and frenet round trip on an L-shaped line', () => {
  const p = new Polyline([[0, 0], [10, 0], [10, 5]]);
  assert.equal(p.length, 15);
  const a = p.toCartesian(4, 1);
  assert.deepEqual([a.x, a.y], [4, 1]); // d > 0 is left of the heading (+x)
  const b = p.toCartesian(12, 0);
  assert.ok(Math.abs(b.x - 10) < 1e-12 && Math.abs(b.y - 2) < 1e-12);
  assert.ok(Math.abs(b.psi - Math.PI / 2) < 1e-12);
  const f = p.toFrenet(4, -2);
  assert.ok(Math.abs(f.s - 4) < 1e-12 && Math.abs(f.d + 2) < 1e-12);
  const g = p.toFrenet(9, 3); // left of the second segment is -x
  assert.ok(Math.abs(g.s - 13) < 1e-12 && Math.abs(g.d - 1) < 1e-12);
});

test('Polyline clamps beyond its ends and refuses a single point', () => {
  const p = new Polyline([[0, 0], [2, 0]]);
  assert.equal(p.toCartesian(-5).x, -5); // extrapolates along the first segment
  assert.equal(p.segmentAt(99), 0);
  assert.throws(() => new Polyline([[0, 0]]), /at least 2 points/);
});

test('lane borders are offset by the half width', () => {
  const { left, right } = new Polyline([[0, 0], [10, 0]]).borders(1.5);
  assert.deepEqual(left[0], [0, 1.5]);
  assert.deepEqual(right[1], [10, -1.5]);
});
