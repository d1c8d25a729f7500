// A look that shows shape: strand shading (Kajiya–Kay with two shifted lobes, base and tip
// colours, root shadowing, tapering), light rigs and backgrounds — compared with screenshots of
// fixed views so a shading regression shows — and pictures: Save image at the window's size or a
// chosen one, and a turntable as PNG frames or a WebM recording.
import { test, expect } from '@playwright/test';
import { ViewportPage } from './ViewportPage.mjs';

const QUERY = 'size=0.02&seed=2022&style=5&hairs=20000&lod=1&points=8&restore=0';

/** Width and height from a PNG's IHDR chunk. */
function pngSize(bytes) {
  const b = Uint8Array.from(bytes);
  expect([...b.subarray(0, 8)]).toEqual([137, 80, 78, 71, 13, 10, 26, 10]);
  const v = new DataView(b.buffer);
  return [v.getUint32(16), v.getUint32(20)];
}

async function open(page) {
  const vp = new ViewportPage(page);
  await vp.open(QUERY);
  await page.evaluate(() => window.tuft.setFrameBudget({ enabled: false }));
  return vp;
}

/** Mean and brightest luminance of the pixels that are not the background. */
async function hairLight(page, bg) {
  await page.evaluate(() => window.tuft.frame());
  return page.evaluate((bg) => {
    const c = document.querySelector('.tuft-viewport canvas');
    const gl = c.getContext('webgl2');
    const [w, h] = [gl.drawingBufferWidth, gl.drawingBufferHeight];
    const px = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
    let [n, sum, max] = [0, 0, 0];
    for (let i = 0; i < px.length; i += 4) {
      if (Math.abs(px[i] - bg[0]) + Math.abs(px[i + 1] - bg[1]) + Math.abs(px[i + 2] - bg[2]) < 24) continue;
      const y = 0.2126 * px[i] + 0.7152 * px[i + 1] + 0.0722 * px[i + 2];
      n++;
      sum += y;
      max = Math.max(max, y);
    }
    return { n, mean: sum / n, max, corner: [...px.subarray(0, 3)] };
  }, bg);
}

test('light rigs and backgrounds: the studio rig lights strands along their tangent, flat counts hairs; fixed views match their screenshots', async ({ page }) => {
  test.setTimeout(360_000);
  const vp = await open(page);
  await page.evaluate(() => window.tuft.setView({ azimuth: 0, elevation: 5 }));
  const studio = await hairLight(page, [0x1d, 0x21, 0x26]);
  await expect(vp.canvas).toHaveScreenshot('look-studio-front.png');

  // Flat: no lighting, full width to the tip: each strand its colour, from root to tip.
  await page.getByRole('combobox', { name: 'Light rig' }).selectOption({ label: 'Flat (count hairs)' });
  await expect.poll(() => page.evaluate(() => window.tuft.state().look)).toEqual({ light: 'flat', background: 'dark' });
  const flat = await hairLight(page, [0x1d, 0x21, 0x26]);
  expect(Math.abs(flat.mean - studio.mean)).toBeGreaterThan(3);
  await expect(vp.canvas).toHaveScreenshot('look-flat-front.png');
  // The rim rig lights from behind: seen from the front the groom is darker than under the studio key.
  await page.evaluate(() => window.tuft.setLook({ light: 'rim' }));
  const rimFront = await hairLight(page, [0x1d, 0x21, 0x26]);
  expect(rimFront.mean).toBeLessThan(studio.mean - 5);

  // Rim from the side, on a light background.
  await page.evaluate(() => window.tuft.setLook({ light: 'rim', background: 'light' }));
  await page.evaluate(() => window.tuft.setView({ azimuth: 70, elevation: 10 }));
  const rim = await hairLight(page, [0xd8, 0xdc, 0xe1]);
  expect(rim.corner).toEqual([0xd8, 0xdc, 0xe1]);
  expect(rim.n).toBeGreaterThan(1000);
  await expect(vp.canvas).toHaveScreenshot('look-rim-side-light.png');
  await page.getByRole('combobox', { name: 'Background' }).selectOption({ label: 'Grey' });
  expect((await hairLight(page, [0x60, 0x65, 0x6c])).corner).toEqual([0x60, 0x65, 0x6c]);
  expect(await page.evaluate(() => window.tuft.setLook({ light: 'disco' }).then(() => null, (e) => e.message))).toMatch(/light 'disco' is unknown: expected studio, rim, flat/);
});

test('Save image at the window size and at a chosen size; a turntable as PNG frames and as WebM; the camera comes back', async ({ page }) => {
  test.setTimeout(360_000);
  const vp = await open(page);
  const size = await page.evaluate(() => {
    const c = document.querySelector('.tuft-viewport canvas');
    return [c.width, c.height];
  });
  expect(pngSize(await page.evaluate(async () => Array.from(await window.tuft.saveImage())))).toEqual(size);
  expect(pngSize(await page.evaluate(async () => Array.from(await window.tuft.saveImage({ width: 640, height: 360 }))))).toEqual([640, 360]);
  expect(await page.evaluate(() => window.tuft.saveImage({ width: 99999 }).then(() => null, (e) => e.message))).toMatch(/image width 99999 is out of range: 16 to \d+ pixels/);
  // The canvas is back at its size, and the view as it was.
  expect(await page.evaluate(() => [document.querySelector('.tuft-viewport canvas').width, document.querySelector('.tuft-viewport canvas').height])).toEqual(size);

  const camera = await page.evaluate(() => window.tuft.camera().viewProj);
  const frames = await page.evaluate(async () => (await window.tuft.turntable({ frames: 4, format: 'png', width: 320, height: 240 })).map((f) => Array.from(f)));
  expect(frames).toHaveLength(4);
  for (const f of frames) expect(pngSize(f)).toEqual([320, 240]);
  expect(frames[1]).not.toEqual(frames[0]);
  const back = await page.evaluate(() => window.tuft.camera().viewProj);
  expect(Math.max(...back.map((x, i) => Math.abs(x - camera[i])))).toBeLessThan(1e-9);

  if (await page.evaluate(() => typeof MediaRecorder !== 'undefined' && MediaRecorder.isTypeSupported('video/webm'))) {
    const webm = await page.evaluate(async () => Array.from((await window.tuft.turntable({ frames: 6, fps: 30, width: 320, height: 240 })).subarray(0, 4)));
    expect(webm).toEqual([0x1a, 0x45, 0xdf, 0xa3]);
  }

  // The Look folder's buttons: Save image downloads a PNG.
  const [download] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'Save image (PNG)' }).click()]);
  expect(download.suggestedFilename()).toBe('demo-creature.png');
  await expect(page.getByRole('button', { name: 'Record turntable (WebM)' })).toBeVisible();
  await expect(vp.slider('Image width (px, 0 = window)')).toBeVisible();
});

test('every control of the Look and Compare folders has an accessible name', async ({ page }) => {
  await open(page);
  const unnamed = await page.evaluate(() => {
    const folders = [...document.querySelectorAll('.lil-gui > .lil-title')].filter((t) => ['Look', 'Compare'].includes(t.textContent.trim())).map((t) => t.parentElement);
    const out = [];
    for (const f of folders) {
      for (const e of f.querySelectorAll('input, select, button')) {
        const name = (e.getAttribute('aria-label') || e.textContent || '').trim();
        if (!name && !e.classList.contains('lil-title')) out.push(e.outerHTML.slice(0, 80));
      }
    }
    return { folders: folders.length, out };
  });
  expect(unnamed).toEqual({ folders: 2, out: [] });
  for (const name of ['Side A', 'Side B', 'Side A shot frame', 'Side B session (link or URL)', 'Compare layout', 'Wipe position', 'Difference map', 'Light rig', 'Background', 'Turntable frames']) {
    await expect(page.getByLabel(name, { exact: true }).first()).toBeAttached();
  }
});
