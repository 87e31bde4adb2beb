// One colour per maneuver (stable by name), shared by the scene and the plots.
const PALETTE = ['#1e88e5', '#e53935', '#43a047', '#fb8c00', '#8e24aa', '#00897b', '#6d4c41'];
const KNOWN = { brake: 0, yield: 0, stop: 0, go: 1, continue: 1, pass: 1, swerve: 2 };
const assigned = new Map();

export function maneuverColor(name) {
  if (!assigned.has(name)) {
    const used = new Set(assigned.values());
    let i = KNOWN[name];
    if (i === undefined || used.has(i)) {
      i = 0;
      while (used.has(i) && i < PALETTE.length - 1) i += 1;
    }
    assigned.set(name, i);
  }
  return PALETTE[assigned.get(name) % PALETTE.length];
}

/** '#rrggbb' + alpha (0..1) -> 'rgba(r,g,b,a)'. */
export function withAlpha(hex, alpha) {
  const n = parseInt(hex.slice(1), 16);
  return `rgba(${(n >> 16) & 255},${(n >> 8) & 255},${n & 255},${alpha.toFixed(3)})`;
}

export const SERIES_COLORS = PALETTE;
