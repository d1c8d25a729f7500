import { test, expect } from '@playwright/test';
import { ViewportPage } from './ViewportPage.mjs';
import { PickerPage } from './PickerPage.mjs';

const QUERY = 'size=0.02&hairs=20000&lod=1&points=8&restore=0';

async function open(page) {
  const vp = new ViewportPage(page);
  await vp.open(QUERY);
  return { vp, picker: new PickerPage(page) };
}

test('the scope grid has a visible and a pickable toggle per scope and kind, and each changes what is drawn', async ({ page }) => {
  const { vp, picker } = await open(page);
  const s0 = await vp.state();
  for (const scope of ['head', 'eye', 'face', 'body'])
    for (const kind of ['renderHairs', 'simGuides', 'styleGuides'])
      for (const what of ['visible', 'pickable']) await expect(picker.scopeToggle(scope, kind, what)).toHaveCount(1);
  const before = await vp.foregroundPixels();
  const drawnBefore = s0.stats.renderHairsDrawn;
  const linesBefore = (await page.evaluate(() => window.tuft.renderInfo())).lines;
  await picker.scopeToggle('head', 'renderHairs', 'visible').uncheck();
  await page.evaluate(() => window.tuft.frame());
  const s1 = await vp.state();
  expect(s1.picker.scopes.head.renderHairs.visible).toBe(false);
  expect(s1.stats.renderHairsDrawn).toBeLessThan(drawnBefore);
  expect((await page.evaluate(() => window.tuft.renderInfo())).lines).toBeLessThan(linesBefore);
  const after = await vp.foregroundPixels();
  expect(after.warm).toBeLessThan(before.warm);
  // The other scopes still draw theirs.
  expect(s1.stats.renderHairsDrawn).toBeGreaterThan(0);

  // Sim guides of one scope: drawn count is exactly that scope's sim guides.
  await picker.scopeToggle('body', 'simGuides', 'visible').check();
  const s2 = await vp.state();
  const bodySims = s2.layers.filter((l) => l.scope === 'body').reduce((a, l) => a + l.curves, 0);
  expect(s2.stats.simGuidesDrawn).toBe(bodySims);

  // Style guides: hiding the face scope drops exactly the face style guides.
  const faceStyle = s2.layers.reduce((a, l, i) => a + (l.scope === 'face' ? s2.styleGuides[i].length : 0), 0);
  expect(faceStyle).toBeGreaterThan(0);
  await picker.scopeToggle('face', 'styleGuides', 'visible').uncheck();
  const s3 = await vp.state();
  expect(s3.stats.styleGuidesDrawn).toBe(s2.stats.styleGuidesDrawn - faceStyle);
});

test('the layer list shows every layer with counts and per-layer toggles', async ({ page }) => {
  const { vp, picker } = await open(page);
  const s = await vp.state();
  const rows = picker.layers.getByRole('row');
  // Two header rows; per layer its toggles and, under them, its counts and selection buttons.
  await expect(rows).toHaveCount(2 * s.layers.length + 2);
  const l = s.layers.findIndex((x) => x.scope === 'head');
  const name = s.layers[l].name;
  await expect(picker.layers).toContainText(`${s.layers[l].curves.toLocaleString('en-US')} sim`);
  await picker.scopeToggle('head', 'simGuides', 'visible').check();
  const headSims = s.layers.filter((x) => x.scope === 'head').reduce((a, x) => a + x.curves, 0);
  expect((await vp.state()).stats.simGuidesDrawn).toBe(headSims);
  const px1 = await vp.foregroundPixels();
  // A layer's own toggle hides just that layer.
  await picker.layerToggle(name, 'simGuides', 'visible').uncheck();
  expect((await vp.state()).stats.simGuidesDrawn).toBe(headSims - s.layers[l].curves);
  const px0 = await vp.foregroundPixels();
  expect(px1.foreground).not.toBe(px0.foreground);
  // And pickability per layer: with the layer's style-guide "Pick" off, a box over everything picks none of its style guides.
  await picker.layerToggle(name, 'styleGuides', 'pickable').uncheck();
  const size = await page.getByLabel('Groom viewport').boundingBox();
  const refs = await page.evaluate((b) => window.tuft.boxSelect(0, 0, b.width, b.height), size);
  expect(refs.length).toBeGreaterThan(0);
  expect(refs.filter((r) => r.layer === l)).toEqual([]);
});

test('hovering the silhouette highlights a scope; clicking isolates it; the Isolate buttons do the same by keyboard', async ({ page }) => {
  const { vp, picker } = await open(page);
  const head = await picker.silhouettePoint('head');
  const before = await vp.foregroundPixels();
  await page.mouse.move(head.x, head.y);
  await expect.poll(async () => (await vp.state()).highlightedScope).toBe('head');
  const lit = await vp.foregroundPixels();
  expect(lit).not.toEqual(before);
  await page.mouse.click(head.x, head.y);
  let s = await vp.state();
  expect(s.picker.isolated).toBe('head');
  for (const sc of ['eye', 'face', 'body']) expect(s.picker.scopes[sc].renderHairs.visible).toBe(false);
  expect(s.picker.scopes.head.renderHairs.visible).toBe(true);
  await expect(picker.isolate('head')).toHaveAttribute('aria-pressed', 'true');
  // State shown truly: the button says what a click does now, and the Display panel's switches
  // stay ticked for what is still drawn (the isolated scope's hairs).
  await expect(picker.isolate('head')).toHaveText('Show all');
  await expect(vp.toggle('Render hairs')).toBeChecked();
  await expect(vp.toggle('Style guides')).toBeChecked();
  await page.mouse.click(head.x, head.y);
  await expect(picker.isolate('head')).toHaveText('Isolate');
  s = await vp.state();
  expect(s.picker.isolated).toBe(null);
  expect(s.picker.scopes.body.renderHairs.visible).toBe(true);
  // Keyboard: focus the body's Isolate button and press Enter.
  await picker.isolate('body').focus();
  await page.keyboard.press('Enter');
  s = await vp.state();
  expect(s.picker.isolated).toBe('body');
  await page.mouse.move(0, 0);
  await expect.poll(async () => (await vp.state()).highlightedScope).toBe(null);
});

/** A style guide of the given layer whose 10th point is on screen and pickable. */
async function styleGuideOnScreen(page) {
  return page.evaluate(async () => {
    const t = window.tuft;
    const s = t.state();
    for (let layer = 0; layer < s.styleGuides.length; layer++)
      for (const index of s.styleGuides[layer]) {
        const ref = { kind: 'styleGuides', layer, index };
        const p = t.screenPoint(ref, 10);
        if (!p || p.x < 10 || p.y < 10) continue;
        // Not under a panel or the toolbar: the click must reach the canvas.
        const c = document.querySelector('.tuft-viewport canvas').getBoundingClientRect();
        if (document.elementFromPoint(c.x + p.x, c.y + p.y)?.tagName !== 'CANVAS') continue;
        const hit = await t.pickAt(p.x, p.y);
        if (hit && hit.kind === ref.kind && hit.layer === layer && hit.index === index) return { ref, p };
      }
    return null;
  });
}

test('clicking picks the curve under the cursor; shift adds, ctrl removes; only pickable curves are picked', async ({ page }) => {
  const { vp, picker } = await open(page);
  await page.evaluate(() => window.tuft.setTool('select'));
  const a = await styleGuideOnScreen(page);
  expect(a).not.toBeNull();
  await page.evaluate(() => window.tuft.selectNone());
  const canvas = await page.getByLabel('Groom viewport').boundingBox();
  await page.mouse.click(canvas.x + a.p.x, canvas.y + a.p.y);
  await expect.poll(async () => (await vp.state()).selection).toEqual([a.ref]);
  await expect(picker.selectionList).toContainText(`style guide ${a.ref.index}`);
  // Ctrl-click removes it.
  await page.keyboard.down('Control');
  await page.mouse.click(canvas.x + a.p.x, canvas.y + a.p.y);
  await page.keyboard.up('Control');
  await expect.poll(async () => (await vp.state()).selection).toEqual([]);
  // Shift-click adds.
  await page.keyboard.down('Shift');
  await page.mouse.click(canvas.x + a.p.x, canvas.y + a.p.y);
  await page.keyboard.up('Shift');
  await expect.poll(async () => (await vp.state()).selection.length).toBe(1);
  // Not pickable: the same click selects nothing (and a plain click on nothing clears).
  const scope = (await vp.state()).layers[a.ref.layer].scope;
  await page.evaluate((s) => window.tuft.setScopeToggle(s, 'styleGuides', 'pickable', false), scope);
  const miss = await page.evaluate((p) => window.tuft.pickAt(p.x, p.y), a.p);
  expect(miss === null || miss.kind !== 'styleGuides' || miss.layer !== a.ref.layer || miss.index !== a.ref.index).toBe(true);
  // Render hairs become pickable when asked to be: a click on the fur picks a render hair.
  await page.evaluate(() => {
    for (const s of ['head', 'eye', 'face', 'body']) window.tuft.setScopeToggle(s, 'renderHairs', 'pickable', true);
  });
  // The middle of the body, seen from the front.
  const c = await page.evaluate(() => {
    const v = document.querySelector('.tuft-viewport');
    return window.tuft.pickAt(v.clientWidth / 2, v.clientHeight * 0.7);
  });
  expect(c?.kind).toBe('renderHairs');
});

test('box select, and select all / none / invert within a layer', async ({ page }) => {
  const { vp, picker } = await open(page);
  const size = await page.getByLabel('Groom viewport').boundingBox();
  const refs = await page.evaluate((s) => window.tuft.boxSelect(0, 0, s.width, s.height), size);
  const s = await vp.state();
  const visibleStyle = s.styleGuides.reduce((a, x) => a + x.length, 0);
  expect(refs.length).toBeGreaterThan(visibleStyle / 3);
  expect(refs.every((r) => r.kind === 'styleGuides')).toBe(true);
  expect(s.selection.length).toBe(refs.length);
  // Through the toolbar and a mouse drag.
  await page.getByRole('toolbar', { name: 'Tools' }).getByRole('button', { name: 'Select', exact: true }).click();
  await page.mouse.move(size.x + 2, size.y + 2);
  await page.mouse.down();
  await page.mouse.move(size.x + size.width / 2, size.y + size.height / 2, { steps: 4 });
  await page.mouse.move(size.x + size.width - 2, size.y + size.height - 2, { steps: 4 });
  await page.mouse.up();
  await expect.poll(async () => (await vp.state()).selection.length).toBe(refs.length);

  const l = s.styleGuides.findIndex((x) => x.length >= 2);
  const name = s.layers[l].name;
  await picker.layerButton('None', name).click();
  let t = await vp.state();
  expect(t.selection.filter((r) => r.layer === l)).toEqual([]);
  await picker.layerButton('All', name).click();
  t = await vp.state();
  expect(t.selection.filter((r) => r.layer === l).map((r) => r.index)).toEqual(s.styleGuides[l]);
  await page.evaluate((x) => window.tuft.select([{ kind: 'styleGuides', layer: x.l, index: x.i }], 'remove'), { l, i: s.styleGuides[l][0] });
  await picker.layerButton('Invert', name).click();
  t = await vp.state();
  expect(t.selection.filter((r) => r.layer === l).map((r) => r.index)).toEqual([s.styleGuides[l][0]]);
  await picker.clearSelection.click();
  expect((await vp.state()).selection).toEqual([]);
});

test('every control has an accessible name equal to the text it shows', async ({ page }) => {
  await open(page);
  const bad = await page.evaluate(() => {
    const text = (e) => (e?.textContent ?? '').replace(/\s+/g, ' ').trim();
    const out = [];
    for (const c of document.querySelectorAll('button, input:not([type=file]), select')) {
      if (c.closest('[hidden]')) continue;
      let name = c.getAttribute('aria-label');
      const by = c.getAttribute('aria-labelledby');
      if (by) name = by.split(' ').map((id) => text(document.getElementById(id))).join(' ');
      if (!name) name = text(c);
      // The text shown: a button's own text; for inputs the label or headers beside them.
      const shown = by
        ? by.split(' ').every((id) => document.getElementById(id)?.offsetParent !== null)
        : c.tagName === 'BUTTON'
          ? text(c) === name
          : text(c.closest('.lil-controller')?.querySelector('.name')) === name;
      if (!name || !shown) out.push(`${c.tagName} ${c.outerHTML.slice(0, 80)} → "${name}"`);
    }
    return out;
  });
  expect(bad).toEqual([]);
});

test('picks are the core\'s (CPU, in the worker) and follow what is drawn: the rest pose, a playback frame, and back', async ({ page }) => {
  test.setTimeout(360_000);
  await open(page);
  // Sim guides only and no scalp, so a guide's own point is what lies under the cursor.
  await page.evaluate(async () => {
    await window.tuft.setVisible('scalp', false);
    await window.tuft.setVisible('renderHairs', false);
    for (const s of ['head', 'eye', 'face', 'body']) {
      window.tuft.setScopeToggle(s, 'simGuides', 'visible', true);
      window.tuft.setScopeToggle(s, 'simGuides', 'pickable', true);
      window.tuft.setScopeToggle(s, 'styleGuides', 'pickable', false);
      window.tuft.setScopeToggle(s, 'renderHairs', 'pickable', false);
    }
  });
  /** Of sim guides 0, 7, 14… of every layer: how many a click on their 6th point picks. */
  const selfPicks = () =>
    page.evaluate(async () => {
      const t = window.tuft;
      let tried = 0;
      let picked = 0;
      const points = [];
      for (const [layer, l] of t.state().layers.entries()) {
        if (l.role !== 'sim') continue;
        for (let index = 0; index < l.curves && tried < 30; index += 7) {
          const ref = { kind: 'simGuides', layer, index };
          const p = t.screenPoint(ref, 6);
          if (!p || p.x < 10 || p.y < 10) continue;
          tried++;
          const hit = await t.pickAt(p.x, p.y);
          if (hit && hit.kind === 'simGuides' && hit.layer === layer && hit.index === index) picked++;
          points.push(p);
        }
      }
      return { tried, picked, points, timings: t.state().timings };
    });
  const rest = await selfPicks();
  expect(rest.tried).toBeGreaterThan(20);
  // A guide in front of another can take its click; most are picked themselves.
  expect(rest.picked / rest.tried).toBeGreaterThan(0.8);
  expect(rest.timings.pickCoreMs).toBeGreaterThanOrEqual(0);
  // Mid head turn every guide has moved on screen; the picks follow.
  await page.evaluate(() => window.tuft.timeline.setSource('head-turn'));
  await page.evaluate(() => window.tuft.timeline.seek(30));
  const turned = await selfPicks();
  const moved = turned.points.filter((p, i) => Math.hypot(p.x - rest.points[i].x, p.y - rest.points[i].y) > 10).length;
  expect(moved / turned.points.length).toBeGreaterThan(0.5);
  expect(turned.picked / turned.tried).toBeGreaterThan(0.8);
  // Back at rest, the rest points pick again.
  await page.evaluate(() => window.tuft.timeline.rest());
  const back = await selfPicks();
  expect(back.picked / back.tried).toBeGreaterThan(0.8);
  expect(back.points).toEqual(rest.points);
});

test('a layer is renamed and moved to another scope from the layer list: the scope toggles follow, undo restores, the session keeps it', async ({ page }) => {
  const { vp, picker } = await open(page);
  const s0 = await vp.state();
  const l = s0.layers.findIndex((x) => x.scope === 'head' && x.role === 'sim');
  const name = s0.layers[l].name;
  // Scope: the layer's own select.
  await picker.layers.getByRole('combobox', { name: `scope ${name}`, exact: true }).selectOption('face');
  await expect.poll(async () => (await vp.state()).layers[l].scope).toBe('face');
  // Hiding the face scope's sim guides now hides this layer's too.
  await picker.scopeToggle('face', 'simGuides', 'visible').check();
  const faceSims = (await vp.state()).layers.filter((x) => x.scope === 'face').reduce((a, x) => a + x.curves, 0);
  expect((await vp.state()).stats.simGuidesDrawn).toBe(faceSims);
  // Rename: the button asks for the new name.
  page.once('dialog', (d) => d.accept('fringe'));
  await picker.layers.getByRole('button', { name: `Rename ${name}`, exact: true }).click();
  await expect.poll(async () => (await vp.state()).layers[l].name).toBe('fringe');
  await expect(picker.layers.getByRole('rowheader', { name: /^fringe\b/ })).toBeVisible();
  // The session file carries both.
  const session = JSON.parse(await page.evaluate(() => window.tuft.exportSession()));
  expect(session.state.layers[l]).toEqual({ name: 'fringe', scope: 'face' });
  expect(session.layers[l]).toBe(name);
  // Undo, twice: the name, then the scope.
  await page.keyboard.press('Control+z');
  await expect.poll(async () => (await vp.state()).layers[l].name).toBe(name);
  await page.keyboard.press('Control+z');
  await expect.poll(async () => (await vp.state()).layers[l].scope).toBe('head');
});

test('a layer is split by scalp part and by a selection from the layer list: the viewport, counts and toggles follow, the sculpt stays, undo and redo, the session and USD keep it', async ({ page }) => {
  const { vp, picker } = await open(page);
  const s0 = await vp.state();
  // The front ear tufts grow on both ears: two parts of the scalp.
  const l = s0.layers.findIndex((x) => x.name === 'ear_front');
  const parts = await page.evaluate((l) => window.tuft.layerParts(l), l);
  expect(parts).toHaveLength(2);
  const sims0 = s0.stats.simGuidesDrawn;
  // Hide the crown's render hairs: the toggle survives the split (by name).
  const crown = s0.layers.findIndex((x) => x.name === 'crown');
  await page.evaluate((c) => window.tuft.setLayerToggle(c, 'renderHairs', 'visible', false), crown);
  await picker.layers.getByRole('button', { name: 'Split… ear_front', exact: true }).click();
  const from = picker.layers.getByRole('combobox', { name: 'What to split off ear_front' });
  await expect(from).toBeVisible();
  // Nothing is selected: a scalp part is offered first.
  expect(await from.inputValue()).toMatch(/^part:/);
  await picker.layers.getByRole('textbox', { name: 'Name of the new layer' }).fill('ear_front_left');
  await picker.layers.getByRole('button', { name: 'Split', exact: true }).click();
  await expect.poll(async () => (await vp.state()).layers.length).toBe(s0.layers.length + 1);
  const s1 = await vp.state();
  expect(s1.layers[l + 1].name).toBe('ear_front_left');
  expect(s1.layers[l + 1].scope).toBe(s0.layers[l].scope);
  expect(s1.layers[l].curves + s1.layers[l + 1].curves).toBe(s0.layers[l].curves);
  expect([s1.layers[l].curves, s1.layers[l + 1].curves].sort()).toEqual(parts.map((p) => p.curves).sort());
  expect(s1.stats.simGuidesDrawn).toBe(sims0);
  await expect(picker.layers.getByRole('rowheader', { name: /^ear_front_left\b/ })).toBeVisible();
  expect(s1.picker.layers[crown + (crown > l ? 1 : 0)].renderHairs.visible).toBe(false);
  expect((await vp.state()).notice).toContain('ear_front_left');
  await page.screenshot({ path: 'test-results/layer-split.png' });
  // Undo gives back the groom as it was; redo the split.
  await page.keyboard.press('Control+z');
  await expect.poll(async () => (await vp.state()).layers.map((x) => x.name)).toEqual(s0.layers.map((x) => x.name));
  await page.keyboard.press('Control+Shift+z');
  await expect.poll(async () => (await vp.state()).layers.length).toBe(s0.layers.length + 1);
  // A selection: five sim guides of the crown, split off through the API.
  const crownNow = (await vp.state()).layers.findIndex((x) => x.name === 'crown');
  await page.evaluate((c) => window.tuft.select([0, 1, 2, 3, 4].map((index) => ({ kind: 'simGuides', layer: c, index }))), crownNow);
  const r = await page.evaluate((c) => window.tuft.splitLayer(c, { name: 'fringe' }), crownNow);
  expect(r.layer).toBe(crownNow + 1);
  const s2 = await vp.state();
  expect(s2.layers[crownNow + 1]).toMatchObject({ name: 'fringe', curves: 5 });
  // The session file records both splits on the groom as loaded, and a fresh page restores them.
  const json = await page.evaluate(() => window.tuft.exportSession());
  const session = JSON.parse(json);
  expect(session.layers).toEqual(s0.layers.map((x) => x.name));
  expect(session.splits.map((x) => x.name)).toEqual(['ear_front_left', 'fringe']);
  expect(session.state.styleGuides).toHaveLength(s0.layers.length + 2);
  const usd = await page.evaluate(async () => new TextDecoder().decode(await window.tuft.exportUsd('usda')));
  expect(usd).toContain('ear_front_left');
  expect(usd).toContain('fringe');
  await page.evaluate(() => window.tuft.undo());
  await page.evaluate(() => window.tuft.undo());
  await expect.poll(async () => (await vp.state()).layers.length).toBe(s0.layers.length);
  await page.evaluate((j) => window.tuft.importSession(j), json);
  await expect.poll(async () => (await vp.state()).layers.map((x) => x.name)).toEqual(s2.layers.map((x) => x.name));
  // Bad splits are named on screen and change nothing.
  await expect(page.evaluate(() => window.tuft.splitLayer(0, { name: 'muzzle', curves: [0] }))).rejects.toThrow(/another layer has it/);
  expect((await vp.state()).layers.length).toBe(s2.layers.length);
});
