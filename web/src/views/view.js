// Base of every view (cf. rosboard's Viewer): a root element, its own error line,
// and render(frame) called from the app's animation-frame loop only when the
// player or the run changed. An exception inside one view shows on that view's
// error line and never stops the others.
//
// A view is a panel of the page when its class declares where it goes:
//   static panel = { name: 'race', tab: 'Backend race' }   a tab of the side panel
//   static panel = { name: 'plots', area: 'plots' }        a grid area of the layout
// and it is listed in panels.js; main.js creates its root element (id = name for
// an area, `tab-<name>` for a tab) and calls, for every panel alike:
//   init(info)       once, with GET /api/info's answer (null without a server)
//   update(frame)    every animation frame while the root is shown
//   exports()        what the export panel offers of it ([{id, title, png?, csv?}])
// A view talks to the others only through what the app hands every view: the
// RunHub (runs, the scenario draft, named run selections) and the Player.
export class View {
  constructor(app, root, name = new.target.panel && new.target.panel.name) {
    this.app = app;
    this.root = root;
    this.name = name;
    this.errorEl = root.querySelector(`[data-error="${name}"]`);
    if (!this.errorEl) {
      this.errorEl = document.createElement('div');
      this.errorEl.className = 'error-line';
      this.errorEl.dataset.error = name;
      root.appendChild(this.errorEl);
    }
    this.drawnKey = null;
    this.errorText = '';
  }

  /** Sets (or clears, with '') the view's error line. */
  error(text) {
    if (text === this.errorText) return;
    this.errorText = text;
    this.errorEl.textContent = text;
  }

  /** A key that changes whenever what this view shows changes. */
  key(frame) {
    const run = frame.run;
    return `${run ? run.id : '-'}|${run ? run.version : 0}|${frame.index}|${frame.player.version}`;
  }

  update(frame) {
    const k = this.key(frame);
    if (k === this.drawnKey) return false;
    this.drawnKey = k;
    try {
      this.render(frame);
    } catch (e) {
      console.warn(`${this.name} view:`, e); // a view bug is shown, not thrown
      this.error(`${this.name}: ${e.message}`);
    }
    return true;
  }

  invalidate() {
    this.drawnKey = null;
  }

  /** Called once when the page starts (info: GET /api/info, or null). */
  async init() {}

  render() {}

  /** Exportable pictures and tables: [{id, title, png?: () => Promise<Blob>, csv?: () => string}]. */
  exports() {
    return [];
  }
}

export function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else if (k === 'dataset') Object.assign(e.dataset, v);
    else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
    else if (v === true) e.setAttribute(k, '');
    else if (v !== false && v !== null && v !== undefined) e.setAttribute(k, v);
  }
  for (const c of children.flat()) {
    if (c === null || c === undefined) continue;
    e.appendChild(typeof c === 'string' || typeof c === 'number' ? document.createTextNode(String(c)) : c);
  }
  return e;
}

/** Downloads `content` (string or Blob) as a file named `name`. */
export function download(name, content, type = 'application/json') {
  const blob = content instanceof Blob ? content : new Blob([content], { type });
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}
