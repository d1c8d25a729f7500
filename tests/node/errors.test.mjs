import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Groom, meshSummary } from './helpers.mjs';

const quad = () => ({
  offsets: new Uint32Array([0, 4]),
  indices: new Uint32Array([0, 1, 2, 3]),
  positions: new Float32Array([0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0]),
});

test('a valid polygon mesh is summarised', () => {
  const q = quad();
  assert.deepEqual(meshSummary(q.offsets, q.indices, q.positions), { vertices: 4, faces: 1, triangles: 0, quads: 1, ngons: 0 });
});

test('bad meshes throw a JS Error naming what is wrong (never a wasm trap)', () => {
  const cases = [
    [(q) => (q.positions[4] = NaN), /vertex 1 has a NaN/],
    [(q) => (q.indices[2] = 9), /face 0 refers to vertex 9, but the mesh has 4 vertices/],
    [(q) => (q.indices[2] = 0), /face 0 lists vertex 0 twice/],
    [(q) => (q.offsets = new Uint32Array([0, 5])), /last offset/],
    [(q) => (q.positions = q.positions.subarray(0, 11)), /not a multiple of 3/],
  ];
  for (const [mutate, re] of cases) {
    const q = quad();
    mutate(q);
    assert.throws(() => meshSummary(q.offsets, q.indices, q.positions), (e) => e instanceof Error && re.test(e.message));
  }
  // The module is still usable after errors.
  const q = quad();
  assert.equal(meshSummary(q.offsets, q.indices, q.positions).faces, 1);
});

test('bad parameters throw named errors', () => {
  assert.throws(() => Groom.demo({ size: NaN }), /parameter 'size' is NaN/);
  assert.throws(() => Groom.demo({ size: 3 }), /parameter 'size' is 3/);
  assert.throws(() => Groom.demo({ seed: -1 }), /parameter 'seed'/);
  const g = Groom.demo({ size: 0.01 });
  assert.throws(() => g.renderHairs(1e9), /render hairs is more than the limit/);
  assert.throws(() => g.renderHairs(NaN), /parameter 'count'/);
  assert.throws(() => g.curves(99), /layer index 99 does not exist/);
  assert.throws(() => g.selectStyleGuides(0), /parameter 'percent'/);
  g.dispose();
  assert.throws(() => g.scalp(), /disposed/);
});
