// Benchmark (wasm build in Node, one thread): scatter + binding of the full
// demo's render hairs, and GPU bytes per render hair.
//   node bench/render-hairs.mjs [--count 2000000] [--runs 5]
import os from 'node:os';
import { Groom } from '../tests/node/helpers.mjs';
import { arg, median } from './util.mjs';

const count = arg('count', 2_000_000);
const runs = arg('runs', 5);

const bar = (stage, f) => {
  if (process.stderr.isTTY) process.stderr.write(`\r${stage.padEnd(24)} [${'#'.repeat(Math.round(f * 30)).padEnd(30)}] ${(f * 100).toFixed(0)}%`);
};

let t = performance.now();
const groom = Groom.demo({ size: 1, onProgress: bar });
const generateMs = performance.now() - t;
if (process.stderr.isTTY) process.stderr.write('\n');
const times = [];
let r;
for (let i = 0; i < runs; i++) {
  t = performance.now();
  r = groom.renderHairs(count, 1, i === 0 ? bar : undefined);
  times.push(performance.now() - t);
  if (i === 0 && process.stderr.isTTY) process.stderr.write('\n');
}
const instanceBytes = r.triangle.byteLength + r.uv.byteLength + r.guides.byteLength + r.weights.byteLength;
const result = {
  machine: `${os.cpus()[0].model}, ${os.cpus().length} cores, Node ${process.version}`,
  simGuides: groom.simGuideCount,
  renderHairs: r.count,
  demoGenerateMs: Math.round(generateMs),
  scatterBindMs: { median: Math.round(median(times)), min: Math.round(Math.min(...times)), max: Math.round(Math.max(...times)) },
  targetMs: 3000,
  ratioToTarget: +(median(times) / 3000).toFixed(3),
  gpuBytesPerHair: instanceBytes / r.count,
  targetBytesPerHair: 32,
};
console.log(JSON.stringify(result, null, 2));
groom.dispose();
