// Route centerline as a polyline with arc length: the page-side stand-in for the
// route's Frenet transforms (paper eq:frenet2cartesian and eq:cartesian2frenet).
// Exact only on the polyline the server sends (world.routes[*].centerline_m); the
// planner's own route is the smooth one, so values agree to the sampling step.

/** A polyline [[x, y], ...] in metres with cumulative arc length s (m). */
export class Polyline {
  constructor(points) {
    if (!Array.isArray(points) || points.length < 2) {
      throw new Error('a route centerline needs at least 2 points');
    }
    this.x = Float64Array.from(points, (p) => p[0]);
    this.y = Float64Array.from(points, (p) => p[1]);
    this.s = new Float64Array(points.length);
    for (let i = 1; i < points.length; ++i) {
      this.s[i] = this.s[i - 1] + Math.hypot(this.x[i] - this.x[i - 1], this.y[i] - this.y[i - 1]);
    }
  }

  get length() {
    return this.s[this.s.length - 1];
  }

  /** Index i of the segment [i, i+1] that holds arc length s (clamped). */
  segmentAt(s) {
    const n = this.s.length;
    if (s <= 0) return 0;
    if (s >= this.s[n - 1]) return n - 2;
    let lo = 0;
    let hi = n - 1;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (this.s[mid] <= s) lo = mid;
      else hi = mid;
    }
    return lo;
  }

  /** eq:frenet2cartesian on the polyline: (s, d) -> {x, y, psi}; d > 0 is left. */
  toCartesian(s, d = 0) {
    const i = this.segmentAt(s);
    const ds = this.s[i + 1] - this.s[i];
    const t = ds > 0 ? (s - this.s[i]) / ds : 0;
    const dx = this.x[i + 1] - this.x[i];
    const dy = this.y[i + 1] - this.y[i];
    const psi = Math.atan2(dy, dx);
    const px = this.x[i] + t * dx;
    const py = this.y[i] + t * dy;
    return { x: px - d * Math.sin(psi), y: py + d * Math.cos(psi), psi };
  }

  /** eq:cartesian2frenet on the polyline: nearest point, {s, d} (d > 0 left). */
  toFrenet(x, y) {
    let best = { dist2: Infinity, s: 0, d: 0 };
    for (let i = 0; i + 1 < this.s.length; ++i) {
      const dx = this.x[i + 1] - this.x[i];
      const dy = this.y[i + 1] - this.y[i];
      const len2 = dx * dx + dy * dy;
      let t = len2 > 0 ? ((x - this.x[i]) * dx + (y - this.y[i]) * dy) / len2 : 0;
      t = Math.min(1, Math.max(0, t));
      const px = this.x[i] + t * dx;
      const py = this.y[i] + t * dy;
      const dist2 = (x - px) ** 2 + (y - py) ** 2;
      if (dist2 < best.dist2) {
        const len = Math.sqrt(len2);
        const cross = len > 0 ? (dx * (y - this.y[i]) - dy * (x - this.x[i])) / len : 0;
        best = { dist2, s: this.s[i] + t * len, d: cross };
      }
    }
    return { s: best.s, d: best.d };
  }

  /** Left and right lane borders at +-halfWidth as two point arrays. */
  borders(halfWidth) {
    const left = [];
    const right = [];
    for (let i = 0; i < this.s.length; ++i) {
      // vertex normal: average of the adjacent segment directions
      const a = Math.max(0, i - 1);
      const b = Math.min(this.s.length - 1, i + 1);
      const psi = Math.atan2(this.y[b] - this.y[a], this.x[b] - this.x[a]);
      const nx = -Math.sin(psi);
      const ny = Math.cos(psi);
      left.push([this.x[i] + halfWidth * nx, this.y[i] + halfWidth * ny]);
      right.push([this.x[i] - halfWidth * nx, this.y[i] - halfWidth * ny]);
    }
    return { left, right };
  }
}
