// Edits applied from the current instant on the page: the RunHub keeps them per
// run (the `edit` event, a log's "edits"), replans after an edit are read with
// its world, and the draft's handles stand where the agents are now.
import test from 'node:test';
import assert from 'node:assert/strict';
import { RunHub } from '../../src/lib/run_store.js';
import { routeEvent } from '../../src/lib/live_source.js';
import { Player, loadRecordedRun } from '../../src/lib/player.js';
import { ScenarioDraft } from '../../src/lib/draft.js';
import { fakeRecord, fakeLog } from '../support/fake_run.mjs';

const edit = (index, before, extra = {}) => ({
  index, before_replan: before, t_s: before * 0.2, patch: [{ op: 'replace', path: '/agents/0/s_m', value: 30 + index }],
  undo_of: null, warm_start: { kept: true, multipliers_kept: true, reason: 'kept' }, pinned_inputs: { kept: true, reason: 'kept' },
  world: { routes: [{ id: 'road', centerline_m: [[0, 0], [300, 0]] }], sample_time_s: 0.1, num_steps: 10, pinned_steps: 2,
    occluders: [{ id: `o${index}`, polygon_m: [[1, 1], [2, 1], [2, 2]] }] },
  config: null, ...extra,
});

test('edit events: kept per run in order, duplicates dropped, replans read with the world of the last edit before them', () => {
  const hub = new RunHub();
  const kinds = [];
  hub.on((kind) => kinds.push(kind));
  const log = fakeLog(0);
  routeEvent(hub, 'run', { run_id: 7, world: log.world, config: log.config });
  routeEvent(hub, 'replan', { run_id: 7, ...fakeRecord(0) });
  routeEvent(hub, 'replan', { run_id: 7, ...fakeRecord(1) });
  routeEvent(hub, 'edit', { run_id: 7, ...edit(0, 2) });
  routeEvent(hub, 'edit', { run_id: 7, ...edit(0, 2) }); // a resent event
  routeEvent(hub, 'replan', { run_id: 7, ...fakeRecord(2) });
  const run = hub.get(7);
  assert.equal(run.edits.length, 1);
  assert.equal(run.duplicates, 1);
  assert.deepEqual(kinds, ['run', 'replan', 'replan', 'edit', 'replan']);
  assert.equal(run.worldFor(1), run.world, 'a replan before the edit keeps the run\'s world');
  assert.equal(run.worldFor(2), run.edits[0].world);
  assert.equal(run.worldFor(2).occluders[0].id, 'o0');
  assert.equal(run.editBefore(2).index, 0);
  assert.equal(run.editBefore(1), null);
  const p = new Player(hub);
  p.select(7, { live: true });
  assert.equal(p.frame().world, run.edits[0].world, 'the frame carries the replan\'s world');
  assert.throws(() => routeEvent(hub, 'edit', { index: 0 }), /without run_id/);
});

test('a recorded log with edits: the edits are read before the replans they precede', () => {
  const hub = new RunHub();
  const log = fakeLog(4);
  log.edits = [edit(0, 1), edit(1, 3, { undo_of: 0, warm_start: { kept: false, reason: 'horizon.num_steps 10 -> 8' } })];
  const run = loadRecordedRun(hub, log);
  assert.equal(run.edits.length, 2);
  assert.equal(run.worldFor(0), run.world);
  assert.equal(run.worldFor(1).occluders[0].id, 'o0');
  assert.equal(run.worldFor(3).occluders[0].id, 'o1');
  assert.equal(run.edits[1].undo_of, 0);
  assert.equal(run.edits[1].warm_start.kept, false);
  assert.equal(run.edits[1].before_replan, 3, 'the edit record keeps its own names');
});

test('the draft\'s handles stand where the agents are now, and a drop lands the agent there', () => {
  const d = new ScenarioDraft();
  d.load('straight', {
    document: { ego: { route: 'road', s_m: 10 }, agents: [{ id: 'car', route: 'road', s_m: 40, speed_mps: 5 }, { id: 'box', route: 'road', s_m: 90 }] },
    effective: { world: { routes: [{ id: 'road', centerline_m: [[0, 0], [200, 0]] }] } },
  });
  const kinds = [];
  d.on((c) => kinds.push(c.kind));
  d.setLive(12);
  assert.equal(d.live, '12');
  // the car has driven on to s = 55 since t = 0; the box stands
  const now = [{ id: 'car', s_m: 55 }, { id: 'box', s_m: 90 }];
  assert.deepEqual(d.handles(now).map((h) => h.kind), ['agent', 'agent'], 'no handle for the ego\'s start');
  const [car, box] = d.handles(now).filter((h) => h.kind === 'agent');
  assert.ok(Math.abs(car.x - 55) < 1e-9, `car at x = ${car.x}`);
  assert.deepEqual([car.s, car.shift], [55, -15]);
  assert.deepEqual([box.x, box.shift], [90, 0]);
  // dropped 10 m ahead of where it is now: s_m moves by 10 (the server moves it by as much)
  d.drag(car, 65, 0, 'end');
  assert.equal(d.working.agents[0].s_m, 50);
  assert.ok(Math.abs(d.handles(now).find((h) => h.id === 'car').x - 65) < 1e-9, 'the handle shows where it will be');
  d.drag(box, 30, 0, 'end');
  assert.equal(d.working.agents[1].s_m, 30);
  // without `now` (editing the start of a run) the handles stand at s_m
  assert.ok(Math.abs(d.handles().find((h) => h.id === 'car').x - 50) < 1e-9);
  d.addAgent(70);
  assert.equal(d.working.agents[2].s_m, 100, '30 m ahead of the ego now');
  d.restore({ agents: [{ id: 'car', route: 'road', s_m: 40 }] });
  assert.deepEqual(d.working, d.doc);
  assert.deepEqual(kinds, ['live', 'drop', 'drop', 'list', 'loaded']);
});
