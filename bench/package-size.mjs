// node bench/package-size.mjs — the npm package's size: the tarball `npm pack`
// makes, the wasm core before and after wasm-opt (raw and gzip -9), and the
// library's JavaScript. Run after `npm run build`.
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, readdirSync, rmSync, statSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { gzipSync } from 'node:zlib';

const root = new URL('..', import.meta.url).pathname;
const kib = (n) => `${(n / 1024).toFixed(1)} KiB`;
const gz = (b) => gzipSync(b, { level: 9 }).length;

const [pack] = JSON.parse(execFileSync('npm', ['pack', '--dry-run', '--ignore-scripts', '--json'], { cwd: root, encoding: 'utf8' }));
const opt = readFileSync(join(root, 'build/lib/core/pkg/tuft_wasm_bg.wasm'));
// The reference: the same cargo output through wasm-bindgen without wasm-opt.
const tmp = mkdtempSync(join(tmpdir(), 'tuft-size-'));
execFileSync('wasm-bindgen', ['--target', 'web', '--out-dir', tmp, join(root, 'target/wasm32-unknown-unknown/release/tuft_wasm.wasm')]);
const raw = readFileSync(join(tmp, 'tuft_wasm_bg.wasm'));
rmSync(tmp, { recursive: true, force: true });
const js = (function walk(d) {
  return readdirSync(d).flatMap((n) => (statSync(join(d, n)).isDirectory() ? walk(join(d, n)) : n.endsWith('.js') ? [readFileSync(join(d, n))] : []));
})(join(root, 'build/lib'));
const jsBytes = Buffer.concat(js);

const rows = [
  ['npm tarball (gzip)', pack.size],
  ['npm package unpacked', pack.unpackedSize],
  ['files in the package', pack.entryCount],
  ['wasm, wasm-bindgen only', raw.length],
  ['wasm, after wasm-opt -O3', opt.length],
  ['wasm gzip -9, wasm-bindgen only', gz(raw)],
  ['wasm gzip -9, after wasm-opt -O3', gz(opt)],
  ['library JS (build/lib, all modules)', jsBytes.length],
  ['library JS gzip -9', gz(jsBytes)],
];
for (const [k, v] of rows) console.log(`${k.padEnd(38)} ${k.startsWith('files') ? v : `${v} B (${kib(v)})`}`);
console.log(`wasm-opt: ${(100 * (1 - opt.length / raw.length)).toFixed(1)} % smaller raw, ${(100 * (1 - gz(opt) / gz(raw))).toFixed(1)} % smaller gzip`);
