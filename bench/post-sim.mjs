// node bench/post-sim.mjs [--size 1] [--frames 48] — the post-simulation
// mover per frame in the wasm build (Node): on every frame of the head turn
// the style guides track their simulated sim guides and the sculpt is
// reapplied in the posed root frames (Playback.applyTo: every layer). Three
// sculpts: none (the identity: the simulation exactly), a local one (30
// neighbouring style guides of one layer, as one brush stroke makes), and
// every style guide of every layer sculpted (the worst case).
// `--workers 1,2`: also plays the whole-groom sculpt on pools of that many (this thread plays
// part 0 of the layers, each other thread, its own wasm instance holding the groom, its part;
// `Groom.playback`'s `share`), a frame timed from the seek to every part's styled points here,
// checked to be the bits of one playback: `by_workers[n].frame_ms` (solver step and styling).
import { Worker } from 'node:worker_threads';
import { Groom } from '../tests/node/helpers.mjs';
import { lift, sculptEvery, sculptedPart } from './post-sim-part.mjs';
import { arg, median, report } from './util.mjs';

const size = arg('size', 1);
const frames = arg('frames', 48);
const wi = process.argv.indexOf('--workers');
const pools = wi > 0 ? process.argv[wi + 1].split(',').map(Number) : [];
const groom = Groom.demo({ size });
groom.selectStyleGuides(5, 1);
const sims = groom.layers.map((l, i) => (l.role === 'sim' ? i : -1)).filter((i) => i >= 0);

/** Lifts the tips of style guides `which(layer)` of a new post-simulation mover. */
function sculpted(which) {
  const m = groom.styleMover({ mode: 'post' });
  for (const l of sims) for (const g of which(l, m)) lift(m, l, g);
  return m;
}

// The local stroke: the 30 style guides of the largest layer nearest its first one.
const big = sims.reduce((a, b) => (groom.layers[b].curves > groom.layers[a].curves ? b : a));
const local = (l, m) => {
  if (l !== big) return [];
  const roots = Array.from({ length: m.styleCount(l) }, (_, g) => m.styleRest(l, g).slice(0, 3));
  const d = (g) => Math.hypot(roots[g][0] - roots[0][0], roots[g][1] - roots[0][1], roots[g][2] - roots[0][2]);
  return roots.map((_, g) => g).sort((a, b) => d(a) - d(b)).slice(0, 30);
};
const cases = {
  none: sculpted(() => []),
  local: sculpted(local),
  everything: sculpted((l, m) => Array.from({ length: m.styleCount(l) }, (_, g) => g)),
};
const pb = groom.playback({ motion: 'head-turn', fps: 24, frames: frames + 1 });
const times = Object.fromEntries(Object.keys(cases).map((k) => [k, []]));
const moved = Object.fromEntries(Object.keys(cases).map((k) => [k, 0]));
const stepTimes = [];
for (let f = 1; f <= frames; f++) {
  const t0 = performance.now();
  pb.seek(f);
  stepTimes.push(performance.now() - t0);
  for (const [k, m] of Object.entries(cases)) {
    const t1 = performance.now();
    moved[k] = pb.applyTo(m);
    times[k].push(performance.now() - t1);
  }
}
const post = (k) => +median(times[k]).toFixed(2);

/** A pool of `n` playing the whole-groom sculpt: this thread part 0, `n - 1` worker threads the rest. */
async function pool(n) {
  const share = (index) => (n > 1 ? { index, of: n } : undefined);
  const own = sculptedPart(groom, { frames: frames + 1, share: share(0) });
  const others = await Promise.all(
    Array.from({ length: n - 1 }, (_, i) => new Promise((res, rej) => {
      const w = new Worker(new URL('./workers/playback-part.mjs', import.meta.url), { workerData: { size, frames: frames + 1, share: share(i + 1) } });
      w.once('message', () => res(w));
      w.once('error', rej);
    })),
  );
  const ask = (w, frame) => new Promise((res) => {
    w.once('message', res);
    w.postMessage({ frame });
  });
  return {
    /** Frame `f` on every part: [ms, points by layer]. */
    frame: async (f) => {
      const t = performance.now();
      const asked = others.map((w) => ask(w, f));
      const mine = own.frame(f);
      const all = [...mine, ...(await Promise.all(asked)).flat()];
      return [performance.now() - t, all];
    },
    close: () => (own.dispose(), Promise.all(others.map((w) => w.terminate()))),
  };
}
const byWorkers = {};
if (pools.length) {
  // One playback's bits, to check every pool against.
  const ref = groom.styleMover({ mode: 'post' });
  sculptEvery(ref, groom);
  const refPb = groom.playback({ motion: 'head-turn', fps: 24, frames: frames + 1 });
  const bits = (a) => Buffer.from(a.buffer, a.byteOffset, a.byteLength).toString('base64');
  const check = frames >> 1;
  refPb.seek(check);
  refPb.applyTo(ref);
  const want = Object.fromEntries(sims.map((l) => [l, bits(ref.moved(l))]));
  ref.dispose();
  refPb.dispose();
  const made = {};
  for (const n of pools) made[n] = await pool(n);
  for (const n of pools) byWorkers[n] = [];
  // The counts alternate frame by frame, each pool playing on from its own last frame.
  for (let f = 1; f <= frames; f++) {
    for (const n of pools) {
      const [ms, all] = await made[n].frame(f);
      byWorkers[n].push(ms);
      if (f === check) for (const { layer, points } of all) if (bits(points) !== want[layer]) throw new Error(`${n} workers: layer ${layer} at frame ${f} differs from one playback`);
    }
  }
  for (const n of pools) await made[n].close();
}
const scaling = Object.fromEntries(Object.entries(byWorkers).map(([n, x]) => [n, { frame_ms: +median(x).toFixed(2) }]));
await report({ no_sculpt_ms: post('none'), local_sculpt_ms: post('local'), whole_sculpt_ms: post('everything'), ...(pools.length ? { by_workers: scaling } : {}) }, () =>
  console.log(
  JSON.stringify({
    size,
    simGuides: groom.simGuideCount,
    styleGuides: sims.reduce((s, l) => s + cases.none.styleCount(l), 0),
    frames,
    solverStepMs: +median(stepTimes).toFixed(2),
    postFrameMs: Object.fromEntries(Object.entries(times).map(([k, t]) => [k, +median(t).toFixed(2)])),
    simGuidesMovedBySculpt: moved,
    ...(pools.length ? { wholeSculptFrameByWorkers: scaling } : {}),
  }),

  ),
);
for (const m of Object.values(cases)) m.dispose();
pb.dispose();
groom.dispose();
