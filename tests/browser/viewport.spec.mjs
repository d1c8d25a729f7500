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
