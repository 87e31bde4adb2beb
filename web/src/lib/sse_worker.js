// Web Worker of the page's live source: reads /api/events, parses the JSON of
// each event off the main thread and timestamps it on arrival (the page's
// replan-to-browser latency is emitted_unix_ms to this timestamp).
import { SseConnection, decodeEvent } from './live_source.js';

let conn = null;
self.onmessage = (m) => {
  const c = m.data;
  if (c.cmd === 'start' && !conn) {
    conn = new SseConnection({
      url: c.url,
      onEvent: (ev, receivedMs) => {
        const d = decodeEvent(ev);
        if (d.error) self.postMessage({ kind: 'error', message: d.error });
        else self.postMessage({ kind: 'event', type: ev.type, id: ev.id, data: d.data, receivedMs });
      },
      onStatus: (s) => self.postMessage({ kind: 'status', status: s.snapshot() }),
    });
    conn.start();
  } else if (c.cmd === 'reconnect' && conn) {
    conn.reconnect();
  } else if (c.cmd === 'stop' && conn) {
    conn.stop();
  }
};
