// Web build (Node built-ins only): copies the page's sources from src/ and the
// vendored npm files (uPlot's ES module and CSS, with their licence) into dist/,
// which is what `dtmpc serve` delivers. Writes to a temporary directory first
// and renames it into place, so a failed build never leaves a half dist/.
//   node build.mjs [--out DIR]
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const args = process.argv.slice(2);
const outArg = args.indexOf('--out');
const out = path.resolve(outArg >= 0 ? args[outArg + 1] : path.join(here, 'dist'));
const src = path.join(here, 'src');
const vendor = [
  ['node_modules/uplot/dist/uPlot.esm.js', 'vendor/uPlot.esm.js'],
  ['node_modules/uplot/dist/uPlot.min.css', 'vendor/uPlot.min.css'],
  ['node_modules/uplot/LICENSE', 'vendor/uPlot.LICENSE'],
];

function fail(msg) {
  console.error(`web build: ${msg}`);
  process.exit(1);
}

function copyTree(from, to) {
  fs.mkdirSync(to, { recursive: true });
  for (const e of fs.readdirSync(from, { withFileTypes: true })) {
    const a = path.join(from, e.name);
    const b = path.join(to, e.name);
    if (e.isDirectory()) copyTree(a, b);
    else if (e.isFile()) fs.copyFileSync(a, b);
  }
}

for (const [from] of vendor) {
  if (!fs.existsSync(path.join(here, from))) {
    fail(`${from} is missing: run \`npm ci\` in web/ (scripts/install-deps.sh installs nodejs and npm)`);
  }
}
const tmp = `${out}.tmp-${process.pid}`;
fs.rmSync(tmp, { recursive: true, force: true });
copyTree(src, tmp);
for (const [from, to] of vendor) {
  fs.mkdirSync(path.dirname(path.join(tmp, to)), { recursive: true });
  fs.copyFileSync(path.join(here, from), path.join(tmp, to));
}
const files = [];
(function list(d, rel) {
  for (const e of fs.readdirSync(d, { withFileTypes: true })) {
    if (e.isDirectory()) list(path.join(d, e.name), `${rel}${e.name}/`);
    else files.push(`${rel}${e.name}`);
  }
})(tmp, '');
const pkg = JSON.parse(fs.readFileSync(path.join(here, 'package.json'), 'utf8'));
fs.writeFileSync(path.join(tmp, 'build-info.json'),
  JSON.stringify({ name: pkg.name, version: pkg.version, files: files.sort() }, null, 1) + '\n');
fs.rmSync(out, { recursive: true, force: true });
fs.renameSync(tmp, out);
console.log(`web build: ${files.length + 1} files in ${path.relative(process.cwd(), out) || out}`);
