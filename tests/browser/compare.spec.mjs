// A/B comparison: the Compare panel and compare() in the API — the mover against a kernel
// baseline, a session file and a share link as sides — shown side by side and as a wipe with the
// difference map; the figures equal the same comparison run by the Node library on the same
// state; the largest differences go to their guide; sculpting ends the comparison.
import { test, expect } from '@playwright/test';
import { ViewportPage } from './ViewportPage.mjs';
import { Groom, SculptSession, compareGuides, evaluateSide, initTuftNode } from '../../build/lib/core/node.js';

const QUERY = 'size=0.02&seed=2022&style=5&hairs=20000&lod=1&points=8&restore=0';
const FIGURES = ['maxDisplacement', 'meanDisplacement', 'p95Displacement', 'lengthChangeMax', 'guidesMoved', 'guides'];

async function combStroke(page, dx = 6) {
  return page.evaluate(async (dx) => {
    const t = window.tuft;
    const s = t.state();
    const layer = s.layers.findIndex((l) => l.name === 'crown');
    const p = t.screenPoint({ kind: 'styleGuides', layer, index: s.styleGuides[layer][0] }, 12);
    return t.stroke('comb', [0, 1, 2, 3, 4, 5].map((i) => [p.x + dx * i, p.y + 2 * i]), { radius: 120, strength: 0.8, falloff: 0.5 });
  }, dx);
}

test('compare the mover with a kernel baseline, a session and a link: figures, map, wipe, largest differences', async ({ page }) => {
  test.setTimeout(450_000);
  const vp = new ViewportPage(page);
  await vp.open(QUERY);
  await combStroke(page);

  // The Interpolation menu offers every method the core has.
  const methods = await page.getByRole('combobox', { name: 'Interpolation' }).locator('option').allTextContents();
  expect(methods).toEqual(['Hair style mover', 'Kernel, world offsets (KB1)', 'Kernel, rotated offsets (KB2)', 'Kernel, rotated and gated (KB3)', 'Kernel, shape (KB4)']);

  // From the panel: the sculpt on show against KB1, side by side.
  await page.getByRole('combobox', { name: 'Side B', exact: true }).selectOption({ label: 'Kernel, world offsets (KB1)' });
  await page.getByRole('button', { name: 'Compare', exact: true }).click();
  const figures = page.getByRole('region', { name: 'Comparison figures' });
  await expect(figures).toContainText('Guides moved (> 1 % of length)');
  await expect(figures).toContainText('Kernel, world offsets (KB1)');
  await expect(page.getByRole('img', { name: /^Colour scale: displacement from 0 to .* scene units$/ })).toBeVisible();
  await expect(page.locator('.tuft-compare-label')).toHaveText([/^A: Sculpt on show \(Hair style mover\)$/, /^B: Kernel, world offsets \(KB1\)$/]);
  const shown = await vp.foregroundPixels();
  expect(shown.foreground).toBeGreaterThan(1000);

  // The same through the API; and the Node library on the same state gets the same figures.
  const r = await page.evaluate(() => window.tuft.compare({ a: 'current', b: 'kernel-world' }));
  expect(r.guidesMoved).toBeGreaterThan(0);
  expect(r.maxDisplacement).toBeGreaterThan(r.p95Displacement);
  expect(r.largest[0].displacement).toBe(r.maxDisplacement);
  const session = JSON.parse(await page.evaluate(() => window.tuft.exportSession()));
  await initTuftNode();
  const g = Groom.demo({ size: 0.02, seed: 2022 });
  g.selectStyleGuides(5, 1);
  const s = new SculptSession(g);
  s.adopt({ ...session.state, styleGuides: session.state.styleGuides.map((x) => Uint32Array.from(x)), sculpts: session.state.sculpts.map((x) => ({ sources: x.sources, points: Float32Array.from(x.points) })) });
  const node = compareGuides(g, evaluateSide(s, { method: 'mover' }), evaluateSide(s, { method: 'kernel-world' }));
  for (const k of FIGURES) expect(r[k], k).toBe(node[k]);
  expect(r.largest).toEqual(node.largest);

  // A largest difference goes to its guide: selected, in the middle of the view.
  await page.getByRole('list', { name: 'Largest differences' }).getByRole('button').first().click();
  expect((await vp.state()).selection).toEqual([{ kind: 'simGuides', layer: r.largest[0].layer, index: r.largest[0].guide }]);

  // A wipe across one view, moved along.
  await page.getByRole('combobox', { name: 'Compare layout' }).selectOption({ label: 'Wipe' });
  await vp.slider('Wipe position').fill('0.3');
  await vp.slider('Wipe position').press('Enter');
  await expect(page.locator('.tuft-compare-overlay')).toHaveAttribute('data-layout', 'wipe');
  await expect(page.locator('.tuft-compare-overlay')).toHaveAttribute('style', /--wipe: 0.3;/);

  // A session as a side: the session file of the sculpt before a second stroke, then a share link.
  const before = await page.evaluate(() => window.tuft.exportSession());
  await combStroke(page, -8);
  await expect(page.locator('.tuft-compare-overlay')).toBeHidden();
  const vsFile = await page.evaluate((json) => window.tuft.compare({ a: 'current', b: { session: json } }), before);
  expect(vsFile.b).toBe('session, Hair style mover');
  expect(vsFile.guidesMoved).toBeGreaterThan(0);
  // The same session file chosen from disk in the panel.
  const [chooser] = await Promise.all([page.waitForEvent('filechooser'), page.getByRole('button', { name: 'Side B session file…' }).click()]);
  await chooser.setFiles({ name: 'before.tuft-session.json', mimeType: 'application/json', buffer: Buffer.from(before) });
  await expect(page.locator('.tuft-compare-label')).toHaveText([/^A: /, /^B: session, Hair style mover$/]);
  await expect(figures).toContainText(`${vsFile.guidesMoved} of ${vsFile.guides}`);
  const link = await page.evaluate(() => window.tuft.shareLink());
  const vsLink = await page.evaluate((url) => window.tuft.compare({ a: 'current', b: { session: url } }), link);
  expect(vsLink.maxDisplacement).toBe(0);
  expect(vsLink.guidesMoved).toBe(0);
  const bad = await page.evaluate(() => window.tuft.compare({ b: { session: '{"format":"tuft-session"}' } }).then(() => null, (e) => e.message));
  expect(bad).toBeTruthy();

  // compare(null) ends it: one view again.
  await page.evaluate(() => window.tuft.compare(null));
  await expect(page.locator('.tuft-compare-overlay')).toBeHidden();
  await expect(figures).toBeEmpty();
});
