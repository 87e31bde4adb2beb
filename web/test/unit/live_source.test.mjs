import test from 'node:test';
import assert from 'node:assert/strict';
import http from 'node:http';
import { RunHub } from '../../src/lib/run_store.js';
import { LiveSource, routeEvent } from '../../src/lib/live_source.js';
import { fakeRecord, fakeLog } from '../support/fake_run.mjs';

// A loopback SSE server that numbers events globally, honours Last-Event-ID,
// and (when asked) resends one event the client already has.
function sseServer(events, { resendOne = false } = {}) {
  const seen = [];
  const clients = new Set();
  const server = http.createServer((req, res) => {
    const last = req.headers['last-event-id'];
    seen.push(last ?? null);
    res.writeHead(200, { 'Content-Type': 'text/event-stream', 'Cache-Control': 'no-store' });
    let from = last === undefined ? 0 : Number(last) + 1;
    if (resendOne && last !== undefined) from -= 1;
    for (let i = from; i < events.length; ++i) res.write(`id: ${i}\nevent: ${events[i].type}\ndata: ${JSON.stringify(events[i].data)}\n\n`);
    res.write(': heartbeat\n\n');
    clients.add(res);
    req.on('close', () => clients.delete(res));
  });
  return new Promise((resolve) => server.listen(0, '127.0.0.1', () => resolve({ server, seen, clients,
    url: `http://127.0.0.1:${server.address().port}/api/events` })));
}

const wait = (cond, ms = 5000) => new Promise((resolve, reject) => {
  const t0 = Date.now();
  const tick = () => (cond() ? resolve() : Date.now() - t0 > ms ? reject(new Error('timeout')) : setTimeout(tick, 10));
  tick();
});

function events(n) {
  const log = fakeLog(1);
  const out = [{ type: 'run', data: { run_id: 7, label: 'x', planner: 'dt', world: log.world, config: log.config } }];
  for (let i = 0; i < n; ++i) out.push({ type: 'replan', data: { run_id: 7, ...fakeRecord(i), emitted_unix_ms: Date.now() } });
  return out;
}

for (const resendOne of [false, true]) {
  test(`reconnect sends Last-Event-ID and shows no replan twice (server ${resendOne ? 'resends one' : 'exact'})`, async () => {
    const evs = events(3);
    const s = await sseServer(evs, { resendOne });
    const hub = new RunHub();
    const live = new LiveSource(hub, { url: s.url, retryMs: 20 });
    live.start();
    try {
      await wait(() => hub.get(7) && hub.get(7).count === 3);
      for (let i = 3; i < 6; ++i) evs.push({ type: 'replan', data: { run_id: 7, ...fakeRecord(i) } });
      live.reconnect();
      await wait(() => hub.get(7).count === 6);
      assert.deepEqual(s.seen, [null, '3']);
      assert.deepEqual(hub.get(7).records.map((r) => r.index), [0, 1, 2, 3, 4, 5]);
      assert.equal(hub.get(7).duplicates, 0);
      assert.equal(live.duplicates, resendOne ? 1 : 0);
      assert.equal(live.connections, 2);
      assert.ok(live.heartbeats >= 1);
      assert.deepEqual(live.errors, []);
    } finally {
      live.stop();
      for (const c of s.clients) c.destroy();
      s.server.close();
    }
  });
}

test('a broken event is reported on the source, the stream goes on', async () => {
  const evs = events(1);
  evs.push({ type: 'replan', data: { run_id: 7, index: 5, t_s: 1 } }); // a gap
  evs.push({ type: 'replan', data: { run_id: 7, ...fakeRecord(1) } });
  const s = await sseServer(evs);
  const hub = new RunHub();
  const live = new LiveSource(hub, { url: s.url, retryMs: 20 });
  live.start();
  try {
    await wait(() => hub.get(7) && hub.get(7).count === 2);
    assert.equal(live.errors.length, 1);
    assert.match(live.errors[0], /gap/);
  } finally {
    live.stop();
    for (const c of s.clients) c.destroy();
    s.server.close();
  }
});

test('race events land on their run by replan index, with the standings so far', () => {
  const hub = new RunHub();
  routeEvent(hub, 'run', { run_id: 7, kind: 'race', backend: 'ipopt', race_backends: ['ipopt', 'slsqp', 'new_backend'] });
  const run = hub.get(7);
  assert.deepEqual(run.raceBackends, ['ipopt', 'slsqp', 'new_backend']);
  const entries = ['ipopt', 'slsqp', 'new_backend'].map((b, i) => ({ backend: b, plan_distance_m: i * 0.5 }));
  const v0 = run.version;
  routeEvent(hub, 'race', { run_id: 7, index: 1, t_s: 0.4, reference: 'ipopt', entries, standings: [{ backend: 'ipopt' }] });
  assert.equal(run.race.length, 2);
  assert.equal(run.race[0], undefined, 'replan 0 not raced yet');
  assert.equal(run.race[1].entries[2].plan_distance_m, 1);
  assert.deepEqual(run.raceStandings, [{ backend: 'ipopt' }]);
  assert.ok(run.version > v0);
  assert.throws(() => routeEvent(hub, 'race', { run_id: 8, index: 0, entries }), /unknown run 8/);
  assert.throws(() => routeEvent(hub, 'race', { run_id: 7, entries }), /without an index/);
});
