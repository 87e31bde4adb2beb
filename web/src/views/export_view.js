// Export: the run (JSON, byte-identical to `dtmpc run --out`: the server's
// GET /api/runs/{id}/log, or the opened file as read), and whatever every other
// panel offers in exports() — the scene as PNG, each plot as PNG and CSV (also
// from the buttons in every plot's title).
import { View, el, download } from './view.js';

export class ExportView extends View {
  static panel = { name: 'export', tab: 'Export' };

  constructor(app, root) {
    super(app, root);
    this.list = el('div');
    root.append(
      el('div', { class: 'row' },
        el('button', { type: 'button', 'data-testid': 'export-run', onclick: () => this.exportRun() }, 'run log (JSON)')),
      el('h4', {}, 'pictures and tables'), this.list);
  }

  key() {
    return 'static';
  }

  render() {
    this.list.replaceChildren(...this.app.exports().map((x) => el('div', { class: 'row' }, x.title,
      x.png ? el('button', { type: 'button', 'data-export-png': x.id, onclick: () => this.save(`${x.id}.png`, x.png) }, 'PNG') : null,
      x.csv ? el('button', { type: 'button', 'data-export-csv': x.id, onclick: () => this.save(`${x.id}.csv`, x.csv, 'text/csv') }, 'CSV') : null)));
  }

  async save(name, make, type) {
    try {
      const content = await make();
      if (content === null || content === undefined) throw new Error(`${name}: nothing drawn yet`);
      download(name, content, type);
      this.error('');
    } catch (e) {
      this.error(e.message);
    }
  }

  /** The run log text, exactly as the server or the file gave it. */
  async runLogText(run) {
    if (run.logText) return run.logText;
    const r = await fetch(`/api/runs/${encodeURIComponent(run.id)}/log`);
    if (!r.ok) throw new Error(`GET /api/runs/${run.id}/log: HTTP ${r.status}`);
    return r.text();
  }

  async exportRun() {
    const run = this.app.player.run;
    if (!run) return;
    try {
      const text = await this.runLogText(run);
      download(`${run.scenario || 'run'}-${run.planner || ''}-${run.id}.json`.replace(/[^\w.-]+/g, '_'), text);
      this.error('');
    } catch (e) {
      this.error(e.message);
    }
  }
}
