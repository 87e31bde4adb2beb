// The backend race's figures (docs/dashboard.md, "Backend race"): starts a real
// `dtmpc serve`, races a scenario through POST /api/race as the page does, waits
// for the run to finish, writes GET /api/runs/{id}/race to --json and prints the
// standings as a Markdown table (the numbers are the server's, nothing is
// computed here).
//   node web/bench/race_table.mjs [--scenario s_shape_two_groups] [--budget-mode iterations]
//        [--budget slsqp=2 --budget ceres=1 ...] [--json FILE]
import fs from 'node:fs';
import os from 'node:os';
import { startServer, api } from '../test/support/server.mjs';
import { fmt } from '../src/lib/format.js';

const a = process.argv.slice(2);
const opt = (n, d) => (a.includes(n) ? a[a.indexOf(n) + 1] : d);
const scenario = opt('--scenario', 's_shape_two_groups');
const mode = opt('--budget-mode', null);
const budgets = {};
a.forEach((v, i) => {
  if (v !== '--budget') return;
  const [name, s] = String(a[i + 1]).split('=');
  if (!name || !(Number(s) > 0)) throw new Error(`--budget NAME=SECONDS, got ${a[i + 1]}`);
  budgets[name] = Number(s);
});

const server = await startServer({ scenario, args: ['--no-autostart', '--realtime-factor', '0'] });
try {
  const body = { scenario, ...(mode ? { budget_mode: mode } : {}), ...(Object.keys(budgets).length ? { time_budget_s: budgets } : {}) };
  const r = await api(server.url, 'POST', '/api/race', body);
  if (r.status !== 201) throw new Error(`POST /api/race: ${r.status} ${r.text}`);
  const id = r.json.run_id;
  const t0 = Date.now();
  for (;;) {
    const run = await api(server.url, 'GET', `/api/runs/${id}`);
    if (!['running', 'paused'].includes(run.json.state)) {
      if (run.json.state !== 'finished') throw new Error(`race run ${id} ended ${run.json.state}: ${run.text}`);
      break;
    }
    await new Promise((res) => setTimeout(res, 1000));
  }
  const race = (await api(server.url, 'GET', `/api/runs/${id}/race`)).json;
  const out = { scenario, request: body, wall_s: (Date.now() - t0) / 1000, ...race };
  if (opt('--json', null)) fs.writeFileSync(opt('--json'), JSON.stringify(out, null, 1) + '\n');
  const n = race.replans.length;
  const rt = race.replans.length > 1 ? race.replans[1].realtime_budget_s : NaN;
  console.log(`race on ${scenario}: ${n} replans, reference ${race.reference}, budget mode ${mode || 'of the scenario'}, ` +
    `budgets ${JSON.stringify(budgets)}, real-time budget t_pin ${fmt(rt * 1e3, 0)} ms; ${os.cpus().length} cores, ` +
    `load average ${os.loadavg().map((v) => v.toFixed(1)).join(' ')}\n`);
  const families = Object.keys(race.standings[0].cost_by_family_mean);
  const head = ['backend', 'accepted', 'met t_pin', 'solve ms median / max', `both accepted with ${race.reference}`, 'mean J',
    `${race.reference}'s mean J (same replans)`, ...families.map((f) => `mean ${f}`), 'max violation',
    `distance to ${race.reference} m median / max`];
  console.log(`| ${head.join(' | ')} |\n|${head.map(() => '---').join('|')}|`);
  for (const s of race.standings) {
    console.log(`| ${[s.backend, `${s.accepted} / ${s.replans}`, `${s.met_budget} / ${s.replans}`,
      `${fmt(s.solve_ms_median, 1)} / ${fmt(s.solve_ms_max, 1)}`, String(s.common_replans), fmt(s.total_cost_mean, 3),
      fmt(s.reference_total_cost_mean, 3),
      ...families.map((f) => fmt(s.cost_by_family_mean[f], 3)), fmt(s.max_violation, 2),
      `${fmt(s.plan_distance_median_m, 3)} / ${fmt(s.plan_distance_max_m, 3)}`].join(' | ')} |`);
  }
} finally {
  await server.stop();
}
