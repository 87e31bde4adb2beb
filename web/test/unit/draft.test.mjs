import test from 'node:test';
import assert from 'node:assert/strict';
import { ScenarioDraft } from '../../src/lib/draft.js';
import { RunHub } from '../../src/lib/run_store.js';

const body = () => ({
  document: { name: 'straight', ego: { route: 'road', s_m: 10 }, agents: [{ id: 'car', route: 'road', s_m: 40, speed_mps: 5 }],
    occluders: [{ id: 'house', polygon: [[20, 5], [30, 5], [30, 10], [20, 10]] }] },
  effective: { duration_s: 8, world: { routes: [{ id: 'road', lane_half_width_m: 1.75, centerline_m: [[0, 0], [200, 0]] }] },
    config: { sensor: { range_m: 50 } } },
});

test('the scenario draft: loaded, working and last valid documents; shown values fall back to the effective scenario', () => {
  const d = new ScenarioDraft();
  const seen = [];
  d.on((c) => seen.push(c.kind));
  d.load('straight', body());
  assert.equal(d.name, 'straight');
  assert.equal(d.world.routes.length, 1);
  assert.equal(d.shown('/duration_s'), 8);
  assert.equal(d.shown('/config/sensor/range_m'), 50);
  assert.equal(d.shown('/config/sensor/sigma_position_m', 0.3), 0.3);
  d.edit('/agents/0/s_m', 35);
  assert.equal(d.working.agents[0].s_m, 35);
  assert.equal(d.doc.agents[0].s_m, 40, 'the last valid document changes only when accepted');
  assert.equal(d.edited, false);
  d.accept(d.snapshot());
  assert.equal(d.doc.agents[0].s_m, 35);
  assert.equal(d.edited, true);
  d.edit('/agents/0/s_m', undefined);
  assert.equal('s_m' in d.working.agents[0], false, 'clearing a field removes the key');
  assert.deepEqual(seen, ['loaded', 'field', 'valid', 'field']);
});

test('the scenario draft: handles and drags move agents along their route and occluder vertices', () => {
  const d = new ScenarioDraft();
  d.load('straight', body());
  const kinds = [];
  d.on((c) => kinds.push(c.kind));
  const hs = d.handles();
  assert.deepEqual(hs.map((h) => h.kind), ['ego', 'agent', 'vertex', 'vertex', 'vertex', 'vertex']);
  const agent = hs.find((h) => h.kind === 'agent');
  assert.deepEqual([agent.x, agent.y], [40, 0]);
  const v0 = d.version;
  d.drag(agent, 52.04, 0.01, 'move');
  assert.equal(d.working.agents[0].s_m, 52);
  assert.equal(d.working.agents[0].d_m, undefined, 'no lateral offset below 5 cm');
  d.drag(agent, 55, 1.26, 'end');
  assert.deepEqual([d.working.agents[0].s_m, d.working.agents[0].d_m], [55, 1.3]);
  d.drag(hs.find((h) => h.kind === 'vertex'), 18.04, 4.96, 'end');
  assert.deepEqual(d.working.occluders[0].polygon[0], [18, 5]);
  assert.deepEqual(d.world.occluders[0].polygon_m[0], [18, 5], 'the world follows the occluder');
  assert.deepEqual(kinds, ['drag', 'drop', 'drop']);
  assert.equal(d.version, v0 + 3);
  d.addAgent();
  assert.equal(d.working.agents[1].s_m, 40);
  d.removeAt('agents', 0);
  assert.deepEqual(d.working.agents.map((a) => a.id), ['agent2']);
  assert.deepEqual(kinds.slice(3), ['list', 'list']);
});

test('the run hub shares the draft and named run selections', () => {
  const hub = new RunHub();
  assert.ok(hub.draft instanceof ScenarioDraft);
  const events = [];
  hub.on((kind) => events.push(kind));
  assert.deepEqual(hub.selection('compare'), []);
  const v = hub.selectionVersion;
  hub.select('compare', [3, 4]);
  assert.deepEqual(hub.selection('compare'), ['3', '4']);
  assert.equal(hub.selectionVersion, v + 1);
  assert.deepEqual(events, ['selection']);
});
