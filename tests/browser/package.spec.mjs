// The npm package as a user gets it: `npm pack`, install the tarball into a
// fresh folder, use it from Node, bundle the examples with vite and drive
// <tuft-picker> in Chromium (several on a page, removal, a cross-origin
// iframe with the postMessage allow-list, and a plain page with no bundler).
import { test, expect } from '@playwright/test';
import { execFileSync } from 'node:child_process';
import { cpSync, mkdtempSync, readFileSync, rmSync, symlinkSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { build } from 'vite';
import { serve } from './staticServer.mjs';

const repo = new URL('../..', import.meta.url).pathname;
const sintel = join(repo, 'tests/fixtures/grooms/sintel');
const [APP, TRACKER, STRANGER] = [4191, 4192, 4193];
const url = (port, path) => `http://127.0.0.1:${port}/${path}`;
let dir;
let packed;
const servers = [];

test.describe.configure({ mode: 'serial' });

test.beforeAll(async () => {
  test.setTimeout(600_000);
  dir = mkdtempSync(join(tmpdir(), 'tuft-package-'));
  [packed] = JSON.parse(execFileSync('npm', ['pack', '--ignore-scripts', '--json', '--pack-destination', dir], { cwd: repo, encoding: 'utf8' }));
  const three = JSON.parse(readFileSync(join(repo, 'package.json'), 'utf8')).devDependencies.three;
  writeFileSync(
    join(dir, 'package.json'),
    JSON.stringify({ name: 'tuft-package-test', private: true, type: 'module', dependencies: { tuft: `file:./${packed.filename}`, three } }),
  );
  execFileSync('npm', ['install', '--no-audit', '--no-fund', '--prefer-offline', '--loglevel=error'], { cwd: dir, stdio: 'inherit' });
  // The examples as a user copies them; one node_modules above them all.
  cpSync(join(repo, 'examples'), join(dir, 'examples'), { recursive: true });
  symlinkSync(join(dir, 'node_modules'), join(dir, 'examples/html-embed/node_modules'));
  // Grooms served next to the pages, for src= and scalp-src=.
  cpSync(sintel, join(dir, 'grooms'), { recursive: true });
  const app = join(dir, 'examples/vite-app');
  await build({ root: app, configFile: join(app, 'vite.config.js'), logLevel: 'warn' });
  // Deploying the embed: list the tracker's origin (the example lists localhost:5173).
  const embed = join(app, 'dist/embed.html');
  writeFileSync(embed, readFileSync(embed, 'utf8').replace('http://localhost:5173', `http://127.0.0.1:${TRACKER}`));
  for (const port of [APP, TRACKER, STRANGER]) servers.push(await serve(dir, port));
});

test.afterAll(async () => {
  await Promise.all(servers.map((s) => new Promise((r) => s.close(r))));
  if (dir) rmSync(dir, { recursive: true, force: true });
});

test('the packed package holds the library, the wasm, the CLI and types, and nothing of the sources', () => {
  const files = packed.files.map((f) => f.path);
  for (const f of ['package.json', 'LICENSE', 'README.md', 'bin/tuft.mjs', 'build/lib/core/index.js', 'build/lib/core/index.d.ts', 'build/lib/core/node.js', 'build/lib/core/pkg/tuft_wasm_bg.wasm', 'build/lib/embed/picker.js', 'build/lib/embed/picker.d.ts', 'build/lib/worker/core.worker.js'])
    expect(files, f).toContain(f);
  expect(files.filter((f) => /^(web|wasm-core|tests|target|dist|third_party)\//.test(f))).toEqual([]);
  // One wasm build serves Node and browsers.
  expect(files.filter((f) => f.endsWith('.wasm'))).toEqual(['build/lib/core/pkg/tuft_wasm_bg.wasm']);
  const pkg = JSON.parse(readFileSync(join(dir, 'node_modules/tuft/package.json'), 'utf8'));
  expect(pkg.sideEffects).toBe(false);
});

test('installed into a fresh folder, it runs in Node: style guides and a move on a real groom, and the CLI', () => {
  const out = join(dir, 'moved.usda');
  const report = JSON.parse(
    execFileSync(process.execPath, ['examples/node-script/style-guides.mjs', join(sintel, 'sintel_hair.tfx'), '--scalp', join(sintel, 'sintel.obj'), '-o', out], { cwd: dir, encoding: 'utf8' }),
  );
  expect(report.layers).toHaveLength(1);
  expect(report.layers[0]).toMatchObject({ simGuides: 228, styleGuides: 11 });
  // The sculpt lifts tips by up to 2 cm; the moved sim guides follow by about as much.
  expect(report.layers[0].maxShift).toBeGreaterThan(0.01);
  expect(report.layers[0].maxShift).toBeLessThan(0.1);
  const info = JSON.parse(execFileSync(join(dir, 'node_modules/.bin/tuft'), ['info', out, '--json'], { cwd: dir, encoding: 'utf8' }));
  expect(info.layers.map((l) => [l.role, l.curves])).toEqual([
    ['sim', 228],
    ['style', 11],
  ]);
  // The Node entry is chosen by the "node" export condition.
  const entry = execFileSync(process.execPath, ['--input-type=module', '-e', "const m = await import('tuft'); console.log(typeof m.initTuftNode, typeof m.SculptSession)"], { cwd: dir, encoding: 'utf8' });
  expect(entry.trim()).toBe('function function');
});

test('tree-shaking: a bundle that imports only TuftFrame from tuft/picker carries no three.js and no app', async () => {
  writeFileSync(join(dir, 'shake.js'), "import { TuftFrame } from 'tuft/picker';\nexport const make = (w, o) => new TuftFrame(w, o);\n");
  const r = await build({
    root: dir,
    configFile: false,
    logLevel: 'warn',
    build: { write: false, minify: false, lib: { entry: join(dir, 'shake.js'), formats: ['es'], fileName: 'shake' }, rollupOptions: { external: [] } },
  });
  const code = [r].flat().flatMap((o) => o.output).map((c) => c.code ?? '').join('\n');
  expect(code).toContain('tuft: no reply to');
  for (const absent of ['WebGLRenderer', 'lil-gui', 'class App', 'customElements.define']) expect(code, absent).not.toContain(absent);
  expect(code.length).toBeLessThan(10_000);
});

test('two <tuft-picker>s on a vite page: attributes, method API, events, isolated styles, no leaked globals', async ({ page }) => {
  await page.addInitScript(() => {
    window.__baseline = Object.getOwnPropertyNames(window);
  });
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(url(APP, 'examples/vite-app/dist/index.html'));
  await page.evaluate(async () => {
    await customElements.whenDefined('tuft-picker');
    await Promise.all([...document.querySelectorAll('tuft-picker')].map((e) => e.ready));
  });
  const look = await page.evaluate(() => {
    const [hero, overview] = document.querySelectorAll('tuft-picker');
    const panel = (el) => getComputedStyle(el.shadowRoot.querySelector('.tuft-picker')).display;
    const shadowButton = hero.shadowRoot.querySelector('.tuft-toolbar button');
    return {
      // three.js (the peer dependency) marks its version in __THREE__ when loaded; Tuft adds nothing.
      leaked: Object.getOwnPropertyNames(window).filter((n) => !window.__baseline.includes(n) && !['__baseline', '__THREE__'].includes(n)),
      headStyles: document.head.querySelectorAll('style, link[rel=stylesheet]').length,
      adopted: document.adoptedStyleSheets.length,
      pageButton: getComputedStyle(document.querySelector('header button')).backgroundColor,
      shadowButton: getComputedStyle(shadowButton).backgroundColor,
      hero: { visible: hero.state().visible, lod: hero.state().lod.fraction, panel: panel(hero), loaded: hero.state().loaded },
      overview: { visible: overview.state().visible, panel: panel(overview), loaded: overview.state().loaded },
    };
  });
  expect(errors).toEqual([]);
  expect(look.leaked).toEqual([]);
  expect(look.headStyles).toBe(1);
  expect(look.adopted).toBe(0);
  expect(look.pageButton).toBe('rgb(204, 51, 51)');
  expect(look.shadowButton).not.toBe('rgb(204, 51, 51)');
  expect(look.hero).toEqual({ visible: { scalp: true, renderHairs: true, simGuides: false, styleGuides: true }, lod: 0.5, panel: 'block', loaded: true });
  expect(look.overview).toEqual({ visible: { scalp: true, renderHairs: false, simGuides: false, styleGuides: true }, panel: 'none', loaded: true });

  // Events: the test listens like a dashboard would.
  await page.evaluate(() => {
    const seen = (window.__events = []);
    for (const el of document.querySelectorAll('tuft-picker'))
      for (const t of ['tuft-selection-change', 'tuft-sculpt-change']) el.addEventListener(t, (e) => seen.push({ id: el.id, type: t, detail: e.detail }));
  });
  const events = () => page.evaluate(() => window.__events);
  // Brushes reach only hair whose root faces the camera: look down on the crown.
  await page.evaluate(() => document.getElementById('hero').api.setView({ azimuth: 0, elevation: 60 }));
  const picked = await page.evaluate(() => {
    const hero = document.getElementById('hero');
    // The style guide whose root is nearest the camera (clip-space depth).
    const sources = hero.state().styleGuides[0];
    const { points } = hero.api.styleGuidePoints(0);
    const per = points.length / 3 / sources.length;
    const m = hero.api.camera().viewProj;
    const depth = (g) => {
      const [x, y, z] = [points[3 * g * per], points[3 * g * per + 1], points[3 * g * per + 2]];
      return (m[2] * x + m[6] * y + m[10] * z + m[14]) / (m[3] * x + m[7] * y + m[11] * z + m[15]);
    };
    let best = 0;
    for (let g = 1; g < sources.length; g++) if (depth(g) < depth(best)) best = g;
    const ref = { kind: 'styleGuides', layer: 0, index: sources[best] };
    hero.select([ref]);
    return ref;
  });
  expect(await events()).toEqual([{ id: 'hero', type: 'tuft-selection-change', detail: { selection: [picked] } }]);
  await expect(page.getByLabel('Event log')).toContainText('hero: 1 curves selected');

  // A comb stroke through the method API, then the page's Undo button.
  await page.evaluate(async (ref) => {
    const hero = document.getElementById('hero');
    const p = hero.api.screenPoint(ref, 6);
    await hero.api.stroke('comb', [[p.x, p.y], [p.x + 30, p.y], [p.x + 60, p.y]], { radius: 80, strength: 1 });
  }, picked);
  await page.getByRole('button', { name: 'Undo on hero' }).click();
  await expect.poll(async () => (await events()).filter((e) => e.type === 'tuft-sculpt-change').map((e) => e.detail.label).slice(-2)).toEqual(['strokeEnd', 'undo']);
  const sculpt = (await events()).filter((e) => e.type === 'tuft-sculpt-change');
  expect(sculpt.every((e) => e.id === 'hero')).toBe(true);
  expect(sculpt.at(-1).detail.canRedo).toBe(true);

  // Attributes after the start, and a page button, act on one element only.
  await page.getByRole('button', { name: 'Hide hero render hairs' }).click();
  await page.evaluate(() => document.getElementById('hero').setAttribute('lod', '0.25'));
  await expect.poll(() => page.evaluate(() => document.getElementById('hero').state().lod.fraction)).toBe(0.25);
  expect(await page.evaluate(() => document.getElementById('hero').state().visible.renderHairs)).toBe(false);
  await page.evaluate(() => document.getElementById('overview').setAttribute('visible', 'scalp sim-guides'));
  await expect.poll(() => page.evaluate(() => document.getElementById('overview').state().visible)).toEqual({ scalp: true, renderHairs: false, simGuides: true, styleGuides: false });
  expect(await page.evaluate(() => document.getElementById('hero').state().visible.styleGuides)).toBe(true);
});

test('removing a <tuft-picker> frees its GPU resources, its worker and its listeners; adding it back starts it again', async ({ page }) => {
  await page.goto(url(APP, 'examples/vite-app/dist/index.html'));
  await page.evaluate(async () => {
    await customElements.whenDefined('tuft-picker');
    await Promise.all([...document.querySelectorAll('tuft-picker')].map((e) => e.ready));
  });
  // One worker per element once loaded (the pool's others live only while a load binds its render hairs).
  await expect.poll(() => page.workers().length).toBe(2);
  const r = await page.evaluate(async () => {
    const el = document.getElementById('overview');
    const api = el.api;
    const gl = el.shadowRoot.querySelector('canvas').getContext('webgl2');
    const before = api.renderInfo();
    el.remove();
    await new Promise((res) => setTimeout(res, 100));
    const after = api.renderInfo();
    let rejected = null;
    await api.undo().catch((e) => (rejected = e.message));
    return { before, after, lost: gl.isContextLost(), api: el.api, children: el.shadowRoot.childElementCount, rejected };
  });
  expect(r.before.geometries).toBeGreaterThan(0);
  expect(r.before.textures).toBeGreaterThan(0);
  expect({ geometries: r.after.geometries, textures: r.after.textures }).toEqual({ geometries: 0, textures: 0 });
  expect(r.lost).toBe(true);
  expect(r.api).toBeNull();
  expect(r.children).toBe(0);
  expect(r.rejected).toMatch(/removed/);
  await expect.poll(() => page.workers().length).toBe(1);
  // The other one is untouched.
  expect(await page.evaluate(() => document.getElementById('hero').state().loaded)).toBe(true);
  // Moving an element keeps its groom; adding a removed one back mounts it afresh.
  const moved = await page.evaluate(async () => {
    const hero = document.getElementById('hero');
    const api = hero.api;
    document.body.append(hero);
    await new Promise((res) => setTimeout(res, 50));
    return hero.api === api;
  });
  expect(moved).toBe(true);
  const back = await page.evaluate(async () => {
    const el = document.createElement('tuft-picker');
    el.id = 'again';
    el.setAttribute('size', '0.01');
    el.setAttribute('hairs', '1000');
    el.style.height = '300px';
    document.body.append(el);
    await el.ready;
    return el.state().loaded && el.api.renderInfo().geometries > 0;
  });
  expect(back).toBe(true);
});

test('in an iframe, the postMessage API answers the allowed origin and ignores any other', async ({ page }) => {
  const embed = url(APP, 'examples/vite-app/dist/embed.html');
  const frameState = async () => {
    const f = page.frames().find((x) => x.url().startsWith(embed));
    return f.evaluate(async () => {
      const el = document.querySelector('tuft-picker');
      await el.ready;
      return { renderHairs: el.state().visible.renderHairs, rejected: el.rejectedMessages };
    });
  };
  // The tracker (allowed): the ready event arrives, calls are answered.
  await page.goto(url(TRACKER, `examples/vite-app/dist/parent.html?embed=${encodeURIComponent(embed)}`));
  await expect(page.locator('#status')).toContainText('ready:', { timeout: 60_000 });
  await page.getByRole('button', { name: 'Hide render hairs' }).click();
  await expect(page.locator('#status')).toHaveText('render hairs hidden');
  expect(await frameState()).toEqual({ renderHairs: false, rejected: 0 });

  // Another origin: no events reach it, its calls are dropped and time out, nothing changes.
  await page.goto(url(STRANGER, `examples/vite-app/dist/parent.html?timeout=1500&embed=${encodeURIComponent(embed)}`));
  await expect.poll(() => frameState().then((s) => s.renderHairs)).toBe(true);
  await page.getByRole('button', { name: 'Hide render hairs' }).click();
  await expect(page.locator('#status')).toContainText('refused: tuft: no reply to setVisible');
  const s = await frameState();
  expect(s.renderHairs).toBe(true);
  expect(s.rejected).toBeGreaterThanOrEqual(1);
});

test('a plain HTML page with an import map and no bundler runs <tuft-picker> from node_modules', async ({ page }) => {
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(url(APP, 'examples/html-embed/index.html'));
  const r = await page.evaluate(async () => {
    await customElements.whenDefined('tuft-picker');
    const el = document.querySelector('tuft-picker');
    await el.ready;
    await el.api.frame();
    return { loaded: el.state().loaded, calls: el.api.renderInfo().calls, layers: el.state().layers.length };
  });
  expect(errors).toEqual([]);
  expect(r.loaded).toBe(true);
  expect(r.calls).toBeGreaterThan(0);
  expect(r.layers).toBeGreaterThan(1);
  // The library entry itself in the browser (the same wasm file as Node): the demo and k-means.
  const lib = await page.evaluate(async () => {
    const t = await import('tuft');
    await t.initTuft();
    const g = t.Groom.demo({ size: 0.01 });
    const picked = g.selectStyleGuides(10, 1).map((s) => s.length);
    const km = t.kmeans(new Float64Array([0, 0, 0.1, 0, 5, 5, 5.1, 5]), 2, 2, 1);
    const out = { layers: g.layers.length, sims: g.simGuideCount, picked, clusters: [...km.labels] };
    g.dispose();
    return out;
  });
  expect(lib.layers).toBe(r.layers);
  expect(lib.picked.every((n) => n >= 1)).toBe(true);
  expect(lib.clusters[0]).toBe(lib.clusters[1]);
  expect(lib.clusters[2]).toBe(lib.clusters[3]);
  expect(lib.clusters[0]).not.toBe(lib.clusters[2]);
});

test('src and scalp-src open a groom by URL; a bad URL is a named error event and a rejected ready', async ({ page }) => {
  await page.goto(url(APP, 'examples/html-embed/index.html'));
  const r = await page.evaluate(async () => {
    await customElements.whenDefined('tuft-picker');
    const make = (attrs) => {
      const el = document.createElement('tuft-picker');
      for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, v);
      el.style.cssText = 'position: static; height: 300px';
      document.body.append(el);
      return el;
    };
    const good = make({ src: '../../grooms/sintel_hair.tfx', 'scalp-src': '../../grooms/sintel.obj', hairs: '2000' });
    await good.ready;
    const s = good.state();
    const bad = make({ src: '../../grooms/missing.tfx' });
    const error = new Promise((res) => bad.addEventListener('tuft-error', (e) => res(e.detail.message)));
    const rejected = await bad.ready.then(() => null, (e) => e.message);
    const badAttr = make({ visible: 'scalp fur' });
    const attrError = await badAttr.ready.then(() => null, (e) => e.message);
    return { source: s.source, layers: s.layers.map((l) => [l.name, l.curves]), error: await error, rejected, attrError };
  });
  expect(r.source).toBe('sintel_hair.tfx + sintel.obj');
  expect(r.layers).toEqual([['sintel_hair', 228]]);
  expect(r.error).toMatch(/missing\.tfx: HTTP 404/);
  expect(r.rejected).toMatch(/missing\.tfx: HTTP 404/);
  expect(r.attrError).toBe("visible: 'fur' is not a kind (expected scalp, render-hairs, sim-guides, style-guides)");
});
