// Live source of the player: GET /api/events read with fetch() and SseParser
// (so a reconnect can send Last-Event-ID itself), events routed into the RunHub.
// The SSE `id:` is the server's global sequence number; an event whose id is not
// above the last one seen is a duplicate and is dropped (counted), so a reconnect
// never shows a replan twice even if the server resent it.
//
// In the page the connection runs in a Web Worker (sse_worker.js): reading the
// stream and JSON.parse happen off the main thread, so an event is received and
// timestamped when it arrives, not when the main thread finishes drawing a frame.
// The worker posts parsed events; this class dedupes and routes them.
import { SseParser } from './sse.js';

export const wallMs = () =>
  typeof performance !== 'undefined' && performance.timeOrigin
    ? performance.timeOrigin + performance.now()
    : Date.now();

/** One reconnecting text/event-stream connection (no JSON, no routing). */
export class SseConnection {
  constructor({ url, fetchImpl = globalThis.fetch, retryMs = 500, onEvent, onStatus = () => {} }) {
    this.url = url;
    this.fetch = (...a) => fetchImpl(...a); // a bare call: window.fetch refuses another `this`
    this.retryMs = retryMs;
    this.onEvent = onEvent;
    this.onStatus = onStatus;
    this.lastId = null; // raw id string of the last event received
    this.connected = false;
    this.connections = 0;
    this.heartbeats = 0;
    this.errors = [];
    this.controller = null;
    this.stopped = false;
  }

  snapshot() {
    return { connected: this.connected, connections: this.connections, heartbeats: this.heartbeats,
      errors: this.errors.slice(), lastId: this.lastId };
  }

  start() {
    this.stopped = false;
    this._loop();
  }

  stop() {
    this.stopped = true;
    if (this.controller) this.controller.abort();
  }

  /** Drops the current connection; the loop reconnects with Last-Event-ID. */
  reconnect() {
    if (this.controller) this.controller.abort();
  }

  error(msg) {
    this.errors.push(msg);
    if (this.errors.length > 20) this.errors.shift();
    this.onStatus(this);
  }

  async _loop() {
    while (!this.stopped) {
      try {
        await this._connectOnce();
      } catch (e) {
        if (!(e && e.name === 'AbortError')) this.error(`event stream: ${e.message || e}`);
      }
      this.connected = false;
      this.onStatus(this);
      if (this.stopped) break;
      await new Promise((r) => setTimeout(r, this.retryMs));
    }
  }

  async _connectOnce() {
    this.controller = new AbortController();
    const headers = { Accept: 'text/event-stream' };
    if (this.lastId !== null) headers['Last-Event-ID'] = this.lastId;
    const res = await this.fetch(this.url, { headers, signal: this.controller.signal, cache: 'no-store' });
    if (!res.ok) {
      const retry = Number(res.headers.get('Retry-After'));
      if (Number.isFinite(retry) && retry > 0) this.retryMs = Math.max(this.retryMs, retry * 1000);
      throw new Error(`HTTP ${res.status} ${res.statusText}`);
    }
    this.connected = true;
    this.connections += 1;
    this.onStatus(this);
    const parser = new SseParser((ev) => {
      if (ev.id !== null && ev.id !== '') this.lastId = ev.id;
      this.onEvent(ev, wallMs());
    });
    const reader = res.body.getReader();
    const decoder = new TextDecoder();
    for (;;) {
      const { value, done } = await reader.read();
      if (done) break;
      const before = parser.comments;
      parser.feed(decoder.decode(value, { stream: true }));
      if (parser.comments !== before) {
        this.heartbeats += parser.comments - before;
      }
      if (parser.retryMs) this.retryMs = parser.retryMs;
    }
  }
}

/** JSON of one event: {data} or {error}. */
export function decodeEvent(ev) {
  try {
    return { data: JSON.parse(ev.data) };
  } catch (e) {
    return { error: `event ${ev.type} #${ev.id}: invalid JSON (${e.message})` };
  }
}

export class LiveSource {
  /**
   * workerUrl: module URL of sse_worker.js to read the stream in a worker (the
   * page); without it (Node tests) the connection runs on this thread.
   */
  constructor(hub, { url = '/api/events', fetchImpl = globalThis.fetch, retryMs = 500, onStatus, workerUrl = null } = {}) {
    this.hub = hub;
    this.url = url;
    this.onStatus = onStatus || (() => {});
    this.lastId = null; // numeric id of the last event routed
    this.duplicates = 0;
    this.routingErrors = [];
    this.status = { connected: false, connections: 0, heartbeats: 0, errors: [], lastId: null };
    this.worker = null;
    this.conn = null;
    if (workerUrl && typeof Worker !== 'undefined') {
      this.worker = new Worker(workerUrl, { type: 'module' });
      this.worker.onmessage = (m) => this._message(m.data);
      this.worker.onerror = (e) => this._routingError(`event worker: ${e.message || 'failed'}`);
    } else {
      this.conn = new SseConnection({ url, fetchImpl, retryMs,
        onEvent: (ev, t) => {
          const d = decodeEvent(ev);
          if (d.error) this._routingError(d.error);
          else this.deliver(ev.type, ev.id, d.data, t);
        },
        onStatus: (c) => this._status(c.snapshot()) });
    }
  }

  get connected() { return this.status.connected; }
  get connections() { return this.status.connections; }
  get heartbeats() { return this.status.heartbeats; }
  get errors() { return [...this.status.errors, ...this.routingErrors]; }

  start() {
    if (this.worker) {
      const abs = new URL(this.url, typeof location !== 'undefined' ? location.href : undefined).href;
      this.worker.postMessage({ cmd: 'start', url: abs });
    } else {
      this.conn.start();
    }
  }

  stop() {
    if (this.worker) {
      this.worker.postMessage({ cmd: 'stop' });
      this.worker.terminate();
    } else this.conn.stop();
  }

  reconnect() {
    if (this.worker) this.worker.postMessage({ cmd: 'reconnect' });
    else this.conn.reconnect();
  }

  _message(m) {
    if (m.kind === 'event') this.deliver(m.type, m.id, m.data, m.receivedMs);
    else if (m.kind === 'status') this._status(m.status);
    else if (m.kind === 'error') this._routingError(m.message);
  }

  _status(s) {
    this.status = s;
    this.onStatus(this);
  }

  _routingError(msg) {
    this.routingErrors.push(msg);
    if (this.routingErrors.length > 20) this.routingErrors.shift();
    this.onStatus(this);
  }

  /** Dedupes by the SSE id and applies one decoded event to the hub. */
  deliver(type, rawId, data, receivedMs) {
    if (rawId !== null && rawId !== '' && rawId !== undefined) {
      const id = Number(rawId);
      if (Number.isFinite(id)) {
        if (this.lastId !== null && id <= this.lastId) {
          this.duplicates += 1;
          return;
        }
        this.lastId = id;
      }
    }
    try {
      routeEvent(this.hub, type, data, receivedMs);
    } catch (e) {
      this._routingError(`event ${type} #${rawId}: ${e.message}`);
    }
  }
}

/** Applies one decoded server event to the hub (shared with tests). */
export function routeEvent(hub, type, data, receivedMs) {
  if (type === 'run') {
    const run = hub.ensure(runMeta(data));
    if (data.state && data.state !== run.state) hub.setState(run.id, data.state, data.summary);
  } else if (type === 'replan') {
    const id = data.run_id;
    if (id === undefined) throw new Error('replan event without run_id');
    hub.addReplan(id, data, receivedMs);
  } else if (type === 'edit') {
    if (data.run_id === undefined) throw new Error('edit event without run_id');
    hub.addEdit(data.run_id, data);
  } else if (type === 'run_state') {
    hub.setState(data.run_id, data.state, data.summary);
  } else if (type === 'race') {
    hub.addRace(data.run_id, data);
  }
}

/** Run metadata of a `run` event (or a GET /api/runs row). */
export function runMeta(d) {
  return {
    id: d.run_id ?? d.id,
    label: d.label || '',
    planner: d.planner || (d.world && d.world.planner) || '',
    backend: d.backend || d.solver || (d.world && d.world.backend) || '',
    model: d.model || (d.world && d.world.model) || '',
    scenario: d.scenario || '',
    world: d.world || null,
    config: d.config || null,
    group: d.group ?? null,
    raceBackends: Array.isArray(d.race_backends) ? d.race_backends : null,
  };
}
