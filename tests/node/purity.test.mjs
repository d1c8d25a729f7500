// The core's algorithm crate never depends on or imports wasm-bindgen.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readdirSync, readFileSync, statSync } from 'node:fs';
import { join } from 'node:path';

const root = new URL('../..', import.meta.url).pathname;

function* rustFiles(dir) {
  for (const e of readdirSync(dir)) {
    const p = join(dir, e);
    if (statSync(p).isDirectory()) yield* rustFiles(p);
    else if (p.endsWith('.rs')) yield p;
  }
}

test('tuft-core has no wasm-bindgen / js-sys / web-sys in its dependency tree', () => {
  const tree = execFileSync('cargo', ['tree', '-p', 'tuft-core', '-e', 'normal,build', '--prefix', 'none'], {
    cwd: root,
    encoding: 'utf8',
  });
  assert.match(tree, /^tuft-core /m);
  for (const bad of ['wasm-bindgen', 'js-sys', 'web-sys']) assert.ok(!tree.includes(bad), `${bad} in:\n${tree}`);
});

test('no source file of tuft-core mentions wasm_bindgen', () => {
  const files = [...rustFiles(join(root, 'wasm-core/core/src'))];
  assert.ok(files.length > 5);
  for (const f of files) assert.ok(!/wasm_bindgen|js_sys|web_sys/.test(readFileSync(f, 'utf8')), f);
});
