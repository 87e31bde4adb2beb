import test from 'node:test';
import assert from 'node:assert/strict';
import { ViewTransform } from '../../src/lib/transform.js';

test('world and screen are inverse; y points up in the world', () => {
  const t = new ViewTransform({ width: 200, height: 100, scale: 10, cx: 5, cy: 5 });
  assert.deepEqual(t.toScreen(5, 5), [100, 50]);
  assert.deepEqual(t.toScreen(6, 6), [110, 40]);
  const [x, y] = t.toWorld(...t.toScreen(-3.25, 7.5));
  assert.ok(Math.abs(x + 3.25) < 1e-12 && Math.abs(y - 7.5) < 1e-12);
});

test('zoomAt keeps the point under the cursor fixed; pan moves by pixels', () => {
  const t = new ViewTransform({ width: 200, height: 100, scale: 10 });
  const before = t.toWorld(150, 20);
  t.zoomAt(150, 20, 2.5);
  const after = t.toWorld(150, 20);
  assert.ok(Math.abs(before[0] - after[0]) < 1e-9 && Math.abs(before[1] - after[1]) < 1e-9);
  assert.equal(t.scale, 25);
  t.pan(25, 0);
  assert.ok(Math.abs(t.toWorld(175, 20)[0] - after[0]) < 1e-9);
  t.zoomAt(0, 0, 1e9);
  assert.equal(t.scale, t.maxScale);
});

test('fit shows the whole box and follow leads along the heading', () => {
  const t = new ViewTransform({ width: 240, height: 140 });
  t.fit(0, 0, 100, 10, 20);
  assert.equal(t.scale, 2);
  const [x0] = t.toScreen(0, 0);
  const [x1] = t.toScreen(100, 0);
  assert.ok(x0 >= 20 - 1e-9 && x1 <= 220 + 1e-9);
  t.follow(10, 0, Math.PI / 2, 5);
  assert.ok(Math.abs(t.cx - 10) < 1e-12 && Math.abs(t.cy - 5) < 1e-12);
});
