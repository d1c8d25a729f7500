// Benchmark: two builds of the library compared in one process, their runs alternated round by
// round (the first of each pair swapped every round), so both sample the same minutes of a machine
// whose speed drifts. This is how a change is measured on a noisy host: copy `build/lib` aside
// (say to /tmp/lib-before), rebuild, and compare.
//   node bench/ab.mjs BEFORE_LIB AFTER_LIB [--rounds 20] [--json]
// Each round times, on the full demo at 5 % style guides: a full mover update (every style guide
// turned about its root), a dragged brush step (the back layer's 30 style guides nearest its first,
// eight steps of a stroke, then settled) and a post-simulation frame with every style guide
// sculpted. Medians drop the first two rounds. Then both builds run the same fixed inputs and the
// outputs are compared float by float (how many differ, the largest difference).
// Keys: `full_ratio`, `brush_ratio`, `post_ratio` (after / before), `{full,brush,post}_ms`
// ({before, after}), `differ` ({full, brush, post}: {floats, of, max}).
import { resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { brushed, rotY, turnEvery } from './mover-cases.mjs';
import { lift } from './post-sim-part.mjs';
import { arg, median } from './util.mjs';

const dirs = process.argv.slice(2, 4);
if (dirs.length < 2 || dirs.some((d) => d.startsWith('--'))) {
  console.error('usage: node bench/ab.mjs BEFORE_LIB AFTER_LIB [--rounds 20] [--json]  (each a copy of build/lib)');
  process.exit(2);
}
const rounds = Math.max(3, arg('rounds', 20));

/** One build's demo session and the three timed cases on it. */
async function session(dir) {
  const lib = await import(pathToFileURL(resolve(dir, 'core/node.js')).href);
  await lib.initTuftNode();
  const groom = lib.Groom.demo({ size: 1 });
  groom.selectStyleGuides(5, 1);
  const mover = groom.styleMover({});
  const layers = groom.layers.map((_, l) => l);
  const rests = layers.map((l) => Array.from({ length: mover.styleCount(l) }, (_, g) => mover.styleRest(l, g)));
  const { back, near } = brushed(groom, rests);
  const per = rests[back][0].length;
  const post = groom.styleMover({ mode: 'post' });
  groom.layers.forEach((l, li) => {
    if (l.role === 'sim') for (let g = 0; g < post.styleCount(li); g++) lift(post, li, g);
  });
  const playback = groom.playback({ motion: 'head-turn', fps: 24, frames: 25 });
  let [fi, bi, pf] = [0, 0, 0];
  const s = {
    full() {
      const a = 0.2 + 0.01 * (fi++ % 30);
      const t0 = performance.now();
      turnEvery(mover, rests, a);
      for (const l of layers) mover.apply(l);
      return performance.now() - t0;
    },
    brush() {
      const t0 = performance.now();
      for (let i = 0; i < 8; i++) {
        const a = 0.3 + 0.01 * (bi++ % 40);
        const pts = new Float32Array(near.length * per);
        near.forEach((g, k) => pts.set(rotY(rests[back][g], a), k * per));
        mover.applyRows(back, mover.dragSculpts(back, Uint32Array.from(near), pts));
      }
      const t = (performance.now() - t0) / 8;
      mover.settle(back);
      return t;
    },
    post() {
      playback.seek(1 + (pf++ % 24));
      const t0 = performance.now();
      playback.applyTo(post);
      return performance.now() - t0;
    },
    outputs: {
      full: () => {
        fi = 5;
        s.full();
        return layers.map((l) => mover.moved(l).slice());
      },
      brush: () => {
        bi = 13;
        s.brush();
        return [mover.moved(back).slice()];
      },
      post: () => {
        playback.seek(7);
        playback.applyTo(post);
        return layers.map((l) => playback.points(l).slice());
      },
    },
  };
  return s;
}

const [before, after] = [await session(dirs[0]), await session(dirs[1])];
const cases = ['full', 'brush', 'post'];
const ms = { before: { full: [], brush: [], post: [] }, after: { full: [], brush: [], post: [] } };
for (let r = 0; r < rounds; r++) {
  const order = r % 2 ? [['before', before], ['after', after]] : [['after', after], ['before', before]];
  for (const k of cases) for (const [name, s] of order) ms[name][k].push(s[k]());
}
const med = (xs) => median(xs.slice(2));
const differ = {};
for (const k of cases) {
  const [xa, xb] = [before.outputs[k](), after.outputs[k]()];
  let [floats, of, max] = [0, 0, 0];
  xa.forEach((a, l) => {
    for (let i = 0; i < a.length; i++) {
      of++;
      const d = Math.abs(a[i] - xb[l][i]);
      if (d > 0 || Number.isNaN(d)) {
        floats++;
        max = Math.max(max, d);
      }
    }
  });
  differ[k] = { floats, of, max };
}
const round3 = (x) => Math.round(x * 1000) / 1000;
const figures = {};
for (const k of cases) {
  figures[`${k}_ms`] = { before: round3(med(ms.before[k])), after: round3(med(ms.after[k])) };
  figures[`${k}_ratio`] = round3(med(ms.after[k]) / med(ms.before[k]));
}
if (process.argv.includes('--json')) {
  process.stdout.write(JSON.stringify({ workers: 1, rounds, ...figures, differ }) + '\n');
} else {
  for (const k of cases) {
    const f = figures[`${k}_ms`];
    console.log(`${k.padEnd(5)} before ${f.before.toFixed(2)} ms  after ${f.after.toFixed(2)} ms  after/before ${figures[`${k}_ratio`].toFixed(3)}`);
  }
  for (const k of cases) console.log(`${k} outputs: ${differ[k].floats} of ${differ[k].of} floats differ, the largest by ${differ[k].max}`);
}
