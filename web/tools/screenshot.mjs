// Regenerates the README's dashboard screenshot (docs/figures/dashboard.png):
// a real `dtmpc serve` on the default scenario, headless Debian chromium, the
// page at the replan where the phantom is still unresolved (two branches).
//   node web/tools/screenshot.mjs [--out docs/figures/dashboard.png] [--replan 1]
import path from 'node:path';
import { launch, newPage } from '../test/support/browser.mjs';
import { startServer, REPO } from '../test/support/server.mjs';

const a = process.argv.slice(2);
const opt = (n, d) => (a.includes(n) ? a[a.indexOf(n) + 1] : d);
const out = path.resolve(opt('--out', path.join(REPO, 'docs/figures/dashboard.png')));
const replan = Number(opt('--replan', '1'));

const server = await startServer({ scenario: 'phantom_cleared', args: ['--realtime-factor', '0'] });
const browser = await launch({ width: 1440, height: 1020 });
try {
  const page = await newPage(browser.context);
  await page.goto(server.url);
  await page.waitForFunction(() => { const r = window.dtmpc.player.run; return r && r.state === 'finished'; }, null, { timeout: 120000 });
  await page.evaluate((k) => window.dtmpc.player.seek(k), replan);
  await page.locator('#tabs button[data-tab=teach]').click();
  await page.waitForTimeout(800);
  await page.screenshot({ path: out, fullPage: false });
  if (page.problems.length) throw new Error(page.problems.join('\n'));
  console.log(`screenshot: ${path.relative(process.cwd(), out)} (replan ${replan} of ${server.url})`);
} finally {
  await browser.close();
  await server.stop();
}
