import test from 'node:test';
import assert from 'node:assert/strict';
import { normalQuantile, covarianceEllipse, readCovariance, coveringCircles, egoCircleCentres,
  visibilityPolygon, pointInPolygon, ellipseDistance, boxCorners } from '../../src/lib/geometry.js';

test('normal quantile matches known values (phi^-1(0.95) = 1.6449)', () => {
  assert.ok(Math.abs(normalQuantile(0.95) - 1.6448536269514722) < 1e-8);
  assert.ok(Math.abs(normalQuantile(0.5)) < 1e-12);
  assert.ok(Math.abs(normalQuantile(0.001) + 3.090232306167813) < 1e-7);
  assert.throws(() => normalQuantile(1), /outside/);
});

test('covariance ellipse: axes are the scaled square roots of the eigenvalues', () => {
  const e = covarianceEllipse([[4, 0], [0, 1]], 2);
  assert.ok(Math.abs(e.a - 4) < 1e-12 && Math.abs(e.b - 2) < 1e-12 && Math.abs(e.angle) < 1e-12);
  // rotated by 45 degrees: eigenvalues 3 and 1
  const r = covarianceEllipse([[2, 1], [1, 2]]);
  assert.ok(Math.abs(r.a - Math.sqrt(3)) < 1e-12 && Math.abs(r.b - 1) < 1e-12);
  assert.ok(Math.abs(r.angle - Math.PI / 4) < 1e-12);
  assert.throws(() => covarianceEllipse([[1, 2], [2, 1]]), /positive semi-definite/);
  assert.throws(() => covarianceEllipse([[1, NaN], [NaN, 1]]), /non-finite/);
  assert.deepEqual(readCovariance([1, 0.5, 2]), [[1, 0.5], [0.5, 2]]);
  assert.deepEqual(readCovariance({ xx: 1, xy: 0, yy: 3 }), [[1, 0], [0, 3]]);
  assert.throws(() => readCovariance('x'), /unrecognised/);
});

test('three covering circles equal EgoCircles::covering and cover the box corners', () => {
  const c = coveringCircles(4.5, 1.8);
  assert.deepEqual(c.offsets, [-1.5, 0, 1.5]);
  assert.ok(Math.abs(c.radius - Math.hypot(0.75, 0.9)) < 1e-12);
  const centres = egoCircleCentres(1, 2, Math.PI / 3, c.offsets);
  for (const [x, y] of boxCorners(1, 2, Math.PI / 3, 4.5, 1.8)) {
    assert.ok(centres.some(([cx, cy]) => Math.hypot(x - cx, y - cy) <= c.radius + 1e-9));
  }
});

test('visibility polygon stops at an occluder and reaches the range elsewhere', () => {
  const wall = [[5, -1], [6, -1], [6, 1], [5, 1]];
  const poly = visibilityPolygon(0, 0, 20, [wall], 4); // rays at 0, 90, 180, 270 degrees
  assert.ok(Math.abs(poly[0][0] - 5) < 1e-12); // blocked by the wall's near face
  assert.ok(Math.abs(poly[1][1] - 20) < 1e-12);
  assert.ok(pointInPolygon(5.5, 0, wall) && !pointInPolygon(7, 0, wall));
});

test('ellipse distance is 1 on the rim of a rotated ellipse', () => {
  const e = { x: 1, y: 1, a: 2, b: 1, angle: Math.PI / 2 };
  assert.ok(Math.abs(ellipseDistance(1, 3, e) - 1) < 1e-12);
  assert.ok(Math.abs(ellipseDistance(2, 1, e) - 1) < 1e-12);
  assert.ok(ellipseDistance(1, 1.5, e) < 1);
});
