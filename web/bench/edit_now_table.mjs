// The table of docs/dashboard.md "Edits from the current instant" from a render
// benchmark result (render_bench.mjs --only now --json FILE): per stage of an edit
// applied from the current instant, median and p95 over the edits, in ms.
//   node web/bench/edit_now_table.mjs docs/data/edit_now_bench.json
import fs from 'node:fs';
import { summarize } from './edit_stages.mjs';

const file = process.argv[2];
if (!file) {
  console.error('usage: node web/bench/edit_now_table.mjs RESULT.json');
  process.exit(2);
}
const rows = JSON.parse(fs.readFileSync(file, 'utf8')).edit_now;
if (!Array.isArray(rows) || rows.length === 0) {
  console.error(`${file}: no "edit_now" rows (run render_bench.mjs --only now --json ${file})`);
  process.exit(1);
}
const f = (v) => (Number.isFinite(v) ? v.toFixed(1) : '—');
const line = (label, get, note = '') => {
  const s = summarize(rows, get);
  return `| ${label} | ${f(s.median)} | ${f(s.p95)} | ${note} |`;
};
const kept = rows.filter((r) => r.warm_start_kept).length;
const out = [
  `${rows.length} edits, the warm start kept in ${kept}.`,
  '',
  '| stage | median [ms] | p95 [ms] | |',
  '|---|---|---|---|',
  line('**edit → the replan after it drawn**', (r) => r.ms, 'target ≤ 100 ms median'),
  line('server: POST sent → that replan serialized', (r) => r.server_ms),
  line('page: the rest', (r) => r.page_ms),
  line('change → POST sent', (r) => r.stages.to_post, 'page'),
  line('POST round trip (validate, patch, queue)', (r) => r.stages.post, 'server'),
  line('POST sent → edit applied at the boundary', (r) => r.stages.to_applied, 'server: waits for a solve in progress'),
  line('the replan (setup + solve, warm start)', (r) => r.stages.replan, 'server'),
  line('→ its record serialized (beyond setup + solve)', (r) => r.stages.to_emitted, 'server'),
  line('→ parsed by the page\'s event worker', (r) => r.stages.to_worker, 'network, worker'),
  line('→ the RunHub (main thread)', (r) => r.stages.to_main, 'page'),
  line('→ the scene drawn', (r) => r.stages.to_drawn, 'page'),
  line('→ that frame painted', (r) => r.stages.to_painted, 'page'),
  line('iterations of that replan', (r) => r.iterations),
];
console.log(out.join('\n'));
