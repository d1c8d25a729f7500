// A/B comparison (review sessions): two sides of the groom on show — methods, sessions, shot
// frames — evaluated at rest and compared in the core; the figures equal an independent Node
// computation that follows the definitions in tuft_core::compare.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Groom, SculptSession, comb, compareGuides, evaluateSide, simLayers, MOVER_METHODS } from './helpers.mjs';

/** The figures by their definitions, in plain JavaScript (f64 from the f32 points). */
function reference(groom, a, b) {
  const disp = [];
  let lengthChangeMax = 0;
  let guidesMoved = 0;
  for (const l of simLayers(groom)) {
    const off = groom.curves(l).offsets;
    const [pa, pb] = [a[l], b[l]];
    const at = (p, i) => [p[3 * i], p[3 * i + 1], p[3 * i + 2]];
    const dist = (x, y) => Math.sqrt((x[0] - y[0]) * (x[0] - y[0]) + (x[1] - y[1]) * (x[1] - y[1]) + (x[2] - y[2]) * (x[2] - y[2]));
    for (let c = 0; c + 1 < off.length; c++) {
      let d = 0;
      let la = 0;
      let lb = 0;
      for (let i = off[c]; i < off[c + 1]; i++) {
        d = Math.max(d, dist(at(pa, i), at(pb, i)));
        if (i > off[c]) {
          la += dist(at(pa, i), at(pa, i - 1));
          lb += dist(at(pb, i), at(pb, i - 1));
        }
      }
      const change = la > 0 ? Math.abs(lb / la - 1) : lb > 0 ? 1 : 0;
      lengthChangeMax = Math.max(lengthChangeMax, change);
      if (d > 0.01 * la) guidesMoved++;
      disp.push(d);
    }
  }
  const n = disp.length;
  const mean = disp.reduce((s, x) => s + x, 0) / n;
  const sorted = [...disp].sort((x, y) => x - y);
  return { maxDisplacement: sorted[n - 1], meanDisplacement: mean, p95Displacement: sorted[Math.round(0.95 * (n - 1))], lengthChangeMax, guidesMoved, guides: n, disp };
}

const FIGURES = ['maxDisplacement', 'meanDisplacement', 'p95Displacement', 'lengthChangeMax', 'guidesMoved', 'guides'];

function combed() {
  const g = Groom.demo({ size: 0.05 });
  g.selectStyleGuides(8, 1);
  const s = new SculptSession(g);
  comb(s, 380, 260, 14, 5);
  comb(s, 300, 320, -12, 8);
  return { g, s };
}

test('mover against each kernel baseline: the core figures equal the Node computation', () => {
  const { g, s } = combed();
  const a = evaluateSide(s, { method: 'mover' });
  for (const method of MOVER_METHODS.filter((m) => m !== 'mover')) {
    const b = evaluateSide(s, { method });
    const r = compareGuides(g, a, b, { largest: 5 });
    const ref = reference(g, a, b);
    for (const k of FIGURES) assert.equal(r[k], ref[k], `${method}: ${k}`);
    assert.ok(r.maxDisplacement > 0 && r.guidesMoved > 0, `${method} differs from the mover somewhere`);
    // Per guide, in layer order, as the colours of the difference map.
    const flat = simLayers(g).flatMap((l) => [...r.perGuide[l]]);
    assert.deepEqual(flat, ref.disp.map((x) => Math.fround(x)));
    assert.equal(r.largest.length, 5);
    assert.equal(r.largest[0].displacement, r.maxDisplacement);
    for (let i = 1; i < 5; i++) assert.ok(r.largest[i].displacement <= r.largest[i - 1].displacement, 'largest first');
    for (const x of r.largest) assert.equal(Math.fround(x.displacement), r.perGuide[x.layer][x.guide]);
  }
  // The session on show is untouched by the sides evaluated beside it.
  assert.equal(s.method, 'mover');
  assert.deepEqual(evaluateSide(s, { method: 'mover' }), a);
});

test('a side compared with itself differs nowhere, and the scalp map is blank only on bare skin', () => {
  const { g, s } = combed();
  const a = evaluateSide(s, { method: 'mover' });
  const same = compareGuides(g, a, a);
  for (const k of ['maxDisplacement', 'meanDisplacement', 'p95Displacement', 'lengthChangeMax', 'guidesMoved']) assert.equal(same[k], 0, k);
  assert.equal(same.largest.length, 0);
  const r = compareGuides(g, a, evaluateSide(s, { method: 'kernel-world' }));
  const { regions } = g.scalp();
  assert.equal(r.scalp.length, regions.length);
  regions.forEach((reg, v) => {
    if (reg === 65535) assert.ok(Number.isNaN(r.scalp[v]), `bare vertex ${v}`);
    else assert.ok(r.scalp[v] >= 0 && r.scalp[v] <= Math.fround(r.maxDisplacement), `vertex ${v}: ${r.scalp[v]} within the guides' range`);
  });
});

test('a session side and a shot-frame side evaluate as those sessions show them, leaving the groom as it was', () => {
  const { g, s } = combed();
  const onShow = evaluateSide(s, { method: 'mover' });
  // Another session: its own style-guide set (regenerated at 15 %) and one more stroke.
  const other = new SculptSession(g);
  other.adopt(s.state());
  other.regenerate(15, 3);
  comb(other, 340, 280, 10, -6);
  const otherState = other.state();
  const expected = simLayers(g).map((l) => other.simPoints(l).slice());
  other.dispose();
  // That session left the groom's sets at 15 %; the session on show keeps its own.
  simLayers(g).forEach((l) => g.setStyleGuides(l, s.styleSources(l)));
  const sets = simLayers(g).map((l) => g.styleGuides(l).slice());
  const side = evaluateSide(s, { state: otherState, method: 'mover' });
  simLayers(g).forEach((l, i) => assert.deepEqual(side[l], expected[i], `layer ${l} as the other session shows it`));
  simLayers(g).forEach((l, i) => assert.deepEqual(g.styleGuides(l), sets[i], 'the groom keeps its style-guide sets'));
  assert.deepEqual(evaluateSide(s, { method: 'mover' }), onShow, 'the session on show is untouched');
  const r = compareGuides(g, onShow, side);
  assert.ok(r.guidesMoved > 0);

  // A shot frame: halfway between keys 0 and 1 of an emote.
  s.saveEmote('lean');
  s.setEmoteWeights({ lean: 0 });
  s.addShot({ name: 'sc10', start: 1, end: 21, mode: 'post', motion: 'none' });
  s.keyShot('sc10', 1, { lean: 0 });
  s.keyShot('sc10', 21, { lean: 1 });
  const mid = evaluateSide(s, { method: 'mover', shot: 'sc10', frame: 11 });
  s.poseShotFrame('sc10', 11);
  simLayers(g).forEach((l) => assert.deepEqual(mid[l], s.simPoints(l), `layer ${l}: the shot's frame 11`));
  assert.throws(() => evaluateSide(s, { method: 'mover', shot: 'nope' }), /no shot is called 'nope' \(shots: sc10\)/);
});

test('sides of different grooms are refused with a message naming the layer', () => {
  const { g, s } = combed();
  const a = evaluateSide(s, { method: 'mover' });
  const l = simLayers(g)[0];
  const b = a.map((p, i) => (i === l ? p.subarray(0, p.length - 3) : p));
  assert.throws(() => compareGuides(g, a, b), new RegExp(`compare layer ${l}: side b has \\d+ floats where its curves need \\d+`));
});
