// Browser benchmark of the hair picker and sculpting on the full-size demo
// (12,000 sim guides, 2,000,000 render hairs) in headless Chromium.
//
//   node bench/browser.mjs [--size 1] [--repeat 5] [--loads 1] [--load-only] [--workers N[,M…]]
//                          [--hair-pick-budget 120]
//
// `--loads N` opens the app N times and reports the median load to first
// frame, and to sculpting (`sculpt_ready_ms`: the session set up, which the
// pool shares); `--load-only` stops there (no picks, no stroke). `--workers` sets the
// app's worker pool (`?workers=`; default: the browser's cores); with several
// counts the loads alternate between them in the same run and each gets its
// median (the last count goes on to the picks and the stroke).
//
// `--hair-pick-budget S`: the most seconds the picks with every render hair drawn may take. On
// SwiftShader one such frame can take seconds, and a pick waits for the frame that shows it; the
// phase stops once over its budget (or when one wait outlasts what is left of it), reports the
// picks it made (`pick_ms` null if none, `hair_picks` how many) and the stroke is measured as usual.
//
// Needs the built app (npm run build) and Debian's chromium. WebGL runs on
// SwiftShader (the CPU) here, so GPU-bound figures are the CPU renderer's;
// the GPU work is drained (a 1-pixel synchronous read) before each timing.
import { chromium } from '@playwright/test';
import { chromiumArgs } from '../tests/browser/chromium.mjs';
import { arg, previewServer, report } from './util.mjs';

const size = arg('size', 1);
const repeat = arg('repeat', 5);
/** Fraction of render hairs drawn (and pickable) for the render-hair pick. */
const hairLod = arg('hair-lod', 0.25);
const loads = Math.max(1, arg('loads', 1));
const loadOnly = process.argv.includes('--load-only');
const hairPickBudgetMs = 1000 * arg('hair-pick-budget', 120);
const wi = process.argv.indexOf('--workers');
/** Worker counts to load with (null: the app's default). */
const workerCounts = wi > 0 ? process.argv[wi + 1].split(',').map(Number) : [null];
const port = 4180;
const server = await previewServer(port);
const base = server.base;

const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: chromiumArgs });
try {
  // Each load in a fresh page (the app asks before leaving unsaved work);
  // the last one goes on to the picks and the stroke.
  const loadMs = [];
  const sculptReady = [];
  const byWorkers = new Map(workerCounts.map((w) => [w, []]));
  let page = null;
  let workers = null;
  for (let i = 0; i < loads * workerCounts.length; i++) {
    const w = workerCounts[i % workerCounts.length];
    await page?.close();
    page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    page.on('pageerror', (e) => console.error('pageerror:', e.message));
    page.on('console', (m) => console.error(`[page] ${m.text()}`));
    await page.addInitScript(() => {
      window.__longTasks = [];
      new PerformanceObserver((l) => l.getEntries().forEach((e) => window.__longTasks.push({ start: e.startTime, ms: e.duration }))).observe({ type: 'longtask', buffered: true });
      // A 4 ms heartbeat on the UI thread: a beat later than asked is a stretch the thread could
      // not run it (the Long Tasks API only reports tasks over 50 ms). Recorded once
      // `__blockedFrom` is set.
      window.__blocked = [];
      let last = performance.now();
      const beat = () => {
        const t = performance.now();
        if (window.__blockedFrom !== undefined && last >= window.__blockedFrom) window.__blocked.push(Math.max(0, t - last - 4));
        last = t;
        setTimeout(beat, 4);
      };
      setTimeout(beat, 4);
    });
    const t0 = Date.now();
    await page.goto(`${base}?size=${size}&restore=0${w ? `&workers=${w}` : ''}`);
    await page.evaluate(() => window.tuft.ready);
    const ms = Date.now() - t0;
    // Ready to sculpt: a request to the core worker answers once the session is set up (a click
    // in the corner picks nothing).
    await page.evaluate(() => window.tuft.pickAt(1, 1));
    const sculptMs = Date.now() - t0;
    workers = await page.evaluate(() => window.tuft.state().workers);
    byWorkers.get(w).push([ms, sculptMs]);
    if (w === workerCounts.at(-1)) loadMs.push(ms), sculptReady.push(sculptMs);
    console.error(`workers ${workers}: first frame after ${ms} ms, ready to sculpt after ${sculptMs} ms`);
  }
  const med = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
  const readyMs = med(loadMs);
  const sculptReadyMs = med(sculptReady);
  const perWorkers =
    workerCounts.length > 1
      ? Object.fromEntries(
          [...byWorkers].map(([w, xs]) => [
            w,
            { load_first_frame_ms: med(xs.map((x) => x[0])), sculpt_ready_ms: med(xs.map((x) => x[1])), loads: xs.map((x) => x[0]), ready: xs.map((x) => x[1]) },
          ]),
        )
      : undefined;
  if (loadOnly) {
    await report({ load_first_frame_ms: readyMs, sculpt_ready_ms: sculptReadyMs, workers, loads: loadMs, ...(perWorkers ? { by_workers: perWorkers } : {}) }, () => {
      if (perWorkers) {
        for (const [w, x] of Object.entries(perWorkers))
          console.log(`workers ${w}: load to first frame: median ${x.load_first_frame_ms} ms of ${loads} (${x.loads.join(', ')} ms); to sculpt: median ${x.sculpt_ready_ms} ms (${x.ready.join(', ')} ms)`);
      } else console.log(`load to first frame (workers ${workers}): median ${readyMs} ms of ${loads} (${loadMs.join(', ')} ms); to sculpt: median ${sculptReadyMs} ms (${sculptReady.join(', ')} ms)`);
    });
    await browser.close();
    server.stop();
    process.exit(0);
  }
  const r = await page.evaluate(async ([repeat, hairLod, hairPickBudgetMs]) => {
    const t = window.tuft;
    /** `p`, or `late` once `ms` have passed without it. */
    const late = Symbol('late');
    const within = (p, ms) => Promise.race([p, new Promise((res) => setTimeout(() => res(late), Math.max(0, ms)))]);
    const canvas = document.querySelector('.tuft-viewport canvas');
    const gl = canvas.getContext('webgl2');
    const px = new Uint8Array(4);
    /** Waits for every queued GPU command (a synchronous 1-pixel read). */
    const drain = () => gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
    const med = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
    const w = canvas.clientWidth;
    const h = canvas.clientHeight;
    const s0 = t.state();
    const simGuides = s0.layers.reduce((a, l) => a + l.curves, 0);

    // Scope toggle: synchronous cost, and frames until it is on screen.
    const toggle = [];
    let framesToShow = 0;
    for (let i = 0; i < repeat; i++) {
      drain();
      const f0 = t.renderInfo().frame;
      const a = performance.now();
      const p = t.setScopeToggle('head', 'renderHairs', 'visible', i % 2 === 1);
      toggle.push(performance.now() - a);
      await p;
      framesToShow = Math.max(framesToShow, t.renderInfo().frame - f0);
    }
    await t.setScopeToggle('head', 'renderHairs', 'visible', true);

    console.log('picking guides');
    // Picking among the sim guides and style guides (render hairs not pickable;
    // hidden while guides are measured, so SwiftShader's raster of the fur
    // does not sit in front of every measurement).
    await t.setVisible('renderHairs', false);
    for (const sc of ['head', 'eye', 'face', 'body']) await t.setScopeToggle(sc, 'simGuides', 'visible', true);
    const pts = [0.3, 0.4, 0.5, 0.6, 0.7].map((f, i) => [w * (0.35 + 0.07 * i), h * f]);
    const guidePick = [];
    const guideCore = [];
    let guideHits = 0;
    for (let i = 0; i < repeat; i++) {
      await t.frame();
      drain();
      const ref = await t.pickAt(...pts[i % pts.length]);
      if (ref) guideHits++;
      guidePick.push(t.state().timings.pickMs);
      guideCore.push(t.state().timings.pickCoreMs);
    }
    // Reference: a linear scan of every sim-guide point on the main thread (what the issue rules out).
    const scan = [];
    const layersPts = s0.layers.map((_, l) => t.simGuidePoints(l));
    for (let i = 0; i < repeat; i++) {
      const a = performance.now();
      const { viewProj: m, width, height } = t.camera();
      const [x, y] = pts[i % pts.length];
      let best = Infinity;
      for (const p of layersPts) {
        for (let k = 0; k < p.length; k += 3) {
          const cw = m[3] * p[k] + m[7] * p[k + 1] + m[11] * p[k + 2] + m[15];
          const sx = ((m[0] * p[k] + m[4] * p[k + 1] + m[8] * p[k + 2] + m[12]) / cw + 1) * 0.5 * width;
          const sy = (1 - (m[1] * p[k] + m[5] * p[k + 1] + m[9] * p[k + 2] + m[13]) / cw) * 0.5 * height;
          best = Math.min(best, (sx - x) ** 2 + (sy - y) ** 2);
        }
      }
      scan.push(performance.now() - a);
    }

    // Picking with every render hair pickable, all of them drawn.
    await t.setVisible('renderHairs', true);
    console.log('picking render hairs');
    await t.setLod({ fraction: hairLod });
    for (const sc of ['head', 'eye', 'face', 'body']) await t.setScopeToggle(sc, 'renderHairs', 'pickable', true);
    const hairPick = [];
    const hairCore = [];
    let hairHits = 0;
    let hairPickNote = null;
    /** A pick given up on: it still selects what it hits once its frame is drawn. */
    let stray = null;
    const hairEnd = performance.now() + hairPickBudgetMs;
    for (let i = 0; i < repeat; i++) {
      const a = performance.now();
      if (a > hairEnd || (await within(t.frame(), hairEnd - a)) === late) {
        hairPickNote = `stopped after ${i} of ${repeat} picks: over the ${hairPickBudgetMs / 1000} s budget (frames of every render hair drawn)`;
        break;
      }
      drain();
      const b = performance.now();
      const pick = t.pickAt(...pts[i % pts.length]);
      const ref = await within(pick, hairEnd - b);
      if (ref === late) {
        stray = pick;
        hairPickNote = `stopped in pick ${i + 1} of ${repeat}: its frame outlasted the ${hairPickBudgetMs / 1000} s budget`;
        break;
      }
      if (ref?.kind === 'renderHairs') hairHits++;
      hairPick.push(t.state().timings.pickMs);
      hairCore.push(t.state().timings.pickCoreMs);
      console.log(`render-hair pick ${i + 1}/${repeat}: frame ${(b - a).toFixed(0)} ms, pick ${(performance.now() - b).toFixed(0)} ms`);
    }
    if (hairPickNote) console.log(hairPickNote);
    // Hidden first: each change below waits for a frame, and one of every render hair can take
    // a minute on SwiftShader (this waits out the one being drawn).
    console.log('hiding render hairs');
    await t.setVisible('renderHairs', false);
    // Settled before the selection is cleared, so it cannot select a hair during the stroke.
    await stray;
    for (const sc of ['head', 'eye', 'face', 'body']) await t.setScopeToggle(sc, 'renderHairs', 'pickable', false);
    await t.setLod({ fraction: 0.25 });
    await t.selectNone();

    // Brush steps: a comb stroke across the back (no drains from here on, so
    // long tasks below are the app's own).
    drain();
    const strokePhase = performance.now();
    window.__blockedFrom = strokePhase;
    console.log('stroke');
    const layer = s0.layers.findIndex((l) => l.name === 'back');
    const sp = t.screenPoint({ kind: 'styleGuides', layer, index: s0.styleGuides[layer][0] }, 16) ?? { x: w / 2, y: h / 2 };
    const steps = await t.stroke('comb', Array.from({ length: repeat * 4 + 1 }, (_, i) => [sp.x + 4 * i, sp.y + i]), { radius: 80, strength: 0.6 });
    const longTasks = window.__longTasks.filter((e) => e.start >= strokePhase).map((e) => e.ms);
    const blocked = [...window.__blocked].sort((a, b) => a - b);
    window.__blockedFrom = undefined;
    return {
      simGuides,
      renderHairs: s0.stats.renderHairsTotal,
      toggleMs: med(toggle),
      framesToShow,
      guidePickMs: med(guidePick),
      guidePickAll: guidePick,
      guideCoreMs: med(guideCore),
      hairCoreMs: hairCore.length ? med(hairCore) : null,
      hairPicks: hairPick.length,
      hairPickNote,
      hairPickAll: hairPick,
      guideHits,
      linearScanMs: med(scan),
      hairPickMs: hairPick.length ? med(hairPick) : null,
      hairsPickable: Math.round(s0.stats.renderHairsTotal * hairLod),
      hairHits,
      brushCoreMs: med(steps.map((s) => s.coreMs)),
      brushFrameMs: med(steps.map((s) => s.frameMs)),
      brushSteps: steps.length,
      longTasks: longTasks.length,
      longestTaskMs: longTasks.length ? Math.max(...longTasks) : 0,
      longestBlockMs: blocked.length ? blocked.at(-1) : 0,
      blockP99Ms: blocked.length ? blocked[Math.floor(0.99 * (blocked.length - 1))] : 0,
      beats: blocked.length,
    };
  }, [repeat, hairLod, hairPickBudgetMs]);
  const ua = await page.evaluate(() => {
    const gl = document.createElement('canvas').getContext('webgl2');
    const e = gl.getExtension('WEBGL_debug_renderer_info');
    return e ? gl.getParameter(e.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);
  });
  const figures = { load_first_frame_ms: readyMs, sculpt_ready_ms: sculptReadyMs, brush_step_worker_ms: r.brushCoreMs, pick_ms: r.hairPickMs, hair_picks: r.hairPicks, long_tasks: r.longTasks, longest_block_ms: +r.longestBlockMs.toFixed(1), workers, wasm_memory_bytes: null, ...(perWorkers ? { by_workers: perWorkers } : {}) };
  await report(figures, () => {
    console.log(JSON.stringify({ size, readyMs, renderer: ua, ...r }, null, 1));
    console.log(`
| measure (size ${size}: ${r.simGuides.toLocaleString('en-US')} sim guides, ${r.renderHairs.toLocaleString('en-US')} render hairs) | result |
|---|---|
| load to first frame | ${(readyMs / 1000).toFixed(1)} s |
| scope toggle, main-thread time | ${r.toggleMs.toFixed(2)} ms; on screen after ${r.framesToShow} frame |
| pick among sim + style guides: click to reply (core BVH pick in the worker) | ${r.guidePickMs.toFixed(2)} ms (core ${r.guideCoreMs.toFixed(2)} ms; ${r.guideHits}/${repeat} hits) |
| reference: linear scan of every sim-guide point on the main thread | ${r.linearScanMs.toFixed(1)} ms (ratio ${(r.guidePickMs / r.linearScanMs).toFixed(2)}) |
| pick with ${r.hairsPickable.toLocaleString('en-US')} render hairs pickable and drawn: click to reply | ${r.hairPickMs === null ? `not measured (${r.hairPickNote})` : `${r.hairPickMs.toFixed(2)} ms (core ${r.hairCoreMs.toFixed(2)} ms; ${r.hairHits}/${r.hairPicks} render-hair hits${r.hairPickNote ? `; ${r.hairPickNote}` : ''})`} |
| brush step, core time in the worker (median of ${r.brushSteps}) | ${r.brushCoreMs.toFixed(1)} ms |
| brush step, pointer to the frame that shows it (render hairs hidden) | ${r.brushFrameMs.toFixed(0)} ms |
| main-thread long tasks (> 50 ms) during the stroke | ${r.longTasks} (longest ${r.longestTaskMs.toFixed(0)} ms) |
| UI thread blocked during the stroke (a 4 ms heartbeat's lateness, ${r.beats} beats) | longest ${r.longestBlockMs.toFixed(1)} ms, 99th percentile ${r.blockP99Ms.toFixed(1)} ms |
`);
  });
} finally {
  await browser.close();
  server.stop();
}
