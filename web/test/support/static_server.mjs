// A tiny static file server for tests and development without `dtmpc serve`:
// serves web/dist/ and, under /logs/, the files of --logs DIR. Loopback only;
// stops by itself after --max-s seconds (default 600).
//   node test/support/static_server.mjs [--port 0] [--logs DIR] [--max-s 600]
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const dist = path.resolve(here, '../../dist');
const TYPES = { '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css', '.json': 'application/json', '.png': 'image/png' };

export function startStaticServer({ port = 0, logs = null } = {}) {
  const server = http.createServer((req, res) => {
    const url = new URL(req.url, 'http://127.0.0.1');
    let root = dist;
    let rel = decodeURIComponent(url.pathname);
    if (logs && rel.startsWith('/logs/')) {
      root = logs;
      rel = rel.slice(5);
    }
    if (rel === '/') rel = '/index.html';
    const file = path.resolve(root, '.' + rel);
    if (!file.startsWith(root + path.sep) || !fs.existsSync(file) || !fs.statSync(file).isFile()) {
      res.writeHead(404, { 'Content-Type': 'text/plain' });
      res.end('not found');
      return;
    }
    res.writeHead(200, { 'Content-Type': TYPES[path.extname(file)] || 'application/octet-stream', 'Cache-Control': 'no-store' });
    fs.createReadStream(file).pipe(res);
  });
  return new Promise((resolve) => server.listen(port, '127.0.0.1', () => resolve(server)));
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const a = process.argv.slice(2);
  const opt = (n, d) => (a.includes(n) ? a[a.indexOf(n) + 1] : d);
  const logs = opt('--logs', null);
  const server = await startStaticServer({ port: Number(opt('--port', 0)), logs: logs && path.resolve(logs) });
  console.log(`http://127.0.0.1:${server.address().port}/`);
  setTimeout(() => server.close(() => process.exit(0)), Number(opt('--max-s', 600)) * 1000).unref();
}
