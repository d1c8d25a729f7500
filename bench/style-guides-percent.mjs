// Benchmark: `tuft style-guides` as a new user runs it (the command line, reading the groom and
// writing USD), at falling percentages, on the fur groom of issue 18 (48,000 strands on a
// 40,000-triangle body, written by bench/fur-groom.mjs when missing) or on any groom.
// Selection must never cost more at a low percentage than at 5 %.
//   node bench/style-guides-percent.mjs [--groom FILE --scalp MESH] [--percents 5,1,0.2,0.001] [--runs 3] [--json]
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync } from 'node:fs';
import os from 'node:os';
import { join } from 'node:path';
import { arg, median, report } from './util.mjs';

const text = (k, d) => {
  const i = process.argv.indexOf(`--${k}`);
  return i > 0 ? process.argv[i + 1] : d;
};
const runs = arg('runs', 3);
const percents = text('percents', '5,1,0.2,0.001').split(',').map(Number);
let groom = text('groom');
let scalp = text('scalp');
if (!groom) {
  groom = 'test-results/fur/fur.hair';
  scalp = 'test-results/fur/body.obj';
  if (!existsSync(groom) || !existsSync(scalp)) execFileSync(process.execPath, ['bench/fur-groom.mjs', '--out', 'test-results/fur'], { stdio: 'inherit' });
}
const out = join(mkdtempSync(join(os.tmpdir(), 'tuft-sg-')), 'styled.usda');
const byPercent = {};
for (const p of percents) {
  const ms = [];
  let said = '';
  for (let r = 0; r < runs; r++) {
    const t = performance.now();
    said = execFileSync(process.execPath, ['bin/tuft.mjs', 'style-guides', groom, ...(scalp ? ['--scalp', scalp] : []), '--percent', String(p), '-o', out], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] });
    ms.push(performance.now() - t);
  }
  byPercent[p] = Math.round(median(ms));
  console.error(`bench: ${p} %: ${byPercent[p]} ms (median of ${runs}; ${said.split('\n').find((l) => l.startsWith('wrote')) ?? said.trim()})`);
}
const five = byPercent[5] ?? byPercent[percents[0]];
const worst = Math.max(...Object.values(byPercent)) / five;
// The core runs in the command-line processes, not this one: its memory is not seen here.
await report({ wasm_memory_bytes: null, by_percent_ms: byPercent, worst_over_5_percent: Math.round(worst * 100) / 100 }, () =>
  console.log(`${groom}${scalp ? ` + ${scalp}` : ''}: ${percents.map((p) => `${p} % ${byPercent[p]} ms`).join(', ')}; the slowest is ${worst.toFixed(2)}× the 5 % run (target ≤ 1)`),
);
