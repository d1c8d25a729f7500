// node bench/post-sim.mjs [--size 1] [--frames 48] — the post-simulation
// mover per frame in the wasm build (Node): on every frame of the head turn
// the style guides track their simulated sim guides and the sculpt is
// reapplied in the posed root frames (Playback.applyTo: every layer). Three
// sculpts: none (the identity: the simulation exactly), a local one (30
// neighbouring style guides of one layer, as one brush stroke makes), and
// every style guide of every layer sculpted (the worst case).
import { Groom } from '../tests/node/helpers.mjs';
import { arg, median, report } from './util.mjs';

const size = arg('size', 1);
const frames = arg('frames', 48);
const groom = Groom.demo({ size });
groom.selectStyleGuides(5, 1);
const sims = groom.layers.map((l, i) => (l.role === 'sim' ? i : -1)).filter((i) => i >= 0);

/** Lifts the tips of style guides `which(layer)` of a new post-simulation mover. */
function sculpted(which) {
  const m = groom.styleMover({ mode: 'post' });
  for (const l of sims) {
    for (const g of which(l, m)) {
      const r = m.styleRest(l, g);
      const n = r.length / 3;
      const p = r.map((v, i) => (i % 3 === 1 ? v + (0.02 * Math.floor(i / 3)) / n : v));
      m.setSculpt(l, g, p);
    }
  }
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
await report({ no_sculpt_ms: post('none'), local_sculpt_ms: post('local'), whole_sculpt_ms: post('everything') }, () =>
  console.log(
  JSON.stringify({
    size,
    simGuides: groom.simGuideCount,
    styleGuides: sims.reduce((s, l) => s + cases.none.styleCount(l), 0),
    frames,
    solverStepMs: +median(stepTimes).toFixed(2),
    postFrameMs: Object.fromEntries(Object.entries(times).map(([k, t]) => [k, +median(t).toFixed(2)])),
    simGuidesMovedBySculpt: moved,
  }),

  ),
);
for (const m of Object.values(cases)) m.dispose();
pb.dispose();
groom.dispose();
