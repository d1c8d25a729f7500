// Review notes: pinned from the Notes panel (to the selected guide) and from the API (to a
// point), shown as numbered markers and a list; a marker goes back to the note's view; notes are
// undoable and come back through a reload, a session file, a share link and USD.
import { test, expect } from '@playwright/test';
import { ViewportPage } from './ViewportPage.mjs';
import { GroomDocument, initTuftNode } from '../../build/lib/core/node.js';

const QUERY = 'size=0.02&seed=2022&style=5&hairs=20000&lod=1&points=8';

test('notes are pinned, listed and marked, go back to their view, and survive reload, session, link and USD', async ({ page, browser }) => {
  test.setTimeout(450_000);
  const vp = new ViewportPage(page);
  await vp.open(`${QUERY}&restore=1`);
  const crown = (await vp.state()).layers.findIndex((l) => l.name === 'crown');
  const guide = (await vp.state()).styleGuides[crown][0];

  // From the panel: the author once, the text, pinned to the selected style guide.
  await page.getByRole('textbox', { name: 'Your name' }).fill('Mei');
  await page.getByRole('textbox', { name: 'Your name' }).press('Enter');
  await page.evaluate(([layer, index]) => window.tuft.select([{ kind: 'styleGuides', layer, index }]), [crown, guide]);
  await page.getByRole('textbox', { name: 'Note', exact: true }).fill('crown reads flat here');
  await page.getByRole('button', { name: 'Pin note to selection' }).click();
  await expect.poll(() => page.evaluate(() => window.tuft.notes().length)).toBe(1);
  const [first] = await page.evaluate(() => window.tuft.notes());
  expect(first).toMatchObject({ text: 'crown reads flat here', author: 'Mei', frame: 0, at: { curve: { kind: 'styleGuides', layer: crown, index: guide } } });
  expect(Date.parse(first.time)).toBeGreaterThan(Date.parse('2026-01-01'));
  // From the API, to a point, on another view.
  await page.evaluate(() => window.tuft.setView({ azimuth: 70, elevation: 10 }));
  const wrote = await page.evaluate(() => window.tuft.camera().viewProj);
  const id = await page.evaluate(() => window.tuft.addNote({ text: 'ear tuft too long', at: { point: [0.1, 1.1, 0] } }));
  expect(await page.evaluate(() => window.tuft.notes().map((n) => n.text))).toEqual(['crown reads flat here', 'ear tuft too long']);
  expect(await page.evaluate(() => window.tuft.addNote({ text: ' ', at: { point: [0, 0, 0] } }).then(() => null, (e) => e.message))).toMatch(/needs some text/);

  // Markers and the list; a marker goes back to the view the note was written in.
  await expect(page.getByRole('button', { name: /^Note \d: / })).toHaveCount(2);
  await expect(page.getByRole('button', { name: 'Go to 2. ear tuft too long' })).toBeVisible();
  await page.evaluate(() => window.tuft.setView({ azimuth: -30, elevation: 0 }));
  await page.getByRole('button', { name: 'Note 2: ear tuft too long' }).click();
  await expect.poll(async () => {
    const now = await page.evaluate(() => window.tuft.camera().viewProj);
    return Math.max(...now.map((x, i) => Math.abs(x - wrote[i])));
  }).toBeLessThan(1e-6);

  // Undo, redo, delete from the list.
  await page.evaluate(() => window.tuft.undo());
  expect(await page.evaluate(() => window.tuft.notes().length)).toBe(1);
  await page.evaluate(() => window.tuft.redo());
  expect(await page.evaluate(() => window.tuft.notes().length)).toBe(2);

  // Through the autosave, the session file, a share link and USD.
  await page.evaluate(() => window.tuft.autosaved());
  await page.reload();
  await page.evaluate(() => window.tuft.ready);
  await expect.poll(() => page.evaluate(() => window.tuft.notes().map((n) => n.id))).toContain(id);
  const session = JSON.parse(await page.evaluate(() => window.tuft.exportSession()));
  expect(session.state.notes.map((n) => n.text)).toEqual(['crown reads flat here', 'ear tuft too long']);
  const link = await page.evaluate(() => window.tuft.shareLink());
  const ctx = await browser.newContext();
  const other = await ctx.newPage();
  await other.goto(link);
  await other.evaluate(() => window.tuft.ready);
  expect(await other.evaluate(() => window.tuft.notes().map((n) => [n.text, n.author]))).toEqual([
    ['crown reads flat here', 'Mei'],
    ['ear tuft too long', 'Mei'],
  ]);
  await ctx.close();
  const usda = await page.evaluate(async () => new TextDecoder().decode(await window.tuft.exportUsd('usda')));
  expect(usda).toContain('tuftNotes');
  await initTuftNode();
  const doc = GroomDocument.read(new TextEncoder().encode(usda), 'notes.usda');
  expect(JSON.parse(doc.notes).map((n) => n.text)).toEqual(['crown reads flat here', 'ear tuft too long']);
  doc.dispose();
  await page.getByRole('button', { name: 'Delete note 1' }).click();
  await expect.poll(() => page.evaluate(() => window.tuft.notes().map((n) => n.text))).toEqual(['ear tuft too long']);
});
