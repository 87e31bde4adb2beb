// Base of the views that start a group of runs on the editor's current scenario
// (DT vs conventional, backend race) and show them side by side.
import { View } from './view.js';
import { postJson, errorList, runIds } from '../lib/api.js';

export class GroupView extends View {
  constructor(app, root, name, endpoint) {
    super(app, root, name);
    this.endpoint = endpoint;
    this.ids = [];
  }

  key(frame) {
    return this.ids.map((id) => { const r = this.app.hub.get(id); return r ? `${r.version}` : '-'; }).join('|') +
      `|${frame.index}|${frame.run ? frame.run.id : ''}`;
  }

  /** The runs of the group the page has (in the server's order). */
  runs() {
    return this.ids.map((id) => this.app.hub.get(id)).filter(Boolean);
  }

  /** POSTs the editor's (last valid) document, or the default scenario, plus `extra`. */
  async start(extra = {}) {
    const ed = this.app.editor;
    const body = ed && ed.doc ? { document: ed.doc, label: ed.name, ...extra }
      : { scenario: this.app.info && this.app.info.default_scenario, ...extra };
    const r = await postJson(this.endpoint, body);
    if (!r.ok) {
      this.error(`${this.name}: ${errorList(r.body).map((e) => `${e.pointer || ''} ${e.message}`.trim()).join('; ')}`);
      return;
    }
    this.ids = runIds(r.body);
    this.error('');
    if (this.ids[0]) this.app.follow(this.ids[0]);
    this.invalidate();
  }
}
