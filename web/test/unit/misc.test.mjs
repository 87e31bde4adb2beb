import test from 'node:test';
import assert from 'node:assert/strict';
import { alignOnGrid } from '../../src/lib/align.js';
import { toCsv } from '../../src/lib/csv.js';
import { parsePointer, formatPointer, getPointer, setPointer, nearestPointer } from '../../src/lib/pointer.js';
import { quantile } from '../../src/lib/format.js';
import { runIds, errorList } from '../../src/lib/api.js';
import { constraintEquation, EQUATIONS } from '../../src/lib/equations.js';

test('alignOnGrid snaps float times and fills gaps with null', () => {
  const [x, a, b] = alignOnGrid([{ t: [0, 0.1, 0.30000000000000004], y: [1, 2, 3] }, { t: [0.3, 0.4], y: [7, NaN] }], 0.1);
  assert.deepEqual(x, [0, 0.1, 0.3, 0.4]);
  assert.deepEqual(a, [1, 2, 3, null]);
  assert.deepEqual(b, [null, null, 7, null]);
  assert.throws(() => alignOnGrid([], 0), /positive/);
});

test('CSV quoting and empty cells', () => {
  assert.equal(toCsv(['t', 'a,b'], [[0, 1], [NaN, 'x"y']]), 't,"a,b"\n0,\n1,"x""y"\n');
});

test('JSON pointers: parse, format, get, set, nearest known field', () => {
  assert.deepEqual(parsePointer('/a~1b/0/c~0'), ['a/b', '0', 'c~']);
  assert.equal(formatPointer(['a/b', 0]), '/a~1b/0');
  const doc = { agents: [{ s_m: 3 }] };
  assert.equal(getPointer(doc, '/agents/0/s_m'), 3);
  setPointer(doc, '/config/sensor/range_m', 30);
  assert.equal(doc.config.sensor.range_m, 30);
  setPointer(doc, '/agents/0/s_m', 8);
  assert.equal(doc.agents[0].s_m, 8);
  const known = new Set(['/agents/0', '/config/sensor/sigma_position_m']);
  assert.equal(nearestPointer('/config/sensor/sigma_position_m', known), '/config/sensor/sigma_position_m');
  assert.equal(nearestPointer('/agents/0/behavior/type', known), '/agents/0');
  assert.equal(nearestPointer('/routes/0', known), null);
  assert.throws(() => parsePointer('a'), /does not start/);
});

test('quantile, API answer readers and the equation map', () => {
  assert.equal(quantile([5, 1, 3, NaN], 0.5), 3);
  assert.equal(quantile([0, 10], 0.95), 9.5);
  assert.deepEqual(runIds({ run_ids: [1, 2] }), ['1', '2']);
  assert.deepEqual(runIds({ runs: [{ run_id: 'a' }, { run_id: 'b' }] }), ['a', 'b']);
  assert.deepEqual(errorList({ error: 'bad' }), [{ pointer: '', message: 'bad' }]);
  assert.equal(constraintEquation('follow:x').label, 'eq:chance_constraints_braking_delta');
  assert.equal(constraintEquation('yield', 'yield').label, 'eq:chance_constraints_braking_MP_general');
  for (const e of Object.values(EQUATIONS)) assert.ok(e.label && e.name && e.formula);
});
