/// <reference lib="webworker" />
/**
 * The Web Worker that owns the wasm core: the UI thread sends commands and
 * receives typed arrays (transferred, not copied), so the core never blocks
 * rendering or input. It keeps the groom on show, for export.
 */
import { Groom, GroomDocument, initTuft } from '../core/tuft';
import { transferables, type GroomPayload, type OpenRequest, type WorkerRequest, type WorkerResponse } from './protocol';

const post = (m: WorkerResponse, transfer: Transferable[] = []) => (self as DedicatedWorkerGlobalScope).postMessage(m, transfer);

/** The groom on show and the name it came from. */
let current: { groom: Groom; source: string } | null = null;

function show(id: number, groom: Groom, source: string, warnings: string[], generateMs: number, req: { seed: number; renderHairs: number; stylePercent: number }) {
  const progress = (stage: string, f: number, lo: number, hi: number) => post({ type: 'progress', id, stage, fraction: lo + (hi - lo) * f });
  const t1 = performance.now();
  let styleGuides = groom.layers.map((_, i) => groom.styleGuides(i));
  if (styleGuides.every((s) => s.length === 0)) {
    post({ type: 'progress', id, stage: 'choosing style guides', fraction: 0.5 });
    styleGuides = groom.selectStyleGuides(req.stylePercent, req.seed);
  }
  const renderHairs = groom.renderHairs(req.renderHairs, req.seed, (s, f) => progress(s, f, 0.5, 0.95));
  const t2 = performance.now();
  const payload: GroomPayload = {
    source,
    layers: groom.layers,
    scalp: groom.scalp(),
    curves: groom.layers.map((_, i) => groom.curves(i)),
    styleGuides,
    renderHairs,
    warnings,
    timings: { generateMs, renderHairsMs: t2 - t1 },
  };
  // The new groom replaces the old only once it has loaded: a bad file
  // leaves what the user had.
  current?.groom.dispose();
  current = { groom, source };
  post({ type: 'groom', id, groom: payload }, transferables(payload));
}

function open(req: OpenRequest): void {
  const t0 = performance.now();
  post({ type: 'progress', id: req.id, stage: `reading ${req.groom.name}`, fraction: 0.05 });
  const doc = GroomDocument.read(req.groom.bytes, req.groom.name);
  try {
    const s = req.scalp;
    if (s) {
      post({ type: 'progress', id: req.id, stage: `reading ${s.name}`, fraction: 0.2 });
      try {
        if ('mesh' in s) doc.setScalpMesh(s.mesh.faceOffsets, s.mesh.faceVertices, s.mesh.positions);
        else doc.setScalp(s.bytes, s.name);
      } catch (e) {
        throw new Error(`${s.name}: ${e instanceof Error ? e.message : String(e)}`);
      }
    }
    post({ type: 'progress', id: req.id, stage: 'binding roots to the scalp', fraction: 0.35 });
    const { groom, warnings } = Groom.fromDocument(doc);
    const t1 = performance.now();
    show(req.id, groom, s ? `${req.groom.name} + ${s.name}` : req.groom.name, warnings, t1 - t0, req);
  } finally {
    doc.dispose();
  }
}

self.onmessage = async (ev: MessageEvent<WorkerRequest>) => {
  const req = ev.data;
  try {
    await initTuft();
    if (req.type === 'demo') {
      const t0 = performance.now();
      const groom = Groom.demo({
        size: req.size,
        seed: req.seed,
        onProgress: (s, f) => post({ type: 'progress', id: req.id, stage: s, fraction: 0.45 * f }),
      });
      show(req.id, groom, 'demo creature', [], performance.now() - t0, req);
    } else if (req.type === 'open') {
      try {
        open(req);
      } catch (e) {
        // Name the groom file unless the message already names a file.
        const m = e instanceof Error ? e.message : String(e);
        throw new Error(req.scalp && m.startsWith(`${req.scalp.name}: `) ? m : `${req.groom.name}: ${m}`);
      }
    } else if (req.type === 'export') {
      if (!current) throw new Error('no groom is loaded');
      const doc = current.groom.toDocument();
      try {
        const bytes = doc.toUsd(req.encoding);
        const base = current.source.split(' + ')[0].replace(/\.[^.]*$/, '') || 'groom';
        post({ type: 'file', id: req.id, file: { name: `${base}.${req.encoding}`, bytes } }, [bytes.buffer as ArrayBuffer]);
      } finally {
        doc.dispose();
      }
    }
  } catch (e) {
    post({ type: 'error', id: req.id, message: e instanceof Error ? e.message : String(e) });
  }
};
