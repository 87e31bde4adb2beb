// Pure geometry for the scene: uncertainty ellipses, the ego's three circles, the
// visible region, point-in-shape tests for hit-testing (teaching mode, editor).

/** Quantile phi^-1(p) of the standard normal (Acklam's rational approximation,
 *  |rel. error| < 1.2e-9) — the quantile of eq:cumulative_distribution_func. */
export function normalQuantile(p) {
  if (!(p > 0 && p < 1)) throw new Error(`normalQuantile: p = ${p} is outside (0, 1)`);
  const a = [-3.969683028665376e1, 2.209460984245205e2, -2.759285104469687e2, 1.38357751867269e2,
    -3.066479806614716e1, 2.506628277459239];
  const b = [-5.447609879822406e1, 1.615858368580409e2, -1.556989798598866e2, 6.680131188771972e1,
    -1.328068155288572e1];
  const c = [-7.784894002430293e-3, -3.223964580411365e-1, -2.400758277161838, -2.549732539343734,
    4.374664141464968, 2.938163982698783];
  const d = [7.784695709041462e-3, 3.224671290700398e-1, 2.445134137142996, 3.754408661907416];
  const plow = 0.02425;
  if (p < plow) {
    const q = Math.sqrt(-2 * Math.log(p));
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
      ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  if (p > 1 - plow) return -normalQuantile(1 - p);
  const q = p - 0.5;
  const r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
    (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
}

/** Principal axes of a 2x2 covariance [[xx, xy], [xy, yy]] scaled by `scale`:
 *  {a, b, angle} with a >= b the semi-axes (m) and angle of a (rad). Throws on a
 *  matrix that is not symmetric positive semi-definite. */
export function covarianceEllipse(cov, scale = 1) {
  const [[xx, xy], [yx, yy]] = cov;
  if (![xx, xy, yx, yy].every(Number.isFinite)) throw new Error('covariance has a non-finite entry');
  if (Math.abs(xy - yx) > 1e-9 * (1 + Math.abs(xy))) throw new Error('covariance is not symmetric');
  const mean = (xx + yy) / 2;
  const diff = (xx - yy) / 2;
  const r = Math.hypot(diff, xy);
  const l1 = mean + r;
  const l2 = mean - r;
  if (l2 < -1e-12 * (1 + Math.abs(l1))) throw new Error('covariance is not positive semi-definite');
  const angle = 0.5 * Math.atan2(2 * xy, xx - yy);
  return { a: scale * Math.sqrt(Math.max(0, l1)), b: scale * Math.sqrt(Math.max(0, l2)), angle };
}

/** Accepts [[xx, xy], [xy, yy]], [xx, xy, yy] or {xx, xy, yy}; returns the matrix form. */
export function readCovariance(c) {
  if (Array.isArray(c) && c.length === 2 && Array.isArray(c[0])) return c;
  if (Array.isArray(c) && c.length === 3) return [[c[0], c[1]], [c[1], c[2]]];
  if (Array.isArray(c) && c.length === 4) return [[c[0], c[1]], [c[2], c[3]]];
  if (c && typeof c === 'object' && 'xx' in c) return [[c.xx, c.xy], [c.xy, c.yy]];
  throw new Error('unrecognised covariance layout');
}

/** Centres of the ego's covering circles for pose (x, y, psi) and longitudinal
 *  offsets (m from the reference point) — the k = 1..3 of eq:collision_ellipse. */
export function egoCircleCentres(x, y, psi, offsets) {
  const c = Math.cos(psi);
  const s = Math.sin(psi);
  return offsets.map((o) => [x + o * c, y + o * s]);
}

/** Three equal circles covering a length x width rectangle centred on the
 *  reference point: the same construction as EgoCircles::covering in C++. */
export function coveringCircles(length, width) {
  const seg = length / 3;
  const radius = Math.hypot(seg / 2, width / 2);
  return { offsets: [-seg, 0, seg], radius };
}

/** Corners of a box of length x width at pose (x, y, psi), centred. */
export function boxCorners(x, y, psi, length, width) {
  const c = Math.cos(psi);
  const s = Math.sin(psi);
  const hl = length / 2;
  const hw = width / 2;
  return [[hl, hw], [-hl, hw], [-hl, -hw], [hl, -hw]].map(([u, v]) => [x + u * c - v * s, y + u * s + v * c]);
}

export function pointInPolygon(px, py, poly) {
  let inside = false;
  for (let i = 0, j = poly.length - 1; i < poly.length; j = i++) {
    const [xi, yi] = poly[i];
    const [xj, yj] = poly[j];
    if (yi > py !== yj > py && px < ((xj - xi) * (py - yi)) / (yj - yi) + xi) inside = !inside;
  }
  return inside;
}

/** Normalised ellipse distance sqrt((u/a)^2 + (v/b)^2) of (px, py) from an
 *  ellipse (cx, cy, a, b, angle): < 1 inside (the D of eq:collision_ellipse). */
export function ellipseDistance(px, py, e) {
  const c = Math.cos(e.angle);
  const s = Math.sin(e.angle);
  const dx = px - e.x;
  const dy = py - e.y;
  const u = dx * c + dy * s;
  const v = -dx * s + dy * c;
  return Math.hypot(u / Math.max(e.a, 1e-9), v / Math.max(e.b, 1e-9));
}

export function distanceToSegment(px, py, ax, ay, bx, by) {
  const dx = bx - ax;
  const dy = by - ay;
  const len2 = dx * dx + dy * dy;
  let t = len2 > 0 ? ((px - ax) * dx + (py - ay) * dy) / len2 : 0;
  t = Math.min(1, Math.max(0, t));
  return Math.hypot(px - (ax + t * dx), py - (ay + t * dy));
}

/** Smallest distance from (px, py) to a polyline given as parallel x/y arrays. */
export function distanceToPolyline(px, py, xs, ys) {
  let best = Infinity;
  for (let i = 0; i + 1 < xs.length; ++i) {
    best = Math.min(best, distanceToSegment(px, py, xs[i], ys[i], xs[i + 1], ys[i + 1]));
  }
  if (xs.length === 1) best = Math.hypot(px - xs[0], py - ys[0]);
  return best;
}

/** Ray parameter t >= 0 where origin + t * dir hits segment [a, b], or Infinity. */
function raySegment(ox, oy, dx, dy, ax, ay, bx, by) {
  const ex = bx - ax;
  const ey = by - ay;
  const den = dx * ey - dy * ex;
  if (Math.abs(den) < 1e-12) return Infinity;
  const t = ((ax - ox) * ey - (ay - oy) * ex) / den;
  const u = ((ax - ox) * dy - (ay - oy) * dx) / den;
  return t >= 0 && u >= 0 && u <= 1 ? t : Infinity;
}

/** The region visible from (ox, oy) within `range` metres, occluded by polygons:
 *  a ray-cast polygon with `rays` rays (the page's drawing of what the simulated
 *  sensor sees; the planner's own visible distance is visible_until_s_m). */
export function visibilityPolygon(ox, oy, range, occluders, rays = 360) {
  const out = [];
  for (let k = 0; k < rays; ++k) {
    const ang = (2 * Math.PI * k) / rays;
    const dx = Math.cos(ang);
    const dy = Math.sin(ang);
    let t = range;
    for (const poly of occluders) {
      for (let i = 0, j = poly.length - 1; i < poly.length; j = i++) {
        t = Math.min(t, raySegment(ox, oy, dx, dy, poly[j][0], poly[j][1], poly[i][0], poly[i][1]));
      }
    }
    out.push([ox + t * dx, oy + t * dy]);
  }
  return out;
}
