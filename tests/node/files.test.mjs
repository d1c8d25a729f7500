// Readers on the real grooms, writers validated by Pixar's usd-core, and the
// `tuft` command line's outputs, exit codes and messages.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync, spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { GroomDocument, Groom } from './helpers.mjs';

const FIX = new URL('../fixtures/grooms/', import.meta.url).pathname;
const SINTEL = join(FIX, 'sintel/sintel_hair.tfx');
const SINTEL_OBJ = join(FIX, 'sintel/sintel.obj');
const RATBOY = join(FIX, 'ratboy/Ratboy_mohawk.tfx');
const RATBOY_MESH = join(FIX, 'ratboy/Ratboy_body.tfxmesh');
const TUFT = new URL('../../bin/tuft.mjs', import.meta.url).pathname;
const dir = mkdtempSync(join(tmpdir(), 'tuft-cli-'));

function tuft(...args) {
  const r = spawnSync(process.execPath, [TUFT, ...args], { encoding: 'utf8' });
  return { code: r.status, out: r.stdout, err: r.stderr };
}

/** usd-core's view of each file (tests/usd/inspect_usd.py). */
function usdCore(...files) {
  return JSON.parse(execFileSync('python3', [new URL('../usd/inspect_usd.py', import.meta.url).pathname, ...files], { encoding: 'utf8' }));
}

const checksum = (p) => {
  let s = 0;
  for (let i = 0; i < p.length; i += 3) s += p[i] + 2 * p[i + 1] + 3 * p[i + 2];
  return s;
};

/** Small writers of the tests' own, independent of the core's. */
function hairFile(strands) {
  const total = strands.reduce((s, c) => s + c.length, 0);
  const b = Buffer.alloc(128 + 2 * strands.length + 12 * total);
  b.write('HAIR', 0, 'latin1');
  b.writeUInt32LE(strands.length, 4);
  b.writeUInt32LE(total, 8);
  b.writeUInt32LE(1 | 2, 12);
  let o = 128;
  for (const c of strands) (b.writeUInt16LE(c.length - 1, o), (o += 2));
  for (const c of strands) for (const p of c) for (const x of p) (b.writeFloatLE(x, o), (o += 4));
  return b;
}
function dataFile(strands) {
  const total = strands.reduce((s, c) => s + c.length, 0);
  const b = Buffer.alloc(4 + 4 * strands.length + 12 * total);
  b.writeInt32LE(strands.length, 0);
  let o = 4;
  for (const c of strands) {
    b.writeInt32LE(c.length, o);
    o += 4;
    for (const p of c) for (const x of p) (b.writeFloatLE(x, o), (o += 4));
  }
  return b;
}
const strands = [
  [[0, 0, 0], [0, 1, 0], [0.25, 2, 0]],
  [[1, 0, 0], [1, 1.5, 0.5]],
  [[2, 0, 0]], // one point: skipped with a warning
  [[3, 0, 0], [3, 1, 0], [3, 2, 0], [3, 3, 0.5]],
];

test('the core reads the real TressFX grooms and their meshes', () => {
  const s = GroomDocument.read(readFileSync(SINTEL), 'sintel_hair.tfx');
  assert.deepEqual(s.info().layers, [{ name: 'sintel_hair', scope: 'head', role: 'sim', curves: 228, points: 7296 }]);
  s.setScalp(readFileSync(SINTEL_OBJ), 'sintel.obj');
  assert.deepEqual(s.info().scalp, { vertices: 3046, faces: 5952 });
  const { groom, warnings } = Groom.fromDocument(s);
  assert.equal(groom.simGuideCount, 228);
  assert.deepEqual(warnings, []);
  groom.dispose();
  const r = GroomDocument.read(readFileSync(RATBOY), 'Ratboy_mohawk.tfx');
  assert.equal(r.info().layers[0].curves, 2228);
  r.setScalp(readFileSync(RATBOY_MESH), 'Ratboy_body.tfxmesh');
  assert.equal(r.info().scalp.vertices, 12909);
  s.dispose();
  r.dispose();
});

test('tuft info prints the format, scalp, layers and warnings (text and --json)', () => {
  const r = tuft('info', SINTEL, '--scalp', SINTEL_OBJ, '--json');
  assert.equal(r.code, 0);
  assert.equal(r.err, '');
  const info = JSON.parse(r.out);
  assert.deepEqual(Object.keys(info), ['format', 'scalp', 'layers', 'warnings']);
  assert.deepEqual(info, {
    format: 'tfx4',
    scalp: { vertices: 3046, faces: 5952 },
    layers: [{ name: 'sintel_hair', scope: 'head', role: 'sim', curves: 228, points: 7296 }],
    warnings: [],
  });
  const h = join(dir, 'few.hair');
  writeFileSync(h, hairFile(strands));
  const t = tuft('info', h);
  assert.equal(t.code, 0);
  assert.match(t.out, /^.*few\.hair: hair\nscalp: none\nlayers: 1\n {2}few\s+head\s+sim\s+3 curves\s+9 points\nwarning: 1 strand\(s\) with fewer than 2 points skipped\n$/);
  assert.equal(JSON.parse(tuft('info', h, '--json').out).scalp, null);
});

test('convert writes USD that usd-core reads with the same prims, counts and points', () => {
  const inputs = [
    ['sintel.tfx', readFileSync(SINTEL)],
    ['few.hair', hairFile(strands)],
    ['few.data', dataFile(strands)],
  ];
  const outs = [];
  for (const [name, bytes] of inputs) {
    const src = join(dir, name);
    writeFileSync(src, bytes);
    for (const ext of ['usda', 'usdz']) {
      const out = join(dir, `${name}.${ext}`);
      const r = tuft('convert', src, '--scalp', SINTEL_OBJ, '-o', out);
      assert.equal(r.code, 0, r.err);
      assert.equal(r.err, '');
      outs.push([src, name, out]);
    }
  }
  const seen = usdCore(...outs.map((o) => o[2]));
  for (const [i, [src, name]] of outs.entries()) {
    const file = seen[i];
    assert.deepEqual(file.errors, [], `${file.file}: ${file.errors}`);
    assert.equal(file.defaultPrim, '/Groom');
    const doc = GroomDocument.read(readFileSync(src), name);
    const layer = doc.layer(0);
    const curves = file.prims.find((p) => p.type === 'BasisCurves');
    const scalp = file.prims.find((p) => p.type === 'Mesh');
    assert.equal(scalp['tuft:role'], 'scalp');
    assert.equal(scalp.points, 3046);
    assert.equal(scalp.faces, 5952);
    assert.equal(curves.path, `/Groom/head/${name.split('.')[0]}`);
    assert.equal(curves['tuft:role'], 'sim');
    assert.equal(curves['tuft:scope'], 'head');
    assert.equal(curves.curveType, 'linear');
    assert.equal(curves.curves, layer.offsets.length - 1);
    assert.equal(curves.points, layer.points.length / 3);
    assert.ok(Math.abs(curves.sum - checksum(layer.points)) < 1e-6 * Math.max(1, Math.abs(curves.sum)));
    assert.deepEqual(curves.first, Array.from(layer.points.subarray(0, 3)));
    doc.dispose();
  }
});

test('binary .usdc written by usd-core reads the same as the .usda it came from', () => {
  const a = join(dir, 'pixar.usda');
  assert.equal(tuft('style-guides', SINTEL, '--scalp', SINTEL_OBJ, '--percent', '5', '-o', a).code, 0);
  const c = join(dir, 'pixar.usdc');
  execFileSync('python3', ['-c', 'import sys; from pxr import Sdf; Sdf.Layer.FindOrOpen(sys.argv[1]).Export(sys.argv[2])', a, c]);
  assert.equal(readFileSync(c).subarray(0, 8).toString('latin1'), 'PXR-USDC');
  const ia = JSON.parse(tuft('info', a, '--json').out);
  const ic = JSON.parse(tuft('info', c, '--json').out);
  assert.equal(ic.format, 'usdc');
  assert.deepEqual(ic.layers, ia.layers);
  assert.deepEqual(ic.scalp, ia.scalp);
  const [da, dc] = [GroomDocument.read(readFileSync(a), 'pixar.usda'), GroomDocument.read(readFileSync(c), 'pixar.usdc')];
  for (let i = 0; i < ia.layers.length; i++) {
    assert.deepEqual(dc.layer(i).points, da.layer(i).points);
    assert.deepEqual(dc.layer(i).source, da.layer(i).source);
  }
  da.dispose();
  dc.dispose();
});

/** Distance from point `p` to the polyline through `curve` (arrays of xyz). */
function distanceToPolyline(p, curve) {
  let best = Infinity;
  for (let k = 0; k + 1 < curve.length; k++) {
    const [a, b] = [curve[k], curve[k + 1]];
    const ab = [0, 1, 2].map((i) => b[i] - a[i]);
    const ap = [0, 1, 2].map((i) => p[i] - a[i]);
    const l2 = ab.reduce((s, x) => s + x * x, 0);
    const t = l2 > 0 ? Math.min(1, Math.max(0, ab.reduce((s, x, i) => s + x * ap[i], 0) / l2)) : 0;
    best = Math.min(best, Math.hypot(...[0, 1, 2].map((i) => ap[i] - t * ab[i])));
  }
  return best;
}

test('style-guides, move and render-hairs: a whole pipeline through usd-core', () => {
  const groom = join(dir, 'sintel.usda');
  assert.equal(tuft('convert', SINTEL, '--scalp', SINTEL_OBJ, '-o', groom).code, 0);
  const styled = join(dir, 'styled.usda');
  const s = tuft('style-guides', groom, '--percent', '10', '--seed', '3', '-o', styled);
  assert.equal(s.code, 0, s.err);
  assert.equal(s.out, `wrote ${styled}: 23 style guides in 1 layer(s)\n`);
  const [st] = usdCore(styled);
  const style = st.prims.find((p) => p['tuft:role'] === 'style');
  assert.equal(style.path, '/Groom/head/sintel_hair_style');
  assert.equal(style['tuft:layer'], 'sintel_hair');
  assert.equal(style.curves, 23);
  assert.equal(style.sourceInterpolation, 'uniform');
  assert.equal(style.source.length, 23);
  // An artist's tool (here usd-core) writes a sculpt: the style prim, new points.
  const sculpt = join(dir, 'sculpt.usda');
  execFileSync('python3', ['-c', `
import sys
from pxr import Usd, UsdGeom, Gf
stage = Usd.Stage.Open(sys.argv[1])
src = stage.GetPrimAtPath('/Groom/head/sintel_hair_style')
c = UsdGeom.BasisCurves(src)
counts = c.GetCurveVertexCountsAttr().Get()
pts = list(c.GetPointsAttr().Get())
# Every guide pushed out from the middle of the roots (away from the head,
# so the scalp's floor leaves the sculpt as it is), more towards the tip.
starts = [sum(list(counts)[:j]) for j in range(len(counts))]
mid = Gf.Vec3f(0, 0, 0)
for k in starts:
    mid += pts[k] * (1.0 / len(starts))
k = 0
for n in counts:
    out = (pts[k] - mid).GetNormalized()
    for i in range(n):
        pts[k + i] = pts[k + i] + out * (3.0 * i / (n - 1))
    k += n
out = Usd.Stage.CreateNew(sys.argv[2])
dst = UsdGeom.BasisCurves.Define(out, '/Groom/head/sintel_hair_style')
dst.CreateCurveVertexCountsAttr(counts)
dst.CreatePointsAttr(pts)
dst.CreateTypeAttr('linear')
out.GetRootLayer().Save()
`, styled, sculpt]);
  for (const method of ['mover', 'kernel']) {
    const moved = join(dir, `moved-${method}.usda`);
    const m = tuft('move', styled, '--sculpt', sculpt, '--method', method, '--mode', 'pre', '-o', moved);
    assert.equal(m.code, 0, m.err);
    assert.equal(m.err, '');
    const [, sculpted, count] = /(\d+) sculpted style guide\(s\) moved (\d+) sim guide\(s\)/.exec(m.out);
    assert.equal(Number(sculpted), 23);
    assert.ok(Number(count) > 150, m.out);
    const doc = GroomDocument.read(readFileSync(moved), 'moved.usda');
    const [sim, sty] = [doc.layer(0), doc.layer(1)];
    assert.deepEqual(Array.from(sty.source), style.source);
    if (method === 'mover') {
      // Invariant I2 through the files: each style guide's source sim guide is
      // the sculpt's shape (the mover reads a sculpt along the rest's spacing,
      // so its points lie on the sculpted curve, ends included).
      for (const [g, src] of style.source.entries()) {
        const curve = Array.from({ length: 32 }, (_, i) => sty.points.slice(3 * (32 * g + i), 3 * (32 * g + i) + 3));
        for (let i = 0; i < 32; i++) {
          const p = sim.points.slice(3 * (32 * src + i), 3 * (32 * src + i) + 3);
          const d = distanceToPolyline(p, curve);
          assert.ok(d < 1e-3, `guide ${g} point ${i}: ${d} from the sculpted curve`);
        }
        const ends = [0, 31].map((i) => Math.hypot(...[0, 1, 2].map((a) => sim.points[3 * (32 * src + i) + a] - sty.points[3 * (32 * g + i) + a])));
        assert.ok(ends.every((d) => d < 1e-3), `guide ${g} ends: ${ends}`);
      }
    }
    assert.deepEqual(usdCore(moved)[0].errors, []);
    doc.dispose();
  }
  const post = tuft('move', styled, '--sculpt', sculpt, '--mode', 'post', '-o', join(dir, 'post.usda'));
  assert.equal(post.code, 0, post.err);
  const rh = join(dir, 'render.usdz');
  const r = tuft('render-hairs', styled, '--count', '3000', '-o', rh);
  assert.equal(r.code, 0, r.err);
  const [rf] = usdCore(rh);
  assert.deepEqual(rf.errors, []);
  const render = rf.prims.find((p) => p['tuft:role'] === 'render');
  assert.equal(render.path, '/Groom/head/sintel_hair_render');
  assert.ok(render.curves > 2700 && render.curves < 3300, String(render.curves));
  assert.equal(render.points, 32 * render.curves);
});

test('bad input: exit 1 and one line naming the file and the problem', () => {
  const bad = (name, bytes) => {
    const p = join(dir, name);
    writeFileSync(p, bytes);
    return p;
  };
  const hair = hairFile(strands.filter((c) => c.length > 1));
  const nan = dataFile(strands);
  nan.writeFloatLE(NaN, 8 + 4);
  const huge = Buffer.from(readFileSync(SINTEL));
  huge.writeUInt32LE(4_000_000_000, 4);
  const cases = [
    [join(dir, 'missing.tfx'), 'no such file'],
    [bad('short.tfx', readFileSync(SINTEL).subarray(0, 1000)), 'points (strands × points per strand): the file declares 7296, but its size allows at most 52'],
    [bad('magic.hair', Buffer.concat([Buffer.from('HAIX'), hair.subarray(4)])), "not a Cem Yuksel .hair file: expected 'HAIR'"],
    [bad('nan.data', nan), 'strand 0 point 0 is NaN or infinite'],
    [bad('huge.tfx', huge), 'the file declares 128000000000'],
    [bad('faces.obj', 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n'), 'line 4: face index 9 is out of range'],
    [bad('broken.usda', '#usda 1.0\ndef BasisCurves "c" {\n int[] curveVertexCounts = [3]\n'), 'USD:'],
    [bad('counts.usda', '#usda 1.0\ndef BasisCurves "c"\n{\n int[] curveVertexCounts = [3]\n point3f[] points = [(0,0,0),(0,1,0)]\n}\n'), 'curveVertexCounts add up to 3, but there are 2 points'],
    [bad('what.xyz', 'hello'), 'unknown file format'],
  ];
  for (const [file, what] of cases) {
    const r = tuft('info', file);
    assert.equal(r.code, 1, `${file}: ${r.out}${r.err}`);
    assert.equal(r.out, '');
    const lines = r.err.split('\n').filter(Boolean);
    assert.equal(lines.length, 1, r.err);
    assert.ok(lines[0].startsWith(`tuft: error: ${file}: `), lines[0]);
    assert.ok(lines[0].includes(what), `${lines[0]} should say ${what}`);
  }
  // Work that needs a scalp, without one.
  const noScalp = tuft('style-guides', SINTEL, '--percent', '5', '-o', join(dir, 'x.usda'));
  assert.equal(noScalp.code, 1);
  assert.equal(noScalp.err, `tuft: error: ${SINTEL}: no scalp mesh: the file has none (pass one with --scalp MESH)\n`);
  // A bad scalp is blamed on the scalp file.
  const badScalp = bad('scalp.ply', 'ply\nformat ascii 1.0\nelement vertex 99999999\nend_header\n');
  const bs = tuft('convert', SINTEL, '--scalp', badScalp, '-o', join(dir, 'x.usda'));
  assert.equal(bs.code, 1);
  assert.match(bs.err, new RegExp(`^tuft: error: ${badScalp}: PLY element 'vertex': the file declares 99999999`));
});

test('usage: --help on every command; bad options exit 2 with one line', () => {
  for (const c of ['', 'info', 'convert', 'style-guides', 'move', 'render-hairs']) {
    const r = c ? tuft(c, '--help') : tuft('--help');
    assert.equal(r.code, 0);
    assert.match(r.out, /^usage: tuft/);
    assert.equal(r.err, '');
  }
  for (const args of [['frob'], ['info'], ['convert', SINTEL], ['style-guides', SINTEL, '-o', 'x.usda'], ['convert', SINTEL, '-o', 'x.fbx'], ['convert', SINTEL, '-o', 'x.usdx'], ['move', SINTEL, '-o', 'x.usda', '--method', 'magic'], ['info', SINTEL, '--bogus']]) {
    const r = tuft(...args);
    assert.equal(r.code, 2, args.join(' '));
    assert.match(r.err, /^tuft: error: .*\(see tuft --help\)\n$/);
  }
});

test('tuft move --mode post on a time-sampled USD (a cache written by usd-core) writes a time-sampled result', () => {
  const input = new URL('../fixtures/usd/animated.usda', import.meta.url).pathname;
  const info = JSON.parse(tuft('info', input, '--json').out);
  assert.ok(info.warnings.some((w) => /animation: 6 time samples from 1 to 6/.test(w)), info.warnings.join('; '));
  // The sculpt: the style layer with its tips bent sideways (written by usd-core).
  const sculpt = join(dir, 'anim-sculpt.usda');
  execFileSync('python3', ['-c', `
import sys
from pxr import Usd, Gf
stage = Usd.Stage.Open(sys.argv[1])
attr = stage.GetPrimAtPath('/Groom/face/whiskers_style').GetAttribute('points')
pts = attr.Get()
attr.Set([Gf.Vec3f(p[0], p[1], p[2] + (0.04 * (i % 5 - 1) if i % 5 > 1 else 0)) for i, p in enumerate(pts)])
stage.GetRootLayer().Export(sys.argv[2])
`, input, sculpt]);
  const out = join(dir, 'anim-post.usda');
  const m = tuft('move', input, '--sculpt', sculpt, '--mode', 'post', '-o', out);
  assert.equal(m.code, 0, m.err);
  assert.match(m.out, /3 sculpted style guide\(s\) moved \d+ sim guide\(s\) on 6 frames/);
  const [seen] = usdCore(out);
  assert.deepEqual(seen.errors, []);
  assert.deepEqual(seen.timeCodes, [1, 6, 24]);
  const byPath = Object.fromEntries(seen.prims.map((p) => [p.path, p]));
  for (const p of ['/Groom/Scalp', '/Groom/face/whiskers', '/Groom/face/whiskers_style']) {
    assert.equal(byPath[p].timeSamples, 6, p);
    assert.deepEqual(byPath[p].sampleTimes, [1, 2, 3, 4, 5, 6]);
  }
  // The sculpt rides on the cache: the last frame differs from the input's.
  const [orig] = usdCore(input);
  const inSim = orig.prims.find((p) => p.path === '/Groom/face/whiskers');
  assert.ok(Math.abs(byPath['/Groom/face/whiskers'].lastSampleSum - inSim.lastSampleSum) > 0.01);
  // With no sculpt the result is the cache, exactly.
  const same = join(dir, 'anim-same.usda');
  assert.equal(tuft('move', input, '--sculpt', input, '--mode', 'post', '-o', same).code, 0);
  const [s] = usdCore(same);
  assert.equal(s.prims.find((p) => p.path === '/Groom/face/whiskers').lastSampleSum, inSim.lastSampleSum);
  // Pre-simulation mode says why the cache is left out.
  const pre = tuft('move', input, '--sculpt', sculpt, '--mode', 'pre', '-o', join(dir, 'anim-pre.usda'));
  assert.equal(pre.code, 0, pre.err);
  assert.match(pre.out, /warning: pre-simulation mode sets the rest state/);
  // In the viewer's core: a cache playback of the same file.
  const doc = GroomDocument.read(readFileSync(input), 'animated.usda');
  const { groom } = Groom.fromDocument(doc);
  assert.deepEqual(Array.from(groom.animation.times), [1, 2, 3, 4, 5, 6]);
  const pb = groom.cachePlayback();
  assert.equal(pb.isCache, true);
  assert.equal(pb.frameCount, 6);
  pb.seek(5);
  assert.notDeepEqual(pb.points(0), groom.curves(0).points);
  assert.throws(() => pb.setRest(groom.styleMover()), /simulated elsewhere/);
  for (const x of [pb, groom, doc]) x.dispose();
});

test('.usdc written by Tuft opens in usd-core exactly as its .usda: arrays of every size from 1 to 40, and a whole groom', () => {
  const dir = mkdtempSync(join(tmpdir(), 'tuft-usdc-'));
  // One layer of n curves (n = 1 … 40, so curveVertexCounts of every size), 1 + (i % 5) + 1 points each.
  const files = [];
  for (let n = 1; n <= 40; n++) {
    const counts = Array.from({ length: n }, (_, i) => 2 + (i % 5));
    const pts = [];
    counts.forEach((c, i) => {
      for (let k = 0; k < c; k++) pts.push(`(${i * 0.1}, ${k * 0.05}, ${(i * k) % 3 * 0.01})`);
    });
    const usda = `#usda 1.0\n(\n    defaultPrim = "Groom"\n    upAxis = "Y"\n)\n\ndef Xform "Groom"\n{\n    def BasisCurves "hair"\n    {\n        uniform token type = "linear"\n        int[] curveVertexCounts = [${counts.join(', ')}]\n        point3f[] points = [${pts.join(', ')}]\n    }\n}\n`;
    const doc = GroomDocument.read(new TextEncoder().encode(usda), `n${n}.usda`);
    const [a, c] = [join(dir, `n${n}.usda`), join(dir, `n${n}.usdc`)];
    writeFileSync(a, doc.toUsd('usda'));
    writeFileSync(c, doc.toUsd('usdc'));
    doc.dispose();
    files.push([n, a, c]);
  }
  // And a whole groom: Sintel with its scalp and style guides.
  const g = GroomDocument.read(readFileSync(SINTEL), 'sintel_hair.tfx');
  g.setScalp(readFileSync(SINTEL_OBJ), 'sintel.obj');
  const styled = g.withStyleGuides(10, 3);
  const [ga, gc] = [join(dir, 'sintel.usda'), join(dir, 'sintel.usdc')];
  writeFileSync(ga, styled.toUsd('usda'));
  writeFileSync(gc, styled.toUsd('usdc'));
  files.push(['sintel', ga, gc]);
  const seen = usdCore(...files.flatMap(([, a, c]) => [a, c]));
  files.forEach(([n], i) => {
    const [sa, sc] = [seen[2 * i], seen[2 * i + 1]];
    assert.deepEqual(sc.errors, [], `${n}: usd-core errors`);
    assert.deepEqual(sc.prims, sa.prims, `${n}: usdc as usd-core sees it = usda`);
    if (typeof n === 'number') assert.equal(sc.prims.find((p) => p.type === 'BasisCurves').curves, n);
  });
  // Tuft reads its own .usdc back to the same document.
  const back = GroomDocument.read(readFileSync(gc), 'sintel.usdc');
  assert.deepEqual(back.info().layers, styled.info().layers);
  for (const d of [g, styled, back]) d.dispose();
});

test('strand colours: primvars:displayColor written by usd-core reads as root and tip colours, and Tuft writes them back per vertex', () => {
  const groom = join(dir, 'colour-in.usda');
  assert.equal(tuft('convert', SINTEL, '--scalp', SINTEL_OBJ, '-o', groom).code, 0);
  execFileSync('python3', ['-c', `
import sys
from pxr import Usd, UsdGeom, Sdf, Gf
stage = Usd.Stage.Open(sys.argv[1])
prim = stage.GetPrimAtPath('/Groom/head/sintel_hair')
counts = UsdGeom.BasisCurves(prim).GetCurveVertexCountsAttr().Get()
cols = []
for n in counts:
    for i in range(n):
        t = i / (n - 1)
        cols.append(Gf.Vec3f(0.3 + 0.6 * t, 0.15 + 0.65 * t, 0.05 + 0.55 * t))
pv = UsdGeom.PrimvarsAPI(prim).CreatePrimvar('displayColor', Sdf.ValueTypeNames.Color3fArray, UsdGeom.Tokens.vertex)
pv.Set(cols)
stage.GetRootLayer().Export(sys.argv[2])
`, groom, join(dir, 'coloured.usda')]);
  const doc = GroomDocument.read(readFileSync(join(dir, 'coloured.usda')), 'coloured.usda');
  const { groom: g } = Groom.fromDocument(doc);
  const [layer] = g.layers;
  const near = (a, b) => a.every((x, i) => Math.abs(x - b[i]) < 1e-5);
  assert.ok(near(layer.color, [0.3, 0.15, 0.05]), `root ${layer.color}`);
  assert.ok(near(layer.tipColor, [0.9, 0.8, 0.6]), `tip ${layer.tipColor}`);
  const out = join(dir, 'coloured-out.usdc');
  assert.equal(tuft('convert', join(dir, 'coloured.usda'), '-o', out).code, 0);
  const [seen] = usdCore(out);
  const sim = seen.prims.find((p) => p.path === '/Groom/head/sintel_hair');
  assert.equal(sim.displayColor.interpolation, 'vertex');
  assert.equal(sim.displayColor.count, sim.points);
  assert.ok(near(sim.displayColor.first, [0.3, 0.15, 0.05]) && near(sim.displayColor.last, [0.9, 0.8, 0.6]), JSON.stringify(sim.displayColor));
});
