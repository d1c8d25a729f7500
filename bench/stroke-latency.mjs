// Mouse strokes in the browser: how long a full frame takes on the GPU, and
// how long each pointer move of a brush stroke waits, with the frame budget
// (fewer render hairs while a stroke is in progress) on and off.
//
//   node bench/stroke-latency.mjs [--query Q] [--moves 12] [--repeat 3] [--json]
//
// The browser delivers pointer moves aligned to animation frames, so a move
// waits for the frame in flight: the move latency is the page's frame time.
// Default query: the groom of the browser tests' mouse strokes before the fix
// (size 0.02, 20,000 render hairs at 8 points). Needs the built app.
import { chromium } from '@playwright/test';
import { chromiumArgs } from '../tests/browser/chromium.mjs';
import { arg, flag, median, previewServer } from './util.mjs';

const qi = process.argv.indexOf('--query');
const query = qi > 0 ? process.argv[qi + 1] : 'size=0.02&seed=2022&style=5&hairs=20000&lod=1&points=8';
const moves = arg('moves', 12);
const repeat = arg('repeat', 3);
const json = flag('json');
const log = (...a) => (json ? console.error : console.log)(...a);

const server = await previewServer(4181);
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: chromiumArgs });
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  const t0 = Date.now();
  await page.goto(`${server.base}?${query}&restore=0`);
  await page.evaluate(() => window.tuft.ready);
  const readyMs = Date.now() - t0;
  // Full frames at rest: submit, then drain the GPU (a synchronous 1-pixel read).
  const fullFrames = await page.evaluate(async (n) => {
    const gl = document.querySelector('.tuft-viewport canvas').getContext('webgl2');
    const px = new Uint8Array(4);
    const drain = () => gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
    const out = [];
    for (let i = 0; i < n; i++) {
      await window.tuft.frame();
      drain();
      const a = performance.now();
      await window.tuft.setView({ azimuth: 5 * i, elevation: 10 });
      drain();
      out.push(performance.now() - a);
    }
    return out;
  }, 5);
  await page.evaluate(() => window.tuft.setView({ azimuth: 0, elevation: 10 }));
  const target = await page.evaluate(() => {
    const t = window.tuft;
    const s = t.state();
    const layer = s.layers.findIndex((l) => l.name === 'back');
    return t.screenPoint({ kind: 'styleGuides', layer, index: s.styleGuides[layer][0] }, 16);
  });
  await page.getByRole('toolbar', { name: 'Tools' }).getByRole('button', { name: 'Comb', exact: true }).click();
  const box = await page.getByLabel('Groom viewport').boundingBox();

  async function stroke(enabled) {
    await page.evaluate((e) => window.tuft.setFrameBudget({ enabled: e }), enabled);
    const lat = [];
    const frameMs = [];
    const scales = [];
    for (let r = 0; r < repeat; r++) {
      await page.evaluate(() => window.tuft.frame());
      await page.mouse.move(box.x + target.x, box.y + target.y);
      await page.mouse.down();
      for (let i = 1; i <= moves; i++) {
        const a = performance.now();
        await page.mouse.move(box.x + target.x + 4 * i, box.y + target.y + ((i % 2) * 2 - 1) * 3);
        lat.push(performance.now() - a);
        const s = await page.evaluate(() => ({ f: window.tuft.state().timings.brushFrameMs, s: window.tuft.renderInfo().interactiveScale }));
        if (i > 2) {
          frameMs.push(s.f);
          scales.push(s.s);
        }
      }
      await page.mouse.up();
      await page.evaluate(() => window.tuft.frame());
    }
    return { move_ms: median(lat), pointer_to_frame_ms: median(frameMs), scale: median(scales) };
  }
  const off = await stroke(false);
  const on = await stroke(true);
  const renderer = await page.evaluate(() => {
    const gl = document.createElement('canvas').getContext('webgl2');
    const e = gl.getExtension('WEBGL_debug_renderer_info');
    return e ? gl.getParameter(e.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);
  });
  const out = {
    query,
    renderer,
    load_first_frame_ms: readyMs,
    full_frame_gpu_ms: median(fullFrames),
    move_ms_budget_off: off.move_ms,
    pointer_to_frame_ms_budget_off: off.pointer_to_frame_ms,
    move_ms_budget_on: on.move_ms,
    pointer_to_frame_ms_budget_on: on.pointer_to_frame_ms,
    interactive_scale: on.scale,
    ratio_move_on_off: on.move_ms / off.move_ms,
  };
  if (json) console.log(JSON.stringify(out));
  else {
    log(`
| measure (${query}; ${renderer}) | result |
|---|---|
| load to first frame | ${readyMs} ms |
| full frame, submit to drained (1-pixel read) | ${out.full_frame_gpu_ms.toFixed(0)} ms |
| pointer move during a stroke, budget off / on | ${off.move_ms.toFixed(0)} / ${on.move_ms.toFixed(0)} ms (×${out.ratio_move_on_off.toFixed(2)}) |
| brush step, pointer to frame, budget off / on | ${off.pointer_to_frame_ms.toFixed(0)} / ${on.pointer_to_frame_ms.toFixed(0)} ms |
| render hairs drawn while stroking (scale of the LOD) | ${(on.scale * 100).toFixed(1)} % |
`);
  }
} finally {
  await browser.close();
  server.stop();
}
