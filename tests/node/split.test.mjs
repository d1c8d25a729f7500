// Splitting a layer through the npm package: the new groom, the sculpt and
// style guides carried with their sim guides, and the split undone and redone
// exactly through the workbench (with the history on either side of it).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Groom, SculptSession, Workbench, curveM1 as m1, frontView } from './helpers.mjs';

const allStyle = (s) => s.groom.layers.map((_, layer) => ({ layer, sources: s.styleSources(layer) }));
const comb = (s, x, y, dx, dy) => s.strokeStep(allStyle(s), { kind: 'comb', center: [x, y], delta: [dx, dy], radius: 150, strength: 0.8 }, frontView());
const sculpt = (s) => {
  s.beginStroke('comb');
  for (let i = 0; i < 6; i++) comb(s, 380 + 12 * i, 260, 12, 4);
  s.endStroke();
};
const snap = (s) => s.groom.layers.map((_, l) => ({ sim: s.simPoints(l), style: s.stylePoints(l), sources: s.styleSources(l) }));

/** The split layer's points as one layout again (kept and moved curves in their old order). */
function joined(g, l, kept, moved, keptPts, movedPts) {
  const off = g.curves(l).offsets;
  const out = new Float32Array(3 * off.at(-1));
  for (const [curves, pts] of [[kept, keptPts], [moved, movedPts]]) {
    let at = 0;
    for (const c of curves) {
      const n = 3 * (off[c + 1] - off[c]);
      out.set(pts.subarray(at, at + n), 3 * off[c]);
      at += n;
    }
  }
  return out;
}

test('a split carries the sculpt: style guides exactly, sim guides near it (the left flank of the back split off)', () => {
  const g = Groom.demo({ size: 0.05 });
  g.selectStyleGuides(10, 1);
  const bench = new Workbench(g, new SculptSession(g));
  sculpt(bench.session);
  const before = snap(bench.session);
  const l = g.layers.findIndex((x) => x.name === 'back');
  const { points, offsets } = g.curves(l);
  const n = offsets.length - 1;
  // The left flank, away from the stroke (which combs the middle of the back).
  const left = Array.from({ length: n }, (_, c) => c).filter((c) => points[3 * offsets[c]] < -0.1);
  const right = Array.from({ length: n }, (_, c) => c).filter((c) => points[3 * offsets[c]] >= -0.1);
  bench.split(l, left, 'back_left');
  const s = bench.session;
  const h = bench.groom;
  assert.equal(h.layers.length, g.layers.length + 1);
  assert.equal(h.layers[l + 1].name, 'back_left');
  assert.equal(h.layers[l + 1].curves, left.length);
  const after = snap(s);
  // The other layers are untouched.
  for (let k = 0; k < g.layers.length; k++) {
    if (k === l) continue;
    assert.deepEqual(after[k < l ? k : k + 1].sim, before[k].sim, `layer ${g.layers[k].name}`);
  }
  // Style guides went with their sim guides, their sculpts exactly (others
  // may join them, below).
  const sources = [...before[l].sources];
  const per = before[l].style.length / sources.length;
  const place = new Map([...right.map((c, i) => [c, [l, i]]), ...left.map((c, i) => [c, [l + 1, i]])]);
  sources.forEach((c, k) => {
    const [side, i] = place.get(c);
    const at = [...after[side].sources].indexOf(i);
    assert.ok(at >= 0, `style guide on sim guide ${c} is a style guide of ${h.layers[side].name}`);
    const a = before[l].style.subarray(k * per, (k + 1) * per);
    const b = after[side].style.subarray(at * per, (at + 1) * per);
    assert.ok(a.every((v, j) => Math.abs(v - b[j]) < 1e-5), `its sculpt, sim guide ${c}`);
  });
  // Sim guides: each layer now interpolates only its own style guides, so a
  // sculpt that reached across the cut would be lost there; the split makes
  // the sim guides that moved into style guides sculpted as they were, until
  // every sim guide is within 1 % (M1) of its sculpted shape.
  const now = joined(g, l, right, left, after[l].sim, after[l + 1].sim);
  const moved = m1(offsets, before[l].sim, g.curves(l).points);
  const off = m1(offsets, now, before[l].sim);
  assert.ok(Math.max(...moved) > 10, `the stroke reached the back: ${Math.max(...moved)} %`);
  assert.ok(Math.max(...off) <= 1.0001, `a sim guide is off by ${Math.max(...off).toFixed(2)} % of its length`);
  assert.ok(bench.lastSplitAdded[1] > 0, 'style guides were added where the sculpt crossed the cut');
  console.log(`split carry: worst ${Math.max(...off).toFixed(3)} %, added ${bench.lastSplitAdded}`);
  bench.dispose();
});

test('a side left without style guides gets its own, carrying the sculpt', () => {
  const g = Groom.demo({ size: 0.05 });
  g.selectStyleGuides(10, 1);
  const bench = new Workbench(g, new SculptSession(g));
  sculpt(bench.session);
  const before = snap(bench.session);
  const l = g.layers.findIndex((x) => x.name === 'back');
  const style = new Set(before[l].sources);
  const n = g.layers[l].curves;
  const plain = Array.from({ length: n }, (_, c) => c).filter((c) => !style.has(c));
  const some = plain.slice(0, 12);
  bench.split(l, some, 'patch');
  const after = snap(bench.session);
  assert.ok(after[l + 1].sources.length > 0, 'the new layer has style guides');
  const { offsets } = bench.groom.curves(l + 1);
  // Each of its style guides is sculpted as its sim guide was.
  const oldOff = g.curves(l).offsets;
  after[l + 1].sources.forEach((c, k) => {
    const was = before[l].sim.slice(3 * oldOff[some[c]], 3 * oldOff[some[c] + 1]);
    const per = after[l + 1].style.length / after[l + 1].sources.length;
    const sc = after[l + 1].style.slice(k * per, (k + 1) * per);
    assert.ok(was.every((v, i) => Math.abs(v - sc[i]) < 1e-5), `style guide ${k}`);
  });
  assert.equal(offsets.length - 1, 12);
  bench.dispose();
});

test('a split is undone and redone exactly, with the history on both sides of it', () => {
  const g = Groom.demo({ size: 0.03 });
  g.selectStyleGuides(10, 1);
  const bench = new Workbench(g, new SculptSession(g));
  sculpt(bench.session);
  const first = snap(bench.session);
  const crown = g.layers.findIndex((x) => x.name === 'crown');
  bench.split(crown, [0, 1, 2, 3], 'fringe');
  assert.equal(bench.undoLabel, 'split off fringe');
  assert.deepEqual(bench.splits, [{ layer: crown, curves: [0, 1, 2, 3], name: 'fringe' }]);
  sculpt(bench.session);
  const second = snap(bench.session);
  assert.equal(bench.undoLabel, 'comb');
  // Back: the second stroke, then the split, then the first stroke.
  assert.equal(bench.undo().kind, 'edit');
  assert.equal(bench.undo().kind, 'structure');
  assert.equal(bench.groom, g, 'the groom as it was');
  assert.deepEqual(snap(bench.session), first);
  assert.deepEqual(bench.splits, []);
  assert.equal(bench.redoLabel, 'split off fringe');
  assert.equal(bench.undo().kind, 'edit');
  assert.equal(bench.canUndo, false);
  // Forward again to the end.
  bench.redo();
  assert.deepEqual(snap(bench.session), first);
  assert.equal(bench.redo().kind, 'structure');
  bench.redo();
  assert.deepEqual(snap(bench.session), second);
  assert.equal(bench.canRedo, false);
  // An edit after an undone split forgets it.
  bench.undo();
  bench.undo();
  bench.dropFuture();
  assert.equal(bench.canRedo, false);
  assert.equal(bench.groom.layers.length, g.layers.length);
  bench.dispose();
});

test('a scalp part splits off; bad splits are named errors and change nothing', () => {
  const g = Groom.demo({ size: 0.03 });
  g.selectStyleGuides(10, 1);
  const l = g.layers.findIndex((x) => x.name === 'crown');
  const parts = g.layerParts(l);
  assert.equal(parts.length, 1, 'the crown is on the head only');
  assert.equal(parts[0].curves, g.layers[l].curves);
  assert.equal(g.curvesOnPart(l, parts[0].part).length, g.layers[l].curves);
  const bench = new Workbench(g, new SculptSession(g));
  assert.throws(() => bench.split(l, [], 'x'), /cannot split layer 'crown': no curves are chosen/);
  assert.throws(() => bench.split(l, g.curvesOnPart(l, parts[0].part), 'x'), /rename the layer instead/);
  assert.throws(() => bench.split(l, [0], 'muzzle'), /another layer has it/);
  assert.throws(() => bench.split(l, [1e6], 'x'), /curve 1000000 does not exist/);
  assert.equal(bench.groom, g);
  assert.equal(bench.canUndo, false);
  bench.dispose();
});
