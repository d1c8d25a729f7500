// Alembic written by Tuft, read back by the Alembic library itself
// (PyAlembic, tests/alembic/inspect_abc.py): every command's .abc output,
// Unreal's groom attributes, centimetres, time samples; and .abc files from
// the Alembic library read by Tuft's core.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync, spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { GroomDocument } from './helpers.mjs';

const FIX = new URL('../fixtures/', import.meta.url).pathname;
const SINTEL = join(FIX, 'grooms/sintel/sintel_hair.tfx');
const SINTEL_OBJ = join(FIX, 'grooms/sintel/sintel.obj');
const ANIMATED = join(FIX, 'usd/animated.usda');
const TUFT = new URL('../../bin/tuft.mjs', import.meta.url).pathname;
const dir = mkdtempSync(join(tmpdir(), 'tuft-abc-'));

function tuft(...args) {
  const r = spawnSync(process.execPath, [TUFT, ...args], { encoding: 'utf8' });
  assert.equal(r.status, 0, `tuft ${args.join(' ')}: ${r.stderr}`);
  assert.equal(r.stderr, '');
  return r.stdout;
}

/** PyAlembic's view of a file. */
const pyAlembic = (file) =>
  JSON.parse(execFileSync('python3', [new URL('../alembic/inspect_abc.py', import.meta.url).pathname, file], { encoding: 'utf8' })).objects;

const checksum = (p) => {
  let s = 0;
  for (let i = 0; i < p.length; i += 3) s += p[i] + 2 * p[i + 1] + 3 * p[i + 2];
  return s;
};

const read = (file) => GroomDocument.read(readFileSync(file), file);

test('convert writes Alembic that PyAlembic reads: every layer, its points in centimetres, the scalp and Unreal groom attributes', () => {
  const usda = join(dir, 'sintel.usda');
  const abc = join(dir, 'sintel.abc');
  tuft('style-guides', SINTEL, '--scalp', SINTEL_OBJ, '--percent', '10', '-o', usda);
  tuft('convert', usda, '-o', abc);
  const doc = read(usda);
  const info = doc.info();
  const seen = pyAlembic(abc);
  const top = seen.find((o) => o.path === '/groom');
  assert.equal(top.schema, 'AbcGeom_Xform_v3');
  assert.equal(top.arb.groom_version_major.values[0], 1);
  assert.equal(top.arb.groom_version_minor.values[0], 5);
  const mesh = seen.find((o) => o.schema === 'AbcGeom_PolyMesh_v1');
  assert.equal(mesh.points, info.scalp.vertices);
  const curves = seen.filter((o) => o.schema === 'AbcGeom_Curve_v2');
  assert.equal(curves.length, info.layers.length);
  // USD's default unit (and Tuft's) is the centimetre: points travel as they are.
  info.layers.forEach((l, i) => {
    const c = curves[i];
    assert.equal(c.path, `/groom/${l.name}`);
    assert.equal(c.curves, l.curves);
    assert.equal(c.points, l.points);
    assert.equal(c.type, 'kLinear');
    const want = checksum(doc.layer(i).points);
    assert.ok(Math.abs(c.sum - want) <= 1e-5 * Math.abs(want) + 1e-3, `${l.name}: ${c.sum} vs ${want}`);
    assert.equal(c.arb.groom_version_major.values[0], 1);
    assert.equal(c.arb.groom_group_id.scope, 'uni');
    assert.equal(c.arb.groom_group_id.count, l.curves);
    assert.equal(c.arb.groom_guide.values[0], 1, 'sim and style guides are guides');
    assert.deepEqual(c.arb.tuft_role.values, [l.role]);
    assert.ok(c.width[0] > 0);
  });
  // A style layer joins its sim layer's group and names its sources.
  const style = curves.find((c) => c.arb.tuft_role.values[0] === 'style');
  const sim = curves.find((c) => c.path === `/groom/${style.arb.tuft_layer.values[0]}`);
  assert.equal(style.arb.groom_group_id.values[0], sim.arb.groom_group_id.values[0]);
  assert.equal(style.arb.tuft_source.count, style.curves);
  // And Tuft reads it back as it was.
  const back = read(abc).info();
  assert.deepEqual(back.layers, info.layers);
  assert.equal(back.format, 'alembic');
});

test('an animated groom writes P per frame at its frame rate; render-hairs and move write .abc too', () => {
  const abc = join(dir, 'animated.abc');
  tuft('convert', ANIMATED, '-o', abc);
  const src = read(ANIMATED);
  const seen = pyAlembic(abc);
  const sim = seen.find((o) => o.path === '/groom/whiskers');
  assert.equal(sim.samples, 6);
  // Time codes 1..6 at 24 codes per second, in seconds.
  sim.times.forEach((t, k) => assert.ok(Math.abs(t - (k + 1) / 24) < 1e-12, `${t}`));
  assert.notDeepEqual(sim.first, sim.last_first, 'the frames differ');
  assert.equal(seen.find((o) => o.schema === 'AbcGeom_PolyMesh_v1').samples, 6);
  const back = read(abc);
  assert.deepEqual(back.info().layers, src.info().layers);

  const hairs = join(dir, 'hairs.abc');
  const out = tuft('render-hairs', SINTEL, '--scalp', SINTEL_OBJ, '--count', '3000', '-o', hairs);
  assert.match(out, /render hairs/);
  const h = pyAlembic(hairs).filter((o) => o.arb?.tuft_role?.values[0] === 'render');
  assert.ok(h.length >= 1);
  assert.ok(h.every((o) => o.arb.groom_guide.values[0] === 0), 'render hairs are strands, not guides');
  assert.ok(h.reduce((s, o) => s + o.curves, 0) > 2000);

  const styled = join(dir, 'styled.abc');
  tuft('style-guides', SINTEL, '--scalp', SINTEL_OBJ, '--percent', '5', '-o', styled);
  const moved = join(dir, 'moved.abc');
  tuft('move', styled, '--sculpt', styled, '-o', moved);
  assert.deepEqual(read(moved).info().layers, read(styled).info().layers);
});

test('.abc files written by the Alembic library read in the core as Alembic computes them', () => {
  const doc = read(join(FIX, 'alembic/static.abc'));
  const info = doc.info();
  assert.equal(info.format, 'alembic');
  assert.deepEqual(info.layers.map((l) => [l.name, l.curves]), [['hair', 7], ['brow_curves', 4]]);
  const want = JSON.parse(readFileSync(join(FIX, 'alembic/static.json'), 'utf8'));
  want.forEach((w, i) => {
    const got = doc.layer(i).points;
    const pts = w.samples[0].points;
    assert.equal(got.length, pts.length);
    got.forEach((x, k) => assert.ok(Math.abs(x - pts[k]) <= 1e-5 * (1 + Math.abs(pts[k]))));
  });
  // A damaged file is a one-line error naming the file.
  const bytes = readFileSync(join(FIX, 'alembic/static.abc'));
  const r = spawnSync(process.execPath, [TUFT, 'info', '/dev/stdin'], { input: bytes.subarray(0, 300), encoding: 'utf8' });
  assert.equal(r.status, 1);
  assert.match(r.stderr, /^tuft: error: \/dev\/stdin: .+\n$/);
});
