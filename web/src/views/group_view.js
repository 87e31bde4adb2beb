// Base of the views that start a group of runs on the scenario draft's last
// valid document (DT vs conventional, backend race) and show them side by side.
// The group's run ids are a named selection of the RunHub (the view's name), so
// other panels (the scene's overlay of the compared runs) read them from there.
import { View } from './view.js';
import { postJson, errorList, runIds } from '../lib/api.js';

export class GroupView extends View {
  constructor(app, root, endpoint) {
    super(app, root);
    this.endpoint = endpoint;
  }

  /** The run ids of the group this view started last (the server's order). */
  get ids() {
    return this.app.hub.selection(this.name);
  }

  key(frame) {
    return this.ids.map((id) => { const r = this.app.hub.get(id); return r ? `${r.version}` : '-'; }).join('|') +
      `|${frame.index}|${frame.run ? frame.run.id : ''}`;
  }

  /** The runs of the group the page has (in the server's order). */
  runs() {
    return this.ids.map((id) => this.app.hub.get(id)).filter(Boolean);
  }

  /** POSTs the draft's last valid document, or the default scenario, plus `extra`. */
  async start(extra = {}) {
    const d = this.app.hub.draft;
    const body = d.doc ? { document: d.doc, label: d.name, ...extra }
      : { scenario: this.app.info && this.app.info.default_scenario, ...extra };
    const r = await postJson(this.endpoint, body);
    if (!r.ok) {
      this.error(`${this.name}: ${errorList(r.body).map((e) => `${e.pointer || ''} ${e.message}`.trim()).join('; ')}`);
      return;
    }
    this.app.hub.select(this.name, runIds(r.body));
    this.error('');
    if (this.ids[0]) this.app.follow(this.ids[0]);
    this.invalidate();
  }
}
