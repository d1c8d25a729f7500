/** A groom file as the core reads and writes it (`GroomDocument`). */
import { readDocument, WasmDocument } from './pkg/tuft_wasm.js';
import { type DocumentInfo, type ExportFormat, type MoverMethod, type ProgressFn, type UsdEncoding } from './types.js';
import { layerInfos, requireReady } from './wasm.js';

/**
 * A groom file's content as read by the core: an optional scalp and curve
 * layers. Reads USD (usda/usdc/usdz), Alembic .abc, .hair, .data, TressFX .tfx
 * (2, 3, 4), CT2Hair .bin, strand .ply, and scalp meshes (.obj, .ply, .tfxmesh).
 * Call `dispose()` when done.
 */
export class GroomDocument {
  #inner: WasmDocument | null;

  /** @internal */
  /** @internal Made by the core (Groom.styleMover, GroomDocument.read), not by hand. */
  constructor(inner: WasmDocument) {
    this.#inner = inner;
  }

  /** Reads a file's bytes; `name` is the file name. Throws an Error naming what is wrong. */
  static read(bytes: Uint8Array, name: string): GroomDocument {
    requireReady();
    return new GroomDocument(readDocument(bytes, name));
  }

  /** @internal */
  get wasm(): WasmDocument {
    if (!this.#inner) throw new Error('tuft: this document has been disposed');
    return this.#inner;
  }

  info(): DocumentInfo {
    const w = this.wasm;
    const v = w.scalpVertices;
    const scalp = v === undefined ? null : { vertices: v, faces: w.scalpFaces ?? 0 };
    const layers = layerInfos(w.layers()).map(({ name, scope, role, curves, points }) => ({ name, scope, role, curves, points }));
    return { format: w.format, scalp, layers, warnings: w.warnings() };
  }

  /** A layer's curves: points (xyz) and offsets; style layers also carry their source sim guides. */
  layer(i: number): { points: Float32Array; offsets: Uint32Array; source: Uint32Array } {
    const w = this.wasm;
    return { points: w.layerPoints(i), offsets: w.layerOffsets(i), source: w.layerSource(i) };
  }

  /** Uses the mesh in a file (.obj, .ply, .tfxmesh or a USD groom's scalp) as the scalp. */
  setScalp(bytes: Uint8Array, name: string): void {
    this.wasm.setScalpFile(bytes, name);
  }

  /** Uses a mesh given as flat polygon arrays as the scalp. */
  setScalpMesh(faceOffsets: Uint32Array, faceVertices: Uint32Array, positions: Float32Array): void {
    this.wasm.setScalpMesh(faceOffsets, faceVertices, positions);
  }

  /** Writes the document as Alembic `.abc` (Ogawa), in Unreal's *Alembic for Grooms* convention: Y up, centimetres. */
  toAlembic(): Uint8Array {
    return this.wasm.toAbc();
  }

  /** Writes the document in the format its extension names (`usda`, `usdc`, `usdz` or `abc`). */
  toFile(format: ExportFormat): Uint8Array {
    if (format === 'abc') return this.toAlembic();
    if (format === 'usda' || format === 'usdc' || format === 'usdz') return this.toUsd(format);
    throw new Error(`tuft: Tuft writes .usda, .usdc, .usdz or .abc, not '${String(format)}'`);
  }

  /** Writes the document in the Tuft USD convention. */
  toUsd(encoding: UsdEncoding = 'usda'): Uint8Array {
    const w = this.wasm;
    if (encoding === 'usda') return new TextEncoder().encode(w.toUsda());
    if (encoding === 'usdc') return w.toUsdc();
    if (encoding === 'usdz') return w.toUsdz();
    throw new Error(`tuft: Tuft writes USD as usda, usdc or usdz, not '${String(encoding)}'`);
  }

  /** A copy with style guides picked at `percent` % of each sim layer (k-means, seeded). */
  withStyleGuides(percent: number, seed = 1): GroomDocument {
    return new GroomDocument(this.wasm.withStyleGuides(percent, seed));
  }

  /** Carries a sculpt (the style layers with new points) to the sim guides. */
  moved(
    sculpt: GroomDocument,
    options: { method?: MoverMethod | 'kernel'; mode?: 'pre' | 'post'; onProgress?: ProgressFn } = {},
  ): { document: GroomDocument; sculpted: number; moved: number; frames: number } {
    const r = this.wasm.moved(sculpt.wasm, options.method ?? 'mover', options.mode ?? 'pre', options.onProgress);
    try {
      return { document: new GroomDocument(r.takeDocument()), sculpted: r.sculpted, moved: r.moved, frames: r.frames };
    } finally {
      r.free();
    }
  }

  /**
   * The document plus about `count` render hairs, written as `usda` or `usdc`
   * straight to `onChunk(offset, bytes)` one render layer at a time, so a file
   * of millions of hairs is never held whole (write each chunk at its offset;
   * the crate writer fills in its header last). The bytes equal
   * `withRenderHairs(count, seed).toUsd(format)`.
   */
  writeRenderHairs(
    count: number,
    seed: number,
    format: 'usda' | 'usdc',
    onChunk: (offset: number, bytes: Uint8Array) => void,
    onProgress?: ProgressFn,
  ): { hairs: number; layers: number; warnings: string[] } {
    const r = this.wasm.writeRenderHairs(count, seed, format, onChunk, onProgress);
    try {
      return { hairs: r.hairs, layers: r.layers, warnings: r.warnings };
    } finally {
      r.free();
    }
  }

  /** A copy with explicit render-hair layers (about `count` hairs blended from the sim guides). */
  withRenderHairs(count: number, seed = 1, onProgress?: ProgressFn): GroomDocument {
    return new GroomDocument(this.wasm.withRenderHairs(count, seed, onProgress));
  }

  dispose(): void {
    this.#inner?.free();
    this.#inner = null;
  }
}
