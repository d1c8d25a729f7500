// Benchmark: `tuft render-hairs` end to end on the full demo groom (12,000
// sim guides × 32 points, 13 layers, 19,570-vertex scalp), written as a
// .usdc (and .usda) file: wall time and peak memory (`/usr/bin/time -v`'s
// maximum resident set of the whole process), against the output's size.
// The render layers stream to disk one at a time (issue 16's target: 2 M
// hairs in ≤ 30 s at a peak ≤ 1.5 × the file).
//   node bench/cli-render-hairs.mjs [--count 2000000] [--usda-count 500000] [--json]
import os from 'node:os';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { Groom } from '../tests/node/helpers.mjs';
import { arg, flag } from './util.mjs';

const count = arg('count', 2_000_000);
const usdaCount = arg('usda-count', 500_000);
const dir = mkdtempSync(join(tmpdir(), 'tuft-bench-rh-'));
const input = join(dir, 'demo.usda');
const g = Groom.demo({ size: 1 });
writeFileSync(input, g.toDocument().toUsd('usda'));

/** One run under `/usr/bin/time -v`: wall seconds, peak resident memory, output size. */
function measure(n, ext) {
  const out = join(dir, `hairs.${ext}`);
  const log = join(dir, 'time.log');
  execFileSync('/usr/bin/time', ['-v', '-o', log, process.execPath, 'bin/tuft.mjs', 'render-hairs', input, '--count', String(n), '-o', out], { stdio: 'ignore' });
  const t = readFileSync(log, 'utf8');
  const wall = t.match(/Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (?:(\d+):)?(\d+):([\d.]+)/);
  const seconds = Number(wall[1] ?? 0) * 3600 + Number(wall[2]) * 60 + Number(wall[3]);
  const peak = Number(t.match(/Maximum resident set size \(kbytes\): (\d+)/)[1]) * 1024;
  const bytes = statSync(out).size;
  rmSync(out);
  return { format: ext, hairs: n, seconds, peakMB: peak / 2 ** 20, fileMB: bytes / 2 ** 20, peakOverFile: peak / bytes };
}

const rows = [measure(count, 'usdc'), measure(usdaCount, 'usda')];
rmSync(dir, { recursive: true, force: true });
const machine = `${os.cpus()[0].model.trim()}, ${os.cpus().length} cores, Node ${process.version}`;
if (flag('json')) {
  process.stdout.write(JSON.stringify({ bench: 'cli-render-hairs', machine, rows }) + '\n');
} else {
  console.log(`tuft render-hairs on the full demo (${machine}), one run each:`);
  console.log('| output | hairs | wall | peak memory | file | peak / file |');
  console.log('|---|---|---|---|---|---|');
  for (const r of rows) {
    console.log(`| .${r.format} | ${r.hairs.toLocaleString('en')} | ${r.seconds.toFixed(1)} s | ${r.peakMB.toFixed(0)} MB | ${r.fileMB.toFixed(0)} MB | ${r.peakOverFile.toFixed(2)} |`);
  }
}
