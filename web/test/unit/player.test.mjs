import test from 'node:test';
import assert from 'node:assert/strict';
import { RunHub } from '../../src/lib/run_store.js';
import { Player, loadRecordedRun } from '../../src/lib/player.js';
import { fakeLog, fakeRecord } from '../support/fake_run.mjs';

test('recorded run: seek, step and real-time playback to the end', () => {
  const hub = new RunHub();
  const run = loadRecordedRun(hub, fakeLog(6));
  const p = new Player(hub);
  p.select(run.id, { live: false });
  assert.equal(p.index, 0);
  p.seek(3);
  assert.equal(p.record.index, 3);
  p.step(-1);
  assert.equal(p.index, 2);
  p.seek(0);
  p.play();
  p.tick(0);
  p.tick(100); // 0.1 s of real time: replans are 0.2 s apart
  assert.equal(p.index, 0);
  p.tick(200);
  assert.equal(p.index, 1);
  for (let t = 300; t < 3000; t += 100) p.tick(t);
  assert.equal(p.index, 5);
  assert.equal(p.playing, false); // stopped at the end of a finished run
});

test('faster rates and the solver pace', () => {
  const hub = new RunHub();
  const run = loadRecordedRun(hub, fakeLog(6));
  const p = new Player(hub);
  p.select(run.id, { live: false });
  p.setRate(5);
  p.play();
  p.tick(0);
  p.tick(80); // 0.4 s of simulation time
  assert.equal(p.index, 2);
  p.seek(0);
  p.setRate('solver');
  p.play();
  p.tick(1000);
  p.tick(1020); // replan 0 took 20 ms
  assert.equal(p.index, 1);
  p.tick(1040); // replan 1 took 21 ms: not yet
  assert.equal(p.index, 1);
  p.tick(1042);
  assert.equal(p.index, 2);
  assert.throws(() => p.setRate(3), /unknown playback rate/);
});

test('live run: follows the newest replan until the user scrubs', () => {
  const hub = new RunHub();
  hub.ensure({ id: 'r1', world: fakeLog(1).world, config: fakeLog(1).config });
  const p = new Player(hub);
  p.select('r1', { live: true });
  for (let i = 0; i < 4; ++i) hub.addReplan('r1', fakeRecord(i), NaN);
  p.tick(0);
  assert.equal(p.index, 3);
  p.seek(1);
  hub.addReplan('r1', fakeRecord(4), NaN);
  p.tick(16);
  assert.equal(p.index, 1);
  p.goLive();
  p.tick(32);
  assert.equal(p.index, 4);
});

test('run store: duplicates dropped and counted, gaps refused, columns back-filled', () => {
  const hub = new RunHub();
  const run = hub.ensure({ id: 'a' });
  assert.equal(hub.addReplan('a', fakeRecord(0), 1000), true);
  assert.equal(hub.addReplan('a', fakeRecord(0), 1000), false);
  assert.equal(run.duplicates, 1);
  assert.throws(() => hub.addReplan('a', fakeRecord(2), 1000), /a gap/);
  const r1 = fakeRecord(1);
  r1.weights.swerve = 0.1;
  r1.emitted_unix_ms = 990;
  hub.addReplan('a', r1, 993.5);
  assert.deepEqual(run.weightCols.get('swerve').toArray(), [null, 0.1]);
  assert.equal(run.cols.latency_ms.view()[1], 3.5);
  assert.equal(run.indexAtTime(0.25), 1);
  assert.equal(run.indexAtTime(-1), 0);
  assert.equal(hub.replansReceived, 2);
  assert.equal(run.ticks.length, 4);
});
