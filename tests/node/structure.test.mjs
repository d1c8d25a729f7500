// The house rules a newcomer relies on, checked so they stay true: no source
// file over 900 lines, no import cycles in the front end, and only the
// facade imports the generated wasm glue.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readdirSync, readFileSync, statSync } from 'node:fs';
import { dirname, join, relative, resolve } from 'node:path';

const root = new URL('../..', import.meta.url).pathname;
/** Generated files (the wasm glue, the stylesheet module). */
const generated = [/\/core\/pkg\//, /web\/src\/ui\/styles\.ts$/];

function* files(dir, ext) {
  for (const e of readdirSync(dir)) {
    const p = join(dir, e);
    if (e === 'node_modules' || e === 'target') continue;
    if (statSync(p).isDirectory()) yield* files(p, ext);
    else if (ext.some((x) => p.endsWith(x)) && !generated.some((g) => g.test(p))) yield p;
  }
}

test('no source file is over 900 lines (Rust, TypeScript, the scripts and tests)', () => {
  const dirs = [
    ['wasm-core/core/src', ['.rs']],
    ['wasm-core/core/benches', ['.rs']],
    ['wasm-core/bindings/src', ['.rs']],
    ['web/src', ['.ts']],
    ['tests', ['.mjs', '.ts']],
    ['scripts', ['.mjs']],
    ['bench', ['.mjs']],
    ['bin', ['.mjs']],
  ];
  const long = [];
  let n = 0;
  for (const [d, ext] of dirs)
    for (const f of files(join(root, d), ext)) {
      n++;
      const lines = readFileSync(f, 'utf8').split('\n').length - 1;
      if (lines > 900) long.push(`${relative(root, f)}: ${lines} lines`);
    }
  assert.ok(n > 100, `only ${n} files found`);
  assert.deepEqual(long, [], 'split these by responsibility');
});

/** The relative imports of a TypeScript module (static, dynamic, type-only and re-exports), as paths. */
function importsOf(file) {
  const text = readFileSync(file, 'utf8');
  const out = new Set();
  for (const m of text.matchAll(/(?:import|export)\s[^'"`;]*?from\s+['"](\.[^'"]+)['"]|import\(\s*['"](\.[^'"]+)['"]\s*\)/g)) {
    const spec = (m[1] ?? m[2]).replace(/\.js$/, '.ts');
    out.add(resolve(dirname(file), spec));
  }
  return [...out];
}

test('the front end has no import cycles (type-only imports included)', () => {
  const mods = [...files(join(root, 'web/src'), ['.ts'])];
  const known = new Set(mods);
  const graph = new Map(mods.map((f) => [f, importsOf(f).filter((g) => known.has(g))]));
  const state = new Map();
  const cycles = [];
  const visit = (f, path) => {
    state.set(f, 'open');
    for (const g of graph.get(f) ?? []) {
      if (state.get(g) === 'open') cycles.push([...path.slice(path.indexOf(g)), g].map((p) => relative(join(root, 'web/src'), p)).join(' → '));
      else if (!state.has(g)) visit(g, [...path, g]);
    }
    state.set(f, 'done');
  };
  for (const f of mods) if (!state.has(f)) visit(f, [f]);
  assert.ok(mods.length > 40);
  assert.deepEqual(cycles, []);
});

test('only the facade imports the generated wasm glue', () => {
  const users = [...files(join(root, 'web/src'), ['.ts'])].filter((f) => /from\s+['"][^'"]*\/pkg\/tuft_wasm/.test(readFileSync(f, 'utf8')) || /['"]\.\/pkg\/tuft_wasm/.test(readFileSync(f, 'utf8')));
  const rel = users.map((f) => relative(root, f));
  assert.ok(rel.length >= 1, 'the facade imports the glue');
  for (const f of rel) assert.match(f, /^web\/src\/core\/[a-z]+\.ts$/, `${f} imports the generated glue; go through the facade (web/src/core/tuft.ts)`);
});
