/** Messages between the UI thread and the core worker. */
import type { CurveArrays, LayerInfo, RenderHairArrays, ScalpArrays } from '../core/tuft';

export interface DemoRequest {
  type: 'demo';
  id: number;
  size: number;
  seed: number;
  renderHairs: number;
  stylePercent: number;
}

export type WorkerRequest = DemoRequest;

export interface GroomPayload {
  layers: LayerInfo[];
  scalp: ScalpArrays;
  curves: CurveArrays[];
  styleGuides: Uint32Array[];
  renderHairs: RenderHairArrays;
  timings: { generateMs: number; renderHairsMs: number };
}

export type WorkerResponse =
  | { type: 'progress'; id: number; stage: string; fraction: number }
  | { type: 'groom'; id: number; groom: GroomPayload }
  | { type: 'error'; id: number; message: string };

/** Every typed-array buffer in a payload, for a zero-copy transfer. */
export function transferables(g: GroomPayload): ArrayBuffer[] {
  const out: ArrayBuffer[] = [];
  const add = (a: ArrayBufferView) => out.push(a.buffer as ArrayBuffer);
  Object.values(g.scalp).forEach(add);
  g.curves.forEach((c) => Object.values(c).forEach(add));
  g.styleGuides.forEach(add);
  const r = g.renderHairs;
  [r.layerStart, r.triangle, r.uv, r.guides, r.weights].forEach(add);
  return out;
}
