import { test, expect } from '@playwright/test';
import { ViewportPage } from './ViewportPage.mjs';
import { ToolsPage } from './ToolsPage.mjs';
import { Groom, SculptSession, initTuftNode } from '../../build/lib/core/node.js';

const SIZE = 0.02;
const SEED = 2022;
const STYLE = 5;
const QUERY = `size=${SIZE}&seed=${SEED}&style=${STYLE}&hairs=20000&lod=1&points=8`;

async function open(page, restore = false) {
  const vp = new ViewportPage(page);
  await vp.open(`${QUERY}${restore ? '' : '&restore=0'}`);
  return { vp, tools: new ToolsPage(page) };
}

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

const allSim = (page) => page.evaluate(() => window.tuft.state().layers.map((_, l) => Array.from(window.tuft.simGuidePoints(l))));

test('a scripted comb stroke moves the sim guides exactly as the core predicts, and undo restores the prior points', async ({ page }) => {
  const { vp, tools } = await open(page);
  const before = await allSim(page);
  const steps = await combStroke(page);
  expect(steps.length).toBe(5);
  const after = await allSim(page);
  const moved = after.reduce((n, l, i) => n + l.filter((x, k) => x !== before[i][k]).length, 0);
  expect(moved).toBeGreaterThan(10);
  // The style guides' drawn lines (written in place each step).
  const drawnStyle = await page.evaluate(() => window.tuft.state().layers.map((_, l) => Array.from(window.tuft.styleGuidePoints(l).points)));
  // The same steps through the core in Node, on the same groom.
  await initTuftNode();
  const g = Groom.demo({ size: SIZE, seed: SEED });
  g.selectStyleGuides(STYLE, SEED);
  const session = new SculptSession(g);
  for (const st of steps) session.strokeStep(st.targets.map((t) => ({ layer: t.layer, sources: Uint32Array.from(t.sources) })), st.brush, st.view);
  const predicted = g.layers.map((_, l) => Array.from(session.simPoints(l)));
  expect(after).toEqual(predicted);
  expect(drawnStyle).toEqual(g.layers.map((_, l) => Array.from(session.stylePoints(l))));
  session.dispose();
  g.dispose();
  // Undo by the toolbar button: the exact prior points.
  await expect(tools.undo).toBeEnabled();
  await tools.undo.click();
  await expect.poll(async () => (await vp.state()).history.canRedo).toBe(true);
  expect(await allSim(page)).toEqual(before);
  // Redo by the keyboard.
  await page.keyboard.press('Control+Shift+Z');
  await expect.poll(async () => (await vp.state()).history.canUndo).toBe(true);
  expect(await allSim(page)).toEqual(after);
});

// Mouse tests: every pointer move waits for the page's next animation frame,
// and on SwiftShader a frame of the scalp and guides alone costs tens of ms.
// These tests draw few render hairs (what they check is the style guides),
// and the frame budget draws fewer still while a stroke is in progress.
const MOUSE_QUERY = `size=${SIZE}&seed=${SEED}&style=${STYLE}&hairs=2000&lod=1&points=8&restore=0`;

async function openForMouse(page) {
  const vp = new ViewportPage(page);
  await vp.open(MOUSE_QUERY);
  // Brushes reach only hair whose root faces the camera: look at the back.
  await page.evaluate(() => window.tuft.setView({ azimuth: 180, elevation: 20 }));
  const target = await page.evaluate(() => {
    const t = window.tuft;
    const s = t.state();
    const layer = s.layers.findIndex((l) => l.name === 'back');
    return t.screenPoint({ kind: 'styleGuides', layer, index: s.styleGuides[layer][0] }, 16);
  });
  return { vp, tools: new ToolsPage(page), target };
}

test('every brush changes style guides from the viewport by mouse', async ({ page }) => {
  const { vp, tools, target } = await openForMouse(page);
  const styleOf = () => page.evaluate(() => window.tuft.state().layers.map((_, l) => Array.from(window.tuft.styleGuidePoints(l).points)));
  for (const [label, kind] of [['Comb', 'comb'], ['Grow/shrink', 'grow'], ['Puff', 'puff'], ['Smooth', 'smooth'], ['Rotate/bend', 'rotate']]) {
    await tools.tool(label).click();
    await expect(tools.tool(label)).toHaveAttribute('aria-pressed', 'true');
    expect((await vp.state()).tool).toBe(kind);
    const before = await styleOf();
    const n0 = (await vp.state()).history.length;
    await tools.drag([0, 1, 2, 3, 4].map((i) => ({ x: target.x + 10 * i, y: target.y })));
    await expect.poll(async () => (await vp.state()).history.length, { message: label }).toBe(n0 + 1);
    expect(await styleOf(), label).not.toEqual(before);
  }
  // After the strokes the frame budget is done: every render hair is drawn again.
  const stats = await page.evaluate(async () => {
    await window.tuft.frame();
    return window.tuft.state().stats;
  });
  expect(stats.renderHairsDrawn).toBe(stats.renderHairsTotal);
});

test('keys like Blender: number keys pick tools, F and Shift+F set radius and strength by dragging, E opens the brush menu', async ({ page }) => {
  const { vp, tools, target: local } = await openForMouse(page);
  const target = await tools.toPage(local);
  await page.mouse.move(target.x, target.y);
  await page.keyboard.press('3');
  expect((await vp.state()).tool).toBe('comb');
  await page.keyboard.press('1');
  expect((await vp.state()).tool).toBe('orbit');
  const r0 = (await vp.state()).brush.radius;
  await page.keyboard.press('f');
  await page.mouse.move(target.x + 50, target.y);
  await page.mouse.down();
  await page.mouse.up();
  expect((await vp.state()).brush.radius).toBe(r0 + 50);
  const s0 = (await vp.state()).brush.strength;
  await page.keyboard.press('Shift+F');
  await page.mouse.move(target.x + 110, target.y);
  expect((await vp.state()).brush.strength).not.toBe(s0);
  await page.keyboard.press('Escape');
  expect((await vp.state()).brush.strength).toBe(s0);
  await page.keyboard.press('e');
  const menu = page.getByRole('menu', { name: 'Brushes' });
  await expect(menu.getByRole('menuitem')).toHaveCount(7);
  await menu.getByRole('menuitem', { name: /Puff/ }).click();
  expect((await vp.state()).tool).toBe('puff');
  await expect(menu).toHaveCount(0);
});

test('undo and redo keys work whatever has focus, a side-panel button included', async ({ page }) => {
  const vp = new ViewportPage(page);
  await vp.open(MOUSE_QUERY);
  await page.getByRole('button', { name: 'Regenerate style guides' }).click();
  await expect.poll(async () => (await vp.state()).history.canUndo).toBe(true);
  // Focus stays on the panel's button.
  await page.keyboard.press('Control+z');
  await expect.poll(async () => (await vp.state()).history.canUndo).toBe(false);
  await page.keyboard.press('Control+Shift+Z');
  await expect.poll(async () => (await vp.state()).history.canUndo).toBe(true);
});

test('mirror symmetry: a comb by mouse on one side moves style guides on both sides of x = 0', async ({ page }) => {
  const { vp, tools, target } = await openForMouse(page);
  await page.evaluate(() => window.tuft.setBrush({ symmetry: true, radius: 150 }));
  const sides = () =>
    page.evaluate(() => {
      const t = window.tuft;
      return t.state().layers.map((_, l) => {
        const s = t.styleGuidePoints(l);
        return { per: s.sources.length ? s.points.length / 3 / s.sources.length : 0, points: Array.from(s.points) };
      });
    });
  const b = await sides();
  await tools.tool('Comb').click();
  const n0 = (await vp.state()).history.length;
  await tools.drag([0, 1, 2, 3, 4].map((i) => ({ x: target.x + 10 * i, y: target.y - 4 * i })));
  await expect.poll(async () => (await vp.state()).history.length).toBe(n0 + 1);
  const a = await sides();
  let left = 0;
  let right = 0;
  a.forEach((l, li) => {
    for (let g = 0; l.per && g < l.points.length / 3 / l.per; g++) {
      const k = 3 * g * l.per;
      const changed = l.points.slice(k, k + 3 * l.per).some((x, i) => x !== b[li].points[k + i]);
      if (changed) l.points[k] < 0 ? left++ : right++;
    }
  });
  expect(left).toBeGreaterThan(0);
  expect(right).toBeGreaterThan(0);
});

test('style-guide actions: add and remove selected, regenerate, reset sculpt and the kernel baseline, all undoable', async ({ page }) => {
  const { vp, tools } = await open(page);
  const s0 = await vp.state();
  const layer = s0.layers.findIndex((l) => l.name === 'back');
  const sim = [...Array(s0.layers[layer].curves).keys()].find((i) => !s0.styleGuides[layer].includes(i));
  await page.evaluate((x) => window.tuft.select([{ kind: 'simGuides', layer: x.layer, index: x.sim }]), { layer, sim });
  await tools.action('Add selected sim guides as style guides').click();
  await expect.poll(async () => (await vp.state()).styleGuides[layer]).toContain(sim);
  await page.evaluate((x) => window.tuft.select([{ kind: 'styleGuides', layer: x.layer, index: x.sim }]), { layer, sim });
  await tools.action('Remove selected style guides').click();
  await expect.poll(async () => (await vp.state()).styleGuides[layer]).not.toContain(sim);
  await tools.undo.click();
  await expect.poll(async () => (await vp.state()).styleGuides[layer]).toContain(sim);

  const pct = tools.setting('Style guides (%)');
  await pct.fill('20');
  await pct.press('Enter');
  await tools.action('Regenerate style guides').click();
  await expect.poll(async () => (await vp.state()).styleGuides[layer].length).toBeGreaterThan(s0.styleGuides[layer].length * 2);

  const rest = await allSim(page);
  await combStroke(page);
  const combed = await allSim(page);
  expect(combed).not.toEqual(rest);
  await page.getByLabel('Interpolation', { exact: true }).selectOption('Kernel, rotated and gated (KB3)');
  await expect.poll(async () => (await vp.state()).history.method).toBe('kernel-gated');
  const kernel = await allSim(page);
  expect(kernel).not.toEqual(combed);
  // Every kernel variant the core has is on the menu, and each gives its own result.
  await page.getByLabel('Interpolation', { exact: true }).selectOption('Kernel, world offsets (KB1)');
  await expect.poll(async () => (await vp.state()).history.method).toBe('kernel-world');
  expect(await allSim(page)).not.toEqual(kernel);
  await page.getByLabel('Interpolation', { exact: true }).selectOption('Hair style mover');
  await expect.poll(async () => (await vp.state()).history.method).toBe('mover');
  expect(await allSim(page)).toEqual(combed);
  await page.getByLabel('Mode', { exact: true }).selectOption('Post-simulation');
  await expect.poll(async () => (await vp.state()).history.mode).toBe('post');
  await tools.action('Reset sculpt').click();
  await expect.poll(async () => JSON.stringify(await allSim(page)) === JSON.stringify(rest)).toBe(true);
  await tools.undo.click();
  await expect.poll(async () => (await vp.state()).history.canRedo).toBe(true);
  const back = await allSim(page);
  const flatRest = rest.flat();
  const diff = back.flat().reduce((m, x, i) => Math.max(m, Math.abs(x - flatRest[i])), 0);
  expect(diff).toBeGreaterThan(1e-4);
});

test('a reload restores the autosaved sculpt; a session file exports and imports; leaving with unsaved changes warns', async ({ page }) => {
  const { vp } = await open(page, true);
  await combStroke(page);
  const combed = await allSim(page);
  expect((await vp.state()).unsaved).toBe(true);
  await page.evaluate(() => window.tuft.autosaved());
  await page.reload();
  await page.evaluate(() => window.tuft.ready);
  await expect.poll(async () => (await vp.state()).notice ?? '').toMatch(/Restored the autosaved sculpt/);
  expect(await allSim(page)).toEqual(combed);
  await expect(page.getByRole('status').filter({ hasText: 'Restored' })).toBeVisible();

  const json = await page.evaluate(() => window.tuft.exportSession());
  expect((await vp.state()).unsaved).toBe(false);
  const f = JSON.parse(json);
  expect(f.format).toBe('tuft-session');
  expect(f.groom).toEqual({ kind: 'demo', size: SIZE, seed: SEED, stylePercent: STYLE });
  await page.evaluate(() => window.tuft.resetSculpt());
  expect(await allSim(page)).not.toEqual(combed);
  await page.evaluate((j) => window.tuft.importSession(j), json);
  expect(await allSim(page)).toEqual(combed);
  // A session for another groom is refused by name, and nothing changes.
  const other = JSON.stringify({ ...f, groom: { ...f.groom, seed: 7 } });
  const err = await page.evaluate((j) => window.tuft.importSession(j).then(() => null, (e) => e.message), other);
  expect(err).toMatch(/the session is for the demo creature \(size 0.02, seed 7\)/);
  await expect(page.getByRole('alert')).toContainText('Could not import');
  expect(await allSim(page)).toEqual(combed);
  const broken = await page.evaluate(() => window.tuft.importSession('{"format":"tuft-session","version":1').then(() => null, (e) => e.message));
  expect(broken).toMatch(/not JSON/);

  // Unsaved edits: leaving asks first.
  await combStroke(page);
  let asked = null;
  page.on('dialog', async (d) => {
    asked = d.type();
    await d.dismiss();
  });
  await page.close({ runBeforeUnload: true });
  await expect.poll(() => asked).toBe('beforeunload');
});

/** Signed depth of `p` over a scalp (closest point by brute force, signed by the interpolated normal). */
function depthOver(scalp, p) {
  const P = scalp.positions;
  const N = scalp.normals;
  const T = scalp.triangles;
  const v = (i) => [P[3 * i], P[3 * i + 1], P[3 * i + 2]];
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  let best = { d2: Infinity, q: null, n: null };
  for (let t = 0; t < T.length; t += 3) {
    const [ia, ib, ic] = [T[t], T[t + 1], T[t + 2]];
    const [a, b, c] = [v(ia), v(ib), v(ic)];
    // Ericson, Real-Time Collision Detection §5.1.5: barycentrics (u, v) of b and c.
    const ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
    const d1 = dot(ab, ap), d2 = dot(ac, ap);
    let u, w;
    const bp = sub(p, b), d3 = dot(ab, bp), d4 = dot(ac, bp);
    const cp = sub(p, c), d5 = dot(ab, cp), d6 = dot(ac, cp);
    const vc = d1 * d4 - d3 * d2, vb = d5 * d2 - d1 * d6, va = d3 * d6 - d5 * d4;
    if (d1 <= 0 && d2 <= 0) [u, w] = [0, 0];
    else if (d3 >= 0 && d4 <= d3) [u, w] = [1, 0];
    else if (vc <= 0 && d1 >= 0 && d3 <= 0) [u, w] = [d1 / (d1 - d3), 0];
    else if (d6 >= 0 && d5 <= d6) [u, w] = [0, 1];
    else if (vb <= 0 && d2 >= 0 && d6 <= 0) [u, w] = [0, d2 / (d2 - d6)];
    else if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
      const s = (d4 - d3) / (d4 - d3 + (d5 - d6));
      [u, w] = [1 - s, s];
    } else [u, w] = [vb / (va + vb + vc), vc / (va + vb + vc)];
    const q = [0, 1, 2].map((k) => a[k] + ab[k] * u + ac[k] * w);
    const e = sub(p, q);
    const d2q = dot(e, e);
    if (d2q < best.d2) {
      const n = [0, 1, 2].map((k) => N[3 * ia + k] * (1 - u - w) + N[3 * ib + k] * u + N[3 * ic + k] * w);
      best = { d2: d2q, q, n };
    }
  }
  const d = Math.sqrt(best.d2);
  return dot(sub(p, best.q), best.n) < 0 ? -d : d;
}

test("the brushes' bounds hold through the mouse: the scalp is a floor, comb keeps lengths, grow at most doubles a stroke, puff never kinks", async ({ page }) => {
  const { tools, target } = await openForMouse(page);
  const layer = await page.evaluate(() => window.tuft.state().layers.findIndex((l) => l.name === 'back'));
  const guides = async () => {
    const s = await page.evaluate((l) => {
      const g = window.tuft.styleGuidePoints(l);
      return { points: Array.from(g.points), per: g.points.length / 3 / Math.max(1, g.sources.length) };
    }, layer);
    return s;
  };
  await initTuftNode();
  const g = Groom.demo({ size: SIZE, seed: SEED });
  const scalp = g.scalp();
  g.dispose();
  const start = await guides();
  const per = start.per;
  const curves = (pts) => Array.from({ length: pts.length / (3 * per) }, (_, c) => Array.from({ length: per }, (_, i) => pts.slice(3 * (c * per + i), 3 * (c * per + i) + 3)));
  const len = (c) => c.slice(1).reduce((s, p, i) => s + Math.hypot(p[0] - c[i][0], p[1] - c[i][1], p[2] - c[i][2]), 0);
  const segs = (c) => c.slice(1).map((p, i) => Math.hypot(p[0] - c[i][0], p[1] - c[i][1], p[2] - c[i][2]));
  const turns = (c) => {
    const d = c.slice(1).map((p, i) => {
      const v = [p[0] - c[i][0], p[1] - c[i][1], p[2] - c[i][2]];
      const l = Math.hypot(...v) || 1;
      return v.map((x) => x / l);
    });
    return d.slice(1).map((x, i) => (Math.acos(Math.max(-1, Math.min(1, x[0] * d[i][0] + x[1] * d[i][1] + x[2] * d[i][2]))) * 180) / Math.PI);
  };
  // Strokes that push sideways and down over the back, towards the scalp.
  const down = [0, 1, 2, 3, 4, 5].map((i) => ({ x: target.x + 10 * i, y: target.y + 8 * i }));
  for (const [label, check] of [
    ['Comb', (a, b) => a.forEach((c, k) => segs(b[k]).forEach((s, i) => expect(Math.abs(s - segs(c)[i]), `comb: guide ${k} segment ${i}`).toBeLessThan(1e-4 * len(c) + 1e-6)))],
    ['Grow/shrink', (a, b) => a.forEach((c, k) => expect(len(b[k]), `grow: guide ${k}`).toBeLessThanOrEqual(2 * len(c) * (1 + 1e-5)))],
    ['Puff', (a, b) => a.forEach((c, k) => turns(b[k]).forEach((t, i) => expect(t - turns(c)[i], `puff: guide ${k} turn ${i}`).toBeLessThanOrEqual(15)))],
  ]) {
    await tools.tool(label).click();
    const before = curves((await guides()).points);
    await tools.drag(down);
    await expect.poll(async () => (await guides()).points.join() !== before.flat(2).join(), { message: `${label} moved something` }).toBe(true);
    check(before, curves((await guides()).points));
  }
  // The floor, against a brute-force closest point: no point moved below the surface, unless it started below (then no deeper).
  const end = curves((await guides()).points);
  const first = curves(start.points);
  let moved = 0;
  end.forEach((c, k) =>
    c.forEach((p, i) => {
      if (i === 0 || p.join() === first[k][i].join()) return;
      moved++;
      const d0 = depthOver(scalp, first[k][i]);
      expect(depthOver(scalp, p), `guide ${k} point ${i}`).toBeGreaterThanOrEqual(Math.min(0, d0) - 1e-4);
    }),
  );
  expect(moved).toBeGreaterThan(20);
});
