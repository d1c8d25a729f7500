// The app's playback in headless Chromium with 1 and several workers: the frames of a timeline,
// shared by layer with the workers that kept the groom (each simulates, and in post-simulation
// mode styles, the sim layers its part owns; the main worker joins them).
//
//   node bench/app-playback.mjs [--size 1] [--frames 24] [--workers 1,2] [--hairs] [--json]
//
// The render hairs are hidden (every scope) unless `--hairs`: WebGL runs on the CPU here
// (SwiftShader), and drawing 2,000,000 hairs a frame takes the cores the workers would use.
//
// For each worker count: the full demo is opened, then the head turn is played frame by frame
// (1…frames, each seek awaited) in pre-simulation mode unsculpted, and in post-simulation mode
// with every style guide sculpted (the tips raised, imported as a session), the worst case of a
// post-simulation frame. Figures per count: `pre_frame_ms`, `post_frame_ms` (median time from
// the seek to the frame handed to the viewport, UI thread; each seek once the last frame is
// rendered, since SwiftShader renders on the same cores), `pre_core_ms`, `post_core_ms` (median core time of a
// frame: the slowest part's), `pre_parts_ms`, `post_parts_ms` (each worker's median core time,
// the main worker's first), and `workers` as the frames report them.
//
// Needs the built app (npm run build) and Debian's chromium; WebGL is SwiftShader (the CPU) here.
import { chromium } from '@playwright/test';
import { chromiumArgs } from '../tests/browser/chromium.mjs';
import { arg, previewServer, report } from './util.mjs';

const size = arg('size', 1);
const frames = arg('frames', 24);
const wi = process.argv.indexOf('--workers');
const counts = wi > 0 ? process.argv[wi + 1].split(',').map(Number) : [1, 2];
const hairs = process.argv.includes('--hairs');
const server = await previewServer(4181);
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: chromiumArgs });

/** Plays frames 1…n of the head turn; the medians of the wall and core times, and the workers. */
async function play(page, n) {
  return page.evaluate(async (n) => {
    const t = window.tuft;
    await t.timeline.setSource('head-turn');
    const wall = [];
    const core = [];
    const parts = [];
    for (let f = 1; f <= n; f++) {
      // The last frame rendered first: SwiftShader renders on the CPU, beside the workers.
      await t.frame();
      const a = performance.now();
      const r = await t.timeline.seek(f);
      wall.push(performance.now() - a);
      core.push(r.ms);
      parts.push(t.state().playback.ms);
    }
    await t.timeline.rest();
    const med = (xs) => [...xs].sort((x, y) => x - y)[Math.floor(xs.length / 2)];
    return { wall: med(wall), core: med(core), parts: parts[0].map((_, i) => +med(parts.map((p) => p[i])).toFixed(1)), workers: t.state().playback.workers };
  }, n);
}

const by = {};
try {
  for (const w of counts) {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    page.on('pageerror', (e) => console.error('pageerror:', e.message));
    await page.goto(`${server.base}?size=${size}&restore=0&workers=${w}`);
    await page.evaluate(() => window.tuft.ready);
    // The other workers keep the groom once their parts of the load are in.
    for (let i = 0; w > 1 && i < 600 && !((await page.evaluate(() => window.tuft.state().pool?.moverLayers)) > 0); i++) await page.waitForTimeout(100);
    if (!hairs) await page.evaluate(async () => {
      for (const s of ['head', 'eye', 'face', 'body']) await window.tuft.setScopeToggle(s, 'renderHairs', 'visible', false);
    });
    const pre = await play(page, frames);
    // Every style guide sculpted: the tips raised by a tenth of the strand's height span.
    await page.evaluate(async () => {
      const t = window.tuft;
      const file = JSON.parse(await t.exportSession());
      const s = t.state();
      file.state.sculpts = s.layers.map((l, i) => {
        const { sources, points } = t.styleGuidePoints(i);
        if (!sources.length) return { sources: [], points: [] };
        const per = points.length / sources.length / 3;
        const p = Array.from(points);
        for (let g = 0; g < sources.length; g++) for (let k = Math.floor(per / 2); k < per; k++) p[3 * (g * per + k) + 1] += 0.002 * (k - Math.floor(per / 2) + 1);
        return { sources: Array.from(sources), points: p };
      });
      await t.importSession(JSON.stringify(file));
      await t.setMethod('mover', 'post');
    });
    const post = await play(page, frames);
    by[w] = { pre_frame_ms: +pre.wall.toFixed(1), pre_core_ms: +pre.core.toFixed(1), pre_parts_ms: pre.parts, post_frame_ms: +post.wall.toFixed(1), post_core_ms: +post.core.toFixed(1), post_parts_ms: post.parts, workers: post.workers };
    console.error(`workers ${w}: ${JSON.stringify(by[w])}`);
    await page.close();
  }
} finally {
  await browser.close();
  server.stop();
}
const [a, b] = [by[counts[0]], by[counts.at(-1)]];
await report({ frames, size, hairs, by_workers: by, pre_speedup: +(a.pre_frame_ms / b.pre_frame_ms).toFixed(2), post_speedup: +(a.post_frame_ms / b.post_frame_ms).toFixed(2) }, () => {
  console.log(`app playback, ${frames} frames of the head turn, size ${size}, render hairs ${hairs ? 'drawn' : 'hidden'}`);
  for (const [w, x] of Object.entries(by)) console.log(`  workers ${w} (frames by ${x.workers}): pre ${x.pre_frame_ms} ms (core ${x.pre_core_ms}), post, every style guide sculpted ${x.post_frame_ms} ms (core ${x.post_core_ms})`);
  console.log(`  ${counts[0]} -> ${counts.at(-1)} workers: pre ${(a.pre_frame_ms / b.pre_frame_ms).toFixed(2)}x, post ${(a.post_frame_ms / b.post_frame_ms).toFixed(2)}x`);
});
