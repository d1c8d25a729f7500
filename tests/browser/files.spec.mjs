import { test, expect } from '@playwright/test';
import { execFileSync } from 'node:child_process';
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { ViewportPage } from './ViewportPage.mjs';
import { FilesPage, FIXTURES, gridGlb, hairGrid } from './FilesPage.mjs';

const small = 'size=0.02&hairs=4000&lod=1&points=8';

test('opens the real Sintel groom with its bust mesh from the file picker, with progress', async ({ page }) => {
  const vp = new ViewportPage(page);
  const files = new FilesPage(page);
  await vp.open(small);
  await files.pick([FIXTURES + 'sintel/sintel_hair.tfx', FIXTURES + 'sintel/sintel.obj']);
  await files.waitForSource('sintel_hair.tfx + sintel.obj');
  const s = await vp.state();
  expect(s.layers.map((l) => [l.name, l.scope, l.role, l.curves])).toEqual([['sintel_hair', 'head', 'sim', 228]]);
  expect(s.stats.scalpVertices).toBe(3046);
  expect(s.stats.renderHairsTotal).toBeGreaterThan(3000);
  expect(s.stats.styleGuidesDrawn).toBeGreaterThan(0);
  await expect(files.title).toHaveText('sintel_hair.tfx + sintel.obj');
  await expect(vp.progress).toBeHidden();
  const px = await vp.foregroundPixels();
  expect(px.foreground / px.total).toBeGreaterThan(0.03);
  await page.screenshot({ path: 'test-results/sintel-opened.png' });
});

test('File → Open sample opens Ratboy with its body from public/samples; the app has an icon', async ({ page }) => {
  const vp = new ViewportPage(page);
  const files = new FilesPage(page);
  await vp.open(small);
  await page.getByRole('button', { name: 'Ratboy (mohawk + body)' }).click();
  await files.waitForSource('Ratboy_mohawk.tfx + Ratboy_body.tfxmesh');
  const s = await vp.state();
  expect(s.layers.map((l) => [l.name, l.role, l.curves])).toEqual([['Ratboy_mohawk', 'sim', 2228]]);
  expect(s.stats.scalpVertices).toBe(12909);
  await expect(vp.progress).toBeHidden();
  // The icon the page names is served (public/icon.svg), and so are the samples' licences.
  const icon = await page.locator('link[rel="icon"]').getAttribute('href');
  const r = await page.request.get(new URL(icon, page.url()).href);
  expect(r.status()).toBe(200);
  expect(await r.text()).toContain('<svg');
  expect((await page.request.get(new URL('samples/ratboy/LICENSE.txt', page.url()).href)).status()).toBe(200);
});

test('drag and drop: a .hair groom with a glTF (GLB) scalp read by three.js, then an Alembic groom', async ({ page }) => {
  const vp = new ViewportPage(page);
  const files = new FilesPage(page);
  await vp.open(small);
  await files.drop([
    { name: 'tufts.hair', bytes: hairGrid(8) },
    { name: 'plane.glb', bytes: gridGlb(6) },
  ]);
  await files.waitForSource('tufts.hair + plane.glb');
  const s = await vp.state();
  expect(s.layers).toHaveLength(1);
  expect(s.layers[0].curves).toBe(64);
  expect(s.stats.scalpVertices).toBe(49);
  expect(s.stats.scalpFaces).toBe(72);
  // An Alembic groom (written by the Alembic library) with its scalp inside.
  await files.drop([{ name: 'static.abc', bytes: readFileSync('tests/fixtures/alembic/static.abc') }]);
  await files.waitForSource('static.abc');
  const a = await vp.state();
  expect(a.layers.map((l) => [l.name, l.role, l.curves])).toEqual([['hair', 'sim', 7], ['brow_curves', 'sim', 4]]);
  expect(a.stats.scalpVertices).toBe(25);
});

test('a bad file names the problem and keeps the groom on show', async ({ page }) => {
  const vp = new ViewportPage(page);
  const files = new FilesPage(page);
  await vp.open(small);
  const before = await vp.state();
  const bytes = files.fixture('sintel/sintel_hair.tfx').bytes.subarray(0, 2000);
  await expect(page.evaluate((b) => window.tuft.open([{ name: 'cut.tfx', bytes: new Uint8Array(b) }]), Array.from(bytes))).rejects.toThrow(
    /cut\.tfx: points \(strands × points per strand\): the file declares 7296/,
  );
  await expect(files.alert).toContainText('Could not open: cut.tfx: points');
  const after = await vp.state();
  expect(after.source).toBe('demo creature');
  expect(after.layers).toEqual(before.layers);
  // A groom without a scalp says what to do.
  await expect(page.evaluate((b) => window.tuft.open([{ name: 'lone.tfx', bytes: new Uint8Array(b) }]), Array.from(files.fixture('sintel/sintel_hair.tfx').bytes))).rejects.toThrow(
    /lone\.tfx: no scalp mesh/,
  );
  // Said in the browser's terms: no command-line flags, and the fix offered as a file picker.
  await expect(files.alert).toContainText('lone.tfx has no scalp mesh');
  await expect(files.alert).not.toContainText('--scalp');
  await expect(page.getByRole('button', { name: 'Choose scalp mesh…' })).toBeVisible();
  await page.getByRole('button', { name: 'Dismiss' }).click();
  await expect(files.alert).toBeHidden();
});

test('exports the groom on show as USD with its style guides, and opens the export again', async ({ page }) => {
  const vp = new ViewportPage(page);
  const files = new FilesPage(page);
  await vp.open(small);
  const s = await vp.state();
  const usda = await page.evaluate(async () => Array.from(await window.tuft.exportUsd('usda')));
  const text = Buffer.from(usda).toString('utf8');
  expect(text.startsWith('#usda 1.0')).toBe(true);
  expect(text).toContain('custom string tuft:role = "scalp"');
  expect(text).toContain('primvars:tuft:source');
  // Pixar's usd-core opens the browser's export: the scalp, every layer and its style layer.
  mkdirSync('test-results', { recursive: true });
  writeFileSync('test-results/export.usda', Buffer.from(usda));
  const [seen] = JSON.parse(execFileSync('python3', ['tests/usd/inspect_usd.py', 'test-results/export.usda'], { encoding: 'utf8' }));
  expect(seen.errors).toEqual([]);
  const curves = seen.prims.filter((p) => p.type === 'BasisCurves');
  expect(curves.filter((p) => p['tuft:role'] === 'sim').map((p) => p.curves)).toEqual(s.layers.map((l) => l.curves));
  expect(curves.filter((p) => p['tuft:role'] === 'style').reduce((n, p) => n + p.curves, 0)).toBe(s.stats.styleGuidesDrawn);
  expect(seen.prims.find((p) => p.type === 'Mesh').points).toBe(s.stats.scalpVertices);
  // The download button hands over a file named after the groom.
  const download = page.waitForEvent('download');
  await files.exportUsda.click();
  expect((await download).suggestedFilename()).toBe('demo creature.usda');
  // Round trip in the app: the same layers and style guides come back.
  await page.evaluate((b) => window.tuft.open([{ name: 'again.usda', bytes: new Uint8Array(b) }]), usda);
  const again = await vp.state();
  expect(again.source).toBe('again.usda');
  expect(again.layers.map((l) => [l.name, l.scope, l.curves])).toEqual(s.layers.map((l) => [l.name, l.scope, l.curves]));
  expect(again.stats.styleGuidesDrawn).toBe(s.stats.styleGuidesDrawn);
});

/**
 * Sintel's bust broken the ways production heads are: a fin on an edge
 * (non-manifold), a tenth of the faces wound the other way, a row of faces
 * on split (duplicated) vertices, a zero-area face and an unused vertex.
 */
function brokenSintelObj() {
  const lines = readFileSync(FIXTURES + 'sintel/sintel.obj', 'utf8').split('\n');
  const verts = lines.filter((l) => l.startsWith('v '));
  const faces = lines.filter((l) => l.startsWith('f ')).map((l) => l.slice(2).trim().split(/\s+/).map((c) => Number(c.split('/')[0])));
  const nv = verts.length;
  const out = [...verts];
  // Split vertices: faces 0..49 use copies of their corners.
  const copies = new Map();
  for (const f of faces.slice(0, 50)) {
    f.forEach((v, i) => {
      if (!copies.has(v)) {
        out.push(verts[v - 1]);
        copies.set(v, nv + copies.size + 1);
      }
      f[i] = copies.get(v);
    });
  }
  // A tenth of the faces flipped.
  faces.forEach((f, i) => i % 10 === 3 && f.reverse());
  // A fin on the edge of face 200, a zero-area face, an unused vertex.
  const [a, b] = faces[200];
  const pa = verts[a - 1].split(/\s+/).slice(1).map(Number);
  out.push(`v ${pa[0] + 0.05} ${pa[1] + 0.05} ${pa[2]}`);
  const tip = out.length;
  faces.push([a, b, tip], [a, b, a]);
  out.push('v 9 9 9');
  return Buffer.from(`${out.join('\n')}\n${faces.map((f) => `f ${f.join(' ')}`).join('\n')}\n`);
}

test('a head that is not manifold nor consistently oriented opens, is styled and sculpted, and exports as it was read', async ({ page }) => {
  const vp = new ViewportPage(page);
  await vp.open(small);
  const obj = brokenSintelObj();
  const tfx = readFileSync(FIXTURES + 'sintel/sintel_hair.tfx');
  await page.evaluate(
    ([t, o]) => window.tuft.open([{ name: 'sintel_hair.tfx', bytes: new Uint8Array(t) }, { name: 'broken_head.obj', bytes: new Uint8Array(o) }]),
    [Array.from(tfx), Array.from(obj)],
  );
  const s = await vp.state();
  expect(s.error).toBeNull();
  expect(s.source).toBe('sintel_hair.tfx + broken_head.obj');
  for (const what of ['non-manifold edges', 'consistently oriented', 'coincident vertices welded', 'used by no face']) {
    expect(s.warnings.filter((w) => w.includes(what)), what).toHaveLength(1);
  }
  expect(s.stats.styleGuidesDrawn).toBeGreaterThan(0);
  // Sculpt: a comb stroke over the hair moves sim guides.
  const before = await page.evaluate(() => Array.from(window.tuft.simGuidePoints(0)));
  await page.evaluate(async () => {
    const t = window.tuft;
    const p = t.screenPoint({ kind: 'styleGuides', layer: 0, index: t.state().styleGuides[0][0] }, 12);
    await t.stroke('comb', [0, 1, 2, 3, 4].map((i) => [p.x + 8 * i, p.y + 3 * i]), { radius: 150, strength: 0.8 });
  });
  const after = await page.evaluate(() => Array.from(window.tuft.simGuidePoints(0)));
  expect(after.some((x, i) => x !== before[i])).toBe(true);
  expect(after.every(Number.isFinite)).toBe(true);
  await page.screenshot({ path: 'test-results/broken-head.png' });
  // The export keeps the head as it was read (usd-core counts its points).
  const usda = await page.evaluate(async () => Array.from(await window.tuft.exportUsd('usda')));
  writeFileSync('test-results/broken-head.usda', Buffer.from(usda));
  const [seen] = JSON.parse(execFileSync('python3', ['tests/usd/inspect_usd.py', 'test-results/broken-head.usda'], { encoding: 'utf8' }));
  expect(seen.errors).toEqual([]);
  const objVertices = obj.toString().split('\n').filter((l) => l.startsWith('v ')).length;
  expect(seen.prims.find((p) => p.type === 'Mesh').points).toBe(objVertices);
  expect(s.stats.scalpVertices).not.toBe(objVertices);
  // The binary crate export opens in usd-core exactly as the text one.
  const usdc = await page.evaluate(async () => Array.from(await window.tuft.exportUsd('usdc')));
  writeFileSync('test-results/broken-head.usdc', Buffer.from(usdc));
  const [a, c] = JSON.parse(execFileSync('python3', ['tests/usd/inspect_usd.py', 'test-results/broken-head.usda', 'test-results/broken-head.usdc'], { encoding: 'utf8' }));
  expect(c.errors).toEqual([]);
  expect(c.prims).toEqual(a.prims);
  // Alembic export (Unreal's groom convention): PyAlembic sees the head as read and every layer.
  const abc = await page.evaluate(async () => Array.from(await window.tuft.exportUsd('abc')));
  writeFileSync('test-results/broken-head.abc', Buffer.from(abc));
  const seenAbc = JSON.parse(execFileSync('python3', ['tests/alembic/inspect_abc.py', 'test-results/broken-head.abc'], { encoding: 'utf8' }));
  expect(seenAbc.objects.find((o) => o.schema === 'AbcGeom_PolyMesh_v1').points).toBe(objVertices);
  const abcCurves = seenAbc.objects.filter((o) => o.schema === 'AbcGeom_Curve_v2');
  expect(abcCurves.length).toBe(a.prims.filter((p) => p.type === 'BasisCurves').length);
  expect(abcCurves.every((o) => o.arb.groom_version_major.values[0] === 1)).toBe(true);
});

test('two grooms opened at once on a pool of workers open in turn: the last one stays on show, with its own render hairs and pick scene', async ({ browser }) => {
  const tfx = Array.from(readFileSync(FIXTURES + 'sintel/sintel_hair.tfx'));
  const obj = Array.from(readFileSync(FIXTURES + 'sintel/sintel.obj'));
  const abc = Array.from(readFileSync('tests/fixtures/alembic/static.abc'));
  const grooms = {
    'sintel_hair.tfx + sintel.obj': [
      { name: 'sintel_hair.tfx', bytes: tfx },
      { name: 'sintel.obj', bytes: obj },
    ],
    'static.abc': [{ name: 'static.abc', bytes: abc }],
  };
  const open = (files) => window.tuft.open(files.map((f) => ({ name: f.name, bytes: new Uint8Array(f.bytes) })));
  /** The drawn render hairs' hash, and the first render hair a grid of clicks picks. */
  const seen = async (page) => {
    const hairs = await new ViewportPage(page).renderHairsHash();
    const hit = await page.evaluate(async () => {
      for (const s of ['head', 'eye', 'face', 'body']) await window.tuft.setScopeToggle(s, 'renderHairs', 'pickable', true);
      const v = document.querySelector('.tuft-viewport');
      let hit = null;
      for (let y = 0.2; y < 0.9 && !hit; y += 0.1)
        for (let x = 0.2; x < 0.9 && !hit; x += 0.1) {
          const p = await window.tuft.pickAt(v.clientWidth * x, v.clientHeight * y);
          if (p?.kind === 'renderHairs') hit = { ...p, x, y };
        }
      return hit;
    });
    return { hairs, hit };
  };
  const expected = {};
  for (const [source, files] of Object.entries(grooms)) {
    const alone = await (await browser.newContext()).newPage();
    await new ViewportPage(alone).open(`${small}&workers=1`);
    await alone.evaluate(open, files);
    expected[source] = await seen(alone);
    expect(expected[source].hit, source).not.toBeNull();
  }
  const page = await (await browser.newContext()).newPage();
  const vp = new ViewportPage(page);
  await vp.open(`${small}&workers=2`);
  // Asked together: the second waits for the first to be on show (a slow load's parts must not
  // land on the groom that replaced it), then replaces it.
  const settled = await page.evaluate(
    ([a, b]) => Promise.allSettled([a, b].map((files) => window.tuft.open(files.map((f) => ({ name: f.name, bytes: new Uint8Array(f.bytes) }))))),
    Object.values(grooms),
  );
  expect(settled.map((x) => x.status)).toEqual(['fulfilled', 'fulfilled']);
  const s = await vp.state();
  expect(s.error).toBeNull();
  expect(s.source).toBe('static.abc');
  expect(await seen(page)).toEqual(expected[s.source]);
});
