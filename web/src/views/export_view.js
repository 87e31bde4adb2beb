// Export: the run (JSON, byte-identical to `dtmpc run --out`: the server's
// GET /api/runs/{id}/log, or the opened file as read), the scene (PNG), and each
// plot (PNG, CSV; also from the buttons in every plot's title).
import { View, el, download } from './view.js';

export class ExportView extends View {
  constructor(app, root) {
    super(app, root, 'export');
    this.list = el('div');
    root.append(
      el('div', { class: 'row' },
        el('button', { type: 'button', 'data-testid': 'export-run', onclick: () => this.exportRun() }, 'run log (JSON)'),
        el('button', { type: 'button', 'data-testid': 'export-scene', onclick: () => this.exportScene() }, 'scene (PNG)')),
      el('h4', {}, 'plots'), this.list);
  }

  key() {
    return 'static';
  }

  render() {
    const charts = this.app.plots.charts;
    this.list.replaceChildren(...Object.values(charts).map((c) => el('div', { class: 'row' }, c.title,
      el('button', { type: 'button', onclick: () => c.exportPng() }, 'PNG'),
      el('button', { type: 'button', 'data-export-csv': c.id, onclick: () => c.exportCsv() }, 'CSV'))));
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

  exportScene() {
    this.app.scene.canvas.toBlob((b) => download('scene.png', b, 'image/png'));
  }
}
