import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Groom, inOtherInstance } from './helpers.mjs';

// A sculpt that stands a guide up: a rigid turn about its root by `angle`
// towards the root normal n (lengths kept, and the scalp's floor leaves it
// as it is).
function raised(p, n, angle) {
  const k = p.length - 3;
  const chord = [p[k] - p[0], p[k + 1] - p[1], p[k + 2] - p[2]];
  const ax = [chord[1] * n[2] - chord[2] * n[1], chord[2] * n[0] - chord[0] * n[2], chord[0] * n[1] - chord[1] * n[0]];
  const len = Math.hypot(...ax);
  const [x, y, z] = ax.map((a) => a / len);
  const c = Math.cos(angle);
  const s = Math.sin(angle);
  const out = new Float32Array(p.length);
  for (let i = 0; i < p.length; i += 3) {
    const v = [p[i] - p[0], p[i + 1] - p[1], p[i + 2] - p[2]];
    const d = x * v[0] + y * v[1] + z * v[2];
    const cr = [y * v[2] - z * v[1], z * v[0] - x * v[2], x * v[1] - y * v[0]];
    // Rodrigues: v c + (a × v) s + a (a · v)(1 − c).
    for (let a = 0; a < 3; a++) out[i + a] = p[a] + v[a] * c + cr[a] * s + [x, y, z][a] * d * (1 - c);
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
    const normal = g.curves(l).rootNormals.slice(3 * sel[l][0], 3 * sel[l][0] + 3);
    const sculpt = raised(m.styleRest(l, 0), normal, 0.4);
    const changed = m.setSculpt(l, 0, sculpt);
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
      const want = sculpt;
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

test('the mover set up from parts made in other wasm instances is the mover set up in one, bit for bit', async () => {
  const [size, seed] = [0.05, 2022];
  const g = Groom.demo({ size, seed });
  const sets = g.selectStyleGuides(5, 1);
  // Every style guide of every layer turned about its root, then every layer applied.
  const sculpted = (m) =>
    g.layers.map((_, l) => {
      const n = m.styleCount(l);
      if (n === 0) return new Uint8Array(0);
      for (let k = 0; k < n; k++) {
        const rest = m.styleRest(l, k);
        const normal = g.curves(l).rootNormals.slice(3 * sets[l][k], 3 * sets[l][k] + 3);
        m.setSculpt(l, k, raised(rest, normal, 0.3 + 0.01 * k));
      }
      const out = m.apply(l);
      return new Uint8Array(out.buffer.slice(out.byteOffset, out.byteOffset + out.byteLength));
    });
  const whole = g.styleMover();
  const want = sculpted(whole);
  whole.dispose();
  const of = 3;
  const others = await Promise.all([1, 2].map((index) => inOtherInstance('mover-share.mjs', { size, seed, styleGuides: sets, share: { index, of } })));
  const weights = [...g.moverWeights({ index: 0, of }), ...others.flat()];
  // Each sim layer with style guides is made by exactly one part.
  const layers = weights.map((w) => w.layer).sort((a, b) => a - b);
  assert.deepEqual(layers, g.layers.flatMap((l, i) => (l.role === 'sim' && sets[i].length ? [i] : [])));
  assert.ok(others.every((p) => p.length > 0), 'every worker has some layers');
  const m = g.styleMover({ weights });
  const got = sculpted(m);
  m.dispose();
  got.forEach((b, l) => assert.ok(Buffer.from(b).equals(Buffer.from(want[l])), `layer ${l} differs`));
  // Weights made for other style guides are refused by name; the groom is untouched.
  const wrong = weights.map((w) => ({ ...w, style: w.style.map((s) => s + 1) }));
  assert.throws(() => g.styleMover({ weights: wrong }), /mover weights/);
  assert.throws(() => g.moverWeights({ index: 3, of: 3 }), /share/);
  g.dispose();
});
