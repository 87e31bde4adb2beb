// World (metres, x east, y north) <-> screen (CSS pixels, y down) for the scene
// canvas: a uniform scale about a centre, pan, zoom about a point, follow a pose.

export class ViewTransform {
  constructor({ width = 800, height = 600, scale = 8, cx = 0, cy = 0 } = {}) {
    this.width = width;
    this.height = height;
    this.scale = scale; // px per metre
    this.cx = cx; // world point at the canvas centre
    this.cy = cy;
    this.minScale = 0.5;
    this.maxScale = 200;
  }

  resize(width, height) {
    this.width = width;
    this.height = height;
  }

  toScreen(x, y) {
    return [this.width / 2 + (x - this.cx) * this.scale, this.height / 2 - (y - this.cy) * this.scale];
  }

  toWorld(px, py) {
    return [this.cx + (px - this.width / 2) / this.scale, this.cy - (py - this.height / 2) / this.scale];
  }

  /** Moves the view by a screen-space drag of (dx, dy) pixels. */
  pan(dx, dy) {
    this.cx -= dx / this.scale;
    this.cy += dy / this.scale;
  }

  /** Multiplies the scale by factor keeping the world point under (px, py) fixed. */
  zoomAt(px, py, factor) {
    const [wx, wy] = this.toWorld(px, py);
    this.scale = Math.min(this.maxScale, Math.max(this.minScale, this.scale * factor));
    const [nx, ny] = this.toWorld(px, py);
    this.cx += wx - nx;
    this.cy += wy - ny;
  }

  /** Centres on (x, y), optionally ahead of it by lead metres along heading psi. */
  follow(x, y, psi = 0, lead = 0) {
    this.cx = x + lead * Math.cos(psi);
    this.cy = y + lead * Math.sin(psi);
  }

  /** Fits the axis-aligned box [x0, x1] x [y0, y1] with a margin in pixels. */
  fit(x0, y0, x1, y1, margin = 20) {
    const w = Math.max(1e-6, x1 - x0);
    const h = Math.max(1e-6, y1 - y0);
    const sx = (this.width - 2 * margin) / w;
    const sy = (this.height - 2 * margin) / h;
    this.scale = Math.min(this.maxScale, Math.max(this.minScale, Math.min(sx, sy)));
    this.cx = (x0 + x1) / 2;
    this.cy = (y0 + y1) / 2;
  }
}
