// Aligns series sampled at different times onto one x column for uPlot (whose
// series share their x values). Times are snapped to a grid of step `ts` (the
// planner's t_s) so t = 0.1 * 3 and 0.30000000000000004 are the same point.

/**
 * series: [{t: ArrayLike<number>, y: ArrayLike<number>}]; returns
 * [xs, ys_0, ys_1, ...] with null where a series has no sample at that x.
 */
export function alignOnGrid(series, ts) {
  if (!(ts > 0)) throw new Error('alignOnGrid: the grid step must be positive');
  const keys = new Map(); // grid index -> row
  const idx = series.map((s) => {
    const out = new Array(s.t.length);
    for (let i = 0; i < s.t.length; ++i) {
      const t = s.t[i];
      out[i] = Number.isFinite(t) ? Math.round(t / ts) : null;
      if (out[i] !== null) keys.set(out[i], 0);
    }
    return out;
  });
  const sorted = [...keys.keys()].sort((a, b) => a - b);
  sorted.forEach((k, row) => keys.set(k, row));
  const xs = sorted.map((k) => Number((k * ts).toFixed(9)));
  const cols = series.map((s, j) => {
    const col = new Array(xs.length).fill(null);
    for (let i = 0; i < s.t.length; ++i) {
      const k = idx[j][i];
      const v = s.y[i];
      if (k !== null && Number.isFinite(v)) col[keys.get(k)] = v;
    }
    return col;
  });
  return [xs, ...cols];
}
