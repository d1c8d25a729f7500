// Emotes and shots through the command line (the contract in `tuft emote
// --help` and `tuft shot --help`), with every file checked by Pixar's usd-core.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync, spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { Groom, GroomDocument, SculptSession } from './helpers.mjs';
import { writeFileSync } from 'node:fs';

const FIX = new URL('../fixtures/grooms/', import.meta.url).pathname;
const SINTEL = join(FIX, 'sintel/sintel_hair.tfx');
const SINTEL_OBJ = join(FIX, 'sintel/sintel.obj');
const TUFT = new URL('../../bin/tuft.mjs', import.meta.url).pathname;
const dir = mkdtempSync(join(tmpdir(), 'tuft-emotes-'));

function tuft(...args) {
  const r = spawnSync(process.execPath, [TUFT, ...args], { encoding: 'utf8' });
  return { code: r.status, out: r.stdout, err: r.stderr };
}

function ok(...args) {
  const r = tuft(...args);
  assert.equal(r.code, 0, `tuft ${args.join(' ')}: ${r.err}`);
  assert.equal(r.err, '');
  return r.out;
}

function python(script, ...args) {
  return execFileSync('python3', ['-c', script, ...args], { encoding: 'utf8' });
}

/** usd-core's view: validation errors, every prim, and the shots' keyed weights. */
function usdCore(file) {
  return JSON.parse(python(`
import json, sys
from pxr import Usd, UsdGeom, UsdValidation
stage = Usd.Stage.Open(sys.argv[1])
registry = UsdValidation.ValidationRegistry()
context = UsdValidation.ValidationContext(registry.GetOrLoadAllValidators())
out = {"errors": [f"{e.GetName()}: {e.GetMessage()}" for e in context.Validate(stage)], "prims": {}}
for prim in stage.Traverse():
    e = {"type": str(prim.GetTypeName())}
    for a in prim.GetAttributes():
        n = a.GetName()
        if n.startswith("tuft:") and a.HasAuthoredValue():
            if a.GetNumTimeSamples():
                e[n] = {str(t): a.Get(t) for t in a.GetTimeSamples()}
                if n.startswith("tuft:weight:"):
                    e[n + "@mid"] = a.Get(3)
            else:
                v = a.Get()
                e[n] = v if isinstance(v, (str, int, float)) else list(v)
    if prim.GetCustomDataByKey("tuftNotes") is not None:
        plain = lambda v: {k: plain(x) for k, x in v.items()} if isinstance(v, dict) else (v if isinstance(v, (str, int, float, bool)) else [plain(x) for x in v])
        e["notes"] = plain(prim.GetCustomDataByKey("tuftNotes"))
    if prim.IsA(UsdGeom.Imageable):
        e["visibility"] = UsdGeom.Imageable(prim).ComputeVisibility()
    pa = prim.GetAttribute("points")
    if pa and pa.HasAuthoredValue():
        e["timeSamples"] = list(pa.GetTimeSamples())
        pts = pa.Get(pa.GetTimeSamples()[-1]) if pa.GetNumTimeSamples() else pa.Get()
        e["sum"] = float(sum(p[0] + 2 * p[1] + 3 * p[2] for p in pts))
    out["prims"][str(prim.GetPath())] = e
print(json.dumps(out))
`, file));
}

// A groom with style guides, and a sculpt written by usd-core: every style
// guide turned 30° about x at its root (a comb).
const groom = join(dir, 'sintel.usda');
const styled = join(dir, 'styled.usda');
const sculpt = join(dir, 'comb.usda');
function setUp() {
  ok('convert', SINTEL, '--scalp', SINTEL_OBJ, '-o', groom);
  ok('style-guides', groom, '--percent', '10', '--seed', '3', '-o', styled);
  python(`
import sys, math
from pxr import Usd, UsdGeom, Gf
stage = Usd.Stage.Open(sys.argv[1])
c = UsdGeom.BasisCurves(stage.GetPrimAtPath('/Groom/head/sintel_hair_style'))
counts = list(c.GetCurveVertexCountsAttr().Get())
pts = list(c.GetPointsAttr().Get())
r = Gf.Rotation(Gf.Vec3d(1, 0, 0), 30)
k = 0
for n in counts:
    root = Gf.Vec3d(pts[k])
    for i in range(n):
        pts[k + i] = Gf.Vec3f(root + r.TransformDir(Gf.Vec3d(pts[k + i]) - root))
    k += n
out = Usd.Stage.CreateNew(sys.argv[2])
dst = UsdGeom.BasisCurves.Define(out, '/Groom/head/sintel_hair_style')
dst.CreateCurveVertexCountsAttr(counts)
dst.CreatePointsAttr(pts)
dst.CreateTypeAttr('linear')
out.GetRootLayer().Save()
`, styled, sculpt);
}
setUp();

const simPoints = (file) => {
  const doc = GroomDocument.read(readFileSync(file), file);
  try {
    return doc.layer(0).points;
  } finally {
    doc.dispose();
  }
};

test('emote add / list / remove: a named sculpt kept in the USD file', () => {
  const withEmote = join(dir, 'emote.usda');
  const out = ok('emote', 'add', styled, '--name', 'bristle', '--sculpt', sculpt, '-o', withEmote);
  assert.equal(out, `wrote ${withEmote}: emote 'bristle' on 23 style guide(s) in 1 layer(s)\n`);
  assert.deepEqual(JSON.parse(ok('emote', 'list', withEmote, '--json')), [{ name: 'bristle', layers: ['sintel_hair'], styleGuides: 23 }]);
  assert.equal(ok('emote', 'list', withEmote), 'bristle: 23 style guide(s) in sintel_hair\n');
  const seen = usdCore(withEmote);
  assert.deepEqual(seen.errors, []);
  const e = seen.prims['/Groom/Emotes/bristle/head/sintel_hair_style'];
  assert.equal(e.type, 'BasisCurves');
  assert.equal(e['tuft:role'], 'emote');
  assert.equal(e['tuft:layer'], 'sintel_hair');
  assert.equal(e.visibility, 'invisible', 'DCCs that do not know Tuft do not draw an emote');
  assert.equal(seen.prims['/Groom/Emotes/bristle']['tuft:name'], 'bristle');
  // The emote holds the sculpt's points (the same checksum as the sculpt's prim).
  const sc = usdCore(sculpt).prims['/Groom/head/sintel_hair_style'];
  assert.ok(Math.abs(e.sum - sc.sum) < 1e-3 * Math.abs(sc.sum), `${e.sum} vs ${sc.sum}`);
  // info shows it; the groom's own layers are unchanged.
  assert.match(ok('info', withEmote), /\nemotes: bristle\n/);
  assert.equal(JSON.parse(ok('info', withEmote, '--json')).layers.length, 2);
  // A second emote, then remove the first.
  const two = join(dir, 'two.usdc');
  ok('emote', 'add', withEmote, '--name', 'wind swept', '--sculpt', sculpt, '-o', two);
  assert.deepEqual(JSON.parse(ok('emote', 'list', two, '--json')).map((x) => x.name), ['bristle', 'wind swept']);
  const one = join(dir, 'one.usda');
  assert.equal(ok('emote', 'remove', two, '--name', 'bristle', '-o', one), `wrote ${one}: removed emote 'bristle'\n`);
  assert.deepEqual(JSON.parse(ok('emote', 'list', one, '--json')).map((x) => x.name), ['wind swept']);
  assert.deepEqual(usdCore(one).errors, []);
});

test('move --emote: weight 0 moves nothing, weight 1 is the sculpt, between is between', () => {
  const withEmote = join(dir, 'emote2.usda');
  ok('emote', 'add', styled, '--name', 'bristle', '--sculpt', sculpt, '-o', withEmote);
  const zero = join(dir, 'w0.usda');
  assert.match(ok('move', withEmote, '--emote', 'bristle=0', '-o', zero), /: 0 sculpted style guide\(s\) moved 0 sim guide\(s\)\n$/);
  assert.deepEqual(simPoints(zero), simPoints(styled));
  const one = join(dir, 'w1.usda');
  const direct = join(dir, 'direct.usda');
  assert.match(ok('move', withEmote, '--emote', 'bristle=1', '-o', one), /: 23 sculpted style guide\(s\) moved \d+ sim guide\(s\)\n$/);
  ok('move', styled, '--sculpt', sculpt, '-o', direct);
  assert.deepEqual(simPoints(one), simPoints(direct));
  // Half the weight: every sim guide's tip moves less than at full weight.
  const half = join(dir, 'w05.usda');
  ok('move', withEmote, '--emote', 'bristle=0.5', '-o', half);
  const [r, h, f] = [styled, half, one].map(simPoints);
  let less = 0;
  let n = 0;
  for (let g = 0; g < r.length / 96; g++) {
    const tip = 3 * (32 * g + 31);
    const d = (p) => Math.hypot(p[tip] - r[tip], p[tip + 1] - r[tip + 1], p[tip + 2] - r[tip + 2]);
    if (d(f) > 1e-3) {
      n++;
      if (d(h) < d(f)) less++;
    }
  }
  assert.ok(n > 100 && less === n, `${less} of ${n}`);
  assert.deepEqual(usdCore(half).errors, []);
});

test('shot add / key / list, and move --shot writes time samples usd-core reads', () => {
  const withEmote = join(dir, 'emote3.usda');
  ok('emote', 'add', styled, '--name', 'bristle', '--sculpt', sculpt, '-o', withEmote);
  const shot = join(dir, 'shot.usda');
  assert.equal(ok('shot', 'add', withEmote, '--name', 'take1', '--frames', '1-5', '-o', shot), `wrote ${shot}: shot 'take1', frames 1-5, pre-simulation, the rig's style guides\n`);
  const k1 = join(dir, 'k1.usda');
  assert.equal(ok('shot', 'key', shot, '--shot', 'take1', '--frame', '1', '--emote', 'bristle=0', '-o', k1), `wrote ${k1}: shot 'take1' keyed at frame 1 (1 key(s))\n`);
  const k2 = join(dir, 'k2.usda');
  ok('shot', 'key', k1, '--shot', 'take1', '--frame', '5', '--emote', 'bristle=1', '--ease', 'smooth', '-o', k2);
  assert.deepEqual(JSON.parse(ok('shot', 'list', k2, '--json')), [
    {
      name: 'take1',
      frames: [1, 5],
      mode: 'pre',
      motion: 'none',
      styleGuides: 'rig',
      keys: [
        { frame: 1, weights: { bristle: 0 }, ease: 'linear' },
        { frame: 5, weights: { bristle: 1 }, ease: 'smooth' },
      ],
    },
  ]);
  assert.match(ok('shot', 'list', k2), /^take1: frames 1-5, pre-simulation, motion none, the rig's style guides, 2 key\(s\)\n {2}frame 1: bristle=0 \(linear\)\n {2}frame 5: bristle=1 \(smooth\)\n$/);
  // USD's own animation: the weights are time samples any USD tool reads.
  const seen = usdCore(k2);
  assert.deepEqual(seen.errors, []);
  const s = seen.prims['/Groom/Shots/take1'];
  assert.equal(s['tuft:role'], 'shot');
  assert.deepEqual([s['tuft:startFrame'], s['tuft:endFrame'], s['tuft:mode'], s['tuft:motion']], [1, 5, 'pre', 'none']);
  assert.deepEqual(s['tuft:weight:bristle'], { '1.0': 0, '5.0': 1 });
  assert.equal(s['tuft:weight:bristle@mid'], 0.5, 'usd-core interpolates linearly between keys');
  assert.deepEqual(s['tuft:ease'], { '1.0': 'linear', '5.0': 'smooth' });
  // Play it: the sim and style guides on every frame.
  const played = join(dir, 'played.usda');
  assert.match(ok('move', k2, '--shot', 'take1', '-o', played), /: 23 sculpted style guide\(s\) moved \d+ sim guide\(s\) on 5 frames\n$/);
  const p = usdCore(played);
  assert.deepEqual(p.errors, []);
  for (const path of ['/Groom/head/sintel_hair', '/Groom/head/sintel_hair_style']) {
    assert.deepEqual(p.prims[path].timeSamples, [1, 2, 3, 4, 5], path);
  }
  // The last frame is the key's blend: bristle at 1 is the sculpt.
  const direct = join(dir, 'direct3.usda');
  ok('move', styled, '--sculpt', sculpt, '-o', direct);
  const d = usdCore(direct).prims['/Groom/head/sintel_hair'];
  assert.ok(Math.abs(p.prims['/Groom/head/sintel_hair'].sum - d.sum) < 1e-6 * Math.abs(d.sum));
  // An on-demand set and post-simulation mode are kept too.
  const own = join(dir, 'own.usda');
  ok('shot', 'add', k2, '--name', 'close-up', '--frames', '10-12', '--percent', '20', '--seed', '4', '--mode', 'post', '-o', own);
  const list = JSON.parse(ok('shot', 'list', own, '--json'));
  assert.deepEqual(list[1], { name: 'close-up', frames: [10, 12], mode: 'post', motion: 'none', styleGuides: { percent: 20, seed: 4 }, keys: [] });
});

test('emote and shot errors keep the one-line contract', () => {
  const withEmote = join(dir, 'emote4.usda');
  ok('emote', 'add', styled, '--name', 'bristle', '--sculpt', sculpt, '-o', withEmote);
  const shot = join(dir, 'shot4.usda');
  ok('shot', 'add', withEmote, '--name', 'take1', '--frames', '1-5', '-o', shot);
  const cases = [
    [['move', withEmote, '--emote', 'nope=1', '-o', join(dir, 'x.usda')], 1, `${withEmote}: no emote 'nope' (it has bristle)`],
    [['move', withEmote, '--emote', 'bristle=lots', '-o', join(dir, 'x.usda')], 2, "--emote 'bristle=lots' must be NAME=W with W a number"],
    [['move', withEmote, '--shot', 'nope', '-o', join(dir, 'x.usda')], 1, "no shot 'nope'"],
    [['move', withEmote, '--shot', 'take1', '--emote', 'bristle=1', '-o', join(dir, 'x.usda')], 2, "'move' takes one of --sculpt, --emote and --shot"],
    [['shot', 'add', withEmote, '--name', 's', '--frames', '9-2', '-o', join(dir, 'x.usda')], 2, "--frames '9-2' is out of order"],
    [['shot', 'add', withEmote, '--name', 's', '--frames', 'soon', '-o', join(dir, 'x.usda')], 2, "--frames 'soon' must be A-B"],
    [['shot', 'add', shot, '--name', 'take1', '--frames', '1-2', '-o', join(dir, 'x.usda')], 1, "already has a shot 'take1'"],
    [['shot', 'key', shot, '--shot', 'take1', '--frame', '2', '--emote', 'grin=1', '-o', join(dir, 'x.usda')], 1, "no emote 'grin'"],
    [['shot', 'key', shot, '--shot', 'take1', '--frame', 'x', '--emote', 'bristle=1', '-o', join(dir, 'x.usda')], 2, "--frame 'x' must be a number"],
    [['shot', 'key', shot, '--shot', 'take1', '--frame', '2', '-o', join(dir, 'x.usda')], 2, "'shot key' needs --emote NAME=W"],
    [['emote', 'add', styled, '--name', 'b', '--sculpt', sculpt, '-o', join(dir, 'x.abc')], 2, 'emotes and shots are kept in USD files'],
    [['emote', 'add', withEmote, '--name', 'bristle', '--sculpt', sculpt, '-o', join(dir, 'x.usda')], 1, "already has an emote 'bristle'"],
    [['emote', 'remove', withEmote, '--name', 'nope', '-o', join(dir, 'x.usda')], 1, "no emote 'nope'"],
    [['emote', 'frob', withEmote], 2, "unknown 'emote' command 'frob'"],
  ];
  for (const [args, code, what] of cases) {
    const r = tuft(...args);
    assert.equal(r.code, code, `${args.join(' ')}: ${r.out}${r.err}`);
    assert.equal(r.out, '');
    const lines = r.err.split('\n').filter(Boolean);
    assert.equal(lines.length, 1, r.err);
    assert.ok(lines[0].startsWith('tuft: error: '), lines[0]);
    assert.ok(lines[0].includes(what), `${lines[0]} should say ${what}`);
  }
  for (const c of [['emote'], ['emote', 'add'], ['shot'], ['shot', 'key']]) {
    const r = tuft(...c, '--help');
    assert.equal(r.code, 0);
    assert.match(r.out, /^usage: tuft (emote|shot) /);
  }
  // Alembic keeps no emotes: a convert says so.
  const abc = tuft('convert', withEmote, '-o', join(dir, 'x.abc'));
  assert.equal(abc.code, 0, abc.err);
  assert.match(abc.out, /warning: Alembic holds no emotes or shots/);
});

test('review notes ride on /Groom as customData that usd-core reads, in .usda and .usdc', () => {
  const g = Groom.demo({ size: 0.02 });
  g.selectStyleGuides(5, 1);
  const s = new SculptSession(g);
  const notes = [{ id: 'n1', text: 'crown reads flat from the left — "lift it"', author: 'Mei', time: '2026-12-21T12:00:00Z', frame: 12, at: { point: [0, 1, 0] }, position: [0, 1, 0] }];
  const doc = g.toDocument(s.mover);
  try {
    doc.setNotes(JSON.stringify(notes));
    for (const enc of ['usda', 'usdc']) {
      const file = join(dir, `notes.${enc}`);
      writeFileSync(file, doc.toFile(enc));
      const seen = usdCore(file);
      assert.deepEqual(seen.errors, []);
      // USD's own dictionary: a note per key in order, its fields typed (text as written).
      assert.deepEqual(seen.prims['/Groom'].notes, { '0000': { ...notes[0], at: { point: [0, 1, 0] } } });
      assert.equal(seen.prims['/Groom'].notes['0000'].text, 'crown reads flat from the left — "lift it"');
      const back = GroomDocument.read(readFileSync(file), file);
      assert.deepEqual(JSON.parse(back.notes), notes);
      back.dispose();
    }
  } finally {
    doc.dispose();
    s.dispose();
    g.dispose();
  }
});
