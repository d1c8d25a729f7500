// Generates the API reference (docs/api, Markdown) from the TypeScript with
// TypeDoc: `npm run docs`. `--check` regenerates into a temporary folder and
// fails if docs/api differs (the tests run it, so the reference stays current).
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, readdirSync, rmSync, statSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, relative } from 'node:path';

const root = new URL('..', import.meta.url).pathname;
const check = process.argv.includes('--check');
const out = check ? mkdtempSync(join(tmpdir(), 'tuft-api-')) : join(root, 'docs/api');
if (!check) rmSync(out, { recursive: true, force: true });
execFileSync(process.execPath, [join(root, 'node_modules/typedoc/bin/typedoc'), '--out', out], { cwd: root, stdio: 'inherit' });

function files(dir) {
  return readdirSync(dir).flatMap((n) => {
    const p = join(dir, n);
    return statSync(p).isDirectory() ? files(p) : [p];
  });
}

if (check) {
  const committed = join(root, 'docs/api');
  const a = new Map(files(out).map((f) => [relative(out, f), readFileSync(f, 'utf8')]));
  const b = new Map(files(committed).map((f) => [relative(committed, f), readFileSync(f, 'utf8')]));
  const stale = [...new Set([...a.keys(), ...b.keys()])].filter((k) => a.get(k) !== b.get(k)).sort();
  rmSync(out, { recursive: true, force: true });
  if (stale.length) {
    console.error(`docs/api is out of date (${stale.length} files differ: ${stale.slice(0, 5).join(', ')}${stale.length > 5 ? ', …' : ''}); run npm run docs`);
    process.exit(1);
  }
  console.log(`docs/api is current (${a.size} files)`);
}
