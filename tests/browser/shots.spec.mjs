// The Shots panel and the timeline's keys: add a shot, key two emotes on it (K and the Key
// buttons), scrub it (each frame the core's blend of the keyed weights; exact at key frames),
// go between keys (Alt+[ / ]), delete a key and undo, and keep the shot through USD, a session
// file and a reload.
import { test, expect } from '@playwright/test';
import { ViewportPage } from './ViewportPage.mjs';
import { GroomDocument, initTuftNode } from '../../build/lib/core/node.js';

const QUERY = 'size=0.02&seed=2022&style=5&hairs=20000&lod=1&points=8';

/** A comb stroke across the head from the front, `dx` px a step. */
const comb = (page, dx, dy) =>
  page.evaluate(
    async ([dx, dy]) => {
      const t = window.tuft;
      const s = t.state();
      const layer = s.layers.findIndex((l) => l.name === 'crown');
      const p = t.screenPoint({ kind: 'styleGuides', layer, index: s.styleGuides[layer][0] }, 12);
      return t.stroke('comb', [0, 1, 2, 3, 4, 5].map((i) => [p.x + dx * i, p.y + dy * i]), { radius: 120, strength: 0.8, falloff: 0.5 });
    },
    [dx, dy],
  );

const crown = (page) =>
  page.evaluate(() => {
    const t = window.tuft;
    const l = t.state().layers.findIndex((x) => x.name === 'crown');
    return Array.from(t.styleGuidePoints(l).points);
  });
const weights = (page) => page.evaluate(() => Object.fromEntries(window.tuft.emotes().map((e) => [e.name, e.weight])));
const maxDiff = (a, b) => a.reduce((m, x, i) => Math.max(m, Math.abs(x - b[i])), 0);

test('key two emotes on a shot and scrub it: the keyed blend on every frame, exact at keys; undo, USD, reload', async ({ page }) => {
  const vp = new ViewportPage(page);
  await vp.open(`${QUERY}&restore=1`);
  const rest = await crown(page);
  // Two emotes, then back to the rest.
  await comb(page, 6, 2);
  await page.evaluate(() => window.tuft.saveEmote('bristle'));
  await page.evaluate(() => window.tuft.setEmoteWeights({ bristle: 0 }));
  await comb(page, -6, 3);
  await page.evaluate(() => window.tuft.saveEmote('droop'));
  await page.evaluate(() => window.tuft.resetSculpt());
  expect(maxDiff(await crown(page), rest)).toBeLessThan(1e-5);

  // A shot from the panel; it goes on the timeline.
  await page.getByRole('textbox', { name: 'Shot name' }).fill('take 1');
  for (const [name, v] of [
    ['First frame', '1'],
    ['Last frame', '24'],
  ]) {
    const f = page.getByRole('textbox', { name, exact: true });
    await f.fill(v);
    await f.press('Enter');
  }
  await page.getByRole('button', { name: 'Add shot' }).click();
  await expect.poll(() => page.evaluate(() => window.tuft.shots().active)).toBe('take 1');
  const shot = await page.evaluate(() => window.tuft.shots().shots[0]);
  expect([shot.start, shot.end, shot.mode, shot.motion]).toEqual([1, 24, 'post', 'none']);
  await expect(page.getByRole('group', { name: 'Timeline' })).toContainText('Shot take 1 (no motion): 1 / 24');

  // Frame 1: both at 0, keyed with K.
  await page.evaluate(() => window.tuft.setEmoteWeights({ bristle: 0, droop: 0 }));
  await page.getByLabel('Groom viewport').focus();
  await page.keyboard.press('k');
  await expect.poll(() => page.evaluate(() => window.tuft.shots().shots[0].keys.length)).toBe(1);
  // Frame 24: bristle 1 with the Key button beside its slider, droop 0.5 with the timeline's Key.
  await page.evaluate(() => window.tuft.timeline.seek(24));
  await page.evaluate(() => window.tuft.setEmoteWeights({ bristle: 1, droop: 0.5 }));
  const at24 = await crown(page);
  await page.getByRole('button', { name: 'Key bristle' }).click();
  await expect.poll(() => page.evaluate(() => window.tuft.shots().shots[0].keys.map((k) => k.frame))).toEqual([1, 24]);
  await page.getByRole('group', { name: 'Timeline' }).getByRole('button', { name: 'Key', exact: true }).click();
  await expect.poll(() => page.evaluate(() => window.tuft.shots().shots[0].keys[1].weights)).toEqual({ bristle: 1, droop: 0.5 });
  // Two diamonds on the timeline, at their frames.
  await expect(page.getByRole('button', { name: /^Key at frame/ })).toHaveCount(2);

  // Scrubbing: each frame the blend of the interpolated weights; at a key frame exactly its blend.
  const d = [];
  for (const f of [1, 8, 16, 24]) {
    await page.evaluate((f) => window.tuft.timeline.seek(f), f);
    const w = await weights(page);
    expect(w.bristle).toBeCloseTo((f - 1) / 23, 6);
    expect(w.droop).toBeCloseTo((0.5 * (f - 1)) / 23, 6);
    d.push(maxDiff(await crown(page), rest));
  }
  expect(d[0]).toBeLessThan(1e-5);
  for (let i = 1; i < d.length; i++) expect(d[i]).toBeGreaterThan(d[i - 1]);
  expect(maxDiff(await crown(page), at24)).toBeLessThan(1e-5);
  // The slider scrubs too.
  const frame = page.getByRole('slider', { name: 'Frame' });
  await frame.fill('12');
  await expect.poll(() => page.evaluate(() => window.tuft.timeline.state().frame)).toBe(12);
  await expect.poll(async () => (await weights(page)).bristle).toBeCloseTo(11 / 23, 6);

  // Between keys with Alt+[ and Alt+]; delete a key and undo it.
  await page.getByLabel('Groom viewport').focus();
  await page.keyboard.press('Alt+BracketLeft');
  await expect.poll(() => page.evaluate(() => window.tuft.timeline.state().frame)).toBe(1);
  await page.keyboard.press('Alt+BracketRight');
  await expect.poll(() => page.evaluate(() => window.tuft.timeline.state().frame)).toBe(24);
  await page.getByRole('button', { name: 'Delete key' }).click();
  await expect.poll(() => page.evaluate(() => window.tuft.shots().shots[0].keys.map((k) => k.frame))).toEqual([1]);
  await expect(page.getByRole('button', { name: /^Key at frame/ })).toHaveCount(1);
  await page.evaluate(() => window.tuft.undo());
  expect(await page.evaluate(() => window.tuft.shots().shots[0].keys.map((k) => k.frame))).toEqual([1, 24]);

  // A post-simulation shot on a motion: the frame is the simulation with the keyed blend on it.
  await page.evaluate(() => window.tuft.setShot('take 1', { motion: 'nod' }));
  const info = await page.evaluate(() => window.tuft.timeline.seek(16));
  expect(info.frame).toBe(16);
  expect(info.steps).toBeGreaterThan(0);
  expect((await weights(page)).bristle).toBeCloseTo(15 / 23, 6);
  await page.evaluate(() => window.tuft.setShot('take 1', { motion: 'none' }));

  // USD: the shot with time-sampled weights, as the core reads it back.
  const usda = await page.evaluate(async () => new TextDecoder().decode(await window.tuft.exportUsd('usda')));
  expect(usda).toContain('def Scope "Shots"');
  expect(usda).toContain('tuft:weight:bristle.timeSamples');
  await initTuftNode();
  const doc = GroomDocument.read(new TextEncoder().encode(usda), 'export.usda');
  const [s] = doc.shots();
  expect([s.name, s.frames, s.mode, s.motion]).toEqual(['take 1', [1, 24], 'post', 'none']);
  expect(s.keys.map((k) => [k.frame, k.weights])).toEqual([
    [1, { bristle: 0, droop: 0 }],
    [24, { bristle: 1, droop: 0.5 }],
  ]);
  doc.dispose();

  // Through the autosave: the shot and its keys come back, on the timeline.
  await page.evaluate(() => window.tuft.autosaved());
  await page.reload();
  await page.evaluate(() => window.tuft.ready);
  await expect.poll(() => page.evaluate(() => window.tuft.shots().active)).toBe('take 1');
  expect(await page.evaluate(() => window.tuft.shots().shots[0].keys.length)).toBe(2);
  await expect(page.getByRole('button', { name: /^Key at frame/ })).toHaveCount(2);
  // Duplicate and delete from the panel.
  await page.getByRole('button', { name: 'Duplicate shot' }).click();
  await expect.poll(() => page.evaluate(() => window.tuft.shots().shots.map((x) => x.name))).toEqual(['take 1', 'take 1 copy']);
  await page.getByRole('button', { name: 'Delete shot' }).click();
  await expect.poll(() => page.evaluate(() => window.tuft.shots().shots.map((x) => x.name))).toEqual(['take 1']);

  // A shot with its own style guides (from the panel): a denser set holding the rig's; off the
  // timeline, the rig's set exactly, and the sculpt on show as it was.
  const rigSets = (await vp.state()).styleGuides;
  const before = await crown(page);
  await page.getByRole('textbox', { name: 'Shot name' }).fill('close-up');
  await page.getByRole('checkbox', { name: 'Own style guides', exact: true }).check();
  const pct = page.getByRole('textbox', { name: 'Shot style guides (%)' });
  await pct.fill('20');
  await pct.press('Enter');
  await page.getByRole('button', { name: 'Add shot' }).click();
  await expect.poll(() => page.evaluate(() => window.tuft.shots().active)).toBe('close-up');
  const fine = (await vp.state()).styleGuides;
  const count = (sets) => sets.reduce((n, x) => n + x.length, 0);
  expect(count(fine)).toBeGreaterThan(2 * count(rigSets));
  rigSets.forEach((r, l) => expect(r.every((x) => fine[l].includes(x))).toBe(true));
  expect(await page.evaluate(() => window.tuft.regenerateStyleGuides(10, 1).then(() => null, (e) => e.message))).toMatch(/uses its own style guides/);
  // A style guide added by hand on the shot's set stays the shot's, and goes to USD with it.
  const crownLayer = (await vp.state()).layers.findIndex((x) => x.name === 'crown');
  const extra = [...Array(300).keys()].find((i) => !fine[crownLayer].includes(i));
  await page.evaluate(([layer, index]) => window.tuft.select([{ kind: 'simGuides', layer, index }]), [crownLayer, extra]);
  await page.evaluate(() => window.tuft.addSelectedAsStyleGuides());
  expect((await page.evaluate(() => window.tuft.shots().shots.find((x) => x.name === 'close-up').set.styleGuides))[crownLayer]).toContain(extra);
  const picked = await page.evaluate(async () => new TextDecoder().decode(await window.tuft.exportUsd('usda')));
  expect(picked).toContain('tuft:pickedLayers');
  const pdoc = GroomDocument.read(new TextEncoder().encode(picked), 'picked.usda');
  expect(pdoc.shots().map((x) => x.name)).toEqual(['take 1', 'close-up']);
  expect(pdoc.info().warnings).toEqual([]);
  pdoc.dispose();
  await page.evaluate(() => window.tuft.setActiveShot('take 1'));
  expect((await vp.state()).styleGuides).toEqual(rigSets);
  expect(maxDiff(await crown(page), before)).toBeLessThan(1e-6);
});
