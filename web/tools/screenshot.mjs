// Regenerates the README's dashboard screenshot (docs/figures/dashboard.png):
// a real `dtmpc serve` on the default scenario, headless Debian chromium, the
// page at replan 0, where the phantom is still unresolved (two branches), in
// teaching mode with the pointer on the phantom.
//   node web/tools/screenshot.mjs [--out docs/figures/dashboard.png] [--replan 1]
import path from 'node:path';
import { launch, newPage } from '../test/support/browser.mjs';
import { startServer, REPO } from '../test/support/server.mjs';

const a = process.argv.slice(2);
const opt = (n, d) => (a.includes(n) ? a[a.indexOf(n) + 1] : d);
const out = path.resolve(opt('--out', path.join(REPO, 'docs/figures/dashboard.png')));
const replan = Number(opt('--replan', '0'));

const server = await startServer({ scenario: 'phantom_cleared', args: ['--realtime-factor', '0'] });
const browser = await launch({ width: 1440, height: 1020 });
try {
  const page = await newPage(browser.context);
  await page.goto(server.url);
  await page.waitForFunction(() => { const r = window.dtmpc.player.run; return r && r.state === 'finished'; }, null, { timeout: 120000 });
  await page.evaluate((k) => { window.dtmpc.player.seek(k); window.dtmpc.views.scene.tf.scale = 16; }, replan);
  await page.locator('#tabs button[data-tab=teach]').click();
  await page.locator('#teach-mode').check();
  await page.waitForTimeout(500);
  // hover the first perceived object: the tooltip names its equation
  const at = await page.evaluate(() => {
    const a = window.dtmpc;
    const o = a.player.record.objects[0];
    if (!o) return null;
    // beside the branches that pass through it, inside its occupancy ellipse
    const [x, y] = a.scene.tf.toScreen(o.x - 0.5, o.y + o.width / 2 + 0.4);
    const r = a.scene.canvas.getBoundingClientRect();
    return [r.left + x, r.top + y];
  });
  if (at) await page.mouse.move(at[0], at[1]);
  await page.waitForTimeout(500);
  await page.screenshot({ path: out, fullPage: false });
  if (page.problems.length) throw new Error(page.problems.join('\n'));
  console.log(`screenshot: ${path.relative(process.cwd(), out)} (replan ${replan} of ${server.url})`);
} finally {
  await browser.close();
  await server.stop();
}
