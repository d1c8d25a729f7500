// The screen fits: at a laptop's 1366 × 768, a desktop's 1920 × 1080 and a narrow embed's
// 800 × 600, nothing overflows sideways, no control's text is cut off, every control can be
// reached (on screen, or scrolled to inside its panel, and not under another panel), and the
// title over the viewport overlaps no panel.
import { test, expect } from '@playwright/test';
import { ViewportPage } from './ViewportPage.mjs';

/** Everything wrong with the layout, as readable lines (empty when it fits). */
function problems() {
  const out = [];
  const W = window.innerWidth;
  const H = window.innerHeight;
  const name = (e) => (e.getAttribute('aria-label') || e.textContent || e.id || e.className || e.tagName).trim().slice(0, 40);
  if (document.documentElement.scrollWidth > W + 1) out.push(`the page scrolls sideways: ${document.documentElement.scrollWidth} > ${W}`);
  const shown = (e) => {
    const s = getComputedStyle(e);
    return s.display !== 'none' && s.visibility !== 'hidden' && e.getClientRects().length > 0;
  };
  const panels = ['.tuft-picker', '.lil-gui.lil-root', '.tuft-toolbar', '.tuft-timeline', '.tuft-stats'].flatMap((q) => [...document.querySelectorAll(q)]).filter(shown);
  for (const p of panels) {
    const r = p.getBoundingClientRect();
    if (r.left < -1 || r.right > W + 1 || r.top < -1 || r.bottom > H + 1) out.push(`${p.className} leaves the window: ${JSON.stringify(r.toJSON())}`);
    if (p.scrollWidth > p.clientWidth + 1) out.push(`${p.className} scrolls sideways: ${p.scrollWidth} > ${p.clientWidth}`);
  }
  for (const t of document.querySelectorAll('.tuft-layers')) {
    if (shown(t) && t.scrollWidth > t.clientWidth + 1) out.push(`the layer table is wider than its panel: ${t.scrollWidth} > ${t.clientWidth}`);
  }
  // Every control: its text fits, it lies inside its panel sideways, and scrolled into view it is
  // the element under its own centre (no other panel covers it).
  const controls = [...document.querySelectorAll('.tuft-app button, .tuft-app input, .tuft-app select')].filter(shown);
  for (const c of controls) {
    if (c.tagName === 'BUTTON' && c.scrollWidth > c.clientWidth + 1) out.push(`button "${name(c)}" cuts its text: ${c.scrollWidth} > ${c.clientWidth}`);
    const panel = panels.find((p) => p.contains(c));
    c.scrollIntoView({ block: 'nearest', inline: 'nearest' });
    const r = c.getBoundingClientRect();
    if (panel) {
      const pr = panel.getBoundingClientRect();
      if (r.left < pr.left - 1 || r.right > pr.right + 1) out.push(`"${name(c)}" sticks out of its panel sideways`);
    }
    if (r.width === 0 || r.height === 0) continue;
    const x = Math.min(W - 1, Math.max(0, r.left + r.width / 2));
    const y = Math.min(H - 1, Math.max(0, r.top + r.height / 2));
    const at = document.elementFromPoint(x, y);
    if (!(at && (at === c || c.contains(at) || at.contains(c) || (c.labels && [...c.labels].some((l) => l.contains(at)))))) {
      out.push(`"${name(c)}" is covered by ${at ? name(at) : 'nothing'} at (${Math.round(x)}, ${Math.round(y)})`);
    }
  }
  const title = document.querySelector('.tuft-title');
  if (title && shown(title)) {
    const t = title.getBoundingClientRect();
    if (title.scrollWidth > title.clientWidth + 1 && getComputedStyle(title).textOverflow !== 'ellipsis') out.push('the title is cut off');
    for (const p of panels) {
      const r = p.getBoundingClientRect();
      if (t.left < r.right && r.left < t.right && t.top < r.bottom && r.top < t.bottom) out.push(`the title overlaps ${p.className}`);
    }
  }
  return out;
}

for (const [w, h] of [
  [1366, 768],
  [1920, 1080],
  [800, 600],
]) {
  test(`at ${w} × ${h} nothing is cut off, nothing overflows sideways, and every control can be reached`, async ({ page }) => {
    await page.setViewportSize({ width: w, height: h });
    const vp = new ViewportPage(page);
    await vp.open();
    expect(await page.evaluate(problems)).toEqual([]);
    // Folded, the picker panel gives the viewport the room, and unfolds again.
    const canvasWidth = () => page.evaluate(() => document.querySelector('.tuft-viewport').getBoundingClientRect().width);
    const before = await canvasWidth();
    await page.getByRole('button', { name: 'Fold', exact: true }).click();
    if (w > 960) expect(await canvasWidth()).toBeGreaterThan(before + 200);
    expect(await page.evaluate(problems)).toEqual([]);
    await page.getByRole('button', { name: 'Unfold', exact: true }).click();
    expect(await canvasWidth()).toBeCloseTo(before, 0);
  });
}
