import { test, expect } from '@playwright/test';
import { ViewportPage } from './ViewportPage.mjs';
import { TimelinePage } from './TimelinePage.mjs';
import { readFileSync } from 'node:fs';
import { Groom, GroomDocument, SculptSession, initTuftNode } from '../../build/lib/core/node.js';

const SIZE = 0.02;
const SEED = 2022;
const STYLE = 5;
const QUERY = `size=${SIZE}&seed=${SEED}&style=${STYLE}&hairs=5000&lod=1&points=8&restore=0`;

const allStyle = (page) => page.evaluate(() => window.tuft.state().layers.map((_, l) => { const s = window.tuft.styleGuidePoints(l); return { sources: s.sources, points: Array.from(s.points) }; }));
const allSim = (page) => page.evaluate(() => window.tuft.state().layers.map((_, l) => Array.from(window.tuft.simGuidePoints(l))));

/** The core's frames in Node for the same groom: the simulation of each sim layer at `frame`. */
async function predicted(frame, motion = 'head-turn') {
  await initTuftNode();
  const g = Groom.demo({ size: SIZE, seed: SEED });
  g.selectStyleGuides(STYLE, SEED);
  const session = new SculptSession(g);
  const pb = g.playback({ motion, fps: 24, frames: 48 });
  pb.setRest(session.mover);
  pb.seek(frame);
  const out = g.layers.map((l, i) => (l.role === 'sim' ? Array.from(pb.points(i)) : null));
  const scalp = Array.from(pb.scalp());
  for (const x of [pb, session, g]) x.dispose();
  return { out, scalp };
}

test('the timeline plays, pauses and scrubs a motion; each frame is the core\'s simulation and the render hairs and scalp follow', async ({ page }) => {
  const vp = new ViewportPage(page);
  await vp.open(QUERY);
  const tl = new TimelinePage(page);
  const rest = await allSim(page);
  const restScalp = await page.evaluate(() => Array.from(window.tuft.scalpPoints()));
  const restStyle = await allStyle(page);
  await expect(tl.label).toHaveText('rest');
  await expect(tl.rest).toBeDisabled();
  // End is the motion's real last frame before anything plays (the core's count: 3 s + 0.5 s at 24 fps).
  await expect(tl.end).toHaveValue('84');
  await tl.motion.selectOption({ label: 'Head turn' });
  await expect.poll(async () => (await tl.state()).frameCount).toBe(85);
  await expect.poll(async () => (await tl.state()).active).toBe(true);
  // Play: frames advance; pause stops them.
  await tl.play.click();
  await expect.poll(async () => (await tl.state()).frame, { timeout: 30_000 }).toBeGreaterThan(2);
  await tl.pause.click();
  await expect(tl.play).toBeVisible();
  const paused = (await tl.state()).frame;
  await page.waitForTimeout(300);
  expect((await tl.state()).frame).toBe(paused);
  // Scrub to frame 20: what is drawn is the simulation the core gives in Node.
  await tl.scrub(20);
  await expect(tl.label).toHaveText('20 / 84');
  const want = await predicted(20);
  const drawn = await allSim(page);
  const state = await vp.state();
  state.layers.forEach((l, i) => {
    if (l.role === 'sim') expect(drawn[i], `layer ${l.name}`).toEqual(want.out[i]);
  });
  expect(drawn.some((l, i) => l.some((v, k) => v !== rest[i][k]))).toBe(true);
  // The style guides move with the hair: each is its sim guide as the frame has it (pre-simulation
  // mode sculpts the rest, which is not where the frame is).
  const style = await allStyle(page);
  state.layers.forEach((l, i) => {
    const { sources, points } = style[i];
    if (l.role !== 'sim' || !sources.length) return;
    const n = l.points / l.curves;
    expect(points.length, `layer ${l.name}: one style guide per source`).toBe(3 * n * sources.length);
    sources.forEach((src, g) => expect(points.slice(3 * n * g, 3 * n * (g + 1)), `layer ${l.name}, style guide ${g}`).toEqual(drawn[i].slice(3 * n * src, 3 * n * (src + 1))));
  });
  expect(style.some((x, i) => x.points.some((v, k) => v !== restStyle[i].points[k]))).toBe(true);
  // The posed scalp is drawn, and the render hairs are drawn from it.
  expect(await page.evaluate(() => Array.from(window.tuft.scalpPoints()))).toEqual(want.scalp);
  const info = await page.evaluate(async () => (await window.tuft.frame(), window.tuft.renderInfo()));
  expect(info.lines).toBeGreaterThan(0);
  // Back and forth gives the same bits (snapshots replay exactly).
  await tl.scrub(5);
  await tl.scrub(20);
  await expect(tl.label).toHaveText('20 / 84');
  expect(await allSim(page)).toEqual(drawn);
  // The frame range: playing loops within it.
  await tl.start.fill('10');
  await tl.start.press('Enter');
  await tl.end.fill('14');
  await tl.end.press('Enter');
  await tl.play.click();
  const seen = new Set();
  await expect
    .poll(async () => {
      seen.add((await tl.state()).frame);
      return seen.size;
    }, { timeout: 30_000 })
    .toBeGreaterThan(3);
  await tl.pause.click();
  for (const f of seen) if (f !== 20) expect(f >= 10 && f <= 14, `frame ${f}`).toBe(true);
  // Rest: the groom as sculpted, exactly, on the rest scalp.
  await tl.rest.click();
  await expect(tl.label).toHaveText('rest');
  expect(await allSim(page)).toEqual(rest);
  expect(await page.evaluate(() => Array.from(window.tuft.scalpPoints()))).toEqual(restScalp);
  expect(await allStyle(page)).toEqual(restStyle);
});

test('post-simulation: with no sculpt a frame is the simulation exactly; a sculpt made on a frame rides on it and undoes exactly', async ({ page }) => {
  const vp = new ViewportPage(page);
  await vp.open(QUERY);
  const tl = new TimelinePage(page);
  // The timeline says the frame it shows, through every history change (a mode switch, a stroke,
  // an undo: each refreshes the Shots panel, which has no shot to put on the timeline).
  const onFrame = async (f) => {
    await expect(tl.label).toHaveText(`${f} / 84`);
    await expect(tl.rest).toBeEnabled();
    expect(await tl.state()).toMatchObject({ active: true, frame: f });
  };
  await page.evaluate(() => window.tuft.setMethod('mover', 'post'));
  await page.evaluate(() => window.tuft.timeline.setSource('head-turn'));
  await page.evaluate(() => window.tuft.timeline.seek(20));
  await onFrame(20);
  const frame20 = await allSim(page);
  const { out } = await predicted(20);
  const state = await vp.state();
  state.layers.forEach((l, i) => {
    if (l.role === 'sim') expect(frame20[i], `layer ${l.name}`).toEqual(out[i]);
  });
  // Comb at frame 20: the sim guides near the stroke move with it.
  await page.evaluate(async () => {
    const t = window.tuft;
    const s = t.state();
    const layer = s.layers.findIndex((l) => l.name === 'crown');
    // A crown style guide the camera sees (brushes reach only hair that faces it): the crown
    // covers the top and back of the head.
    await t.setView({ azimuth: 180, elevation: 35 });
    let p = null;
    for (const index of s.styleGuides[layer]) {
      const q = t.screenPoint({ kind: 'styleGuides', layer, index }, 12);
      const hit = q && (await t.pickAt(q.x, q.y));
      if (hit && hit.kind === 'styleGuides' && hit.layer === layer && hit.index === index) {
        p = q;
        break;
      }
    }
    return t.stroke('comb', [0, 1, 2, 3, 4].map((i) => [p.x + 8 * i, p.y]), { radius: 120, strength: 0.8 });
  });
  const combed = await allSim(page);
  expect(combed.some((l, i) => l.some((v, k) => v !== frame20[i][k]))).toBe(true);
  await onFrame(20);
  // The comb's rows are as the frame styled again has them (no floor of the rest scalp on a frame).
  await page.evaluate(() => window.tuft.timeline.seek(21));
  await page.evaluate(() => window.tuft.timeline.seek(20));
  expect(worstOff(await allSim(page), combed)).toBeLessThan(1e-5);
  // The sculpt rides along to another frame (it is not the plain simulation there).
  await page.evaluate(() => window.tuft.timeline.seek(30));
  const at30 = await allSim(page);
  const plain30 = (await predicted(30)).out;
  const crown = state.layers.findIndex((l) => l.name === 'crown');
  expect(at30[crown]).not.toEqual(plain30[crown]);
  // Undo at frame 20 gives the simulation back exactly.
  await page.evaluate(() => window.tuft.timeline.seek(20));
  await page.evaluate(() => window.tuft.undo());
  expect(await allSim(page)).toEqual(frame20);
  await onFrame(20);
  // Rest: the groom as sculpted (the comb undone: the rest pose as the page opened).
  await tl.rest.click();
  await expect(tl.label).toHaveText('rest');
  expect(await tl.state()).toMatchObject({ active: false, frame: 0 });
});

/** The largest coordinate difference between two sets of layers' points. */
const worstOff = (a, b) => Math.max(0, ...a.flatMap((l, i) => l.map((v, k) => Math.abs(v - b[i][k]))));

/** A comb over a visible style guide of one of `names` (the first found, from one of a few views); null where none is. */
async function combOn(page, names) {
  return page.evaluate(async (names) => {
    const t = window.tuft;
    const s = t.state();
    for (const view of [{ azimuth: 180, elevation: 35 }, { azimuth: 0, elevation: 10 }, { azimuth: 90, elevation: 10 }, { azimuth: 270, elevation: 10 }, { azimuth: 180, elevation: -20 }]) {
      await t.setView(view);
      for (const name of names) {
        const layer = s.layers.findIndex((l) => l.name === name);
        for (const index of s.styleGuides[layer]) {
          const q = t.screenPoint({ kind: 'styleGuides', layer, index }, 12);
          const hit = q && (await t.pickAt(q.x, q.y));
          if (!hit || hit.kind !== 'styleGuides' || hit.layer !== layer || hit.index !== index) continue;
          const steps = await t.stroke('comb', [0, 1, 2, 3, 4].map((i) => [q.x + 8 * i, q.y]), { radius: 120, strength: 0.8 });
          return { name, view, targets: steps.map((x) => x.targets) };
        }
      }
    }
    return null;
  }, names);
}

test('a playback shared with the workers that kept the groom draws every frame as one worker does, bit for bit, in either mode, sculpted on a frame too', async ({ browser }) => {
  const run = async (workers, names) => {
    const page = await (await browser.newContext()).newPage();
    const vp = new ViewportPage(page);
    await vp.open(`${QUERY}&workers=${workers}`);
    // The other workers keep the groom once their parts of the load are in.
    if (workers > 1) await expect.poll(async () => (await vp.state()).pool?.moverLayers ?? 0, { timeout: 60_000 }).toBeGreaterThan(0);
    const seen = {};
    const record = async (key) => (seen[key] = { sim: await allSim(page), style: await allStyle(page), playback: (await vp.state()).playback });
    // Which layers the kept workers play (a comb there needs the whole frame in the main worker).
    await page.evaluate(() => window.tuft.timeline.setSource('head-turn'));
    const split = (await vp.state()).playback;
    const layerNames = (await vp.state()).layers.map((l) => l.name);
    const theirs = names ?? split.layers.slice(1).flat().map((l) => layerNames[l]);
    await page.evaluate(() => window.tuft.timeline.rest());
    // Pre-simulation: a sculpt at rest, then frames forward, back past a snapshot, and on.
    const pre = await combOn(page, theirs);
    await page.evaluate(() => window.tuft.timeline.setSource('head-turn'));
    for (const f of [12, 30, 5, 14]) {
      await page.evaluate((f) => window.tuft.timeline.seek(f), f);
      await record(`pre ${f}`);
    }
    // Post-simulation: a frame, a comb on it (on a layer a kept worker plays), another frame, undo.
    await page.evaluate(() => window.tuft.setMethod('mover', 'post'));
    await page.evaluate(() => window.tuft.timeline.setSource('head-turn'));
    await page.evaluate(() => window.tuft.timeline.seek(20));
    await record('post 20');
    const post = await combOn(page, [pre.name]);
    await record('post 20 combed');
    await page.evaluate(() => window.tuft.timeline.seek(26));
    await record('post 26');
    // A pick on the frame finds a style guide of that layer where the frame draws it (the main
    // worker's pick scene follows the kept workers' layers too).
    const picked = await page.evaluate(async (name) => {
      const t = window.tuft;
      const s = t.state();
      const layer = s.layers.findIndex((l) => l.name === name);
      for (const index of s.styleGuides[layer]) {
        const q = t.screenPoint({ kind: 'styleGuides', layer, index }, 12);
        const hit = q && (await t.pickAt(q.x, q.y));
        if (hit && hit.kind === 'styleGuides' && hit.layer === layer) return { index, hit };
      }
      return null;
    }, pre.name);
    await page.evaluate(() => window.tuft.timeline.seek(20));
    await page.evaluate(() => window.tuft.undo());
    await record('post 20 undone');
    // A layer split: the groom on show is no longer the one the other workers kept, so the main
    // worker plays every layer (the same frames).
    await page.evaluate(() => window.tuft.timeline.rest());
    await page.evaluate(() => window.tuft.select([0, 1, 2, 3, 4].map((index) => ({ kind: 'simGuides', layer: 0, index }))));
    await page.evaluate(() => window.tuft.splitLayer(0, { name: 'fringe' }));
    await page.evaluate(() => window.tuft.timeline.setSource('head-turn'));
    await page.evaluate(() => window.tuft.timeline.seek(8));
    await record('split 8');
    await page.context().close();
    return { seen, pre, post, picked, names: theirs };
  };
  const three = await run(3, null);
  expect(three.pre, 'a style guide of a kept worker\'s layer was combed').not.toBeNull();
  const one = await run(1, [three.pre.name]);
  expect(one.pre).toEqual(three.pre);
  expect(one.post).toEqual(three.post);
  expect(three.picked, 'a style guide picked where the frame draws it').not.toBeNull();
  expect(one.picked).toEqual(three.picked);
  for (const key of Object.keys(three.seen)) {
    const [a, b] = [one.seen[key], three.seen[key]];
    expect(a.playback.workers, key).toBe(1);
    expect(b.playback.workers, key).toBe(key.startsWith('split') ? 1 : 3);
    expect(b.playback.layers.flat().sort((x, y) => x - y), key).toEqual(a.playback.layers[0]);
    expect(b.sim, `${key}: sim guides`).toEqual(a.sim);
    expect(b.style, `${key}: style guides`).toEqual(a.style);
  }
  // The sculpts showed: the combed frame and the one after it are not the plain frames.
  expect(three.seen['post 20 combed'].sim).not.toEqual(three.seen['post 20'].sim);
  // Undo on the frame takes the comb off, over the sculpt made before (to rounding).
  expect(worstOff(three.seen['post 20 undone'].sim, three.seen['post 20'].sim)).toBeLessThan(1e-5);
});

test('a USD groom with time samples (a cache written by usd-core) plays back its own animation', async ({ page }) => {
  const vp = new ViewportPage(page);
  await vp.open(QUERY);
  const tl = new TimelinePage(page);
  const path = new URL('../fixtures/usd/animated.usda', import.meta.url).pathname;
  const bytes = Array.from(readFileSync(path));
  await page.evaluate((b) => window.tuft.open([{ name: 'animated.usda', bytes: new Uint8Array(b) }]), bytes);
  await expect(tl.motion).toHaveValue('file');
  await expect(tl.motion.locator('option:checked')).toHaveText('File animation (6 frames)');
  // Frame 4 as drawn: the file's sim guides and scalp at that time code, as the core reads them in Node.
  await tl.scrub(4);
  await expect(tl.label).toHaveText('4 / 5');
  await initTuftNode();
  const doc = GroomDocument.read(readFileSync(path), 'animated.usda');
  const { groom } = Groom.fromDocument(doc);
  const pb = groom.cachePlayback();
  pb.seek(4);
  const want = { sim: Array.from(pb.points(0)), scalp: Array.from(pb.scalp()) };
  const rest = Array.from(groom.curves(0).points);
  for (const x of [pb, groom, doc]) x.dispose();
  const drawn = await page.evaluate(() => Array.from(window.tuft.simGuidePoints(0)));
  expect(drawn).toEqual(want.sim);
  expect(drawn).not.toEqual(rest);
  expect(await page.evaluate(() => Array.from(window.tuft.scalpPoints()))).toEqual(want.scalp);
  await tl.rest.click();
  await expect(tl.label).toHaveText('rest');
  expect(await page.evaluate(() => Array.from(window.tuft.simGuidePoints(0)))).toEqual(rest);
});
