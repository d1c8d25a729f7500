import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Groom } from './helpers.mjs';

function rotateAboutRoot(p, angle) {
  // About the world y axis through the first point.
  const out = new Float32Array(p.length);
  const [x0, y0, z0] = [p[0], p[1], p[2]];
  const c = Math.cos(angle);
  const s = Math.sin(angle);
  for (let i = 0; i < p.length; i += 3) {
    const [x, y, z] = [p[i] - x0, p[i + 1] - y0, p[i + 2] - z0];
    out[i] = x0 + c * x + s * z;
    out[i + 1] = y0 + y;
    out[i + 2] = z0 - s * x + c * z;
  }
  return out;
}

test('the mover leaves sim guides unchanged without a sculpt and moves them with one', () => {
  const g = Groom.demo({ size: 0.03 });
  const sel = g.selectStyleGuides(5, 1);
  for (const method of ['mover', 'kernel-gated']) {
    const m = g.styleMover({ method });
    const l = 9;
    const rest = g.curves(l).points;
    assert.deepEqual(m.apply(l), rest, `${method}: identity`);
    const changed = m.setSculpt(l, 0, rotateAboutRoot(m.styleRest(l, 0), 0.6));
    assert.ok(changed.length > 0);
    const moved = m.apply(l);
    const o = g.curves(l).offsets;
    let maxMove = 0;
    for (const r of changed) {
      for (let k = 3 * o[r]; k < 3 * o[r + 1]; k++) maxMove = Math.max(maxMove, Math.abs(moved[k] - rest[k]));
    }
    assert.ok(maxMove > 1e-4, `${method}: sim guides follow the sculpt (${maxMove})`);
    // The source sim guide of style guide 0 becomes its sculpt (mover only).
    if (method === 'mover') {
      const src = sel[l][0];
      const want = rotateAboutRoot(m.styleRest(l, 0), 0.6);
      for (let i = 0; i < want.length; i++) assert.ok(Math.abs(moved[3 * o[src] + i] - want[i]) < 1e-5);
    }
    m.resetSculpt(l);
    assert.deepEqual(m.apply(l), rest);
    m.dispose();
  }
  g.dispose();
});

test('style-mover errors are named', () => {
  const g = Groom.demo({ size: 0.02 });
  assert.throws(() => g.styleMover(), /no style guides/);
  g.selectStyleGuides(5, 1);
  assert.throws(() => g.styleMover({ method: 'magic' }), /method 'magic' is unknown/);
  assert.throws(() => g.styleMover({ mode: 'mid' }), /mode 'mid' is unknown/);
  const m = g.styleMover();
  assert.throws(() => m.setSculpt(0, 0, new Float32Array([0, 0, NaN])), /sculpt points/);
  assert.throws(() => m.styleRest(0, 999), /style guide 999 does not exist/);
  assert.throws(() => m.applyRows(0, new Uint32Array([1e6])), /sim guide 1000000 does not exist/);
  m.dispose();
  g.dispose();
});

test('manual add and remove of a style guide refactors one layer', () => {
  const g = Groom.demo({ size: 0.03 });
  const sel = g.selectStyleGuides(5, 1);
  const m = g.styleMover();
  const l = 9;
  const n = g.layers[l].curves;
  const extra = [...Array(n).keys()].find((i) => !sel[l].includes(i));
  const added = g.setLayerStyleGuides(m, l, Uint32Array.from([...sel[l], extra]));
  assert.equal(added.length, sel[l].length + 1);
  assert.equal(m.styleCount(l), added.length);
  assert.deepEqual(g.styleGuides(l), added);
  const removed = g.setLayerStyleGuides(m, l, sel[l]);
  assert.deepEqual([...removed], [...sel[l]]);
  assert.throws(() => g.setLayerStyleGuides(m, l, Uint32Array.from([n + 5])), /style guide source/);
  m.dispose();
  g.dispose();
});
