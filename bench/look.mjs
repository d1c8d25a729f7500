// Browser benchmark of review-session rendering: the frame time of the render hairs under each
// light rig (strand shading against the flat, unlit rig as the reference in the same run), an
// A/B comparison's frame (two sides, side by side; with and without the difference map) and its
// core time, and Save image at 1920 × 1080.
//
//   node bench/look.mjs [--size 0.25] [--lod 1] [--repeat 5] [--json]
//
// Needs the built app and Debian's chromium. WebGL runs on SwiftShader (the CPU) here, so frame
// times are the CPU renderer's; each is drained (a 1-pixel synchronous read).
import { chromium } from '@playwright/test';
import { chromiumArgs } from '../tests/browser/chromium.mjs';
import { arg, previewServer, report } from './util.mjs';

const size = arg('size', 0.25);
const lod = arg('lod', 1);
const repeat = arg('repeat', 5);
const server = await previewServer(4181);
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: chromiumArgs });
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  page.on('pageerror', (e) => console.error('pageerror:', e.message));
  await page.goto(`${server.base}?size=${size}&lod=${lod}&restore=0`);
  await page.evaluate(() => window.tuft.ready);
  const r = await page.evaluate(async (repeat) => {
    const t = window.tuft;
    t.setFrameBudget({ enabled: false });
    const gl = document.querySelector('.tuft-viewport canvas').getContext('webgl2');
    const px = new Uint8Array(4);
    const med = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
    const frameMs = async () => {
      const xs = [];
      for (let i = 0; i < repeat; i++) {
        await t.frame();
        gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
        const a = performance.now();
        await t.frame();
        gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
        xs.push(performance.now() - a);
      }
      return med(xs);
    };
    const out = { renderHairs: t.state().stats.renderHairsDrawn };
    for (const light of ['flat', 'studio', 'rim']) {
      await t.setLook({ light });
      out[`${light}FrameMs`] = await frameMs();
    }
    const c = await t.compare({ a: 'current', b: 'kernel-world', map: false });
    out.compareCoreMs = c.ms;
    out.compareFrameMs = await frameMs();
    await t.compare({ a: 'current', b: 'kernel-world', map: true });
    out.compareMapFrameMs = await frameMs();
    await t.compare(null);
    const a = performance.now();
    const png = await t.saveImage({ width: 1920, height: 1080 });
    out.saveImage1080pMs = performance.now() - a;
    out.saveImageBytes = png.length;
    return out;
  }, repeat);
  const ua = await page.evaluate(() => {
    const gl = document.createElement('canvas').getContext('webgl2');
    const d = gl.getExtension('WEBGL_debug_renderer_info');
    return d ? gl.getParameter(d.UNMASKED_RENDERER_WEBGL) : 'unknown';
  });
  const figures = { size, lod, renderer: ua, ...r, studioOverFlat: r.studioFrameMs / r.flatFrameMs, compareOverSingle: r.compareFrameMs / r.studioFrameMs };
  await report(figures, () => {
    console.log(`
| measure (size ${size}, LOD ${lod}, ${ua}) | result |
|---|---|
| frame, flat rig (unlit: the reference) | ${r.flatFrameMs.toFixed(1)} ms |
| frame, studio rig (strand shading) | ${r.studioFrameMs.toFixed(1)} ms (× ${figures.studioOverFlat.toFixed(2)} of flat) |
| frame, rim rig | ${r.rimFrameMs.toFixed(1)} ms |
| compare mover vs KB1: core (both sides evaluated and compared) | ${r.compareCoreMs.toFixed(0)} ms |
| compare frame, side by side (two passes) | ${r.compareFrameMs.toFixed(1)} ms (× ${figures.compareOverSingle.toFixed(2)} of one view) |
| compare frame, difference map | ${r.compareMapFrameMs.toFixed(1)} ms |
| Save image 1920 × 1080 | ${r.saveImage1080pMs.toFixed(0)} ms (${(r.saveImageBytes / 1e6).toFixed(2)} MB PNG) |`);
  });
} finally {
  await browser.close();
  server.stop();
}
