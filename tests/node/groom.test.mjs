import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Groom, SCOPES } from './helpers.mjs';

test('full-size demo: 12,000 sim guides of 32 points in >= 12 layers over the four scopes', () => {
  const g = Groom.demo({ size: 1 });
  try {
    assert.equal(g.simGuideCount, 12000);
    assert.ok(g.layers.length >= 12, `${g.layers.length} layers`);
    assert.deepEqual([...new Set(g.layers.map((l) => l.scope))].sort(), [...SCOPES].sort());
    for (const l of g.layers) {
      assert.equal(l.points, l.curves * 32, l.name);
      const c = g.curves(l === g.layers[0] ? 0 : g.layers.indexOf(l));
      assert.equal(c.offsets.length, l.curves + 1);
      assert.equal(c.rootNormals.length, 3 * l.curves);
    }
    const s = g.scalp();
    const faces = s.faceOffsets.length - 1;
    let quads = 0;
    for (let f = 0; f < faces; f++) quads += s.faceOffsets[f + 1] - s.faceOffsets[f] === 4 ? 1 : 0;
    assert.ok(quads > 0.9 * faces, `quad-dominant: ${quads}/${faces}`);
    assert.equal(s.positions.length, s.normals.length);
    assert.equal(s.regions.length, s.positions.length / 3);
  } finally {
    g.dispose();
  }
});

test('the size parameter scales the demo and the seed makes it reproducible', () => {
  const a = Groom.demo({ size: 0.02, seed: 5 });
  const b = Groom.demo({ size: 0.02, seed: 5 });
  const c = Groom.demo({ size: 0.02, seed: 6 });
  assert.ok(a.simGuideCount >= 240 && a.simGuideCount < 300, `${a.simGuideCount}`);
  assert.deepEqual(a.curves(0).points, b.curves(0).points);
  assert.notDeepEqual(a.curves(0).points, c.curves(0).points);
  for (const g of [a, b, c]) g.dispose();
});

test('demo roots lie on the scalp (binding distance reported as 0)', () => {
  const g = Groom.demo({ size: 0.02 });
  for (let l = 0; l < g.layers.length; l++) assert.ok(g.rootDistances(l).every((d) => d === 0));
  g.dispose();
});

test('style guides: k-means picks distinct sim guides per layer at the given percentage', () => {
  const g = Groom.demo({ size: 0.05 });
  const sel = g.selectStyleGuides(5, 3);
  sel.forEach((s, l) => {
    const n = g.layers[l].curves;
    // k = max(1, round(p·N)), raised where a layer has more connected regions than that.
    const k = Math.max(1, Math.round(0.05 * n));
    assert.ok(s.length >= k && s.length <= Math.max(k, 5), `${g.layers[l].name}: ${s.length} vs ${k}`); // the ringed tail layers have 5 regions
    assert.equal(new Set(s).size, s.length);
    assert.ok(s.every((i) => i < n));
  });
  assert.deepEqual(g.selectStyleGuides(5, 3), sel, 'same seed, same result');
  g.dispose();
});
