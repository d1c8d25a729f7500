// Shots in a sculpting session (the app's worker runs the same code): keys of emote weights, the
// core's interpolation between them, exactness at key frames, undo across key edits, emotes
// renamed and removed in keys, the session file, and a pre-simulation shot whose rest changes
// frame by frame.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Groom, SculptSession, curveM1, weightsAt, withKey, comb, style, maxDiff } from './helpers.mjs';
import { fromJson, toJson } from '../../build/lib/persist/sessionFile.js';


/** A session with two emotes (a comb each way), both at weight 0. */
function twoEmotes() {
  const g = Groom.demo({ size: 0.05 });
  g.selectStyleGuides(10, 1);
  const s = new SculptSession(g);
  const rest = style(s);
  comb(s, 380, 260, 12, 4);
  s.saveEmote('bristle');
  s.setEmoteWeights({ bristle: 0 });
  comb(s, 300, 300, -10, 6);
  s.saveEmote('droop');
  // droop's own sculpt holds the first stroke's correction too; both at 0 is the second stroke alone.
  s.resetSculpt();
  return { g, s, rest };
}

test('the core interpolates keys: exact at key frames, monotone between, smooth eases in and out', () => {
  let keys = withKey([], 10, { a: 0, b: 1 });
  keys = withKey(keys, 30, { a: 1 });
  assert.deepEqual(
    keys.map((k) => [k.frame, k.weights]),
    [
      [10, { a: 0, b: 1 }],
      [30, { a: 1, b: 1 }],
    ],
    'a new key starts from the weights there',
  );
  assert.deepEqual(weightsAt(keys, 10), { a: 0, b: 1 });
  assert.deepEqual(weightsAt(keys, 30), { a: 1, b: 1 });
  assert.deepEqual(weightsAt(keys, 0), { a: 0, b: 1 }, 'before the first key: its weights');
  assert.deepEqual(weightsAt(keys, 99), { a: 1, b: 1 }, 'after the last: its weights');
  assert.equal(weightsAt(keys, 20).a, 0.5);
  let last = -1;
  for (let f = 10; f <= 30; f++) {
    const w = weightsAt(keys, f).a;
    assert.ok(w >= last, `monotone at ${f}`);
    last = w;
  }
  const smooth = withKey(keys, 10, {}, 'smooth');
  assert.ok(weightsAt(smooth, 12).a < weightsAt(keys, 12).a, 'smooth leaves the key slower');
  assert.equal(weightsAt(smooth, 20).a, 0.5);
});

test('a shot poses its keyed blend, exactly at key frames; key edits undo and redo', () => {
  const { s, rest } = twoEmotes();
  assert.ok(maxDiff(style(s), rest) < 1e-6);
  s.addShot({ name: 'take 1', start: 1, end: 24, mode: 'pre', motion: 'none' });
  assert.equal(s.activeShot, 'take 1');
  assert.throws(() => s.addShot({ name: 'take 1', start: 1, end: 2, mode: 'pre', motion: 'none' }), /already a shot 'take 1'/);
  assert.throws(() => s.addShot({ name: 'bad', start: 9, end: 2, mode: 'pre', motion: 'none' }), /out of order/);
  assert.throws(() => s.keyShot('nope', 1), /no shot 'nope'/);
  assert.throws(() => s.keyShot('take 1', 1, { ghost: 1 }), /no emote 'ghost'/);
  s.keyShot('take 1', 1, { bristle: 0, droop: 0 });
  s.keyShot('take 1', 24, { bristle: 1, droop: 0.5 });
  const n = s.historyLength;
  // At a key frame the pose is that key's blend exactly: the same as setting the weights.
  s.poseShotFrame('take 1', 24);
  const at24 = style(s);
  assert.deepEqual(Object.fromEntries(s.emotes().map((e) => [e.name, e.weight])), { bristle: 1, droop: 0.5 });
  s.setEmoteWeights({ bristle: 0, droop: 0 });
  s.setEmoteWeights({ bristle: 1, droop: 0.5 });
  assert.ok(maxDiff(style(s), at24) < 1e-6, 'key frame = the blend of its weights');
  s.poseShotFrame('take 1', 1);
  assert.ok(maxDiff(style(s), rest) < 1e-5, 'first key at 0: the rest');
  // Between keys, each style guide moves monotonically from the first key's shape to the last's.
  const d = [];
  for (const f of [1, 6, 12, 18, 24]) {
    s.poseShotFrame('take 1', f);
    d.push(maxDiff(style(s), rest));
  }
  for (let i = 1; i < d.length; i++) assert.ok(d[i] >= d[i - 1] - 1e-6, `distance from the rest grows: ${d}`);
  assert.ok(d.at(-1) > 0.01);
  // Posing a frame is not an edit.
  assert.equal(s.historyLength, n + 2, 'two weight commits, no pose entries');
  // Key edits are undoable: delete the last key, undo brings it back.
  const before = s.shots()[0].keys;
  s.deleteKey('take 1', 24);
  assert.deepEqual(
    s.shots()[0].keys.map((k) => k.frame),
    [1],
  );
  s.undo();
  assert.deepEqual(s.shots()[0].keys, before);
  s.redo();
  assert.equal(s.shots()[0].keys.length, 1);
  s.undo();
  // Keying with the weights on show (the default), and renaming and removing emotes in keys.
  s.setEmoteWeights({ bristle: 0.25, droop: 0.75 });
  s.keyShot('take 1', 12);
  assert.deepEqual(s.shots()[0].keys[1].weights, { bristle: 0.25, droop: 0.75 });
  s.renameEmote('droop', 'sag');
  assert.ok(s.shots()[0].keys.every((k) => !('droop' in k.weights) && 'sag' in k.weights));
  s.removeEmote('sag');
  assert.ok(s.shots()[0].keys.every((k) => Object.keys(k.weights).join() === 'bristle'));
  // Duplicate and delete shots; undo brings a deleted one back.
  s.duplicateShot('take 1');
  assert.deepEqual(
    s.shots().map((x) => x.name),
    ['take 1', 'take 1 copy'],
  );
  assert.equal(s.activeShot, 'take 1 copy');
  s.removeShot('take 1 copy');
  assert.equal(s.activeShot, null);
  s.undo();
  assert.equal(s.activeShot, 'take 1 copy');
  s.setShot('take 1', { start: 0, end: 48, motion: 'nod', mode: 'post' });
  assert.deepEqual(
    (({ start, end, motion, mode }) => ({ start, end, motion, mode }))(s.shots()[0]),
    { start: 0, end: 48, motion: 'nod', mode: 'post' },
  );
});

test('shots travel in the session file and a fresh session poses them the same', () => {
  const { g, s } = twoEmotes();
  s.addShot({ name: 'a', start: 1, end: 10, mode: 'post', motion: 'head-turn' });
  s.keyShot('a', 1, { bristle: 0 });
  s.keyShot('a', 10, { bristle: 1, droop: 0.3 }, 'smooth');
  s.poseShotFrame('a', 6);
  const posed = style(s);
  const file = { format: 'tuft-session', version: 1, groom: { kind: 'demo', size: 0.05, seed: 2022, stylePercent: 10 }, layers: g.layers.map((l) => l.name), method: 'mover', mode: 'pre', state: s.state(), savedAt: '' };
  const back = fromJson(toJson(file));
  assert.deepEqual(back.state.shots, s.shots());
  assert.equal(back.state.shot, 'a');
  const t = new SculptSession(g);
  t.load(back.state);
  t.poseShotFrame('a', 1);
  t.poseShotFrame('a', 6);
  assert.ok(maxDiff(style(t), posed) < 1e-6);
  // A bad shot in a file is named.
  const bad = JSON.parse(toJson(file));
  bad.state.shots[0].end = -5;
  assert.throws(() => fromJson(JSON.stringify(bad), 'x.json'), /x.json: shot 'a': frames 1--5 are out of order/);
  bad.state.shots[0] = { name: 'a', start: 1, end: 2, keys: [{ frame: 1, weights: { bristle: 'lots' } }] };
  assert.throws(() => fromJson(JSON.stringify(bad), 'x.json'), /a key needs a frame and weights/);
});

test('a pre-simulation shot: the solver pulls toward each frame’s blend without jumping', () => {
  const { g, s } = twoEmotes();
  s.addShot({ name: 'p', start: 0, end: 20, mode: 'pre', motion: 'still' });
  s.keyShot('p', 0, { bristle: 0 });
  s.keyShot('p', 20, { bristle: 1 });
  // Two runs of the same motion: one from a fixed rest (frame 0's blend), one whose rest follows the keys.
  const fixed = g.playback({ motion: 'still', fps: 24 });
  const keyed = g.playback({ motion: 'still', fps: 24 });
  try {
    s.poseShotFrame('p', 0);
    fixed.setRest(s.mover);
    keyed.setRest(s.mover);
    const sim = g.layers.findIndex((l, i) => l.role === 'sim' && s.styleSources(i).length > 0);
    const far = (a, b) => a.reduce((m, v, i) => Math.max(m, Math.abs(v - b[i])), 0);
    const apart = [];
    for (let f = 1; f <= 20; f++) {
      s.poseShotFrame('p', f);
      keyed.restyle(s.mover);
      keyed.seek(f);
      fixed.seek(f);
      apart.push(far(keyed.points(sim), fixed.points(sim)));
    }
    s.poseShotFrame('p', 20);
    const target = s.mover.moved(sim);
    const full = far(target, g.curves(sim).points);
    assert.ok(full > 0.01, `the emote moves the layer (${full})`);
    // No jump: one frame after the rest began to change the two runs are close; they part as the keys go on.
    assert.ok(apart[0] < 0.25 * full, `frame 1: ${apart[0]} apart, the whole emote ${full}`);
    assert.ok(apart[19] > apart[0], `the runs part: ${apart[0]} -> ${apart[19]}`);
    // Against a run that had frame 20's blend as its rest from the start, the keyed run is the nearer.
    const settled = g.playback({ motion: 'still', fps: 24 });
    try {
      settled.setRest(s.mover);
      settled.seek(20);
      const to = settled.points(sim);
      assert.ok(far(keyed.points(sim), to) < far(fixed.points(sim), to), `keyed ${far(keyed.points(sim), to)}, fixed ${far(fixed.points(sim), to)} from the settled blend`);
    } finally {
      settled.dispose();
    }
  } finally {
    fixed.dispose();
    keyed.dispose();
  }
});

test('a shot with its own style guides: a denser set holding the rig’s, emotes carried there and back', () => {
  const g = Groom.demo({ size: 0.05 });
  g.selectStyleGuides(5, 1);
  const s = new SculptSession(g);
  comb(s, 380, 260, 12, 4);
  s.saveEmote('bristle');
  const rigSets = g.layers.map((_, l) => Array.from(s.styleSources(l)));
  const rigStyle = style(s);
  const layers = g.layers.map((_, l) => l).filter((l) => rigSets[l].length > 0);
  const rigResult = layers.map((l) => s.mover.apply(l).slice());
  s.addShot({ name: 'close-up', start: 1, end: 10, mode: 'pre', motion: 'none', set: { percent: 20, seed: 3 } });
  assert.ok(s.state().rig, 'the rig’s set is kept while the shot’s is in use');
  for (const l of layers) {
    const now = Array.from(s.styleSources(l));
    assert.ok(now.length >= rigSets[l].length, `layer ${l}: ${now.length} style guides, the rig ${rigSets[l].length}`);
    assert.ok(
      rigSets[l].every((x) => now.includes(x)),
      `layer ${l}: the shot's set holds the rig's`,
    );
  }
  const count = (sets) => sets.reduce((n, x) => n + x.length, 0);
  assert.ok(count(layers.map((l) => s.styleSources(l))) > 3 * count(rigSets), 'about four times as many');
  assert.throws(() => s.regenerate(10, 1), /uses its own style guides/);
  // The emote at 1 in the denser set: the rig's guides (held by the shot's set) keep its shape.
  s.setEmoteWeights({ bristle: 0 });
  s.setEmoteWeights({ bristle: 1 });
  for (const l of layers) {
    const per = 3 * s.mover.pointsPerStyleGuide(l);
    const now = Array.from(s.styleSources(l));
    const pts = s.stylePoints(l);
    rigSets[l].forEach((x, k) => {
      const i = now.indexOf(x);
      const d = pts.subarray(i * per, (i + 1) * per).reduce((m, v, j) => Math.max(m, Math.abs(v - rigStyle[l][k * per + j])), 0);
      assert.ok(d < 2e-3, `layer ${l}, style guide ${x}: ${d} from the emote's shape`);
    });
  }
  // Back on the rig's set: its style guides exactly, the sculpt within M1 0.5 % of its guides' length.
  s.setActiveShot(null);
  assert.equal(s.state().rig, undefined);
  for (const l of layers) assert.deepEqual(Array.from(s.styleSources(l)), rigSets[l]);
  // What the rig's set shows comes back: each sim guide within M1 0.5 % of its length.
  layers.forEach((l, i) => {
    const m1 = Math.max(...curveM1(g.curves(l).offsets, rigResult[i], s.mover.apply(l)));
    assert.ok(m1 < 0.5, `layer ${l}: round trip M1 ${m1.toFixed(3)} %`);
  });
  // Undo goes back to the shot's set.
  s.undo();
  assert.ok(s.state().rig);
  assert.equal(s.activeShot, 'close-up');
  // Hand-picked on the shot's set: the shot keeps its style guides, off the timeline and back.
  const l0 = layers[0];
  const now = new Set(s.styleSources(l0));
  const extra = Array.from({ length: g.layers[l0].curves }, (_, i) => i).find((i) => !now.has(i));
  s.addStyleGuides(l0, [extra]);
  assert.ok(s.shots()[0].set.styleGuides[l0].includes(extra));
  const picked = Array.from(s.styleSources(l0));
  s.setActiveShot(null);
  assert.deepEqual(Array.from(s.styleSources(l0)), rigSets[l0]);
  s.setActiveShot('close-up');
  assert.deepEqual(Array.from(s.styleSources(l0)), picked);
  // The session file keeps the hand-picked set and the rig's.
  const file = { format: 'tuft-session', version: 1, groom: { kind: 'demo', size: 0.05, seed: 2022, stylePercent: 5 }, layers: g.layers.map((l) => l.name), method: 'mover', mode: 'pre', state: s.state(), savedAt: '' };
  const back = fromJson(toJson(file));
  assert.deepEqual(back.state.shots[0].set.styleGuides, s.shots()[0].set.styleGuides);
  assert.deepEqual(back.state.rig.styleGuides.map((x) => Array.from(x)), rigSets);
});
