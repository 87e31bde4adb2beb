// Incremental parser of a text/event-stream body (the WHATWG "server-sent events"
// interpretation rules): feed it chunks as they arrive, it calls onEvent with
// {type, data, id} for every complete event. Comments (heartbeats) are counted.
export class SseParser {
  constructor(onEvent) {
    this.onEvent = onEvent;
    this.buffer = '';
    this.type = '';
    this.data = [];
    this.id = null;
    this.lastEventId = null;
    this.comments = 0;
    this.retryMs = null;
  }

  feed(chunk) {
    this.buffer += chunk;
    let start = 0;
    for (;;) {
      let nl = -1;
      for (let i = start; i < this.buffer.length; ++i) {
        const ch = this.buffer.charCodeAt(i);
        if (ch === 10 || ch === 13) {
          nl = i;
          break;
        }
      }
      if (nl < 0) break;
      // a CR at the very end may be the first half of CRLF: wait for more
      if (this.buffer.charCodeAt(nl) === 13 && nl + 1 === this.buffer.length) break;
      const line = this.buffer.slice(start, nl);
      let next = nl + 1;
      if (this.buffer.charCodeAt(nl) === 13 && this.buffer.charCodeAt(next) === 10) next += 1;
      this._line(line);
      start = next;
    }
    this.buffer = this.buffer.slice(start);
  }

  _line(line) {
    if (line === '') {
      this._dispatch();
      return;
    }
    if (line[0] === ':') {
      this.comments += 1;
      return;
    }
    const colon = line.indexOf(':');
    const field = colon < 0 ? line : line.slice(0, colon);
    let value = colon < 0 ? '' : line.slice(colon + 1);
    if (value[0] === ' ') value = value.slice(1);
    if (field === 'event') this.type = value;
    else if (field === 'data') this.data.push(value);
    else if (field === 'id') {
      if (!value.includes('\0')) this.id = value;
    } else if (field === 'retry' && /^\d+$/.test(value)) this.retryMs = Number(value);
  }

  _dispatch() {
    if (this.id !== null) this.lastEventId = this.id;
    if (this.data.length > 0) {
      this.onEvent({ type: this.type || 'message', data: this.data.join('\n'), id: this.lastEventId });
    }
    this.type = '';
    this.data = [];
    this.id = null;
  }
}
