// Pointer input of the scene: wheel zoom, drag to pan, drag editor handles
// (edit mode), and the teaching-mode tooltip (the topmost drawn element under the
// pointer names its equation and value).

export function bindSceneInput(view) {
  const cv = view.canvas;
  const pos = (ev) => {
    const r = cv.getBoundingClientRect();
    return [ev.clientX - r.left, ev.clientY - r.top];
  };
  cv.addEventListener('wheel', (ev) => {
    ev.preventDefault();
    const [x, y] = pos(ev);
    view.tf.zoomAt(x, y, Math.exp(-ev.deltaY * 0.0015));
    view.invalidate();
  }, { passive: false });
  cv.addEventListener('pointerdown', (ev) => {
    const [x, y] = pos(ev);
    const [wx, wy] = view.tf.toWorld(x, y);
    let handle = null;
    if (view.editMode.checked) {
      handle = view.editHandles().find((h) => {
        const [hx, hy] = view.tf.toScreen(h.x, h.y);
        return h.kind !== 'ego' && Math.hypot(hx - x, hy - y) < 10;
      });
    }
    view.drag = { x, y, wx, wy, handle };
    cv.setPointerCapture(ev.pointerId);
  });
  cv.addEventListener('pointermove', (ev) => {
    const [x, y] = pos(ev);
    if (view.drag) {
      if (view.drag.handle) {
        const [wx, wy] = view.tf.toWorld(x, y);
        view.app.hub.draft.drag(view.drag.handle, wx, wy, 'move');
      } else {
        view.follow.checked = false;
        view.tf.pan(x - view.drag.x, y - view.drag.y);
        view.drag.x = x;
        view.drag.y = y;
      }
      view.invalidate();
      return;
    }
    showTooltip(view, x, y);
  });
  const end = (ev) => {
    if (view.drag && view.drag.handle) {
      const [x, y] = pos(ev);
      const [wx, wy] = view.tf.toWorld(x, y);
      view.app.hub.draft.drag(view.drag.handle, wx, wy, 'end');
    }
    view.drag = null;
  };
  cv.addEventListener('pointerup', end);
  cv.addEventListener('pointercancel', end);
  cv.addEventListener('pointerleave', () => { view.tooltip.hidden = true; });
}

/** Teaching mode: the topmost element under the pointer names its equation. */
export function showTooltip(view, x, y) {
  if (!view.teach.checked) {
    view.tooltip.hidden = true;
    return;
  }
  const [wx, wy] = view.tf.toWorld(x, y);
  let found = null;
  for (let i = view.hits.length - 1; i >= 0; --i) {
    if (view.hits[i].test(wx, wy)) { found = view.hits[i]; break; }
  }
  if (!found) {
    view.tooltip.hidden = true;
    return;
  }
  view.tooltip.innerHTML = '';
  const b = document.createElement('b');
  b.textContent = found.eq.label;
  view.tooltip.append(b, ` — ${found.eq.name}`, document.createElement('br'), found.eq.formula,
    document.createElement('br'), found.value);
  view.tooltip.dataset.label = found.eq.label;
  view.tooltip.hidden = false;
  view.tooltip.style.left = `${Math.min(x + 14, view.canvas.clientWidth - 360)}px`;
  view.tooltip.style.top = `${y + 14}px`;
}
