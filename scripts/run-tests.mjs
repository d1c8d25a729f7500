// Runs every suite (Rust, Node on the wasm build, Playwright in Chromium) and
// ends with one line: `N passed, N failed`. Exits non-zero on any failure.
import { spawn } from 'node:child_process';
import { existsSync, readFileSync, rmSync } from 'node:fs';

function run(name, cmd, args, env = {}) {
  const t0 = Date.now();
  return new Promise((resolve) => {
    console.log(`\n=== ${name}: ${cmd} ${args.join(' ')}`);
    const child = spawn(cmd, args, { env: { ...process.env, ...env }, stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '';
    const tee = (stream, sink) =>
      stream.on('data', (d) => {
        out += d;
        sink.write(d);
      });
    tee(child.stdout, process.stdout);
    tee(child.stderr, process.stderr);
    child.on('close', (code) => resolve({ code: code ?? 1, out, ms: Date.now() - t0 }));
  });
}

const results = [];
function record(name, passed, failed, code, ms) {
  // A suite that exits non-zero without reporting a failed test still counts as one failure.
  if (code !== 0 && failed === 0) failed = 1;
  results.push({ name, passed, failed, ms });
}
const took = (ms) => `${Math.floor(Math.round(ms / 1000) / 60)} min ${Math.round(ms / 1000) % 60} s`;

{
  // The Rust sources as rustfmt writes them (one check).
  const r = await run('format', 'cargo', ['fmt', '--all', '--check']);
  record('format', r.code === 0 ? 1 : 0, r.code === 0 ? 0 : 1, r.code, r.ms);
}
{
  // Lints, one check each: clippy on every target (warnings are errors; the
  // allowed lints and why are in Cargo.toml), and ESLint on the TypeScript and
  // the .mjs scripts, tests and benches (eslint.config.mjs).
  const clippy = await run('lint', 'cargo', ['clippy', '--workspace', '--all-targets', '--color', 'never', '--', '-D', 'warnings']);
  record('lint', clippy.code === 0 ? 1 : 0, clippy.code === 0 ? 0 : 1, clippy.code, clippy.ms);
  const eslint = await run('lint', process.execPath, ['node_modules/eslint/bin/eslint.js', '.']);
  record('lint', eslint.code === 0 ? 1 : 0, eslint.code === 0 ? 0 : 1, eslint.code, eslint.ms);
}
{
  const r = await run('rust', 'cargo', ['test', '-p', 'tuft-core', '--lib', '--color', 'never']);
  let p = 0;
  let f = 0;
  for (const m of r.out.matchAll(/test result: \w+\. (\d+) passed; (\d+) failed/g)) {
    p += Number(m[1]);
    f += Number(m[2]);
  }
  record('rust', p, f, r.code, r.ms);
}
{
  const r = await run('node', process.execPath, ['--test', '--test-reporter=spec', 'tests/node/']);
  const p = Number(/[ℹ#] pass (\d+)/.exec(r.out)?.[1] ?? 0);
  const f = Number(/[ℹ#] fail (\d+)/.exec(r.out)?.[1] ?? 0);
  record('node', p, f, r.code, r.ms);
}
{
  const json = 'test-results/playwright.json';
  rmSync(json, { force: true });
  const r = await run('browser', process.execPath, ['node_modules/@playwright/test/cli.js', 'test']);
  let p = 0;
  let f = 0;
  if (existsSync(json)) {
    const s = JSON.parse(readFileSync(json, 'utf8')).stats;
    p = s.expected + s.flaky;
    f = s.unexpected;
  }
  record('browser', p, f, r.code, r.ms);
}

{
  // Every reader's fuzz target for a bounded time (scripts/fuzz.sh); longer
  // runs are recorded in FUZZING.md.
  const secs = process.env.TUFT_FUZZ_SECONDS ?? '5';
  const r = await run('fuzz', 'bash', ['scripts/fuzz.sh', secs]);
  const p = (r.out.match(/^fuzz \S+: ok/gm) ?? []).length;
  const f = (r.out.match(/^fuzz \S+: CRASH/gm) ?? []).length;
  record('fuzz', p, f, r.code, r.ms);
}

// Each suite's line says how long it ran (CI's budget is read from them); the last line is the total.
console.log('\n' + results.map((r) => `${r.name}: ${r.passed} passed, ${r.failed} failed (${took(r.ms)})`).join('\n'));
const passed = results.reduce((s, r) => s + r.passed, 0);
const failed = results.reduce((s, r) => s + r.failed, 0);
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed > 0 ? 1 : 0);
