/** Messages between the UI thread and the core worker. */
import type { CurveArrays, LayerInfo, RenderHairArrays, ScalpArrays, UsdEncoding } from '../core/tuft';

export interface DemoRequest {
  type: 'demo';
  id: number;
  size: number;
  seed: number;
  renderHairs: number;
  stylePercent: number;
}

/** A file the user opened: its name and bytes. */
export interface FileBytes {
  name: string;
  bytes: Uint8Array;
}

/** A scalp mesh as flat polygon arrays (a glTF mesh read by three.js). */
export interface MeshArrays {
  faceOffsets: Uint32Array;
  faceVertices: Uint32Array;
  positions: Float32Array;
}

export interface OpenRequest {
  type: 'open';
  id: number;
  groom: FileBytes;
  /** A separate scalp: a mesh file, or a mesh already turned into arrays. */
  scalp?: FileBytes | { name: string; mesh: MeshArrays };
  seed: number;
  renderHairs: number;
  /** Style guides to pick where the file has none. */
  stylePercent: number;
}

export interface ExportRequest {
  type: 'export';
  id: number;
  encoding: UsdEncoding;
}

export type WorkerRequest = DemoRequest | OpenRequest | ExportRequest;

export interface GroomPayload {
  /** What was loaded: "demo creature" or the file names. */
  source: string;
  layers: LayerInfo[];
  scalp: ScalpArrays;
  curves: CurveArrays[];
  styleGuides: Uint32Array[];
  renderHairs: RenderHairArrays;
  warnings: string[];
  timings: { generateMs: number; renderHairsMs: number };
}

export type WorkerResponse =
  | { type: 'progress'; id: number; stage: string; fraction: number }
  | { type: 'groom'; id: number; groom: GroomPayload }
  | { type: 'file'; id: number; file: FileBytes }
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
