// The strand simulation through the wasm build: steps under the demo motions,
// deterministic across runs, lengths kept, and named errors across the boundary.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Groom, MOTIONS, motionDuration } from './helpers.mjs';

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

test('a playback seeks to the frames that playing gives; post-simulation with no sculpt is the simulation exactly', () => {
  const groom = Groom.demo({ size: 0.02 });
  const style = groom.selectStyleGuides(5, 1);
  assert.ok(style.some((s) => s.length > 0));
  const mover = groom.styleMover({ mode: 'post' });
  const pb = groom.playback({ motion: 'head-turn', fps: 24, frames: 30 });
  assert.equal(pb.frameCount, 30);
  const played = [];
  for (let f = 0; f < 30; f++) {
    pb.seek(f);
    played.push(pb.points(0));
    assert.equal(pb.applyTo(mover), 0, `frame ${f}: nothing sculpted`);
    for (let l = 0; l < groom.layers.length; l++) {
      if (groom.layers[l].role !== 'sim' || mover.styleCount(l) === 0) continue;
      assert.deepEqual(mover.moved(l), pb.points(l), `frame ${f}, layer ${l}: the simulation exactly`);
    }
  }
  for (const f of [20, 3, 29, 0, 11]) {
    pb.seek(f);
    assert.deepEqual(pb.points(0), played[f], `seek to ${f}`);
  }
  // The scalp moves with the head; frame 0 is the rest.
  pb.seek(0);
  const rest = groom.scalp().positions;
  assert.deepEqual(pb.scalp(), rest);
  pb.seek(15);
  assert.ok(pb.scalp().some((v, i) => v !== rest[i]));
  // A sculpt made at a frame (the mover holds frame 29, as last applied)
  // rides on the motion: the sculpted layer differs from the simulation.
  const l = groom.layers.findIndex((x, i) => x.role === 'sim' && mover.styleCount(i) > 0);
  pb.seek(29);
  const rest0 = mover.styleRest(l, 0);
  const lifted = rest0.map((v, i) => (i % 3 === 1 && i > 2 ? v + 0.01 * Math.floor(i / 3) : v));
  mover.setSculpt(l, 0, lifted);
  assert.ok(pb.applyTo(mover) > 0);
  const sim = pb.points(l);
  assert.ok(mover.moved(l).some((v, i) => Math.abs(v - sim[i]) > 1e-3));
  // Tracking the frame it was made on gives the sculpt back; at rest it is carried along.
  const back = mover.sculpts(l, Uint32Array.of(0));
  assert.ok(back.every((v, i) => Math.abs(v - lifted[i]) < 1e-5));
  mover.atRest(groom);
  const atRest = mover.sculpts(l, Uint32Array.of(0));
  const restNow = mover.styleRest(l, 0);
  assert.ok(atRest.some((v, i) => Math.abs(v - restNow[i]) > 1e-3));
  assert.deepEqual(restNow, groom.curves(l).points.slice(3 * groom.curves(l).offsets[mover.styleSources(l)[0]], 3 * groom.curves(l).offsets[mover.styleSources(l)[0] + 1]));
  // Pre-simulation: the mover's output is the rest the solver starts from.
  const pre = groom.styleMover({ mode: 'pre' });
  pre.setSculpt(l, 0, lifted);
  pre.apply(l);
  pb.setRest(pre);
  assert.equal(pb.frame, 0);
  assert.deepEqual(pb.points(l), pre.moved(l));
  assert.equal(pb.applyTo(pre), 0, 'a pre-simulation mover is left as it is');
  assert.throws(() => pb.seek(-1), /frame -1 is not a whole number/);
  // By default a playback is the motion's keys and half a second of settling.
  assert.equal(motionDuration('head-turn'), 3);
  const whole = groom.playback({ motion: 'head-turn' });
  assert.equal(whole.frameCount, 85);
  assert.equal(whole.fps, 24);
  whole.dispose();
  assert.throws(() => motionDuration('dance'), /'dance' is not a motion/);
  assert.throws(() => groom.cachePlayback(), /no animation/);
  assert.throws(() => groom.playback({ motion: 'head-turn', fps: 5 }), /frame rate = 5 is outside \[10, 480\]/);
  for (const x of [pb, mover, pre, groom]) x.dispose();
});

test('a post-simulation playback shared by layer between wasm instances styles every layer with the bits of one playback', async () => {
  const { inOtherInstance } = await import('./helpers.mjs');
  const { playShare } = await import('./workers/playback-part.mjs');
  const size = 0.03;
  const frames = [4, 12, 6, 15];
  const here = (share) => {
    const g = Groom.demo({ size });
    const r = playShare(g, frames, share);
    g.dispose();
    return r;
  };
  const whole = here(undefined);
  const of = 3;
  const parts = [here({ index: 0, of }), ...(await Promise.all([1, 2].map((index) => inOtherInstance('playback-share.mjs', { size, frames, share: { index, of } }))))];
  // Every sim layer in exactly one part, and each part some.
  assert.deepEqual(parts.flatMap((p) => p.layers).sort((a, b) => a - b), whole.layers);
  assert.ok(parts.every((p) => p.layers.length > 0), JSON.stringify(parts.map((p) => p.layers)));
  for (const p of parts) {
    frames.forEach((f, i) => {
      for (const l of p.layers) assert.ok(Buffer.from(p.styled[i][l]).equals(Buffer.from(whole.styled[i][l])), `frame ${f}, layer ${l}`);
    });
  }
  // Another part's layer is refused by name.
  const g = Groom.demo({ size });
  const pb = g.playback({ motion: 'head-turn', share: { index: 0, of } });
  const theirs = parts[1].layers[0];
  assert.throws(() => pb.points(theirs), /another part of the pool plays this one/);
  assert.throws(() => g.playback({ motion: 'nod', share: { index: 3, of } }), /share/);
  pb.dispose();
  g.dispose();
});
