/// <reference lib="webworker" />
/**
 * The Web Worker that owns the wasm core: the UI thread sends commands and
 * receives typed arrays (transferred, not copied), so the core never blocks
 * rendering or input.
 */
import { Groom, initTuft } from '../core/tuft';
import { transferables, type GroomPayload, type WorkerRequest, type WorkerResponse } from './protocol';

const post = (m: WorkerResponse, transfer: Transferable[] = []) => (self as DedicatedWorkerGlobalScope).postMessage(m, transfer);

self.onmessage = async (ev: MessageEvent<WorkerRequest>) => {
  const req = ev.data;
  try {
    await initTuft();
    if (req.type === 'demo') {
      const progress = (stage: string, f: number, lo: number, hi: number) =>
        post({ type: 'progress', id: req.id, stage, fraction: lo + (hi - lo) * f });
      const t0 = performance.now();
      const groom = Groom.demo({ size: req.size, seed: req.seed, onProgress: (s, f) => progress(s, f, 0, 0.45) });
      const t1 = performance.now();
      try {
        const styleGuides = groom.selectStyleGuides(req.stylePercent, req.seed);
        post({ type: 'progress', id: req.id, stage: 'choosing style guides', fraction: 0.5 });
        const renderHairs = groom.renderHairs(req.renderHairs, req.seed, (s, f) => progress(s, f, 0.5, 0.95));
        const t2 = performance.now();
        const payload: GroomPayload = {
          layers: groom.layers,
          scalp: groom.scalp(),
          curves: groom.layers.map((_, i) => groom.curves(i)),
          styleGuides,
          renderHairs,
          timings: { generateMs: t1 - t0, renderHairsMs: t2 - t1 },
        };
        post({ type: 'groom', id: req.id, groom: payload }, transferables(payload));
      } finally {
        groom.dispose();
      }
    }
  } catch (e) {
    post({ type: 'error', id: req.id, message: e instanceof Error ? e.message : String(e) });
  }
};
