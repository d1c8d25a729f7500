// Picking through the wasm build: the BVH pick equals the core's scan of
// every segment, agrees with an independent JS scan of the sim guides, and
// bad input gets named errors.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Groom, lookAt } from './helpers.mjs';

const W = 800;
const H = 600;

function setup() {
  const groom = Groom.demo({ size: 0.02 });
  const hairs = groom.renderHairs(8000, 3);
  const scene = groom.pickScene(hairs);
  const sc = groom.scalp().positions;
  const c = [0, 1, 2].map((k) => {
    let lo = Infinity;
    let hi = -Infinity;
    for (let i = k; i < sc.length; i += 3) (lo = Math.min(lo, sc[i])), (hi = Math.max(hi, sc[i]));
    return (lo + hi) / 2;
  });
  const eye = [c[0] + 0.6, c[1] + 0.4, c[2] + 1.5];
  const viewProj = lookAt(eye, c, 0.7, W / H, 0.01, 20);
  return { groom, hairs, scene, view: { viewProj, width: W, height: H } };
}

/** Clip coordinates of p. */
const clip = (m, p) => [0, 1, 2, 3].map((r) => m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r]);
const screen = (q) => [((q[0] / q[3] + 1) / 2) * W, ((1 - q[1] / q[3]) / 2) * H];

/** Sim-guide cursor points: the 5th point of every 11th guide of every layer, on screen. */
function cursors(groom, view) {
  const out = [];
  groom.layers.forEach((_, l) => {
    const cv = groom.curves(l);
    for (let g = 0; g + 1 < cv.offsets.length; g += 11) {
      const i = Math.min(cv.offsets[g] + 5, cv.offsets[g + 1] - 1);
      const q = clip(view.viewProj, cv.points.subarray(3 * i, 3 * i + 3));
      const [x, y] = screen(q);
      if (q[3] > 0 && x > 0 && x < W && y > 0 && y < H) out.push([x + 1.5, y - 1]);
    }
  });
  return out;
}

test('the BVH pick equals the core\'s scan of every drawn segment, for every kind, with and without the scalp hiding', () => {
  const { groom, hairs, scene, view } = setup();
  const n = groom.layers.length;
  const counts = groom.layers.map((_, l) => hairs.layerStart[l + 1] - hairs.layerStart[l]);
  const kinds = new Set();
  for (const scalpOccludes of [true, false]) {
    const req = { scalpOccludes, hairsDrawn: counts, pointsPerHair: 8, pickable: Array.from({ length: n }, () => ({ renderHairs: true, simGuides: true, styleGuides: false })) };
    for (const [x, y] of cursors(groom, view).slice(0, 25)) {
      const fast = scene.pick(view, { ...req, x, y });
      const slow = scene.pickScan(view, { ...req, x, y });
      assert.deepEqual(fast.hit, slow.hit, `(${x}, ${y})`);
      assert.ok(fast.stats.segments <= slow.stats.segments);
      if (fast.hit) kinds.add(fast.hit.kind);
    }
  }
  assert.deepEqual([...kinds].sort(), ['renderHairs', 'simGuides']);
  scene.dispose();
  groom.dispose();
});

test('sim-guide picks agree with an independent JS scan (f64, the same rule)', () => {
  const { groom, scene, view } = setup();
  const n = groom.layers.length;
  const req = { scalpOccludes: false, hairsDrawn: groom.layers.map(() => 0), pointsPerHair: 8, pickable: Array.from({ length: n }, () => ({ renderHairs: false, simGuides: true, styleGuides: false })) };
  const curves = groom.layers.map((_, l) => groom.curves(l));
  const jsPick = (x, y) => {
    const cands = [];
    curves.forEach((cv, layer) => {
      for (let g = 0; g + 1 < cv.offsets.length; g++) {
        let best = null;
        for (let i = cv.offsets[g]; i + 1 < cv.offsets[g + 1]; i++) {
          const a = clip(view.viewProj, cv.points.subarray(3 * i, 3 * i + 3));
          const b = clip(view.viewProj, cv.points.subarray(3 * i + 3, 3 * i + 6));
          if (a[3] <= 0 || b[3] <= 0) continue;
          const [pa, pb] = [screen(a), screen(b)];
          const ab = [pb[0] - pa[0], pb[1] - pa[1]];
          const l2 = ab[0] ** 2 + ab[1] ** 2;
          const t = l2 > 0 ? Math.min(1, Math.max(0, ((x - pa[0]) * ab[0] + (y - pa[1]) * ab[1]) / l2)) : 0;
          const d = Math.hypot(x - pa[0] - ab[0] * t, y - pa[1] - ab[1] * t);
          const depth = 1 / ((1 - t) / a[3] + t / b[3]);
          if (d <= 8) cands.push({ layer, index: g, d, depth });
          if (d <= 8 && (!best || d < best.d)) best = { layer, index: g, d, depth };
        }
      }
    });
    const on = cands.filter((c) => c.d <= 0.5).sort((p, q) => p.depth - q.depth);
    if (on.length) return on[0];
    // Nearest per curve, then the front-most within half a pixel of the nearest.
    const per = new Map();
    for (const c of cands) {
      const k = `${c.layer}:${c.index}`;
      if (!per.has(k) || c.d < per.get(k).d) per.set(k, c);
    }
    const near = [...per.values()].sort((p, q) => p.d - q.d);
    if (!near.length) return null;
    return near.filter((c) => c.d <= near[0].d + 0.5).sort((p, q) => p.depth - q.depth)[0];
  };
  let agree = 0;
  const cs = cursors(groom, view).slice(0, 40);
  for (const [x, y] of cs) {
    const a = scene.pick(view, { ...req, x, y }).hit;
    const b = jsPick(x, y);
    if ((a === null && b === null) || (a && b && a.layer === b.layer && a.index === b.index)) agree++;
    else if (a && b) assert.ok(Math.abs(a.distance - b.d) < 0.51, `(${x}, ${y}): ${JSON.stringify(a)} vs ${JSON.stringify(b)}`);
  }
  // f32 in the core and f64 here can split exact ties at the half-pixel line; nothing else.
  assert.ok(agree >= cs.length - 2, `${agree} of ${cs.length}`);
  scene.dispose();
  groom.dispose();
});

test('bad pick input gets named errors and leaves the scene usable', () => {
  const { groom, hairs, scene, view } = setup();
  const n = groom.layers.length;
  const req = { x: 10, y: 10, hairsDrawn: groom.layers.map(() => 0), pickable: Array.from({ length: n }, () => ({ renderHairs: false, simGuides: true, styleGuides: false })) };
  assert.throws(() => scene.pick({ ...view, viewProj: [1, 2, 3] }, req), /view-projection matrix: 3 values; expected 16/);
  assert.throws(() => scene.pick(view, { ...req, x: NaN }), /cursor x/);
  assert.throws(() => scene.pick(view, { ...req, pickable: [] }), /pickable flags/);
  assert.throws(() => scene.pick(view, { ...req, pointsPerHair: 100 }), /points per hair/);
  assert.throws(() => scene.setPoints(0, new Float32Array(5)), /sim-guide points/);
  assert.throws(() => scene.setRows(0, Uint32Array.of(1e6), new Float32Array(0)), /sim-guide row/);
  assert.throws(() => scene.setScalp(new Float32Array(3), new Float32Array(3)), /scalp positions/);
  assert.throws(() => groom.pickScene({ ...hairs, uv: new Uint16Array(1) }), /uv has 1 values/);
  assert.doesNotThrow(() => scene.pick(view, req));
  scene.dispose();
  assert.throws(() => scene.pick(view, req), /disposed/);
  groom.dispose();
});
