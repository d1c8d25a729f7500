import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Groom, GroomDocument, SculptSession, evaluateSide, frontView, inOtherInstance, openSession } from './helpers.mjs';

function allStyle(s) {
  return s.groom.layers.map((_, layer) => ({ layer, sources: s.styleSources(layer) }));
}

function snapshot(s) {
  return s.groom.layers.map((_, l) => ({ sim: s.simPoints(l), style: s.stylePoints(l), sources: s.styleSources(l) }));
}

function comb(s, x, y, dx, dy) {
  return s.strokeStep(allStyle(s), { kind: 'comb', center: [x, y], delta: [dx, dy], radius: 150, strength: 0.8 }, frontView());
}

/** A session on the small demo (10 % style guides) after one six-step comb stroke seen from the front. */
function combedSession() {
  const g = Groom.demo({ size: 0.05 });
  g.selectStyleGuides(10, 1);
  const s = new SculptSession(g);
  s.beginStroke('comb');
  for (let i = 0; i < 6; i++) comb(s, 380 + 12 * i, 260, 12, 4);
  s.endStroke();
  return s;
}

test('a comb stroke moves style guides and sim guides; undo restores the exact prior points, redo the result', () => {
  const g = Groom.demo({ size: 0.05 });
  g.selectStyleGuides(10, 1);
  const s = new SculptSession(g);
  const before = snapshot(s);
  s.beginStroke('comb');
  let moved = 0;
  for (let i = 0; i < 5; i++) moved += comb(s, 400 + 10 * i, 260, 10, 0).layers.reduce((a, l) => a + l.rows.length, 0);
  assert.ok(s.endStroke());
  assert.ok(moved > 10, `sim guides moved: ${moved}`);
  const after = snapshot(s);
  assert.notDeepEqual(after, before);
  assert.equal(s.historyLength, 1);
  s.undo();
  assert.deepEqual(snapshot(s), before, 'undo restores every bit');
  s.redo();
  assert.deepEqual(snapshot(s), after, 'redo restores every bit');
  s.dispose();
  g.dispose();
});

test("a stroke's dragged steps end, settled, with the bits of the same steps each made in full", () => {
  const g = Groom.demo({ size: 0.05 });
  g.selectStyleGuides(10, 1);
  const dragged = new SculptSession(g);
  const exact = new SculptSession(g);
  const sims = (s) => s.groom.layers.map((_, l) => s.simPoints(l));
  dragged.beginStroke('comb');
  let drift = 0;
  for (let i = 0; i < 6; i++) {
    const a = comb(dragged, 400 + 10 * i, 260, 10, 0);
    // A lone step is a stroke of its own, made in full at once.
    const b = comb(exact, 400 + 10 * i, 260, 10, 0);
    assert.deepEqual(a.layers.map((c) => [c.layer, [...c.rows]]), b.layers.map((c) => [c.layer, [...c.rows]]), `step ${i}: the same sim guides`);
    const [sa, sb] = [sims(dragged), sims(exact)];
    for (let l = 0; l < sa.length; l++) for (let k = 0; k < sa[l].length; k++) drift = Math.max(drift, Math.abs(sa[l][k] - sb[l][k]));
  }
  assert.ok(drift < 1e-5, `while dragging, within rounding of the full refresh: ${drift}`);
  const settled = dragged.settleStroke();
  assert.ok(settled.layers.length > 0, 'the settled sim guides come back, to redraw');
  for (const c of settled.layers) assert.deepEqual(c.points, exact.mover.movedRows(c.layer, c.rows), `layer ${c.layer}: the settled points`);
  assert.ok(dragged.endStroke());
  assert.deepEqual(snapshot(dragged), snapshot(exact), 'every bit of the full refresh');
  assert.equal(dragged.settleStroke().layers.length, 0, 'nothing left to settle');
  dragged.dispose();
  exact.dispose();
  g.dispose();
});

test('more than 1000 strokes undo back to the start and redo to the end, exactly', () => {
  const g = Groom.demo({ size: 0.02 });
  g.selectStyleGuides(10, 1);
  const s = new SculptSession(g);
  const start = snapshot(s);
  let strokes = 0;
  for (let i = 0; strokes < 1100; i++) {
    s.beginStroke('comb');
    comb(s, 300 + (i % 200), 200 + (i % 150), i % 2 ? 3 : -3, 1);
    if (s.endStroke()) strokes++;
  }
  const end = snapshot(s);
  assert.equal(s.historyLength, 1100);
  while (s.canUndo) s.undo();
  assert.deepEqual(snapshot(s), start);
  while (s.canRedo) s.redo();
  assert.deepEqual(snapshot(s), end);
  s.dispose();
  g.dispose();
});

test('adding, removing and regenerating style guides are undoable; sculpts of kept guides survive', () => {
  const g = Groom.demo({ size: 0.05 });
  g.selectStyleGuides(5, 1);
  const s = new SculptSession(g);
  comb(s, 400, 260, 30, 0);
  const sculpted = snapshot(s);
  const layer = sculpted.findIndex((l) => l.sources.length > 0);
  const sources = Array.from(s.styleSources(layer));
  const extra = [...Array(g.layers[layer].curves).keys()].find((i) => !sources.includes(i));
  s.addStyleGuides(layer, [extra]);
  assert.ok(s.styleSources(layer).includes(extra));
  assert.equal(s.styleSources(layer).length, sources.length + 1);
  // The sculpts of the guides that stayed are kept.
  const st = s.state();
  const before = sculpted[layer];
  for (const src of st.sculpts[layer].sources) assert.ok(sources.includes(src));
  s.removeStyleGuides(layer, [sources[0]]);
  assert.ok(!s.styleSources(layer).includes(sources[0]));
  s.undo();
  s.undo();
  assert.deepEqual(snapshot(s), sculpted, 'two undos restore the sculpted state exactly');
  assert.deepEqual(Array.from(snapshot(s)[layer].sources), Array.from(before.sources));
  s.regenerate(10, 7);
  assert.ok(s.styleSources(layer).length > sources.length);
  assert.ok(s.state().sculpts.some((l) => l.sources.length > 0), 'regenerating carries the sculpt to the new style guides');
  s.undo();
  assert.deepEqual(snapshot(s), sculpted);
  s.dispose();
  g.dispose();
});

test('a saved state loads into a fresh session with the same points; reset sculpt returns to the rest', () => {
  const g = Groom.demo({ size: 0.05 });
  g.selectStyleGuides(5, 1);
  const s = new SculptSession(g);
  const rest = snapshot(s);
  comb(s, 380, 250, 40, 10);
  s.strokeStep(allStyle(s), { kind: 'puff', center: [420, 240], radius: 200, strength: 0.5 }, frontView());
  const state = JSON.parse(JSON.stringify(s.state(), (k, v) => (ArrayBuffer.isView(v) ? Array.from(v) : v)));
  const want = snapshot(s);
  const g2 = Groom.demo({ size: 0.05 });
  g2.selectStyleGuides(1, 3);
  const s2 = new SculptSession(g2);
  s2.load({ styleGuides: state.styleGuides.map((a) => Uint32Array.from(a)), sculpts: state.sculpts.map((l) => ({ sources: l.sources, points: Float32Array.from(l.points) })) });
  assert.deepEqual(snapshot(s2), want, 'a state through JSON restores every bit');
  s.resetSculpt();
  assert.deepEqual(snapshot(s), rest);
  s.undo();
  assert.deepEqual(snapshot(s), want);
  // Method switch keeps the sculpt; switching back gives the same points.
  s.setMethod('kernel-gated', 'pre');
  assert.notDeepEqual(snapshot(s).map((l) => l.sim), want.map((l) => l.sim));
  s.setMethod('mover', 'pre');
  assert.deepEqual(snapshot(s), want);
  for (const x of [s, s2, g, g2]) x.dispose();
});

test('bad strokes get named errors and change nothing', () => {
  const g = Groom.demo({ size: 0.02 });
  g.selectStyleGuides(10, 1);
  const s = new SculptSession(g);
  const before = snapshot(s);
  assert.throws(() => s.strokeStep(allStyle(s), { kind: 'comb', center: [NaN, 0], radius: 10, strength: 0.5 }, frontView()), /brush centre x/);
  assert.throws(() => s.strokeStep(allStyle(s), { kind: 'twirl', center: [0, 0], radius: 10, strength: 0.5 }, frontView()), /brush 'twirl' is unknown/);
  assert.throws(() => s.strokeStep([{ layer: 0, sources: [99999] }], { kind: 'comb', center: [0, 0], radius: 10, strength: 0.5 }, frontView()), /not a style guide/);
  assert.deepEqual(snapshot(s), before);
  assert.equal(s.historyLength, 0);
  s.dispose();
  g.dispose();
});

test('regenerate carries the sculpt to the new style guides: the sim guides keep their sculpted shape', () => {
  const g = Groom.demo({ size: 0.05 });
  g.selectStyleGuides(10, 1);
  const s = new SculptSession(g);
  const rest = snapshot(s);
  s.beginStroke('comb');
  for (let i = 0; i < 6; i++) comb(s, 380 + 12 * i, 260, 12, 4);
  s.endStroke();
  const sculpted = snapshot(s);
  // M1: a sim guide's largest point displacement, in % of its length.
  const m1 = (a, b, l, mean = false) => {
    let worst = 0;
    let sum = 0;
    const off = g.curves(l).offsets;
    for (let c = 0; c + 1 < off.length; c++) {
      let len = 0;
      let far = 0;
      for (let i = off[c]; i < off[c + 1]; i++) {
        if (i > off[c]) len += Math.hypot(a[3 * i] - a[3 * i - 3], a[3 * i + 1] - a[3 * i - 2], a[3 * i + 2] - a[3 * i - 1]);
        far = Math.max(far, Math.hypot(a[3 * i] - b[3 * i], a[3 * i + 1] - b[3 * i + 1], a[3 * i + 2] - b[3 * i + 2]));
      }
      worst = Math.max(worst, (100 * far) / Math.max(len, 1e-12));
      sum += (100 * far) / Math.max(len, 1e-12);
    }
    return mean ? sum / (off.length - 1) : worst;
  };
  const moved = sculpted.map((x, l) => m1(x.sim, rest[l].sim, l));
  assert.ok(Math.max(...moved) > 10, `the stroke moved sim guides by ${Math.max(...moved)} %`);
  // Refined: twice the style guides, another seed.
  s.regenerate(20, 7);
  const carried = snapshot(s);
  assert.ok(carried.some((c, l) => c.sources.join() !== sculpted[l].sources.join()), 'a new set');
  // The sculpt keeps most of its shape (without the carry every guide would
  // go back to rest, 100 % off): over the groom the carried result is on
  // average within 35 % of what the sculpt moved, and so is every layer with
  // at least 8 style guides; no guide is off by more than 85 % of its layer's
  // largest move (M1, % of its length; the scalp's floor lifts the few guides
  // the new set's interpolation would sink). A layer with a handful of style
  // guides spreads a one-guide sculpt differently under another set (the
  // demo's tail_light, 5 style guides: one combed 102 %, 43 % off on average)
  // — interpolation from few samples, not the carry.
  let [allMoved, allOff] = [0, 0];
  sculpted.forEach((x, l) => {
    if (moved[l] < 1) return;
    const n = g.curves(l).offsets.length - 1;
    const meanMoved = m1(x.sim, rest[l].sim, l, true);
    const meanOff = m1(carried[l].sim, x.sim, l, true);
    const worstOff = m1(carried[l].sim, x.sim, l);
    allMoved += n * meanMoved;
    allOff += n * meanOff;
    if (x.sources.length >= 8) {
      assert.ok(meanOff < 0.35 * meanMoved, `layer ${l}: carried result off by ${meanOff.toFixed(2)} % on average (the sculpt moved ${meanMoved.toFixed(2)} %)`);
    }
    assert.ok(worstOff < 0.85 * moved[l], `layer ${l}: a carried guide off by ${worstOff.toFixed(1)} % (the sculpt moved up to ${moved[l].toFixed(1)} %)`);
  });
  assert.ok(allOff < 0.35 * allMoved, `the carried result is off by ${(allOff / allMoved).toFixed(3)} of what the sculpt moved`);
  // And it is one undoable step.
  s.undo();
  assert.deepEqual(snapshot(s).map((x) => x.sources), sculpted.map((x) => x.sources));
});

test('regenerate says first what it would lose: a preview changes nothing, a cancel restores the set, and the regenerate that follows is the preview', () => {
  const s = combedSession();
  const before = snapshot(s);
  const sets = s.groom.layers.map((_, l) => s.groom.styleGuides(l));
  // Coarser: the carry is rough somewhere, and says how rough.
  const carry = s.previewRegenerate(1, 7);
  assert.ok(carry.length > 0 && carry.every((c) => Number.isFinite(c.worstPercent) && c.worstPercent >= 0));
  assert.ok(Math.max(...carry.map((c) => c.worstPercent)) > 5, JSON.stringify(carry));
  assert.deepEqual(snapshot(s), before, 'a preview changes nothing');
  s.cancelRegenerate();
  assert.deepEqual(snapshot(s), before);
  s.groom.layers.forEach((_, l) => assert.deepEqual(s.groom.styleGuides(l), sets[l], `layer ${l}: the groom's style guides are back`));
  // Preview then regenerate gives what a plain regenerate gives, bit for bit.
  s.previewRegenerate(20, 7);
  s.regenerate(20, 7);
  const t = combedSession();
  t.regenerate(20, 7);
  assert.deepEqual(snapshot(s), snapshot(t));
  s.dispose();
  t.dispose();
});

test('a regenerate made in parts by other wasm instances is the regenerate made in one, bit for bit; a part changes nothing, and parts that do not fit are refused', async () => {
  // The worker threads make the same demo as combedSession().
  const size = 0.05;
  const [percent, seed, of] = [20, 7, 3];
  const one = combedSession();
  const carryOne = one.previewRegenerate(percent, seed);
  one.regenerate(percent, seed);
  const want = snapshot(one);
  const s = combedSession();
  const before = snapshot(s);
  const sets = s.groom.layers.map((_, l) => s.groom.styleGuides(l));
  // Part 0 here (on the session's groom), parts 1 and 2 in worker threads on their own demo.
  const mine = s.groom.regenerateShare(percent, seed, { index: 0, of });
  assert.deepEqual(snapshot(s), before, 'a part changes nothing');
  s.groom.layers.forEach((_, l) => assert.deepEqual(s.groom.styleGuides(l), sets[l]));
  const others = await Promise.all([1, 2].map((index) => inOtherInstance('regenerate-share.mjs', { size, percent, seed, share: { index, of } })));
  const parts = [mine, ...others];
  assert.ok(parts.every((p) => p.styleGuides.length > 0 && p.weights.length > 0), 'every part has some layers');
  const styleGuides = s.groom.layers.map((_, l) => {
    const picked = parts.flatMap((p) => p.styleGuides.filter((x) => x.layer === l));
    assert.equal(picked.length, 1, `layer ${l}: picked by one part`);
    return picked[0].sources;
  });
  const weights = parts.flatMap((p) => p.weights);
  const made = { styleGuides, weights };
  assert.deepEqual(s.previewRegenerate(percent, seed, undefined, made), carryOne);
  s.regenerate(percent, seed);
  assert.deepEqual(snapshot(s), want);
  // A regenerate given the parts without a preview, and one given only the style guides (the set-up made here).
  for (const m of [made, { styleGuides, weights: [] }]) {
    const t = combedSession();
    t.regenerate(percent, seed, undefined, m);
    assert.deepEqual(snapshot(t), want);
    t.dispose();
  }
  // Parts that do not fit: refused by name, and the session and the groom's style guides are as they were.
  const t = combedSession();
  const was = snapshot(t);
  assert.throws(() => t.previewRegenerate(percent, seed, undefined, { styleGuides: styleGuides.slice(1), weights }), /style guides for 12 layers; the groom has 13/);
  const shifted = styleGuides.map((x, l) => (weights.some((w) => w.layer === l) ? x.slice(0, -1) : x));
  assert.throws(() => t.previewRegenerate(percent, seed, undefined, { styleGuides: shifted, weights }), /mover weights/);
  assert.deepEqual(snapshot(t), was);
  t.groom.layers.forEach((_, l) => assert.deepEqual(t.groom.styleGuides(l), sets[l]));
  for (const x of [one, s, t]) x.dispose();
});

test('a method or mode switch reuses the surface weights it can: the same bits as a session set up afresh in that method and mode', () => {
  const demo = () => {
    const g = Groom.demo({ size: 0.05 });
    g.selectStyleGuides(10, 1);
    return g;
  };
  const s = combedSession();
  const state = s.state();
  for (const [method, mode] of [['mover', 'post'], ['kernel-gated', 'post'], ['kernel', 'pre'], ['mover', 'pre'], ['mover', 'post']]) {
    s.setMethod(method, mode);
    const t = new SculptSession(demo(), { method, mode });
    t.adopt(state);
    assert.deepEqual(snapshot(s), snapshot(t), `${method}, ${mode}`);
    t.dispose();
  }
  // A comparison's side of another mode reuses the session's weights too: the same as a session of its own.
  const side = evaluateSide(s, { method: 'mover', state });
  s.groom.layers.forEach((_, l) => side[l] && assert.deepEqual(side[l], s.simPoints(l), `layer ${l}`));
  s.dispose();
});

test('an undone regenerate or manual add takes back the weights it had (the memo), in either mode, with the same bits', () => {
  const s = combedSession();
  const layersOf = () => s.groom.layers.map((_, l) => Array.from(s.groom.styleGuides(l)));
  const sets = layersOf();
  const before = snapshot(s);
  const memo = () => s.groom.weightsMemo();
  assert.ok(memo().layers > 0 && memo().bytes > 0, JSON.stringify(memo()));
  s.regenerate(3, 7);
  const regenerated = snapshot(s);
  const changed = layersOf().filter((x, l) => x.join() !== sets[l].join() && x.length).length;
  assert.ok(changed >= 3, `${changed} layers changed their set`);
  // Undo: every changed layer's weights from the memo, and the exact prior points.
  let h = memo().hits;
  s.undo();
  assert.equal(memo().hits - h, changed, 'undo solves nothing again');
  assert.deepEqual(snapshot(s), before);
  h = memo().hits;
  s.redo();
  assert.equal(memo().hits - h, changed, 'redo solves nothing again');
  assert.deepEqual(snapshot(s), regenerated);
  // Undone in the other mode (the weights are the same in either), and a manual add undone.
  s.setMethod('mover', 'post');
  h = memo().hits;
  s.undo();
  assert.equal(memo().hits - h, changed, 'undo in post-simulation solves nothing again');
  s.setMethod('mover', 'pre');
  assert.deepEqual(snapshot(s), before);
  const l = sets.reduce((b, x, i) => (x.length > sets[b].length ? i : b), 0);
  const extra = [...Array(s.groom.layers[l].curves).keys()].find((c) => !sets[l].includes(c));
  s.addStyleGuides(l, [extra]);
  h = memo().hits;
  s.undo();
  assert.equal(memo().hits - h, 1);
  assert.deepEqual(snapshot(s), before);
  // A fresh session on the same choice: the same bits, solved afresh.
  const g = Groom.demo({ size: 0.05 });
  g.selectStyleGuides(10, 1);
  const t = new SculptSession(g);
  t.adopt(s.state());
  assert.equal(g.weightsMemo().hits, 0);
  assert.deepEqual(snapshot(t), snapshot(s));
  t.dispose();
  s.dispose();
});

test('a layer is renamed and put under another scope: undoable, in the session state, and in the USD it exports', () => {
  const g = Groom.demo({ size: 0.03 });
  g.selectStyleGuides(10, 1);
  const s = new SculptSession(g);
  const was = { name: g.layers[0].name, scope: g.layers[0].scope };
  s.setLayer(0, { scope: 'face' });
  s.setLayer(0, { name: '  fringe ' });
  assert.deepEqual({ name: g.layers[0].name, scope: g.layers[0].scope }, { name: 'fringe', scope: 'face' });
  assert.deepEqual(s.state().layers[0], { name: 'fringe', scope: 'face' });
  // Named errors, nothing changed.
  assert.throws(() => s.setLayer(0, { name: g.layers[1].name }), /another layer has it/);
  assert.throws(() => s.setLayer(0, { name: '  ' }), /needs a name/);
  assert.throws(() => s.setLayer(0, { scope: 'tail' }), /scope "tail" is unknown/);
  assert.equal(g.layers[0].name, 'fringe');
  // The export writes the layer where it now belongs, and reads back so.
  const doc = g.toDocument(s.mover);
  const bytes = doc.toFile('usda');
  doc.dispose();
  const back = GroomDocument.read(bytes, 'renamed.usda');
  const layers = back.info().layers;
  back.dispose();
  assert.ok(layers.some((l) => l.name === 'fringe' && l.scope === 'face' && l.role === 'sim'), JSON.stringify(layers.slice(0, 3)));
  assert.ok(!layers.some((l) => l.name === was.name && l.role === 'sim'));
  // Undo: the name, then the scope.
  s.undo();
  assert.equal(g.layers[0].name, was.name);
  assert.equal(g.layers[0].scope, 'face');
  s.undo();
  assert.equal(g.layers[0].scope, was.scope);
  s.redo();
  s.redo();
  assert.deepEqual({ name: g.layers[0].name, scope: g.layers[0].scope }, { name: 'fringe', scope: 'face' });
  // A saved state brings the names and scopes back into a fresh session.
  const saved = s.state();
  const h = Groom.demo({ size: 0.03 });
  h.selectStyleGuides(10, 1);
  const t = new SculptSession(h);
  t.load(saved);
  assert.deepEqual({ name: t.groom.layers[0].name, scope: t.groom.layers[0].scope }, { name: 'fringe', scope: 'face' });
  s.dispose();
  t.dispose();
});

test('a groom is drawn before its mover is set up: restStylePoints are what a new session holds, on the demo and on a file with strands of every length', async () => {
  const { readFileSync } = await import('node:fs');
  const fix = new URL('../fixtures/grooms/sintel/', import.meta.url).pathname;
  const demo = Groom.demo({ size: 0.05 });
  demo.selectStyleGuides(10, 1);
  const doc = GroomDocument.read(readFileSync(`${fix}sintel_hair.tfx`), 'sintel_hair.tfx');
  doc.setScalp(readFileSync(`${fix}sintel.obj`), 'sintel.obj');
  const { groom: sintel } = Groom.fromDocument(doc);
  doc.dispose();
  sintel.selectStyleGuides(20, 3);
  for (const g of [demo, sintel]) {
    const rest = g.layers.map((_, l) => g.restStylePoints(l));
    const s = new SculptSession(g);
    g.layers.forEach((_, l) => {
      assert.deepEqual(rest[l], s.stylePoints(l), `layer ${l}`);
      assert.deepEqual(g.styleGuides(l), s.styleSources(l));
    });
    assert.ok(rest.some((r) => r.length > 0));
    s.mover.dispose();
  }
  assert.throws(() => demo.restStylePoints(99), /layer/);
  sintel.dispose();
});

test('openSession: the hair style mover where it sets up; the kernel baseline, with a message naming why, where it does not', () => {
  const g = Groom.demo({ size: 0.05 });
  g.selectStyleGuides(10, 1);
  const said = [];
  const s = openSession(g, (m) => said.push(m));
  assert.equal(s.method, 'mover');
  assert.deepEqual(said, []);
  let tries = 0;
  const fallback = openSession(g, (m) => said.push(m), (o) => {
    tries++;
    if (!o.method || o.method === 'mover') throw new Error('style-mover solve: connection Laplacian is not positive definite');
    return new SculptSession(g, o);
  });
  assert.equal(tries, 2);
  assert.equal(fallback.method, 'kernel-gated');
  assert.equal(said.length, 1);
  assert.match(said[0], /could not be set up on this groom \(style-mover solve: connection Laplacian is not positive definite\); sculpting uses the kernel baseline/);
  // The fallback sculpts: a comb moves sim guides.
  fallback.beginStroke('comb');
  const moved = comb(fallback, 400, 260, 30, 0).layers.reduce((a, l) => a + l.rows.length, 0);
  fallback.endStroke();
  assert.ok(moved > 0);
  // A groom with no style guides at all is refused by both: the error is the core's.
  const bare = Groom.demo({ size: 0.05 });
  assert.throws(() => openSession(bare, () => {}), /no style guides/);
});
