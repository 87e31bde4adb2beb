// Starts a real `dtmpc serve --port 0` for browser tests, benchmarks and the
// screenshot; reads the URL it prints; stops it by pid (SIGTERM, then SIGKILL).
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
export const REPO = path.resolve(here, '../../..');

/** The dtmpc binary: $DTMPC_BIN, else build/ci or build/release of the tree. */
export function dtmpcBinary() {
  const candidates = [process.env.DTMPC_BIN, path.join(REPO, 'build/ci/src/dtmpc'), path.join(REPO, 'build/release/src/dtmpc')];
  for (const c of candidates) if (c && fs.existsSync(c)) return c;
  throw new Error('dtmpc binary not found: build it (cmake --build --preset ci) or set DTMPC_BIN');
}

export async function startServer({ scenario = 'phantom_cleared', args = [], timeoutMs = 60000, webDir = path.join(REPO, 'web/dist') } = {}) {
  const bin = dtmpcBinary();
  const dist = path.join(webDir, 'index.html');
  if (!fs.existsSync(dist)) throw new Error(`${webDir} is not built: run \`node build.mjs\` in web/ (or cmake --build)`);
  const scenarioDir = fs.mkdtempSync(path.join(os.tmpdir(), 'dtmpc-user-scenarios-'));
  const child = spawn(bin, ['serve', scenario, '--port', '0', '--scenario-dir', scenarioDir,
    '--web-dir', webDir, ...args], { cwd: REPO, stdio: ['ignore', 'pipe', 'pipe'] });
  let out = '';
  let err = '';
  child.stderr.on('data', (d) => { err += d; });
  const url = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`dtmpc serve printed no URL in ${timeoutMs} ms:\n${out}\n${err}`)), timeoutMs);
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/http:\/\/127\.0\.0\.1:(\d+)\//);
      if (m) {
        clearTimeout(timer);
        resolve(m[0]);
      }
    });
    child.on('exit', (code) => {
      clearTimeout(timer);
      reject(new Error(`dtmpc serve exited with ${code}:\n${out}\n${err}`));
    });
  });
  const stop = async () => {
    if (child.exitCode !== null) return child.exitCode;
    const exited = new Promise((r) => child.once('exit', (code) => r(code)));
    process.kill(child.pid, 'SIGTERM');
    const t = setTimeout(() => { try { process.kill(child.pid, 'SIGKILL'); } catch {} }, 5000);
    const code = await exited;
    clearTimeout(t);
    fs.rmSync(scenarioDir, { recursive: true, force: true });
    return code;
  };
  return { url, bin, scenarioDir, child, stop, output: () => out + err };
}

/** JSON request from Node (same rules as the page: JSON content type on POST). */
export async function api(base, method, p, body) {
  const init = { method, headers: { Accept: 'application/json' } };
  if (body !== undefined) {
    init.headers['Content-Type'] = 'application/json';
    init.headers.Origin = base.replace(/\/$/, '');
    init.body = JSON.stringify(body);
  }
  const res = await fetch(new URL(p, base), init);
  const text = await res.text();
  let json = null;
  try { json = JSON.parse(text); } catch {}
  return { status: res.status, json, text };
}
