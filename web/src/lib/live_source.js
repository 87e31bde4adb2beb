// Live source of the player: GET /api/events read with fetch() and SseParser
// (so a reconnect can send Last-Event-ID itself), events routed into the RunHub.
// The SSE `id:` is the server's global sequence number; an event whose id is not
// above the last one seen is a duplicate and is dropped (counted), so a reconnect
// never shows a replan twice even if the server resent it.
import { SseParser } from './sse.js';

const wallMs = () =>
  typeof performance !== 'undefined' && performance.timeOrigin
    ? performance.timeOrigin + performance.now()
    : Date.now();

export class LiveSource {
  constructor(hub, { url = '/api/events', fetchImpl = globalThis.fetch, retryMs = 500, onStatus } = {}) {
    this.hub = hub;
    this.url = url;
    this.fetch = (...a) => fetchImpl(...a); // a bare call: window.fetch refuses another `this`
    this.retryMs = retryMs;
    this.onStatus = onStatus || (() => {});
    this.lastId = null; // numeric
    this.connected = false;
    this.connections = 0;
    this.duplicates = 0;
    this.errors = [];
    this.heartbeats = 0;
    this.controller = null;
    this.stopped = false;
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

  async _loop() {
    while (!this.stopped) {
      try {
        await this._connectOnce();
      } catch (e) {
        if (!(e && e.name === 'AbortError')) this._error(`event stream: ${e.message || e}`);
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
    if (this.lastId !== null) headers['Last-Event-ID'] = String(this.lastId);
    const res = await this.fetch(this.url, { headers, signal: this.controller.signal, cache: 'no-store' });
    if (!res.ok) {
      const retry = Number(res.headers.get('Retry-After'));
      if (Number.isFinite(retry) && retry > 0) this.retryMs = Math.max(this.retryMs, retry * 1000);
      throw new Error(`HTTP ${res.status} ${res.statusText}`);
    }
    this.connected = true;
    this.connections += 1;
    this.onStatus(this);
    const parser = new SseParser((ev) => this._event(ev));
    const reader = res.body.getReader();
    const decoder = new TextDecoder();
    for (;;) {
      const { value, done } = await reader.read();
      if (done) break;
      parser.feed(decoder.decode(value, { stream: true }));
      this.heartbeats = parser.comments;
      if (parser.retryMs) this.retryMs = parser.retryMs;
    }
  }

  _error(msg) {
    this.errors.push(msg);
    if (this.errors.length > 20) this.errors.shift();
    this.onStatus(this);
  }

  _event(ev) {
    const received = wallMs();
    if (ev.id !== null && ev.id !== '') {
      const id = Number(ev.id);
      if (Number.isFinite(id)) {
        if (this.lastId !== null && id <= this.lastId) {
          this.duplicates += 1;
          return;
        }
        this.lastId = id;
      }
    }
    let data;
    try {
      data = JSON.parse(ev.data);
    } catch (e) {
      this._error(`event ${ev.type} #${ev.id}: invalid JSON (${e.message})`);
      return;
    }
    try {
      routeEvent(this.hub, ev.type, data, received);
    } catch (e) {
      this._error(`event ${ev.type} #${ev.id}: ${e.message}`);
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
  } else if (type === 'run_state') {
    hub.setState(data.run_id, data.state, data.summary);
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
  };
}
