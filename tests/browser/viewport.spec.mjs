import { test, expect } from '@playwright/test';
import { ViewportPage } from './ViewportPage.mjs';

test('opens on the demo creature with a progress bar, then shows the groom and its counts', async ({ page }) => {
  const vp = new ViewportPage(page);
  await page.goto('./?size=0.02&hairs=20000&lod=1&points=8');
  await page.evaluate(() => window.tuft.ready);
  await expect(vp.progress).toBeHidden();
  const s = await vp.state();
  // The bar went through the generation, binding and upload stages, never backwards.
  const stages = new Set(s.progress.map((p) => p.stage));
  for (const stage of ['generating demo creature', 'growing sim guides', 'binding render hairs', 'uploading to the GPU'])
    expect(stages).toContain(stage);
  const f = s.progress.map((p) => p.fraction);
  expect(f.every((x, i) => i === 0 || x >= f[i - 1])).toBe(true);
  expect(s.loaded).toBe(true);
  expect(s.layers.length).toBeGreaterThanOrEqual(12);
  expect(new Set(s.layers.map((l) => l.scope))).toEqual(new Set(['head', 'eye', 'face', 'body']));
  expect(s.stats.renderHairsTotal).toBeGreaterThan(19000);
  expect(s.stats.renderHairsDrawn).toBe(s.stats.renderHairsTotal);
  expect(s.stats.gpuBytesPerHair).toBe(24);
  expect(s.stats.styleGuidesDrawn).toBeGreaterThan(12);
  await expect(vp.stats).toContainText('render hairs');
  const px = await vp.foregroundPixels();
  expect(px.foreground / px.total).toBeGreaterThan(0.05);
});

test('each display toggle changes what is drawn', async ({ page }) => {
  const vp = new ViewportPage(page);
  await vp.open();
  const all = await vp.foregroundPixels();

  await vp.toggle('Render hairs').uncheck();
  expect((await vp.state()).stats.renderHairsDrawn).toBe(0);
  const noHairs = await vp.foregroundPixels();
  expect(noHairs.warm).toBeLessThan(all.warm * 0.8);

  await vp.toggle('Scalp mesh').uncheck();
  const nothingButGuides = await vp.foregroundPixels();
  expect(nothingButGuides.foreground).toBeLessThan(noHairs.foreground * 0.5);

  await vp.toggle('Style guides').uncheck();
  expect((await vp.state()).stats.styleGuidesDrawn).toBe(0);
  const empty = await vp.foregroundPixels();
  expect(empty.foreground).toBeLessThan(nothingButGuides.foreground);
  expect(empty.foreground).toBe(0);

  await vp.toggle('Sim guides').check();
  const s = await vp.state();
  expect(s.stats.simGuidesDrawn).toBe(s.layers.reduce((a, l) => a + l.curves, 0));
  expect((await vp.foregroundPixels()).foreground).toBeGreaterThan(0);
});

test('level of detail sets the fraction of render hairs drawn and the points per hair', async ({ page }) => {
  const vp = new ViewportPage(page);
  await vp.open();
  const total = (await vp.state()).stats.renderHairsTotal;
  const full = await vp.foregroundPixels();
  await page.evaluate(() => window.tuft.setLod({ fraction: 0.25 }));
  let s = await vp.state();
  expect(s.stats.renderHairsDrawn).toBeGreaterThanOrEqual(Math.floor(total * 0.25));
  expect(s.stats.renderHairsDrawn).toBeLessThanOrEqual(Math.ceil(total * 0.25) + s.layers.length);
  const quarter = await vp.foregroundPixels();
  expect(quarter.warm).toBeLessThan(full.warm);

  // Through the panel: the slider's number box, by its accessible name.
  const box = page.getByLabel('Points per hair');
  await box.fill('4');
  await box.press('Enter');
  await page.evaluate(() => window.tuft.frame());
  s = await vp.state();
  expect(s.lod.pointsPerHair).toBe(4);
  expect(s.stats.pointsPerHair).toBe(4);
});

test('an impossible request shows a clear error instead of a broken page', async ({ page }) => {
  await page.goto('./?size=0.01&hairs=900000000');
  const err = await page.evaluate(() => window.tuft.ready.then(() => null, (e) => e.message));
  expect(err).toMatch(/render hairs is more than the limit/);
  await expect(page.getByRole('alert')).toContainText('Could not load the groom');
});

test('the frame budget: during a stroke a slow frame draws fewer render hairs, and the full level of detail returns after it', async ({ page }) => {
  const vp = new ViewportPage(page);
  await vp.open('size=0.02&seed=2022&hairs=20000&lod=1&points=8&restore=0');
  const full = await page.evaluate(async () => {
    await window.tuft.frame();
    return window.tuft.renderInfo();
  });
  expect(full.interactiveScale).toBe(1);
  // No GPU draws a frame in 0.1 ms: the budget is missed whatever the machine.
  await page.evaluate(() => window.tuft.setFrameBudget({ budgetMs: 0.1 }));
  await page.getByRole('toolbar', { name: 'Tools' }).getByRole('button', { name: 'Comb', exact: true }).click();
  const p = await page.evaluate(() => {
    const t = window.tuft;
    const s = t.state();
    const layer = s.layers.findIndex((l) => l.name === 'back');
    return t.screenPoint({ kind: 'styleGuides', layer, index: s.styleGuides[layer][0] }, 16);
  });
  const box = await vp.canvas.boundingBox();
  await page.mouse.move(box.x + p.x, box.y + p.y);
  await page.mouse.down();
  // Each move waits for a frame; the fence of one of them reports a frame drawn at a smaller scale.
  let during = null;
  for (let i = 1; i <= 20 && !(during?.interactiveScale < 1); i++) {
    await page.mouse.move(box.x + p.x + 3 * i, box.y + p.y);
    during = await page.evaluate(() => window.tuft.renderInfo());
  }
  expect(during.interactiveScale).toBeLessThan(1);
  expect(during.lines).toBeLessThan(full.lines);
  const mid = (await vp.state()).stats;
  expect(mid.renderHairsDrawn).toBeLessThan(mid.renderHairsTotal);
  await page.mouse.up();
  // After the stroke: the next frame is the full level of detail again.
  await expect.poll(() => page.evaluate(() => window.tuft.renderInfo().lines)).toBe(full.lines);
  expect((await vp.state()).stats.renderHairsDrawn).toBe((await vp.state()).stats.renderHairsTotal);
  // Disabled: a stroke draws every hair.
  await page.evaluate(() => window.tuft.setFrameBudget({ enabled: false }));
  await page.mouse.move(box.x + p.x, box.y + p.y);
  await page.mouse.down();
  await page.mouse.move(box.x + p.x + 5, box.y + p.y);
  expect((await vp.state()).stats.renderHairsDrawn).toBe((await vp.state()).stats.renderHairsTotal);
  await page.mouse.up();
  await expect(page.evaluate(() => window.tuft.setFrameBudget({ budgetMs: -1 }))).rejects.toThrow(/positive number of ms/);
});

/** A SHA-256 of every layer's drawn sim guides before and after a comb across the back of the head, and the comb's targets. */
async function combAndDigest(page) {
  const box = await new ViewportPage(page).canvas.boundingBox();
  const [cx, cy] = [box.width / 2, box.height * 0.3];
  const before = await simGuidesDigest(page);
  const steps = await page.evaluate(([x, y]) => window.tuft.stroke('comb', [[x - 40, y], [x, y], [x + 40, y]]), [cx, cy]);
  return { targets: steps.map((s) => s.targets), before, after: await simGuidesDigest(page) };
}

function simGuidesDigest(page) {
  return page.evaluate(async () => {
    const layers = window.tuft.state().layers.length;
    const parts = Array.from({ length: layers }, (_, l) => window.tuft.simGuidePoints(l));
    const bytes = new Uint8Array(parts.reduce((n, a) => n + a.byteLength, 0));
    let at = 0;
    for (const a of parts) {
      bytes.set(new Uint8Array(a.buffer, a.byteOffset, a.byteLength), at);
      at += a.byteLength;
    }
    return Array.from(new Uint8Array(await crypto.subtle.digest('SHA-256', bytes)), (b) => b.toString(16).padStart(2, '0')).join('');
  });
}

test('a pool of workers draws the same render hairs and sculpts the same sim guides as one worker, bit for bit, and picks the same hair', async ({ browser }) => {
  const q = 'size=0.02&hairs=20000&lod=1&points=8';
  const load = async (extra) => {
    const page = await (await browser.newContext()).newPage();
    const vp = new ViewportPage(page);
    await vp.open(`${q}${extra}`);
    const data = await vp.renderHairsHash();
    // A click on the fur picks a render hair: the pick scene is indexed from the joined render hairs.
    const hit = await page.evaluate(async () => {
      for (const s of ['head', 'eye', 'face', 'body']) await window.tuft.setScopeToggle(s, 'renderHairs', 'pickable', true);
      const v = document.querySelector('.tuft-viewport');
      return window.tuft.pickAt(v.clientWidth / 2, v.clientHeight * 0.7);
    });
    // The mover was set up across the pool (its surface weights by layer): a stroke moves the same bits.
    const comb = await combAndDigest(page);
    const state = await vp.state();
    // A regenerate's k-means and set-up are shared with the workers that kept the groom: the same
    // style guides, the same carried sculpt, and a stroke after it moves the same bits.
    await page.evaluate(() => window.tuft.regenerateStyleGuides(12, 3));
    const regenerated = { style: await page.evaluate(() => window.tuft.state().layers.map((_, l) => window.tuft.styleGuidePoints(l).sources)), sim: await simGuidesDigest(page), comb: await combAndDigest(page) };
    const regenerate = (await vp.state()).regenerate;
    // A layer split makes the groom on show another than the one the other workers kept: their
    // parts are not used (and they stop), the main worker makes the regenerate alone, the same.
    await page.evaluate(() => window.tuft.select([0, 1, 2, 3, 4].map((index) => ({ kind: 'simGuides', layer: 0, index }))));
    await page.evaluate(() => window.tuft.splitLayer(0, { name: 'fringe' }));
    await page.evaluate(() => window.tuft.regenerateStyleGuides(8, 5));
    const split = { style: await page.evaluate(() => window.tuft.state().layers.map((_, l) => window.tuft.styleGuidePoints(l).sources)), sim: await simGuidesDigest(page), regenerate: (await vp.state()).regenerate.workers };
    return { page, data, hit, comb, state, regenerated, regenerate, split };
  };
  const one = await load('&workers=1');
  expect(one.state.workers).toBe(1);
  expect(one.data.count).toBeGreaterThan(19000);
  expect(one.comb.targets.length).toBe(2);
  expect(one.comb.after).not.toBe(one.comb.before);
  const three = await load('&workers=3');
  expect(three.state.workers).toBe(3);
  expect(three.data).toEqual(one.data);
  expect(three.hit).toEqual(one.hit);
  expect(one.hit?.kind).toBe('renderHairs');
  expect(three.comb).toEqual(one.comb);
  expect(three.regenerated).toEqual(one.regenerated);
  expect(one.regenerate.workers).toBe(1);
  expect(three.regenerate.workers).toBe(3);
  expect(three.split).toEqual(one.split);
  expect(three.split.regenerate).toBe(1);
  expect(three.split.style.length).toBe(one.state.layers.length + 1);
  // The other two workers set up some of the layers' movers (the demo's 13 layers, by cost).
  expect(one.state.pool).toBeNull();
  expect(three.state.pool.workers).toBe(3);
  expect(three.state.pool.moverLayers).toBeGreaterThan(0);
  expect(three.state.history.canUndo).toBe(true);
  // The setting is remembered in this browser: a page without ?workers takes it.
  await three.page.evaluate(() => window.tuft.setWorkers(2));
  const again = await three.page.context().newPage();
  const vp = new ViewportPage(again);
  await vp.open(q);
  expect((await vp.state()).workers).toBe(2);
});

test('a pool worker that fails leaves the load whole: the main worker binds every render hair', async ({ browser }) => {
  const q = 'size=0.02&hairs=20000&lod=1&points=8';
  const digest = (page) => new ViewportPage(page).renderHairsHash();
  const whole = await (await browser.newContext()).newPage();
  await new ViewportPage(whole).open(`${q}&workers=1`);
  const expected = await digest(whole);
  // The main worker's script loads first; every worker script after it answers each request with an error.
  const context = await browser.newContext();
  let scripts = 0;
  await context.route(/core\.worker[^/]*\.js/, (route) => {
    if (++scripts === 1) return route.continue();
    return route.fulfill({ contentType: 'text/javascript', body: "self.onmessage = (e) => postMessage({ type: 'error', id: e.data.id, message: 'a broken pool worker' });" });
  });
  const page = await context.newPage();
  const vp = new ViewportPage(page);
  await vp.open(`${q}&workers=3`);
  expect(scripts).toBeGreaterThanOrEqual(2);
  expect(await digest(page)).toEqual(expected);
  const s = await vp.state();
  expect(s.error).toBeNull();
  expect(s.stats.renderHairsTotal).toBe(expected.count);
  // Their parts of the mover's set-up failed too: the main worker set up every layer, and sculpts.
  expect(await combAndDigest(page)).toEqual(await combAndDigest(whole));
  expect((await vp.state()).pool).toEqual({ workers: 3, moverLayers: 0 });
});
