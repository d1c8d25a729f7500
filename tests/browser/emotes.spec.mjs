// The Emotes panel: save a sculpt as an emote, blend it by a weight slider (in the core), undo,
// and keep emotes through a reload and a session file.
import { test, expect } from '@playwright/test';
import { ViewportPage } from './ViewportPage.mjs';
import { GroomDocument, initTuftNode } from '../../build/lib/core/node.js';

const QUERY = 'size=0.02&seed=2022&style=5&hairs=20000&lod=1&points=8';

/** A comb stroke across the middle of the head, from the front. */
async function combStroke(page) {
  return page.evaluate(async () => {
    const t = window.tuft;
    const s = t.state();
    const layer = s.layers.findIndex((l) => l.name === 'crown');
    const p = t.screenPoint({ kind: 'styleGuides', layer, index: s.styleGuides[layer][0] }, 12);
    const pts = [0, 1, 2, 3, 4, 5].map((i) => [p.x + 6 * i, p.y + 2 * i]);
    return t.stroke('comb', pts, { radius: 120, strength: 0.8, falloff: 0.5 });
  });
}

const crown = (page) =>
  page.evaluate(() => {
    const t = window.tuft;
    const l = t.state().layers.findIndex((x) => x.name === 'crown');
    return Array.from(t.styleGuidePoints(l).points);
  });

const maxDiff = (a, b) => a.reduce((m, x, i) => Math.max(m, Math.abs(x - b[i])), 0);

test('save as emote, blend it by its slider, undo, and keep it through a reload and a session file', async ({ page }) => {
  const vp = new ViewportPage(page);
  await vp.open(`${QUERY}&restore=1`);
  const rest = await crown(page);
  await combStroke(page);
  const combed = await crown(page);
  expect(maxDiff(combed, rest)).toBeGreaterThan(0.01);

  // Save as emote from the panel: its weight is 1 and nothing on show changes.
  await page.getByRole('textbox', { name: 'Emote name' }).fill('bristle');
  await page.getByRole('button', { name: 'Save as emote' }).click();
  await expect.poll(() => page.evaluate(() => window.tuft.emotes())).toEqual([{ name: 'bristle', weight: 1 }]);
  expect(await crown(page)).toEqual(combed);

  // The slider: 0 is the rest, 0.5 between, 1 the emote again.
  const slider = page.getByRole('textbox', { name: 'bristle', exact: true });
  await slider.fill('0');
  await slider.press('Enter');
  await expect.poll(() => page.evaluate(() => window.tuft.emotes()[0].weight)).toBe(0);
  await page.evaluate(() => window.tuft.autosaved());
  expect(maxDiff(await crown(page), rest)).toBeLessThan(1e-4);
  await page.evaluate(() => window.tuft.setEmoteWeights({ bristle: 0.5 }));
  const half = await crown(page);
  const d = (a) => maxDiff(a, rest);
  expect(d(half)).toBeGreaterThan(0.2 * d(combed));
  expect(d(half)).toBeLessThan(0.8 * d(combed));
  await page.evaluate(() => window.tuft.setEmoteWeights({ bristle: 1 }));
  expect(maxDiff(await crown(page), combed)).toBeLessThan(1e-4);

  // Undo walks back the weights; redo comes forward.
  await page.evaluate(() => window.tuft.undo());
  expect(await crown(page)).toEqual(half);
  expect(await page.evaluate(() => window.tuft.emotes())).toEqual([{ name: 'bristle', weight: 0.5 }]);
  await page.evaluate(() => window.tuft.redo());
  expect(maxDiff(await crown(page), combed)).toBeLessThan(1e-4);

  // A stroke on top of the blend is kept when the slider moves.
  await page.evaluate(() => window.tuft.setEmoteWeights({ bristle: 0 }));
  const beforeStroke = await crown(page);
  await combStroke(page);
  const stroked = await crown(page);
  await page.evaluate(() => window.tuft.setEmoteWeights({ bristle: 0.3 }));
  await page.evaluate(() => window.tuft.setEmoteWeights({ bristle: 0 }));
  expect(maxDiff(await crown(page), stroked)).toBeLessThan(1e-4);
  expect(maxDiff(stroked, beforeStroke)).toBeGreaterThan(0.01);

  // Through the autosave and a session file.
  await page.evaluate(() => window.tuft.autosaved());
  await page.reload();
  await page.evaluate(() => window.tuft.ready);
  await expect.poll(() => page.evaluate(() => window.tuft.emotes().map((e) => e.name))).toEqual(['bristle']);
  const json = await page.evaluate(() => window.tuft.exportSession());
  const f = JSON.parse(json);
  expect(f.state.emotes.map((e) => e.name)).toEqual(['bristle']);
  await page.evaluate(() => window.tuft.removeEmote('bristle'));
  expect(await page.evaluate(() => window.tuft.emotes())).toEqual([]);
  await expect(page.getByRole('button', { name: 'Delete bristle' })).toHaveCount(0);
  await page.evaluate((j) => window.tuft.importSession(j), json);
  expect((await page.evaluate(() => window.tuft.emotes())).map((e) => e.name)).toEqual(['bristle']);
  await expect(page.getByRole('button', { name: 'Delete bristle' })).toHaveCount(1);
  // Exported to USD: the emote as the command line and usd-core read it.
  const usda = await page.evaluate(async () => new TextDecoder().decode(await window.tuft.exportUsd('usda')));
  expect(usda).toContain('def Scope "Emotes"');
  expect(usda).toContain('string tuft:role = "emote"');
  await initTuftNode();
  const doc = GroomDocument.read(new TextEncoder().encode(usda), 'export.usda');
  const [info] = doc.emotes();
  expect(info.name).toBe('bristle');
  expect(info.styleGuides).toBeGreaterThan(5);
  expect(info.layers).toContain('crown');
  doc.dispose();
  // Rename (to the name typed above) and duplicate from the panel.
  await page.getByRole('textbox', { name: 'Emote name' }).fill('gust');
  await page.getByRole('button', { name: 'Rename bristle (to the name above)' }).click();
  await expect.poll(() => page.evaluate(() => window.tuft.emotes().map((e) => e.name))).toEqual(['gust']);
  await page.getByRole('button', { name: 'Duplicate gust' }).click();
  await expect.poll(() => page.evaluate(() => window.tuft.emotes().map((e) => e.name))).toEqual(['gust', 'gust copy']);
  await page.evaluate(() => window.tuft.renameEmote('gust', 'bristle'));
  // A second emote needs another name.
  const err = await page.evaluate(() => window.tuft.saveEmote('bristle').then(() => null, (e) => e.message));
  expect(err).toMatch(/already an emote 'bristle'/);
});
