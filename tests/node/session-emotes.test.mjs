// Emotes in a sculpting session (the app's worker runs the same code): save, blend by weight
// in the core, a stroke kept under a blend, undo, and emotes carried through a layer split.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Groom, SculptSession, Workbench, blendSculpts, comb, style, maxDiff } from './helpers.mjs';


test('an emote blends in the core, keeps strokes made on a blend, and undoes by the drag', () => {
  const g = Groom.demo({ size: 0.05 });
  g.selectStyleGuides(10, 1);
  const s = new SculptSession(g);
  const rest = style(s);
  comb(s, 380, 260, 12, 4);
  const combed = style(s);
  assert.ok(maxDiff(combed, rest) > 0.01);
  s.saveEmote('windswept');
  assert.deepEqual(s.emotes(), [{ name: 'windswept', weight: 1 }]);
  assert.deepEqual(style(s), combed, 'saving changes nothing on show');
  assert.throws(() => s.saveEmote('windswept'), /already an emote 'windswept'/);
  assert.throws(() => s.setEmoteWeights({ nope: 1 }), /no emote 'nope'/);
  assert.throws(() => s.setEmoteWeights({ windswept: NaN }), /not a number/);
  // A drag: previews, then one commit = one undo entry.
  const n = s.historyLength;
  for (const w of [0.8, 0.6, 0.5]) s.setEmoteWeights({ windswept: w }, false);
  s.setEmoteWeights({ windswept: 0.5 }, true);
  assert.equal(s.historyLength, n + 1);
  const half = style(s);
  // The same blend computed straight from the core's function: rest + the emote at 0.5.
  for (let l = 0; l < g.layers.length; l++) {
    const count = s.styleSources(l).length;
    if (!count) continue;
    const per = s.mover.pointsPerStyleGuide(l);
    const r = new Float32Array(rest[l].length);
    for (let k = 0; k < count; k++) r.set(s.mover.styleRest(l, k), 3 * per * k);
    const want = blendSculpts(r, per, [{ points: combed[l], weight: 0.5 }]);
    const d = want.reduce((m, x, i) => Math.max(m, Math.abs(x - half[l][i])), 0);
    assert.ok(d < 1e-4, `layer ${l}: ${d}`);
  }
  s.setEmoteWeights({ windswept: 0 });
  assert.ok(maxDiff(style(s), rest) < 1e-4, 'weight 0: the rest');
  // A stroke on the blend stays when the slider moves.
  comb(s, 300, 300, -10, 6);
  const stroked = style(s);
  s.setEmoteWeights({ windswept: 0.7 });
  s.setEmoteWeights({ windswept: 0 });
  assert.ok(maxDiff(style(s), stroked) < 1e-4);
  // Undo the two weight changes: the stroke on the rest again; the emote survives undo of weights.
  s.undo();
  s.undo();
  assert.ok(maxDiff(style(s), stroked) < 1e-4);
  assert.deepEqual(s.emotes().map((e) => e.name), ['windswept']);
  // Rename keeps the weight; duplicate copies at weight 0.
  s.setEmoteWeights({ windswept: 0.25 });
  s.renameEmote('windswept', 'gust');
  assert.deepEqual(s.emotes(), [{ name: 'gust', weight: 0.25 }]);
  assert.equal(s.duplicateEmote('gust').name, 'gust copy');
  assert.equal(s.duplicateEmote('gust').name, 'gust copy 2');
  assert.deepEqual(s.emotes(), [{ name: 'gust', weight: 0.25 }, { name: 'gust copy', weight: 0 }, { name: 'gust copy 2', weight: 0 }]);
  assert.throws(() => s.renameEmote('gust', 'gust copy'), /already an emote 'gust copy'/);
  s.undo();
  s.undo();
  s.undo();
  assert.deepEqual(s.emotes(), [{ name: 'windswept', weight: 0.25 }]);
  // Reset clears the weights; delete is undoable.
  s.resetSculpt();
  assert.deepEqual(s.emotes(), [{ name: 'windswept', weight: 0 }]);
  s.removeEmote('windswept');
  assert.deepEqual(s.emotes(), []);
  s.undo();
  assert.deepEqual(s.emotes().map((e) => e.name), ['windswept']);
  s.dispose();
  g.dispose();
});

test('a layer split carries the emotes with their style guides', () => {
  const g = Groom.demo({ size: 0.05 });
  g.selectStyleGuides(10, 1);
  const bench = new Workbench(g, new SculptSession(g));
  comb(bench.session, 380, 260, 12, 4);
  bench.session.saveEmote('windswept');
  const l = g.layers.findIndex((x) => x.name === 'back');
  const before = bench.session.state().emotes[0].layers;
  const at = before.find((x) => x.layer === l);
  const n = g.curves(l).offsets.length - 1;
  const half = Array.from({ length: Math.floor(n / 2) }, (_, i) => i);
  bench.split(l, half, 'back_left');
  const after = bench.session.state().emotes[0].layers;
  // Every style guide of the emote is somewhere, with its points.
  assert.equal(after.reduce((k, x) => k + x.sources.length, 0), before.reduce((k, x) => k + x.sources.length, 0));
  const sides = after.filter((x) => x.layer === l || x.layer === l + 1);
  assert.equal(sides.reduce((k, x) => k + x.sources.length, 0), at.sources.length);
  const later = before.filter((x) => x.layer > l);
  for (const x of later) assert.ok(after.some((y) => y.layer === x.layer + 1 && y.points.length === x.points.length), `layer ${x.layer}`);
  assert.deepEqual(bench.session.emotes(), [{ name: 'windswept', weight: 1 }]);
  bench.dispose();
});
