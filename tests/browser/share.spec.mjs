// Share links: the view on show reopens in a fresh browser context (camera, toggles, level of
// detail, selection, sculpt); a view too large for a link puts its session in a served file.
import { test, expect } from '@playwright/test';
import { deflateRawSync } from 'node:zlib';
import { ViewportPage } from './ViewportPage.mjs';

const QUERY = 'size=0.02&seed=2022&style=5&hairs=20000&lod=1&points=8';

const comb = (page) =>
  page.evaluate(async () => {
    const t = window.tuft;
    const s = t.state();
    const layer = s.layers.findIndex((l) => l.name === 'crown');
    const p = t.screenPoint({ kind: 'styleGuides', layer, index: s.styleGuides[layer][0] }, 12);
    return t.stroke('comb', [0, 1, 2, 3, 4, 5].map((i) => [p.x + 6 * i, p.y + 2 * i]), { radius: 120, strength: 0.8, falloff: 0.5 });
  });

/** What a share link must bring back. */
const view = (page) =>
  page.evaluate(() => {
    const t = window.tuft;
    const s = t.state();
    const crown = s.layers.findIndex((l) => l.name === 'crown');
    return { camera: t.camera().viewProj, picker: s.picker, lod: s.lod, look: s.look, scalp: s.visible.scalp, selection: s.selection, crown: Array.from(t.styleGuidePoints(crown).points), emotes: t.emotes() };
  });

test('a share link reopens the same view in a fresh browser; over 32 KB the session goes to a served file', async ({ page, browser }) => {
  const vp = new ViewportPage(page);
  await vp.open(`${QUERY}&restore=0`);
  await comb(page);
  await page.evaluate(async () => {
    const t = window.tuft;
    await t.setView({ azimuth: 40, elevation: 15 });
    await t.setScopeToggle('body', 'renderHairs', 'visible', false);
    await t.setVisible('scalp', false);
    await t.setLod({ fraction: 0.5, pointsPerHair: 6 });
    await t.setLook({ light: 'rim', background: 'grey' });
    const s = t.state();
    const crown = s.layers.findIndex((l) => l.name === 'crown');
    t.select([{ kind: 'styleGuides', layer: crown, index: s.styleGuides[crown][1] }]);
  });
  const want = await view(page);
  const link = await page.evaluate(() => window.tuft.shareLink());
  expect(link).toMatch(/\?size=0\.02&seed=2022&style=5&hairs=20000#tuft=/);
  expect(link.length).toBeLessThan(32 * 1024);
  // File → Copy link puts the same link on the clipboard.
  await page.context().grantPermissions(['clipboard-read', 'clipboard-write']);
  await page.getByRole('button', { name: 'Copy link' }).click();
  await expect(page.getByText(/Copied a link to this view/)).toBeVisible();
  // (The same link but for the session's time of saving.)
  const copied = await page.evaluate(() => navigator.clipboard.readText());
  expect(copied.split('#')[0]).toBe(link.split('#')[0]);
  expect(copied).toMatch(/#tuft=[\w-]+$/);

  const ctx = await browser.newContext();
  const other = await ctx.newPage();
  await other.goto(link);
  await other.evaluate(() => window.tuft.ready);
  const got = await view(other);
  expect(got.camera.map((x, i) => Math.abs(x - want.camera[i])).reduce((a, b) => Math.max(a, b))).toBeLessThan(1e-6);
  expect(got.picker).toEqual(want.picker);
  expect(got.lod).toEqual(want.lod);
  expect(got.look).toEqual({ light: 'rim', background: 'grey' });
  expect(got.scalp).toBe(false);
  expect(got.selection).toEqual(want.selection);
  expect(got.crown).toEqual(want.crown);

  // Many emotes make the session too large for a link: without a place to serve it, a clear error;
  // with one (the dashboard's publish), the link names it as session-src and opens it.
  // (Every sim guide a style guide, and a stroke before each emote so that no two are alike.)
  await page.evaluate(() => window.tuft.regenerateStyleGuides(100, 1));
  for (let i = 0; i < 6; i++) {
    await comb(page);
    await page.evaluate((i) => window.tuft.saveEmote(`e${i}`), i);
  }
  const err = await page.evaluate(() => window.tuft.shareLink().then(() => null, (e) => e.message));
  expect(err).toMatch(/over 32 KB/);
  const big = await page.evaluate(async () => {
    let served = '';
    const url = await window.tuft.shareLink({
      publish: async (json) => {
        served = json;
        return `${location.origin}/shared/session-1.json`;
      },
    });
    return { url, served };
  });
  expect(big.url).toContain('session-src=');
  expect(big.url.length).toBeLessThan(32 * 1024);
  await ctx.route('**/shared/session-1.json', (r) => r.fulfill({ body: big.served, contentType: 'application/json' }));
  // This context autosaved the first link's sculpt: opening the second asks first.
  const third = await ctx.newPage();
  const asked = [];
  third.on('dialog', (d) => {
    asked.push(d.message());
    void d.accept();
  });
  await third.goto(big.url);
  await third.evaluate(() => window.tuft.ready);
  await expect.poll(() => third.evaluate(() => window.tuft.emotes().length)).toBe(6);
  expect(asked).toEqual([expect.stringMatching(/replaces the sculpt on show \(Undo brings it back\)/)]);
  // A link from a newer Tuft says so.
  const newer = await ctx.newPage();
  const fragment = deflateRawSync(Buffer.from(JSON.stringify({ v: 99 }))).toString('base64url');
  await newer.goto(`./?${QUERY}#tuft=${fragment}`);
  await newer.evaluate(() => window.tuft.ready);
  await expect(newer.locator('.tuft-error')).toContainText(/link was made by a newer Tuft \(share format 99/);
  await ctx.close();
});
