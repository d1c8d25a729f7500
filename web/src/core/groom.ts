/** A groom held by the wasm core (`Groom`), mesh checks and k-means. */
import { demoGroom, kmeans as wasmKmeans, meshSummary as wasmMeshSummary, WasmBrush, WasmGroom, WasmMoverWeights, type WasmSculptStep } from './pkg/tuft_wasm.js';
import { GroomDocument } from './document.js';
import { StyleMover } from './mover.js';
import { takeWeights } from './weights.js';
import { PickScene } from './pick.js';
import { GroomSimulation, Playback, motionFrames, wasmSimParams } from './playback.js';
import { type BrushStep, type BrushView, type CurveArrays, type DemoOptions, type KMeansResult, type LayerInfo, type MeshSummary, type MotionName, type MoverMethod, type MoverWeights, type ProgressFn, type RegenerateParts, type RenderHairArrays, type ScalpArrays, type ScalpPart, type Scope, type SimParams, type WeightsMemoInfo } from './types.js';
import { layerInfos, requireReady, wasmView } from './wasm.js';
import type { Share } from './shares.js';

/** Validates a polygon mesh given as flat arrays; throws an Error naming what is wrong. */
export function meshSummary(faceOffsets: Uint32Array, faceVertices: Uint32Array, positions: Float32Array): MeshSummary {
  requireReady();
  const m = wasmMeshSummary(faceOffsets, faceVertices, positions);
  try {
    return { vertices: m.vertices, faces: m.faces, triangles: m.triangles, quads: m.quads, ngons: m.ngons };
  } finally {
    m.free();
  }
}

/** k-means (greedy k-means++, Lloyd with scikit-learn's stopping rule) on `n × dim` points, row-major. */
export function kmeans(points: Float64Array, dim: number, k: number, seed = 0): KMeansResult {
  requireReady();
  const r = wasmKmeans(points, dim, k, seed);
  try {
    return { inertia: r.inertia, iterations: r.iterations, labels: r.labels() };
  } finally {
    r.free();
  }
}

/** A split layer: the new groom, and where the split layer's curves went (`kept` stay in `layer`, `moved` are layer `layer + 1`; both in order). */
export interface LayerSplit {
  groom: Groom;
  layer: number;
  kept: Uint32Array;
  moved: Uint32Array;
}

/** A groom held by the wasm core. Call `dispose()` when done. */
export class Groom {
  /** The layers (kept in step by `renameLayer` and `setLayerScope`). */
  layers: LayerInfo[];
  #inner: WasmGroom | null;

  private constructor(inner: WasmGroom) {
    this.#inner = inner;
    this.layers = layerInfos(inner.layers());
  }

  /** Renames a layer: not empty, not another layer's (a named error otherwise; nothing changes). */
  renameLayer(layer: number, name: string): void {
    this.#g.renameLayer(layer, name);
    this.layers = layerInfos(this.#g.layers());
  }

  /** Puts a layer under a scope (imported grooms land every layer in `head`). */
  setLayerScope(layer: number, scope: Scope): void {
    this.#g.setLayerScope(layer, scope);
    this.layers = layerInfos(this.#g.layers());
  }

  /**
   * A new groom with `curves` of sim layer `layer` moved to a new layer `name`
   * right after it (same scope; each scalp vertex's render-hair density goes
   * with the nearest root; the file's style guides and animation follow).
   * This groom is unchanged. Named errors: not a sim layer, no curves or all
   * of them, a curve out of range, a name another layer has.
   */
  splitLayer(layer: number, curves: ArrayLike<number>, name: string): LayerSplit {
    const r = this.#g.splitLayer(layer, Uint32Array.from(curves), name);
    try {
      return { groom: new Groom(r.takeGroom()!), layer: r.layer, kept: r.kept, moved: r.moved };
    } finally {
      r.free();
    }
  }

  /** The connected parts of the scalp holding roots of `layer`, with how many of its curves each holds. */
  layerParts(layer: number): ScalpPart[] {
    return this.#g.layerParts(layer).map((p) => {
      const part = { part: p.part, curves: p.curves, faces: p.faces };
      p.free();
      return part;
    });
  }

  /** The curves of `layer` rooted on scalp part `part` (see `layerParts`). */
  curvesOnPart(layer: number, part: number): Uint32Array {
    return this.#g.curvesOnPart(layer, part);
  }

  /**
   * Binds a document's layers to its scalp (set one with `setScalp` if the
   * file has none); its style layers become the groom's style guides.
   */
  static fromDocument(doc: GroomDocument): { groom: Groom; warnings: string[] } {
    requireReady();
    const loaded = doc.wasm.toGroom();
    try {
      const warnings = loaded.warnings;
      return { groom: new Groom(loaded.takeGroom()), warnings };
    } finally {
      loaded.free();
    }
  }

  /** The groom as a document for export; with `mover`, the sim guides as it last moved them. */
  toDocument(mover?: StyleMover): GroomDocument {
    return new GroomDocument(mover ? mover.wasm.toDocument(this.#g) : this.#g.toDocument());
  }

  /** The built-in demo creature. */
  static demo(options: DemoOptions = {}): Groom {
    requireReady();
    return new Groom(demoGroom(options.size ?? 1, options.seed ?? 2022, options.onProgress));
  }

  /** @internal The wasm handle (for playbacks). */
  get wasm(): WasmGroom {
    return this.#g;
  }

  get #g(): WasmGroom {
    if (!this.#inner) throw new Error('tuft: this groom has been disposed');
    return this.#inner;
  }

  get simGuideCount(): number {
    return this.layers.filter((l) => l.role === 'sim').reduce((s, l) => s + l.curves, 0);
  }

  scalp(): ScalpArrays {
    const g = this.#g;
    return {
      positions: g.scalpPositions(),
      normals: g.scalpNormals(),
      triangles: g.scalpTriangles(),
      faceOffsets: g.scalpFaceOffsets(),
      faceVertices: g.scalpFaceVertices(),
      regions: g.scalpRegions(),
    };
  }

  curves(layer: number): CurveArrays {
    const g = this.#g;
    return { points: g.layerPoints(layer), offsets: g.layerOffsets(layer), rootNormals: g.layerRootNormals(layer) };
  }

  /** Per scalp vertex render-hair density of a layer. */
  density(layer: number): Float32Array {
    return this.#g.layerDensity(layer);
  }

  /** Distance of each curve's root from the scalp. */
  rootDistances(layer: number): Float32Array {
    return this.#g.layerRootDistances(layer);
  }

  /** Picks style guides by k-means at `percent` of each layer; returns them per layer. */
  selectStyleGuides(percent: number, seed = 1): Uint32Array[] {
    const g = this.#g;
    g.selectStyleGuides(percent, seed);
    return this.layers.map((_, i) => g.styleGuides(i));
  }

  styleGuides(layer: number): Uint32Array {
    return this.#g.styleGuides(layer);
  }

  /**
   * A layer's style guides at rest (xyz, concatenated in `styleGuides` order), exactly as a new
   * mover holds them before any sculpt: what a viewer draws before the mover is set up.
   */
  restStylePoints(layer: number): Float32Array {
    return this.#g.restStylePoints(layer);
  }

  /**
   * What the memo of surface weights holds: the Poisson solves of every style-guide set this
   * groom's movers made, kept (up to 64 MiB, the least recently used dropped first) so that a set
   * that comes back (an undone regenerate, method switch or manual add, a shot's set again) is not
   * solved again; `hits` counts the layers' set-ups it spared.
   */
  weightsMemo(): WeightsMemoInfo {
    const m = this.#g.weightsMemo();
    const info = { bytes: m.bytes, layers: m.layers, hits: m.hits };
    m.free();
    return info;
  }

  /** Forgets what the memo of surface weights holds (its memory): the next set-up of any set solves. */
  clearWeightsMemo(): void {
    this.#g.clearWeightsMemo();
  }

  /** Sets a layer's style guides (sim-guide indices) without a mover; build one afterwards. */
  setStyleGuides(layer: number, simGuides: Uint32Array): Uint32Array {
    return this.#g.setStyleGuides(layer, simGuides);
  }

  /**
   * Layer `layer`'s sculpt on style guides `from` (`points`: xyz, `per` points each) carried to the
   * style guides `to` (`toPer` points each, default `per`): the mover's field on `from` read at
   * `to`'s sim guides; at a guide of both, the sculpt as the mover carries it.
   */
  carrySculpt(layer: number, from: Uint32Array, points: Float32Array, per: number, to: Uint32Array, toPer = per): Float32Array {
    return this.#g.carrySculpt(layer, from, points, per, to, toPer);
  }

  /** A style-guide set that nests `coarse`: `fine` with each of `coarse`'s guides swapped in for the nearest fine guide. */
  nestedStyleGuides(layer: number, fine: Uint32Array, coarse: Uint32Array): Uint32Array {
    return this.#g.nestedStyleGuides(layer, fine, coarse);
  }

  /**
   * Prefactors the hair style mover for the current style guides
   * (`selectStyleGuides` first). `method` "mover" is the surface-aware mover;
   * the kernel baselines are "kernel-world" (KB1), "kernel-rotated" (KB2),
   * "kernel-gated" (KB2 with a normal gate) and "kernel-shape" (KB3). `from`: a mover of this groom
   * whose surface weights the new one reuses on layers with the same style guides (a switch between
   * pre- and post-simulation, or back to the mover after a kernel baseline, solves nothing again).
   */
  styleMover(options: { method?: MoverMethod; mode?: 'pre' | 'post'; onProgress?: ProgressFn; weights?: MoverWeights[]; from?: StyleMover } = {}): StyleMover {
    const [method, mode] = [options.method ?? 'mover', options.mode ?? 'pre'];
    if (options.from) return new StyleMover(this.#g.styleMoverFrom(method, mode, options.from.wasm, options.onProgress));
    if (!options.weights?.length) return new StyleMover(this.#g.styleMover(method, mode, options.onProgress));
    const w = new WasmMoverWeights(this.#g.layerCount());
    try {
      for (const x of options.weights) w.set(x.layer, x.style, x.offsets, x.indices, x.real, x.complex, x.identity, x.report);
    } catch (e) {
      w.free();
      throw e;
    }
    // `styleMoverWith` takes the weights (their wasm object is spent).
    return new StyleMover(this.#g.styleMoverWith(method, mode, w, options.onProgress));
  }

  /**
   * Part `share` of the style mover's set-up for the current style guides and `method` (a worker
   * pool's): the surface weights of the layers that part owns, which {@link Groom.styleMover}
   * takes as `weights` in another worker holding the same groom. None for the kernel baselines.
   */
  moverWeights(share: Share, method: MoverMethod = 'mover', onProgress?: ProgressFn): MoverWeights[] {
    return takeWeights(this.#g.moverWeightsShare(method, share.index, share.of, onProgress));
  }

  /**
   * Part `share` of a regenerate at `percent` % with `method` (a worker pool's): the style guides
   * {@link selectStyleGuides} picks on the layers that part owns (by sim guides × style guides),
   * and their mover's surface weights (none for the kernel baselines). This groom's style guides do
   * not change. A session's regenerate takes every part's (`made`): the same style guides and mover
   * as one worker's, bit for bit.
   */
  regenerateShare(percent: number, seed: number, share: Share, method: MoverMethod = 'mover', onProgress?: ProgressFn): RegenerateParts {
    const r = this.#g.regenerateShare(percent, seed, method, share.index, share.of, onProgress);
    try {
      const styleGuides = Array.from(r.layers(), (layer) => ({ layer, sources: r.styleGuides(layer) }));
      return { styleGuides, weights: takeWeights(r.takeWeights()) };
    } finally {
      r.free();
    }
  }

  /**
   * Manual add/remove of style guides: sets one layer's style guides (sim-guide
   * indices) and refactors `mover` for that layer only; sculpts of style guides
   * that stay are kept. Returns the new list.
   */
  setLayerStyleGuides(mover: StyleMover, layer: number, simGuides: Uint32Array): Uint32Array {
    return this.#g.setLayerStyleGuides(mover.wasm, layer, simGuides);
  }

  /**
   * One sculpting brush step on style guides `guides` (indices into the
   * layer's style guides) of `layer`: the core reads their sculpts from
   * `mover`, applies the brush seen through `view`, stores the new sculpts
   * and moves the affected sim guides (read them with `mover.movedRows`).
   */
  brush(mover: StyleMover, layer: number, guides: Uint32Array, brush: BrushStep, view: BrushView): { style: Uint32Array; rows: Uint32Array } {
    const v = wasmView(view);
    let b: WasmBrush | undefined;
    let r: WasmSculptStep;
    try {
      b = new WasmBrush(brush.kind);
      b.centerX = brush.center[0];
      b.centerY = brush.center[1];
      b.deltaX = brush.delta?.[0] ?? 0;
      b.deltaY = brush.delta?.[1] ?? 0;
      b.radius = brush.radius;
      b.strength = brush.strength;
      b.falloff = brush.falloff ?? 0.5;
      b.bend = brush.bend ?? 0;
      b.ignoreRadius = !!brush.ignoreRadius;
      b.symmetry = !!brush.symmetry;
      b.lieFlat = !!brush.lieFlat;
      b.stroke = brush.stroke ?? 0;
      b.drag = !!brush.drag;
      r = this.#g.brushStep(mover.wasm, layer, guides, v, b);
    } finally {
      v.free();
      b?.free();
    }
    try {
      return { style: r.style, rows: r.rows };
    } finally {
      r.free();
    }
  }

  /**
   * Scatters about `count` render hairs over the layers' density maps and binds them to sim guides.
   * With `share`, only part `index` of `of` (a worker pool's): the layers that part owns, every
   * other layer's range empty; {@link joinRenderHairs} lays the parts into the whole, bit for bit.
   */
  renderHairs(count: number, seed = 1, onProgress?: ProgressFn, share?: Share): RenderHairArrays {
    const r = share ? this.#g.renderHairsShare(count, seed, share.index, share.of, onProgress) : this.#g.renderHairs(count, seed, onProgress);
    try {
      return {
        count: r.count,
        bytesPerHair: r.bytesPerHair,
        maxTurnDeg: r.maxTurnDeg,
        dropped: r.dropped,
        layerStart: r.layerStart(),
        triangle: r.triangle(),
        uv: r.uv(),
        guides: r.guides(),
        weights: r.weights(),
      };
    } finally {
      r.free();
    }
  }

  /** The strand simulation of every sim layer, at rest (see {@link SimParams}; defaults without). */
  simulation(params?: SimParams): GroomSimulation {
    return new GroomSimulation(this.#g.simulation(wasmSimParams(params)));
  }

  /**
   * A playback of Tuft's solver: `frames` frames of `motion` at `fps`
   * (frame 0 is the rest), seekable in any order with the same result.
   * `share`: part of a playback a worker pool shares by layer (each worker its own wasm
   * instance holding this groom): it plays only the sim layers that part owns
   * ({@link Playback.layers}), each with the bits the whole playback gives it.
   */
  playback(options: { motion: MotionName; fps?: number; frames?: number; params?: SimParams; share?: Share }): Playback {
    const fps = options.fps ?? 24;
    // Default: the motion and half a second for the hair to settle.
    const frames = options.frames ?? motionFrames(options.motion, fps);
    const params = wasmSimParams(options.params);
    const s = options.share;
    return new Playback(this, s ? this.#g.playbackShare(options.motion, fps, frames, params, s.index, s.of) : this.#g.playback(options.motion, fps, frames, params));
  }

  /**
   * A playback of the file's time samples (a simulation cache from another tool); throws when it
   * has none. `share`: part of one a worker pool shares, as {@link Groom.playback}'s.
   */
  cachePlayback(share?: Share): Playback {
    return new Playback(this, share ? this.#g.cachePlaybackShare(share.index, share.of) : this.#g.cachePlayback());
  }

  /**
   * What the viewport draws, for picking the curve under the cursor on the
   * CPU: this groom at rest with the render hairs {@link Groom.renderHairs}
   * made. Keep it in step with what is drawn (`setPoints`, `setRows`,
   * `setStyle`, `setScalp`, `setRootNormals`), then `pick`.
   */
  pickScene(hairs: RenderHairArrays): PickScene {
    return new PickScene(this.#g.pickScene(hairs.layerStart, hairs.triangle, hairs.uv, hairs.guides, hairs.weights));
  }

  /** The file's animation: its time codes and their rate (no times when still). */
  get animation(): { times: Float64Array; fps: number } {
    return { times: Float64Array.from(this.#g.animationTimes()), fps: this.#g.animationFps };
  }

  dispose(): void {
    this.#inner?.free();
    this.#inner = null;
  }
}

