import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Groom } from './helpers.mjs';

test('render hairs are packed at 24 bytes per hair, grouped by layer, weights summing to one', () => {
  const g = Groom.demo({ size: 0.02 });
  const r = g.renderHairs(30000, 1);
  assert.equal(r.bytesPerHair, 24);
  const bytes = r.triangle.byteLength + r.uv.byteLength + r.guides.byteLength + r.weights.byteLength;
  assert.equal(bytes, 24 * r.count);
  assert.ok(Math.abs(r.count - 30000) < 1000, `${r.count}`);
  assert.equal(r.layerStart.length, g.layers.length + 1);
  assert.equal(r.layerStart.at(-1), r.count);
  for (let l = 0; l < g.layers.length; l++) {
    for (let h = r.layerStart[l]; h < r.layerStart[l + 1]; h++) {
      let s = 0;
      for (let k = 0; k < 4; k++) {
        s += r.weights[4 * h + k];
        assert.ok(r.guides[4 * h + k] < g.layers[l].curves);
      }
      assert.equal(s, 65535);
    }
  }
  g.dispose();
});

test('raising the render-hair count adds hairs and keeps the existing ones in place', () => {
  const g = Groom.demo({ size: 0.02 });
  const a = g.renderHairs(8000, 4);
  const b = g.renderHairs(16000, 4);
  const key = (r, h) => `${r.triangle[h]}:${r.uv[2 * h]}:${r.uv[2 * h + 1]}`;
  for (let l = 0; l < g.layers.length; l++) {
    const set = new Set();
    for (let h = b.layerStart[l]; h < b.layerStart[l + 1]; h++) set.add(key(b, h));
    for (let h = a.layerStart[l]; h < a.layerStart[l + 1]; h++) assert.ok(set.has(key(a, h)), `layer ${l} hair ${h} moved`);
  }
  g.dispose();
});

test('tuft render-hairs streams .usdc and .usda to disk: the same bytes as the in-memory writer, read by usd-core', async () => {
  const { execFileSync, spawnSync } = await import('node:child_process');
  const { mkdtempSync, readFileSync, writeFileSync, existsSync } = await import('node:fs');
  const { tmpdir } = await import('node:os');
  const { join } = await import('node:path');
  const { GroomDocument } = await import('./helpers.mjs');
  const dir = mkdtempSync(join(tmpdir(), 'tuft-rh-'));
  const g = Groom.demo({ size: 0.05 });
  const input = join(dir, 'demo.usda');
  writeFileSync(input, g.toDocument().toUsd('usda'));
  g.dispose();
  const tuft = new URL('../../bin/tuft.mjs', import.meta.url).pathname;
  const doc = GroomDocument.read(readFileSync(input), 'demo.usda');
  const whole = doc.withRenderHairs(6000, 2);
  for (const ext of ['usdc', 'usda']) {
    const out = join(dir, `hairs.${ext}`);
    const r = spawnSync(process.execPath, [tuft, 'render-hairs', input, '--count', '6000', '--seed', '2', '-o', out], { encoding: 'utf8' });
    assert.equal(r.status, 0, r.stderr);
    assert.match(r.stdout, /^wrote .*: \d+ render hairs in \d+ layer\(s\)/);
    assert.deepEqual(new Uint8Array(readFileSync(out)), whole.toUsd(ext), ext);
  }
  const seen = JSON.parse(execFileSync('python3', [new URL('../usd/inspect_usd.py', import.meta.url).pathname, join(dir, 'hairs.usdc')], { encoding: 'utf8' }))[0];
  assert.deepEqual(seen.errors, []);
  const renders = whole.info().layers.filter((l) => l.role === 'render');
  assert.equal(seen.prims.filter((p) => p.type === 'BasisCurves').length, whole.info().layers.length);
  assert.ok(renders.length >= 3);
  // A failed write leaves no half file behind.
  const bad = join(dir, 'no-such-folder', 'x.usdc');
  const f = spawnSync(process.execPath, [tuft, 'render-hairs', input, '--count', '100', '-o', bad], { encoding: 'utf8' });
  assert.equal(f.status, 1);
  assert.match(f.stderr, /^tuft: error: .*x\.usdc: cannot write/);
  assert.equal(existsSync(bad), false);
});

test('a pool\'s parts of the render hairs, each from its own wasm instance, join into the whole build bit for bit', async () => {
  const { readFileSync } = await import('node:fs');
  const { GroomDocument, inOtherInstance, joinRenderHairs } = await import('./helpers.mjs');
  const fix = new URL('../fixtures/grooms/sintel/', import.meta.url).pathname;
  const sources = [
    { name: 'demo', source: { kind: 'demo', size: 0.05, seed: 2022 }, count: 40000, seed: 7 },
    { name: 'sintel', source: { kind: 'files', groom: `${fix}sintel_hair.tfx`, scalp: `${fix}sintel.obj` }, count: 30000, seed: 3 },
  ];
  const same = (a, b, what) => {
    for (const k of ['layerStart', 'triangle', 'uv', 'guides', 'weights']) assert.ok(Buffer.from(a[k].buffer, a[k].byteOffset, a[k].byteLength).equals(Buffer.from(b[k].buffer, b[k].byteOffset, b[k].byteLength)), `${what}: ${k} differs`);
    assert.equal(a.count, b.count, what);
    assert.equal(a.dropped, b.dropped, what);
  };
  for (const { name, source, count, seed } of sources) {
    let groom;
    if (source.kind === 'demo') groom = Groom.demo({ size: source.size, seed: source.seed });
    else {
      const doc = GroomDocument.read(readFileSync(source.groom), 'sintel_hair.tfx');
      doc.setScalp(readFileSync(source.scalp), 'sintel.obj');
      groom = Groom.fromDocument(doc).groom;
      doc.dispose();
    }
    const whole = groom.renderHairs(count, seed);
    assert.ok(whole.count > 1000, `${name}: ${whole.count}`);
    for (const of of [1, 2, 3, groom.layers.length + 1]) {
      // In this instance: every part is the same bits as its layers' range of the whole.
      const local = Array.from({ length: of }, (_, index) => groom.renderHairs(count, seed, undefined, { index, of }));
      same(joinRenderHairs(local), whole, `${name}, ${of} parts in one instance`);
    }
    // Across instances, as the app's pool runs them: two workers of three, this instance the third.
    const of = 3;
    const parts = await Promise.all([1, 2].map((index) => inOtherInstance('render-hairs-share.mjs', { source, count, seed, share: { index, of } })));
    same(joinRenderHairs([groom.renderHairs(count, seed, undefined, { index: 0, of }), ...parts]), whole, `${name}, 3 wasm instances`);
    assert.throws(() => groom.renderHairs(count, seed, undefined, { index: 3, of: 3 }), /share/);
    assert.throws(() => joinRenderHairs([whole, whole]), /in 2 parts/);
    groom.dispose();
  }
});
