// CSV export of columnar plot data (RFC 4180 quoting; empty cell for null/NaN).
export function toCsv(names, columns) {
  if (names.length !== columns.length) throw new Error('toCsv: one name per column');
  const n = columns.reduce((m, c) => Math.max(m, c.length), 0);
  const q = (s) => (/[",\n\r]/.test(s) ? `"${s.replace(/"/g, '""')}"` : s);
  const cell = (v) => (v === null || v === undefined || (typeof v === 'number' && !Number.isFinite(v)) ? '' : q(String(v)));
  const lines = [names.map((s) => q(String(s))).join(',')];
  for (let i = 0; i < n; ++i) lines.push(columns.map((c) => cell(c[i])).join(','));
  return lines.join('\n') + '\n';
}
