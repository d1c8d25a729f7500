// node bench/pick.mjs [--size 1] [--hairs 2000000] [--picks 60] — picking the
// curve under the cursor in the wasm build (Node), as the app's worker does
// it: the full demo (12,000 sim guides, 5 % style guides, 2,000,000 render
// hairs), the app's first view (1280 × 800, 35° lens, 8 px radius), cursors
// on the middle of every 97th sim guide. Cases: sim + style guides pickable;
// every render hair pickable and drawn (16 points each); a quarter of them
// drawn (the app's default level of detail); and a pick right after an edit
// of a whole layer (the refit). The reference is the same pick by a scan of
// every drawn segment (PickScene.pickScan), in the same run.
import { Groom, lookAt } from '../tests/node/helpers.mjs';
import { arg, flag, median, report, time } from './util.mjs';

// With --json the running commentary goes to stderr: stdout is the one JSON line.
const log = flag('json') ? (...a) => console.error(...a) : (...a) => console.log(...a);

const size = arg('size', 1);
const count = arg('hairs', 2_000_000 * size);
const picks = arg('picks', 60);
const groom = Groom.demo({ size });
const style = groom.selectStyleGuides(5, 1);
const hairs = groom.renderHairs(count, 1);
const [buildMs, scene] = time(() => groom.pickScene(hairs));
const mover = groom.styleMover();
groom.layers.forEach((_, l) => {
  const pts = Float32Array.from(style[l].length ? [...style[l]].flatMap((g) => [...mover.styleRest(l, style[l].indexOf(g))]) : []);
  scene.setStyle(l, style[l].length, pts);
});

// The app's first view: from (1.2, 0.9, 2.6) towards the scalp's bounding sphere.
const sc = groom.scalp();
const lo = [Infinity, Infinity, Infinity];
const hi = [-Infinity, -Infinity, -Infinity];
for (let i = 0; i < sc.positions.length; i++) {
  lo[i % 3] = Math.min(lo[i % 3], sc.positions[i]);
  hi[i % 3] = Math.max(hi[i % 3], sc.positions[i]);
}
const c = lo.map((v, i) => (v + hi[i]) / 2);
const radius = 0.5 * Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) * 1.3;
const fov = (35 * Math.PI) / 180;
const dist = (radius / Math.sin(fov / 2)) * 1.05;
const dir = [1.2, 0.9, 2.6].map((v) => v / Math.hypot(1.2, 0.9, 2.6));
const eye = c.map((v, i) => v + dir[i] * dist);
const [W, H] = [1280, 800];
const viewProj = lookAt(eye, c, fov, W / H, dist / 100, dist * 10);
const view = { viewProj, width: W, height: H };

const project = (p) => {
  const m = viewProj;
  const x = m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12];
  const y = m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13];
  const w = m[3] * p[0] + m[7] * p[1] + m[11] * p[2] + m[15];
  return w > 0 ? [((x / w + 1) / 2) * W, ((1 - y / w) / 2) * H] : null;
};
const cursors = [];
groom.layers.forEach((_, l) => {
  const cv = groom.curves(l);
  for (let g = 0; g + 1 < cv.offsets.length; g += 97) {
    const i = (cv.offsets[g] + cv.offsets[g + 1]) >> 1;
    const s = project(cv.points.subarray(3 * i, 3 * i + 3));
    if (s && s[0] >= 0 && s[0] < W && s[1] >= 0 && s[1] < H) cursors.push(s);
  }
});

const n = groom.layers.length;
const counts = groom.layers.map((_, l) => hairs.layerStart[l + 1] - hairs.layerStart[l]);
const base = { radius: 8, scalpOccludes: true, hairsDrawn: counts, pointsPerHair: 16 };
const cases = {
  guides: { ...base, pickable: Array.from({ length: n }, () => ({ renderHairs: false, simGuides: true, styleGuides: true })) },
  everyHair: { ...base, pickable: Array.from({ length: n }, () => ({ renderHairs: true, simGuides: true, styleGuides: true })) },
};
cases.quarter = { ...cases.everyHair, hairsDrawn: counts.map((k) => Math.ceil(k / 4)) };

const out = { size, hairs: hairs.count, cursors: cursors.length, buildMs };
for (const [name, req] of Object.entries(cases)) {
  scene.pick(view, { ...req, x: 0, y: 0 });
  const ms = [];
  let hits = 0;
  let searched = 0;
  for (let i = 0; i < picks; i++) {
    const [x, y] = cursors[i % cursors.length];
    const [t, r] = time(() => scene.pick(view, { ...req, x, y }));
    ms.push(t);
    hits += r.hit ? 1 : 0;
    searched += r.stats.searchedRadius ? 1 : 0;
  }
  ms.sort((a, b) => a - b);
  out[name] = { median: median(ms), p90: ms[Math.floor(ms.length * 0.9)], max: ms[ms.length - 1], hits, searched };
  log(`${name}: median ${median(ms).toFixed(2)} ms, 90th ${out[name].p90.toFixed(2)} ms, max ${out[name].max.toFixed(2)} ms (${hits}/${picks} hits, ${searched} searched the radius)`);
}

// An edit of the largest layer (every sim guide moved), then a pick with every hair pickable.
const big = counts.indexOf(Math.max(...counts));
const pts = groom.curves(big).points;
const edits = [];
for (let i = 0; i < 10; i++) {
  const moved = pts.map((v, k) => (k % 3 === 0 ? v + 1e-3 * (i + 1) : v));
  const [x, y] = cursors[i % cursors.length];
  const [t] = time(() => {
    scene.setPoints(big, moved);
    return scene.pick(view, { ...cases.everyHair, x, y });
  });
  edits.push(t);
}
out.editThenPick = median(edits);
log(`edit of layer ${big} (${groom.curves(big).offsets.length - 1} sim guides), then a pick with every hair pickable: median ${median(edits).toFixed(1)} ms`);

// A brush step (200 neighbouring sim guides of the largest layer moved, as
// `setRows` from an edit reply), then a pick: only their clusters refit.
const cv = groom.curves(big);
const steps = [];
for (let i = 0; i < 10; i++) {
  const rows = Uint32Array.from({ length: 200 }, (_, k) => (i * 200 + k) % (cv.offsets.length - 1));
  const pts = Float32Array.from([...rows].flatMap((r) => [...cv.points.subarray(3 * cv.offsets[r], 3 * cv.offsets[r + 1])].map((v, k) => (k % 3 === 1 ? v + 2e-3 : v))));
  const [x, y] = cursors[i % cursors.length];
  const [t] = time(() => {
    scene.setRows(big, rows, pts);
    return scene.pick(view, { ...cases.everyHair, x, y });
  });
  steps.push(t);
}
out.stepThenPick = median(steps);
log(`brush step (200 sim guides of layer ${big} moved), then a pick with every hair pickable: median ${median(steps).toFixed(2)} ms`);

// The reference: a scan of every drawn segment, with the same rule.
for (const [name, req, reps] of [['guides', cases.guides, 10], ['everyHair', cases.everyHair, 2]]) {
  const ms = [];
  let agree = 0;
  for (let i = 0; i < reps; i++) {
    const [x, y] = cursors[i % cursors.length];
    const [t, slow] = time(() => scene.pickScan(view, { ...req, x, y }));
    const fast = scene.pick(view, { ...req, x, y });
    ms.push(t);
    agree += JSON.stringify(slow.hit && [slow.hit.kind, slow.hit.layer, slow.hit.index]) === JSON.stringify(fast.hit && [fast.hit.kind, fast.hit.layer, fast.hit.index]) ? 1 : 0;
  }
  out[`${name}Scan`] = median(ms);
  log(`reference scan, ${name}: median ${median(ms).toFixed(1)} ms (${agree}/${reps} agree with the BVH pick; BVH / scan = ${(out[name].median / median(ms)).toFixed(4)})`);
}
await report(
  { pick_guides_ms: out.guides.median, pick_all_hairs_ms: out.everyHair.median, pick_all_hairs_p90_ms: out.everyHair.p90, pick_after_brush_ms: out.stepThenPick },
  () => {
    console.log(`pick scene built in ${buildMs.toFixed(0)} ms for ${hairs.count} render hairs`);
    console.log(JSON.stringify(out));
  },
);

