// Benchmark (wasm build in Node, one thread): scatter + binding of the full
// demo's render hairs, and GPU bytes per render hair.
//   node bench/render-hairs.mjs [--count 2000000] [--runs 5] [--workers 1,2] [--json]
// `--workers`: also bind on pools of that many worker threads (each its own wasm
// instance holding the demo, as the app's pool does; parts joined here, checked
// equal to the one-thread result), the counts alternating run by run.
import os from 'node:os';
import { Worker } from 'node:worker_threads';
import { Groom, joinRenderHairs } from '../tests/node/helpers.mjs';
import { arg, median, report } from './util.mjs';

const count = arg('count', 2_000_000);
const runs = arg('runs', 5);
const wi = process.argv.indexOf('--workers');
const pools = wi > 0 ? process.argv[wi + 1].split(',').map(Number) : [];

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
/** A pool of `n` threads holding the demo; `bind()` makes every part and joins them (wall time). */
async function pool(n) {
  const workers = await Promise.all(
    Array.from({ length: n }, () => new Promise((res, rej) => {
      const w = new Worker(new URL('./workers/render-hairs-part.mjs', import.meta.url), { workerData: { size: 1 } });
      w.once('message', () => res(w));
      w.once('error', rej);
    })),
  );
  const ask = (w, i) => new Promise((res) => {
    w.once('message', (m) => res(m.hairs));
    w.postMessage({ count, seed: 1, share: { index: i, of: n } });
  });
  return {
    bind: async () => {
      const t = performance.now();
      const joined = joinRenderHairs(await Promise.all(workers.map(ask)));
      return [performance.now() - t, joined];
    },
    close: () => Promise.all(workers.map((w) => w.terminate())),
  };
}
const same = (a, b) => ['layerStart', 'triangle', 'uv', 'guides', 'weights'].every((k) => a[k].length === b[k].length && a[k].every((v, i) => v === b[k][i]));
const byWorkers = {};
if (pools.length) {
  const made = {};
  for (const n of pools) made[n] = await pool(n);
  for (const n of pools) byWorkers[n] = [];
  for (let i = 0; i < runs; i++) {
    for (const n of pools) {
      const [ms, joined] = await made[n].bind();
      if (i === 0 && !same(joined, r)) throw new Error(`${n} workers: the joined render hairs differ from one thread's`);
      byWorkers[n].push(ms);
    }
  }
  for (const n of pools) await made[n].close();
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
const scaling = Object.fromEntries(Object.entries(byWorkers).map(([n, xs]) => [n, { scatter_bind_ms: Math.round(median(xs)), runs: xs.map(Math.round) }]));
await report(
  { scatter_bind_ms: Math.round(median(times)), ...(pools.length ? { by_workers: scaling } : {}) },
  () => {
    console.log(JSON.stringify({ ...result, ...(pools.length ? { pools: scaling } : {}) }, null, 2));
  },
);
groom.dispose();
