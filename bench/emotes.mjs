// Benchmark (wasm build in Node, one thread): an emote weight slider on the full demo (12,000 sim
// guides × 32 points, 13 layers, 5 % style guides). The emote sculpts the crown (a comb-like turn of
// its style guides); one slider step = the core's blend + un-blend bookkeeping + the mover's update of
// the sim guides the changed style guides reach. Compared with a whole-groom emote in the same run.
//   node bench/emotes.mjs [--runs 7] [--json]
import os from 'node:os';
import { Groom, SculptSession, blendSculpts } from '../tests/node/helpers.mjs';
import { arg, median, report, time } from './util.mjs';

const runs = arg('runs', 7);

function turned(p, a) {
  // Each strand turned by `a` about the x axis through its root.
  const out = new Float32Array(p.length);
  const c = Math.cos(a);
  const s = Math.sin(a);
  for (let i = 0; i < p.length; i += 3) {
    const y = p[i + 1] - p[1];
    const z = p[i + 2] - p[2];
    out[i] = p[i];
    out[i + 1] = p[1] + c * y - s * z;
    out[i + 2] = p[2] + s * y + c * z;
  }
  return out;
}

const groom = Groom.demo({ size: 1 });
groom.selectStyleGuides(5, 1);
const session = new SculptSession(groom);
const mover = session.mover;

/** A sculpt state turning every style guide of `which` layers by 20°. */
function sculpted(which) {
  const st = session.state();
  st.sculpts = st.sculpts.map((sc, l) => {
    const n = mover.styleCount(l);
    if (!which(l) || n === 0) return sc;
    const per = 3 * mover.pointsPerStyleGuide(l);
    const pts = new Float32Array(n * per);
    for (let g = 0; g < n; g++) pts.set(turned(mover.styleRest(l, g), 0.35), g * per);
    return { sources: Array.from(session.styleSources(l)), points: pts };
  });
  return st;
}

const crown = groom.layers.findIndex((l) => l.name === 'crown');
const results = {};
for (const [name, which] of [
  ['crown', (l) => l === crown],
  ['whole', () => true],
]) {
  session.resetSculpt();
  session.load(sculpted(which));
  session.saveEmote(name);
  const steps = [];
  for (let i = 0; i < runs; i++) steps.push(time(() => session.setEmoteWeights({ [name]: 0.9 - 0.1 * i }, false))[0]);
  session.setEmoteWeights({ [name]: 0 }, true);
  results[name] = median(steps.slice(1));
}
// The blend alone on the crown's style guides.
const per = mover.pointsPerStyleGuide(crown);
const n = mover.styleCount(crown);
const rest = new Float32Array(n * 3 * per);
for (let g = 0; g < n; g++) rest.set(mover.styleRest(crown, g), 3 * per * g);
const emote = new Float32Array(rest.length);
for (let g = 0; g < n; g++) emote.set(turned(mover.styleRest(crown, g), 0.35), 3 * per * g);
const blendMs = median(Array.from({ length: runs }, () => time(() => blendSculpts(rest, per, [{ points: emote, weight: 0.5 }]))[0]));

const figures = {
  slider_step_crown_ms: results.crown,
  slider_step_whole_ms: results.whole,
  blend_crown_ms: blendMs,
  crown_style_guides: n,
};
await report(figures, () => {
  console.log(`emote slider, full demo (${os.cpus()[0].model}, Node ${process.version}), median of ${runs - 1} steps:`);
  console.log(`  crown emote (${n} style guides): ${results.crown.toFixed(1)} ms per step (blend alone ${blendMs.toFixed(2)} ms)`);
  console.log(`  whole-groom emote:                ${results.whole.toFixed(1)} ms per step`);
});
session.dispose();
groom.dispose();
