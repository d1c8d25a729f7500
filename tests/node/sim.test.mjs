// The strand simulation through the wasm build: steps under the demo motions,
// deterministic across runs, lengths kept, and named errors across the boundary.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Groom, MOTIONS } from './helpers.mjs';

test('every demo motion steps the sim guides; the same run gives the same bits; lengths hold', () => {
  const groom = Groom.demo({ size: 0.02 });
  const run = (motion) => {
    const sim = groom.simulation();
    for (let f = 0; f < 48; f++) sim.step(motion, f / 24, 1 / 24);
    const out = [...sim.layers].map((_, i) => sim.points(i));
    const err = sim.maxLengthError();
    sim.dispose();
    return { out, err };
  };
  for (const m of MOTIONS) {
    const a = run(m);
    const b = run(m);
    assert.ok(a.out.every((p) => p.every(Number.isFinite)), m);
    assert.deepEqual(a.out, b.out, `${m} is deterministic`);
    assert.ok(a.err < 2e-3, `${m}: length error ${a.err}`);
  }
  // Under gravity the strands move from their rest shape.
  const sim = groom.simulation();
  const rest = sim.points(0);
  for (let f = 0; f < 30; f++) sim.step('still', f / 60, 1 / 60);
  const now = sim.points(0);
  assert.ok(now.some((v, i) => Math.abs(v - rest[i]) > 1e-3));
  sim.dispose();
  groom.dispose();
});

test('bad simulation input is a named Error, not a crash', () => {
  const groom = Groom.demo({ size: 0.01 });
  const sim = groom.simulation();
  assert.throws(() => sim.step('dance', 0, 1 / 60), /'dance' is not a motion \(expected still, head-turn, nod, shake, jump\)/);
  assert.throws(() => sim.step('nod', 0, 0), /time step 0 s is not in \(0, 0\.1\]/);
  assert.throws(() => sim.step('nod', NaN, 1 / 60), /simulation time NaN is not finite/);
  assert.throws(() => sim.points(99), /simulated layer 99 does not exist/);
  const bad = { gravity: [0, NaN, 0], damping: 1, bend: 0.3, shape: 0, ftlDamping: 0.9, margin: 0 };
  assert.throws(() => groom.simulation(bad), /simulation parameter gravity\.y = NaN is outside/);
  assert.throws(() => sim.setParams(0, { ...bad, gravity: [0, -9.8, 0], bend: 2 }), /bend = 2 is outside \[0, 1\]/);
  sim.step('nod', 0.1, 1 / 60);
  sim.dispose();
  groom.dispose();
});
