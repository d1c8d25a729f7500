// The API reference in docs/api is generated from the TypeScript (TypeDoc,
// warnings are errors) and must match what the sources generate now.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';

test('docs/api is generated from the current TypeScript, with no TypeDoc warnings', () => {
  const root = new URL('../..', import.meta.url).pathname;
  const out = execFileSync(process.execPath, ['scripts/docs.mjs', '--check'], { cwd: root, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
  assert.match(out, /docs\/api is current/);
});
