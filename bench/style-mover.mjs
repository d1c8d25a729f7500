// Benchmark (wasm build in Node, one thread): style guides and the hair style
// mover on the full demo (12,000 sim guides × 32 points, 13 layers, 19,570-vertex
// quad-dominant scalp), 5 % style guides.
//   node bench/style-mover.mjs [--runs 5] [--workers 1,2] [--json]
// `--workers`: also set the mover up on pools of that many (this thread makes
// part 0 of the surface weights while the other threads, each its own wasm
// instance holding the demo, make the rest; then the mover is made from them
// here, checked equal to the one-thread mover), the counts alternating run by
// run. (The app leaves the set-up to its other workers while the main worker
// indexes the pick scene; this measures how the set-up itself scales.) The same
// pools then time a regenerate's whole-groom work at 2 % (`regenerate_ms`: each
// part's k-means and surface weights, this thread making part 0, then the mover
// made here from the joined parts, checked to move the bits of the one-thread
// regenerate's), as the app shares it with the workers that kept the groom.
// Keys: `brush_step_ms` is a dragged step (the app's, within a stroke),
// `brush_step_exact_ms` the same step set in full, `settle_ms` the stroke's end,
// `mode_switch_ms` a switch to post-simulation (the mover's weights reused),
// `setup_again_ms` a mover on a set made before (the groom's memo of weights;
// `setup_ms` clears it before each run, so that every run solves).
import os from 'node:os';
import { Worker } from 'node:worker_threads';
import { Groom } from '../tests/node/helpers.mjs';
import { arg, median, report, time } from './util.mjs';
import { brushed, rotY, turnEvery } from './mover-cases.mjs';

const runs = arg('runs', 5);
const wi = process.argv.indexOf('--workers');
const pools = wi > 0 ? process.argv[wi + 1].split(',').map(Number) : [];
const bar = (stage, f) => {
  if (process.stderr.isTTY) process.stderr.write(`\r${stage.padEnd(28)} [${'#'.repeat(Math.round(f * 30)).padEnd(30)}] ${(f * 100).toFixed(0)}%${f >= 1 ? '\n' : ''}`);
};


const groom = Groom.demo({ size: 1 });
const kmeansMs = [];
for (let i = 0; i < runs; i++) kmeansMs.push(time(() => groom.selectStyleGuides(5, 1 + i))[0]);
const sel = groom.selectStyleGuides(5, 1);
const setupMs = [];
let mover;
for (let i = 0; i < Math.min(runs, 3); i++) {
  mover?.dispose();
  // Each run solves: the memo would give a set-up after the first the weights it made.
  groom.clearWeightsMemo();
  const [ms, m] = time(() => groom.styleMover({ onProgress: i === 0 ? bar : undefined }));
  setupMs.push(ms);
  mover = m;
}
// A set that comes back (an undone regenerate, a shot's set again): the memo's weights, no solve.
const againMs = [];
for (let i = 0; i < runs; i++) {
  const [ms, m] = time(() => groom.styleMover({}));
  againMs.push(ms);
  m.dispose();
}
const layers = groom.layers.map((_, l) => l);
// A switch to post-simulation (a new mover of the other mode on the same style guides): it reuses
// the mover's surface weights, where a set-up afresh solves them again (`setup_ms`).
const modeSwitchMs = [];
for (let i = 0; i < runs; i++) {
  const [ms, m] = time(() => groom.styleMover({ mode: 'post', from: mover }));
  modeSwitchMs.push(ms);
  m.dispose();
}

const rests = layers.map((l) => Array.from({ length: mover.styleCount(l) }, (_, g) => mover.styleRest(l, g)));

// Full update: every style guide moved, then every layer's sim guides.
const fullMs = [];
const applyMs = [];
for (let i = 0; i < runs; i++) {
  const a = 0.2 + 0.05 * i;
  const t0 = performance.now();
  turnEvery(mover, rests, a);
  const t1 = performance.now();
  for (const l of layers) mover.apply(l);
  const t2 = performance.now();
  fullMs.push(t2 - t0);
  applyMs.push(t2 - t1);
}

// Brush step: the 30 style guides of the back layer nearest one point.
const { back, near } = brushed(groom, rests);
// Each step turns them a little further, as a stroke does: first set in full
// (`setSculpts`, every influence of each touched sim root), then dragged
// (`dragSculpts`, the app's steps within a stroke: only the brushed style
// guides' change) and settled at the end (`settle`: the exact interpolation
// of every row the drag touched, moved again).
const per = rests[back][0].length;
const step = (set, i) => {
  const a = 0.3 + 0.01 * i;
  const t0 = performance.now();
  const pts = new Float32Array(near.length * per);
  near.forEach((g, k) => pts.set(rotY(rests[back][g], a), k * per));
  const rows = set(back, Uint32Array.from(near), pts);
  mover.applyRows(back, rows);
  return [performance.now() - t0, rows.length];
};
const exactMs = [];
let touched = 0;
for (let i = 0; i < runs * 4; i++) [exactMs[i], touched] = step((l, g, p) => mover.setSculpts(l, g, p), i);
const brushMs = [];
const settleMs = [];
for (let s = 0; s < runs; s++) {
  for (let i = 0; i < 4; i++) brushMs.push(step((l, g, p) => mover.dragSculpts(l, g, p), 4 * s + i)[0]);
  const t0 = performance.now();
  mover.settle(back);
  settleMs.push(performance.now() - t0);
}
/** A pool of `n` (this thread and `n - 1` others holding the demo); `setUp()` makes a mover from its parts (wall time). */
async function pool(n) {
  const others = await Promise.all(
    Array.from({ length: n - 1 }, () => new Promise((res, rej) => {
      const w = new Worker(new URL('./workers/mover-part.mjs', import.meta.url), { workerData: { size: 1 } });
      w.once('message', () => res(w));
      w.once('error', rej);
    })),
  );
  const ask = (w, i) => new Promise((res) => {
    w.once('message', res);
    w.postMessage({ styleGuides: sel, share: { index: i + 1, of: n } });
  });
  return {
    setUp: async () => {
      const t = performance.now();
      const parts = others.map(ask);
      const own = groom.moverWeights({ index: 0, of: n });
      const weights = [...own, ...(await Promise.all(parts)).flat()];
      const m = groom.styleMover({ weights });
      return [performance.now() - t, m];
    },
    /** A regenerate at `percent` % in parts; the groom's style guides are `sel` again after. */
    regenerate: async (percent, seed) => {
      const t = performance.now();
      const parts = others.map(
        (w, i) =>
          new Promise((res) => {
            w.once('message', res);
            w.postMessage({ regenerate: { percent, seed }, share: { index: i + 1, of: n } });
          }),
      );
      groom.clearWeightsMemo();
      const own = groom.regenerateShare(percent, seed, { index: 0, of: n });
      const all = [own, ...(await Promise.all(parts))];
      for (const p of all) for (const x of p.styleGuides) groom.setStyleGuides(x.layer, x.sources);
      const m = groom.styleMover({ weights: all.flatMap((p) => p.weights) });
      const ms = performance.now() - t;
      sel.forEach((x, l) => groom.setStyleGuides(l, x));
      return [ms, m];
    },
    close: () => Promise.all(others.map((w) => w.terminate())),
  };
}
const bytes = (a) => Buffer.from(a.buffer, a.byteOffset, a.byteLength);
const byWorkers = {};
if (pools.length) {
  // The same sculpt on both movers must give the same bits (every style guide of the back layer turned).
  const check = (m) => {
    const l = groom.layers.findIndex((x) => x.name === 'back');
    const n = m.styleCount(l);
    const per = m.styleRest(l, 0).length;
    const pts = new Float32Array(n * per);
    for (let g = 0; g < n; g++) pts.set(rotY(m.styleRest(l, g), 0.3), g * per);
    m.setSculpts(l, Uint32Array.from({ length: n }, (_, g) => g), pts);
    return bytes(m.apply(l)).toString('base64');
  };
  const want = check(mover);
  const made = {};
  for (const n of pools) made[n] = await pool(n);
  for (const n of pools) byWorkers[n] = { setup: [], regenerate: [] };
  let regenerated = null;
  for (let i = 0; i < Math.min(runs, 3); i++) {
    for (const n of pools) {
      const [ms, m] = await made[n].setUp();
      if (i === 0 && check(m) !== want) throw new Error(`${n} workers: the mover from the pool's parts moves other bits than one thread's`);
      m.dispose();
      byWorkers[n].setup.push(ms);
      const [rms, r] = await made[n].regenerate(2, 7);
      regenerated ??= check(r);
      if (i === 0 && check(r) !== regenerated) throw new Error(`${n} workers: the regenerate from the pool's parts moves other bits than ${pools[0]} workers'`);
      r.dispose();
      byWorkers[n].regenerate.push(rms);
    }
  }
  for (const n of pools) await made[n].close();
}
const round = (x) => Math.round(x * 10) / 10;
const scaling = Object.fromEntries(Object.entries(byWorkers).map(([n, x]) => [n, { setup_ms: round(median(x.setup)), runs: x.setup.map(round), regenerate_ms: round(median(x.regenerate)), regenerate_runs: x.regenerate.map(round) }]));
await report({ setup_ms: round(median(setupMs)), full_update_ms: round(median(fullMs)), brush_step_ms: round(median(brushMs)), brush_step_exact_ms: round(median(exactMs)), settle_ms: round(median(settleMs)), mode_switch_ms: round(median(modeSwitchMs)), setup_again_ms: round(median(againMs)), ...(pools.length ? { by_workers: scaling } : {}) }, () =>
  console.log(
  JSON.stringify(
    {
      machine: `${os.cpus()[0].model}, ${os.cpus().length} cores, Node ${process.version}`,
      simGuides: groom.simGuideCount,
      styleGuides: sel.reduce((s, x) => s + x.length, 0),
      kmeansAllLayersMs: round(median(kmeansMs)),
      setupMs: { median: round(median(setupMs)), target: 3000 },
      modeSwitchMs: round(median(modeSwitchMs)),
      setupAgainMs: round(median(againMs)),
      fullUpdateMs: { median: round(median(fullMs)), applyOnlyMs: round(median(applyMs)), target: 16 },
      brushStep30Ms: { median: round(median(brushMs)), exact: round(median(exactMs)), settleAtStrokeEnd: round(median(settleMs)), simGuidesTouched: touched, target: 4 },
      ...(pools.length ? { setupByWorkers: scaling } : {}),
    },
    null,
    2,
  ),
),
);
mover.dispose();
groom.dispose();
