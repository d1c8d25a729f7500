/** A groom file as the core reads and writes it (`GroomDocument`). */
import { readDocument, WasmDocument, type WasmMoveResult } from './pkg/tuft_wasm.js';
import { type DocumentInfo, type Ease, type EmoteInfo, type ExportFormat, type MoverMethod, type ProgressFn, type ShotInfo, type ShotMotion, type UsdEncoding } from './types.js';
import { layerInfos, requireReady } from './wasm.js';

/** What carrying a sculpt, a blend or a shot to the sim guides made. */
export interface MoveResult {
  document: GroomDocument;
  /** Style guides whose sculpt differs from their rest shape (on any frame, for a shot). */
  sculpted: number;
  /** Sim guides whose points changed. */
  moved: number;
  /** Time samples written (a shot, or post-simulation mode on an animated groom). */
  frames: number;
}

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
  ): MoveResult {
    return moveResult(this.wasm.moved(sculpt.wasm, options.method ?? 'mover', options.mode ?? 'pre', options.onProgress));
  }

  /** The emotes (named sculpts): each one's name, the sim layers it sculpts and how many style guides it holds. */
  emotes(): EmoteInfo[] {
    return this.wasm.emotes().map((e) => {
      try {
        return { name: e.name, layers: e.layers, styleGuides: e.styleGuides };
      } finally {
        e.free();
      }
    });
  }

  /** The shots: frames, mode, motion, style-guide set and keys (weights per emote). */
  shots(): ShotInfo[] {
    return this.wasm.shots().map((s) => {
      try {
        const keys = s.keys.map((k) => {
          try {
            const weights: Record<string, number> = {};
            k.emotes.forEach((n, i) => (weights[n] = k.weights[i]));
            return { frame: k.frame, weights, ease: k.ease as Ease };
          } finally {
            k.free();
          }
        });
        const styleGuides: ShotInfo['styleGuides'] = s.percent === undefined ? 'rig' : { percent: s.percent, seed: s.seed ?? 1 };
        return { name: s.name, frames: [s.start, s.end], mode: s.mode as 'pre' | 'post', motion: s.motion as ShotMotion, styleGuides, keys };
      } finally {
        s.free();
      }
    });
  }

  /** The review notes the file holds (the app's JSON text: see `SessionNote`), or undefined. */
  get notes(): string | undefined {
    return this.wasm.notes;
  }

  /** Sets the review notes written with the document (USD: `customData["tuftNotes"]` on `/Groom`). */
  setNotes(json: string | undefined): void {
    this.wasm.setNotes(json);
  }

  /** Adds to emote `emote` (made if missing) sim layer `simLayer`'s style guides (`sources`) and their sculpted points, as a session holds them. */
  addEmoteLayer(emote: string, simLayer: string, sources: Uint32Array, points: Float32Array): void {
    this.wasm.addEmoteLayer(emote, simLayer, sources, points);
  }

  /** A copy with emote `name` made from `sculpt` (this document's style layers with new points). */
  withEmote(sculpt: GroomDocument, name: string): GroomDocument {
    return new GroomDocument(this.wasm.withEmote(sculpt.wasm, name));
  }

  /** A copy without emote `name` (and without its weights in the shots' keys). */
  withoutEmote(name: string): GroomDocument {
    return new GroomDocument(this.wasm.withoutEmote(name));
  }

  /** The blend of emotes at `weights` (name → weight) carried to the sim guides. */
  movedWithEmotes(
    weights: Record<string, number>,
    options: { method?: MoverMethod | 'kernel'; mode?: 'pre' | 'post'; onProgress?: ProgressFn } = {},
  ): MoveResult {
    const names = Object.keys(weights);
    const r = this.wasm.movedWithEmotes(names, new Float64Array(names.map((n) => weights[n])), options.method ?? 'mover', options.mode ?? 'pre', options.onProgress);
    return moveResult(r);
  }

  /** A copy with shot `name` over frames `start..end`, on the rig's style guides or, with `percent`, on-demand ones. */
  withShot(name: string, shot: { start: number; end: number; percent?: number; seed?: number; mode?: 'pre' | 'post' }): GroomDocument {
    return new GroomDocument(this.wasm.withShot(name, shot.start, shot.end, shot.percent, shot.seed ?? 1, shot.mode ?? 'pre'));
  }

  /** A copy with shot `shot`'s style guides on sim layer `simLayer` hand-picked (these sim guides replace the set's there). */
  withShotStyleGuides(shot: string, simLayer: string, sources: Uint32Array): GroomDocument {
    return new GroomDocument(this.wasm.withShotStyleGuides(shot, simLayer, sources));
  }

  /** A copy with shot `shot` moving with `motion`. */
  withShotMotion(shot: string, motion: ShotMotion): GroomDocument {
    return new GroomDocument(this.wasm.withShotMotion(shot, motion));
  }

  /** A copy with a key on shot `shot` at `frame` (emotes not named keep the weight the keys give there). */
  withKey(shot: string, frame: number, weights: Record<string, number>, ease?: Ease): GroomDocument {
    const names = Object.keys(weights);
    return new GroomDocument(this.wasm.withKey(shot, frame, names, new Float64Array(names.map((n) => weights[n])), ease ?? ''));
  }

  /** Shot `name` played: time-sampled sim guides (and style guides) on each of its frames. */
  movedShot(name: string, options: { method?: MoverMethod | 'kernel'; onProgress?: ProgressFn } = {}): MoveResult {
    return moveResult(this.wasm.movedShot(name, options.method ?? 'mover', options.onProgress));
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

function moveResult(r: WasmMoveResult): MoveResult {
  try {
    return { document: new GroomDocument(r.takeDocument()), sculpted: r.sculpted, moved: r.moved, frames: r.frames };
  } finally {
    r.free();
  }
}
