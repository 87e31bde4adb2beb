import test from 'node:test';
import assert from 'node:assert/strict';
import { SseParser } from '../../src/lib/sse.js';

test('SSE parser: events split across chunks, CRLF, comments, ids and multi-line data', () => {
  const got = [];
  const p = new SseParser((e) => got.push(e));
  const text = ': hello\r\nid: 7\r\nevent: replan\r\ndata: {"a":\r\ndata: 1}\r\n\r\n:hb\n\nevent: run\ndata: x\n\nid: 9\ndata:y\n\n';
  for (let i = 0; i < text.length; i += 3) p.feed(text.slice(i, i + 3));
  assert.deepEqual(got, [
    { type: 'replan', data: '{"a":\n1}', id: '7' },
    { type: 'run', data: 'x', id: '7' }, // the last event id carries over
    { type: 'message', data: 'y', id: '9' },
  ]);
  assert.equal(p.comments, 2);
});

test('SSE parser: an event without data dispatches nothing; retry is read', () => {
  const got = [];
  const p = new SseParser((e) => got.push(e));
  p.feed('event: x\n\nretry: 1500\n\n');
  assert.equal(got.length, 0);
  assert.equal(p.retryMs, 1500);
});
