import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Groom } from './helpers.mjs';

test('render hairs are packed at 24 bytes per hair, grouped by layer, weights summing to one', () => {
  const g = Groom.demo({ size: 0.02 });
  const r = g.renderHairs(30000, 1);
  assert.equal(r.bytesPerHair, 24);
  const bytes = r.triangle.byteLength + r.uv.byteLength + r.guides.byteLength + r.weights.byteLength;
  assert.equal(bytes, 24 * r.count);
  assert.ok(Math.abs(r.count - 30000) < 1000, `${r.count}`);
  assert.equal(r.layerStart.length, g.layers.length + 1);
  assert.equal(r.layerStart.at(-1), r.count);
  for (let l = 0; l < g.layers.length; l++) {
    for (let h = r.layerStart[l]; h < r.layerStart[l + 1]; h++) {
      let s = 0;
      for (let k = 0; k < 4; k++) {
        s += r.weights[4 * h + k];
        assert.ok(r.guides[4 * h + k] < g.layers[l].curves);
      }
      assert.equal(s, 65535);
    }
  }
  g.dispose();
});

test('raising the render-hair count adds hairs and keeps the existing ones in place', () => {
  const g = Groom.demo({ size: 0.02 });
  const a = g.renderHairs(8000, 4);
  const b = g.renderHairs(16000, 4);
  const key = (r, h) => `${r.triangle[h]}:${r.uv[2 * h]}:${r.uv[2 * h + 1]}`;
  for (let l = 0; l < g.layers.length; l++) {
    const set = new Set();
    for (let h = b.layerStart[l]; h < b.layerStart[l + 1]; h++) set.add(key(b, h));
    for (let h = a.layerStart[l]; h < a.layerStart[l + 1]; h++) assert.ok(set.has(key(a, h)), `layer ${l} hair ${h} moved`);
  }
  g.dispose();
});
