/**
 * Tuft's TypeScript facade over the wasm core: the one module that imports
 * the generated bindings. The browser app (in its worker), the Node tests
 * and the command line all go through it.
 */
import init, {
  initSync,
  demoGroom,
  kmeans as wasmKmeans,
  meshSummary as wasmMeshSummary,
  motionDuration as wasmMotionDuration,
  readDocument,
  WasmDocument,
  WasmGroom,
  WasmStyleMover,
  WasmGroomSim,
  WasmPlayback,
  WasmPickScene,
} from './pkg/tuft_wasm.js';

export type Scope = 'head' | 'eye' | 'face' | 'body';
export type Role = 'sim' | 'style' | 'render';
export const SCOPES: readonly Scope[] = ['head', 'eye', 'face', 'body'];

/** Called as long work advances: a stage name and a fraction in [0, 1]. */
export type ProgressFn = (stage: string, fraction: number) => void;

export interface LayerInfo {
  name: string;
  scope: Scope;
  role: Role;
  curves: number;
  points: number;
  /** Display colour, linear RGB in [0, 1]. */
  color: [number, number, number];
  renderDensity: number;
}

export interface ScalpArrays {
  /** xyz interleaved. */
  positions: Float32Array;
  normals: Float32Array;
  /** Fan triangles of the polygon faces, 3 indices each. */
  triangles: Uint32Array;
  faceOffsets: Uint32Array;
  faceVertices: Uint32Array;
  /** Per vertex, the layer growing there (65535 = bare). */
  regions: Uint16Array;
}

export interface CurveArrays {
  points: Float32Array;
  offsets: Uint32Array;
  /** Surface normal at each curve's root. */
  rootNormals: Float32Array;
}

/** Render hairs packed for instanced drawing (see render_hairs.rs). */
export interface RenderHairArrays {
  count: number;
  bytesPerHair: number;
  /** The most a hair turns a guide's shape towards its own root normal, in degrees (the shader's cap). */
  maxTurnDeg: number;
  /** Scattered roots with no guide facing their way (across a fold), not drawn. */
  dropped: number;
  /** Layer l owns hairs layerStart[l] .. layerStart[l + 1]. */
  layerStart: Uint32Array;
  triangle: Uint32Array;
  /** Root barycentrics, 2 × unorm16 per hair. */
  uv: Uint16Array;
  /** Four layer-local guide indices per hair. */
  guides: Uint16Array;
  /** Four unorm16 weights per hair, summing to 65535. */
  weights: Uint16Array;
}

export interface MeshSummary {
  vertices: number;
  faces: number;
  triangles: number;
  quads: number;
  ngons: number;
}

let ready = false;

/**
 * Loads the wasm module. In a browser call it without arguments (the module
 * is fetched next to the glue); in Node pass the bytes of `tuft_wasm_bg.wasm`
 * (see `node.ts`).
 */
export async function initTuft(wasm?: BufferSource | WebAssembly.Module): Promise<void> {
  if (ready) return;
  if (wasm) initSync({ module: wasm });
  else await init();
  ready = true;
}

function requireReady(): void {
  if (!ready) throw new Error('tuft: the wasm core is not loaded; await initTuft() first');
}

/** Validates a polygon mesh given as flat arrays; throws an Error naming what is wrong. */
export function meshSummary(faceOffsets: Uint32Array, faceVertices: Uint32Array, positions: Float32Array): MeshSummary {
  requireReady();
  return JSON.parse(wasmMeshSummary(faceOffsets, faceVertices, positions)) as MeshSummary;
}

export interface KMeansResult {
  inertia: number;
  iterations: number;
  labels: Uint32Array;
}

/** k-means (greedy k-means++, Lloyd with scikit-learn's stopping rule) on `n × dim` points, row-major. */
export function kmeans(points: Float64Array, dim: number, k: number, seed = 0): KMeansResult {
  requireReady();
  const r = wasmKmeans(points, dim, k, seed);
  return { inertia: r[0], iterations: r[1], labels: Uint32Array.from(r.subarray(2)) };
}

export interface DemoOptions {
  /** Fraction of production scale in (0, 1]: 1 = 12,000 sim guides of 32 points. */
  size?: number;
  seed?: number;
  onProgress?: ProgressFn;
}

/** A split layer: the new groom, and where the split layer's curves went (`kept` stay in `layer`, `moved` are layer `layer + 1`; both in order). */
export interface LayerSplit {
  groom: Groom;
  layer: number;
  kept: Uint32Array;
  moved: Uint32Array;
}

/** A connected part of the scalp holding roots of a layer. */
export interface ScalpPart {
  part: number;
  /** The layer's curves rooted on it. */
  curves: number;
  faces: number;
}

/** A groom held by the wasm core. Call `dispose()` when done. */
export class Groom {
  /** The layers (kept in step by `renameLayer` and `setLayerScope`). */
  layers: LayerInfo[];
  #inner: WasmGroom | null;

  private constructor(inner: WasmGroom) {
    this.#inner = inner;
    this.layers = JSON.parse(inner.layersJson()) as LayerInfo[];
  }

  /** Renames a layer: not empty, not another layer's (a named error otherwise; nothing changes). */
  renameLayer(layer: number, name: string): void {
    this.#g.renameLayer(layer, name);
    this.layers = JSON.parse(this.#g.layersJson()) as LayerInfo[];
  }

  /** Puts a layer under a scope (imported grooms land every layer in `head`). */
  setLayerScope(layer: number, scope: Scope): void {
    this.#g.setLayerScope(layer, scope);
    this.layers = JSON.parse(this.#g.layersJson()) as LayerInfo[];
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
      const warnings = JSON.parse(loaded.warningsJson) as string[];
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

  /** Sets a layer's style guides (sim-guide indices) without a mover; build one afterwards. */
  setStyleGuides(layer: number, simGuides: Uint32Array): Uint32Array {
    return this.#g.setStyleGuides(layer, simGuides);
  }

  /**
   * Prefactors the hair style mover for the current style guides
   * (`selectStyleGuides` first). `method` "mover" is the surface-aware mover;
   * the kernel baselines are "kernel-world" (KB1), "kernel-rotated" (KB2),
   * "kernel-gated" (KB2 with a normal gate) and "kernel-shape" (KB3).
   */
  styleMover(options: { method?: MoverMethod; mode?: 'pre' | 'post'; onProgress?: ProgressFn } = {}): StyleMover {
    return new StyleMover(this.#g.styleMover(options.method ?? 'mover', options.mode ?? 'pre', options.onProgress));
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
    const p = Float64Array.of(
      view.width,
      view.height,
      brush.center[0],
      brush.center[1],
      brush.delta?.[0] ?? 0,
      brush.delta?.[1] ?? 0,
      brush.radius,
      brush.strength,
      brush.falloff ?? 0.5,
      brush.bend ?? 0,
      brush.ignoreRadius ? 1 : 0,
      brush.symmetry ? 1 : 0,
      brush.lieFlat ? 1 : 0,
      brush.stroke ?? 0,
    );
    const r = this.#g.brushStep(mover.wasm, layer, guides, brush.kind, Float64Array.from(view.viewProj), p);
    try {
      return { style: r.style, rows: r.rows };
    } finally {
      r.free();
    }
  }

  /** Scatters about `count` render hairs over the layers' density maps and binds them to sim guides. */
  renderHairs(count: number, seed = 1, onProgress?: ProgressFn): RenderHairArrays {
    const r = this.#g.renderHairs(count, seed, onProgress);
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
    return new GroomSimulation(this.#g.simulation(params ? simParamsArray(params) : new Float32Array(0)));
  }

  /**
   * A playback of Tuft's solver: `frames` frames of `motion` at `fps`
   * (frame 0 is the rest), seekable in any order with the same result.
   */
  playback(options: { motion: MotionName; fps?: number; frames?: number; params?: SimParams }): Playback {
    const fps = options.fps ?? 24;
    // Default: the motion and half a second for the hair to settle.
    const frames = options.frames ?? motionFrames(options.motion, fps);
    return new Playback(this, this.#g.playback(options.motion, fps, frames, options.params ? simParamsArray(options.params) : new Float32Array(0)));
  }

  /** A playback of the file's time samples (a simulation cache from another tool); throws when it has none. */
  cachePlayback(): Playback {
    return new Playback(this, this.#g.cachePlayback());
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

/** The demo's scalp motions. */
export type MotionName = 'still' | 'head-turn' | 'nod' | 'shake' | 'jump';
export const MOTIONS: readonly MotionName[] = ['still', 'head-turn', 'nod', 'shake', 'jump'];

/** Frames a playback of a demo motion has by default: its keys and half a second of settling. */
export function motionFrames(motion: MotionName, fps = 24): number {
  return Math.round(fps * (motionDuration(motion) + 0.5)) + 1;
}

/** Length of a demo motion in seconds (its keys; the hair settles after). */
export function motionDuration(motion: MotionName): number {
  requireReady();
  return wasmMotionDuration(motion);
}

/** Strand solver settings of a layer (see sim.rs). */
export interface SimParams {
  /** m/s². */
  gravity: [number, number, number];
  /** Velocity damping, 1/s. */
  damping: number;
  /** Pull towards the rest turn between segments, per 1/60 s, [0, 1]. */
  bend: number;
  /** Pull towards the rest shape in the root's frame (shape and twist), per 1/60 s, [0, 1]. */
  shape: number;
  /** Follow-the-leader velocity correction, [0, 1]. */
  ftlDamping: number;
  /** Distance kept from colliders and the scalp, metres. */
  margin: number;
}

function simParamsArray(p: SimParams): Float32Array {
  return Float32Array.from([...p.gravity, p.damping, p.bend, p.shape, p.ftlDamping, p.margin]);
}

/** The sim guides of a groom under a scalp motion. Call `dispose()` when done. */
export class GroomSimulation {
  #inner: WasmGroomSim | null;
  /** Groom layer index of each simulated layer. */
  readonly layers: Uint32Array;

  /** @internal Made by {@link Groom.simulation}. */
  constructor(inner: WasmGroomSim) {
    this.#inner = inner;
    this.layers = inner.layerIndices();
  }

  get #s(): WasmGroomSim {
    if (!this.#inner) throw new Error('tuft: this simulation has been disposed');
    return this.#inner;
  }

  /** One step of `dt` seconds to time `t` of `motion`. */
  step(motion: MotionName, t: number, dt: number): void {
    this.#s.step(motion, t, dt);
  }

  /** Back to rest. */
  reset(): void {
    this.#s.reset();
  }

  /** Points (xyz) of simulated layer `i` (groom layer `layers[i]`). */
  points(i: number): Float32Array {
    return this.#s.points(i);
  }

  setParams(i: number, p: SimParams): void {
    this.#s.setParams(i, simParamsArray(p));
  }

  /** Largest relative segment-length error over every layer. */
  maxLengthError(): number {
    return this.#s.maxLengthError();
  }

  dispose(): void {
    this.#inner?.free();
    this.#inner = null;
  }
}

/**
 * Frames of a groom's sim guides over time, from the solver or from the
 * file's time samples. Call `dispose()` when done.
 */
export class Playback {
  #inner: WasmPlayback | null;

  /** @internal Made by {@link Groom.playback} and {@link Groom.cachePlayback}. */
  constructor(
    readonly groom: Groom,
    inner: WasmPlayback,
  ) {
    this.#inner = inner;
  }

  get #p(): WasmPlayback {
    if (!this.#inner) throw new Error('tuft: this playback has been disposed');
    return this.#inner;
  }

  get frame(): number {
    return this.#p.frame;
  }
  get frameCount(): number {
    return this.#p.frameCount;
  }
  get fps(): number {
    return this.#p.fps;
  }
  /** Whether the frames are the file's (not Tuft's solver). */
  get isCache(): boolean {
    return this.#p.isCache;
  }
  /** Goes to `frame` (clamped to the range); returns the solver steps it took. */
  seek(frame: number): number {
    if (!Number.isInteger(frame) || frame < 0) throw new Error(`frame ${frame} is not a whole number ≥ 0`);
    return this.#p.seek(frame);
  }
  /** Sim guides of groom layer `layer` at this frame (xyz, the layer's layout). */
  points(layer: number): Float32Array {
    return this.#p.points(this.groom.wasm, layer);
  }
  /** The scalp's positions at this frame. */
  scalp(): Float32Array {
    return this.#p.scalp(this.groom.wasm);
  }
  /** The scalp's vertex normals at this frame. */
  scalpNormals(): Float32Array {
    return this.#p.scalpNormals(this.groom.wasm);
  }
  /** Root normals (xyz per curve) of groom layer `layer` at this frame. */
  rootNormals(layer: number): Float32Array {
    return this.#p.rootNormals(this.groom.wasm, layer);
  }
  /** Pre-simulation: the mover's output becomes the rest the solver runs from (back to frame 0). */
  setRest(mover: StyleMover): void {
    this.#p.setRest(mover.wasm);
  }
  /** Solver parameters of simulated layer `i`; back to frame 0. */
  setParams(i: number, p: SimParams): void {
    this.#p.setParams(i, simParamsArray(p));
  }
  /**
   * Post-simulation: the style guides track this frame's sim guides and the
   * sculpt rides on them; read the result with `mover.moved(layer)`.
   * Returns the sim guides the sculpt moved (0 for a pre-simulation mover).
   */
  applyTo(mover: StyleMover): number {
    return this.#p.applyTo(this.groom.wasm, mover.wasm);
  }
  dispose(): void {
    this.#inner?.free();
    this.#inner = null;
  }
}

export type CurveKind = 'renderHairs' | 'simGuides' | 'styleGuides';
const CURVE_KINDS: readonly CurveKind[] = ['renderHairs', 'simGuides', 'styleGuides'];

/** The camera and viewport of a pick. */
export interface PickView {
  /** World to clip space, column-major (three.js: `projectionMatrix × matrixWorldInverse`). */
  viewProj: ArrayLike<number>;
  /** Viewport size in the cursor's units (CSS pixels). */
  width: number;
  height: number;
}

/** Where to pick and what may be picked. */
export interface PickRequest {
  /** Cursor from the viewport's top-left corner. */
  x: number;
  y: number;
  /** Greatest distance from the cursor to a picked curve (default 8). */
  radius?: number;
  /** Whether the scalp hides what is behind it (default true). */
  scalpOccludes?: boolean;
  /** Per layer: whether each kind may be picked. */
  pickable: Record<CurveKind, boolean>[];
  /** Per layer: render hairs drawn (the level of detail's prefix). */
  hairsDrawn: ArrayLike<number>;
  /** Points per drawn render hair, 2..64 (default 16). */
  pointsPerHair?: number;
}

/** A picked curve: `index` is the style guide's place in its layer's list, or the render hair's index in its layer. */
export interface PickResult {
  kind: CurveKind;
  layer: number;
  index: number;
  /** Distance from the cursor, in the cursor's units. */
  distance: number;
  /** View depth at the picked point. */
  depth: number;
}

/** Work one pick did. */
export interface PickStats {
  segments: number;
  hairChunks: number;
  candidates: number;
  rays: number;
  /** Nothing covered the cursor, so the nearest curve within the radius was searched for. */
  searchedRadius: boolean;
}

/** The groom as drawn, for CPU picking (BVHs refitted after edits; see `pick.rs`). */
export class PickScene {
  #inner: WasmPickScene | null;

  /** @internal Made by {@link Groom.pickScene}. */
  constructor(inner: WasmPickScene) {
    this.#inner = inner;
  }

  get #s(): WasmPickScene {
    if (!this.#inner) throw new Error('tuft: this pick scene has been disposed');
    return this.#inner;
  }

  /** Every sim-guide point of a layer, as drawn. */
  setPoints(layer: number, points: Float32Array): void {
    this.#s.setPoints(layer, points);
  }
  /** Some sim guides of a layer: their rows and points (concatenated). */
  setRows(layer: number, rows: Uint32Array, points: Float32Array): void {
    this.#s.setRows(layer, rows, points);
  }
  /** Root normals of a layer's sim guides, as the render-hair shader reads them. */
  setRootNormals(layer: number, normals: Float32Array): void {
    this.#s.setRootNormals(layer, normals);
  }
  /** A layer's style guides as drawn: `count` curves, points in list order. */
  setStyle(layer: number, count: number, points: Float32Array): void {
    this.#s.setStyle(layer, count, points);
  }
  /** The scalp as drawn: positions and vertex normals. */
  setScalp(positions: Float32Array, normals: Float32Array): void {
    this.#s.setScalp(positions, normals);
  }

  /** Refits every BVH now (render hairs of `pointsPerHair` points), so the next pick pays no refit. */
  prepare(pointsPerHair = 16): void {
    this.#s.prepare(pointsPerHair);
  }

  #run(scan: boolean, view: PickView, req: PickRequest): { hit: PickResult | null; stats: PickStats } {
    const flags = new Uint8Array(req.pickable.length * 3);
    req.pickable.forEach((p, l) => CURVE_KINDS.forEach((k, i) => (flags[3 * l + i] = p[k] ? 1 : 0)));
    const args = [Float32Array.from(view.viewProj), view.width, view.height, req.x, req.y, req.radius ?? 8, req.scalpOccludes ?? true, flags, Uint32Array.from(req.hairsDrawn), req.pointsPerHair ?? 16] as const;
    const r = scan ? this.#s.pickScan(...args) : this.#s.pick(...args);
    const stats: PickStats = { segments: r[5], hairChunks: r[6], candidates: r[7], rays: r[8], searchedRadius: r[9] === 1 };
    const hit = r[0] < 0 ? null : { kind: CURVE_KINDS[r[0]], layer: r[1], index: r[2], distance: r[3], depth: r[4] };
    return { hit, stats };
  }

  /**
   * The curve under the cursor: the front-most pickable curve covering the
   * cursor's pixel, else the nearest within the radius; what the scalp
   * hides does not count.
   */
  pick(view: PickView, req: PickRequest): { hit: PickResult | null; stats: PickStats } {
    return this.#run(false, view, req);
  }
  /** The same pick by a scan of every drawn segment (the reference, for tests and benchmarks). */
  pickScan(view: PickView, req: PickRequest): { hit: PickResult | null; stats: PickStats } {
    return this.#run(true, view, req);
  }
  dispose(): void {
    this.#inner?.free();
    this.#inner = null;
  }
}

export type BrushKind = 'comb' | 'grow' | 'puff' | 'smooth' | 'rotate';

/** One screen-space brush step (pixels, y down, origin top left of the viewport). */
export interface BrushStep {
  kind: BrushKind;
  center: [number, number];
  /** Pointer movement of this step (comb, rotate). */
  delta?: [number, number];
  radius: number;
  /** In [0, 1]; for grow, negative shrinks. */
  strength: number;
  /** 0 hard edge … 1 smooth bell (default 0.5). */
  falloff?: number;
  /** Rotate: 0 rigid … 1 bend. */
  bend?: number;
  /** Full strength on every guide given (acting on a selection). */
  ignoreRadius?: boolean;
  /** Mirror the stroke across the creature's mid-plane x = 0. */
  symmetry?: boolean;
  /** Hair stopped by the scalp lies on it (default: it stays 1 % of its length above). */
  lieFlat?: boolean;
  /**
   * The stroke this step belongs to (a positive integer per stroke): grow
   * never more than doubles a guide within one stroke. `SculptSession`
   * numbers its strokes itself; 0 (the default) bounds each step alone.
   */
  stroke?: number;
  /**
   * Steps to apply here at once (1–16, default 1): a stroke of the brushes
   * that act where they are (grow, puff, smooth) sends one step per fixed
   * distance the pointer travels, so a fast drag does as much as a slow one.
   * `SculptSession.strokeStep` applies them; `Groom.brush` applies one.
   */
  repeat?: number;
}

/** The camera a stroke is seen through: world → clip matrix (column-major, as three.js) and the viewport size. */
export interface BrushView {
  viewProj: ArrayLike<number>;
  width: number;
  height: number;
}

export type MoverMethod = 'mover' | 'kernel-world' | 'kernel-rotated' | 'kernel-gated' | 'kernel-shape';

/** Carries sculpts of style guides to the sim guides. Call `dispose()` when done. */
export class StyleMover {
  #inner: WasmStyleMover | null;

  /** @internal Made by the core (Groom.styleMover, GroomDocument.read), not by hand. */
  constructor(inner: WasmStyleMover) {
    this.#inner = inner;
  }

  /** @internal The wasm handle (for Groom.setLayerStyleGuides). */
  get wasm(): WasmStyleMover {
    return this.#m;
  }

  get #m(): WasmStyleMover {
    if (!this.#inner) throw new Error('tuft: this style mover has been disposed');
    return this.#inner;
  }

  styleCount(layer: number): number {
    return this.#m.styleCount(layer);
  }
  /** Rest points (xyz) of style guide `g` of `layer`. */
  styleRest(layer: number, g: number): Float32Array {
    return this.#m.styleRest(layer, g);
  }
  /** Sets the sculpted points of a style guide; returns the sim guides whose result changes. */
  setSculpt(layer: number, g: number, points: Float32Array): Uint32Array {
    return this.#m.setSculpt(layer, g, points);
  }
  /** Sets several sculpts at once (points concatenated); each affected sim guide is refreshed once. */
  setSculpts(layer: number, guides: Uint32Array, points: Float32Array): Uint32Array {
    return this.#m.setSculpts(layer, guides, points);
  }
  /**
   * Sculpts every style guide of `layer` as `points` (a moved result in the
   * layer's curve layout, e.g. another mover's) has its source sim guide;
   * returns the sim guides changed. Carries a sculpt to new style guides.
   */
  sculptFrom(layer: number, points: Float32Array): Uint32Array {
    return this.#m.sculptFrom(layer, points);
  }
  /** Moves every sim guide of `layer`; returns their points (xyz, the layer's curve layout). */
  apply(layer: number): Float32Array {
    return this.#m.apply(layer);
  }
  /** Back to the rest pose after a playback (every layer moved again). */
  atRest(groom: Groom): void {
    this.#m.atRest(groom.wasm);
  }
  /** Moves only `rows` of `layer` (for a brush step); read the result with `moved`. */
  applyRows(layer: number, rows: Uint32Array): void {
    this.#m.applyRows(layer, rows);
  }
  moved(layer: number): Float32Array {
    return this.#m.moved(layer);
  }
  resetSculpt(layer: number): void {
    this.#m.resetSculpt(layer);
  }
  /** Sim-guide index of each style guide of `layer`. */
  styleSources(layer: number): Uint32Array {
    return this.#m.styleSources(layer);
  }
  pointsPerStyleGuide(layer: number): number {
    return this.#m.pointsPerStyleGuide(layer);
  }
  /** Current sculpts of style guides `guides` of `layer` (xyz, concatenated). */
  sculpts(layer: number, guides: Uint32Array): Float32Array {
    return this.#m.sculpts(layer, guides);
  }
  /** Last moved points of sim guides `rows` of `layer`, concatenated. */
  movedRows(layer: number, rows: Uint32Array): Float32Array {
    return this.#m.movedRows(layer, rows);
  }
  dispose(): void {
    this.#inner?.free();
    this.#inner = null;
  }
}

/** Encodings Tuft writes: text, binary crate, and a zip archive of a text layer. */
export type UsdEncoding = 'usda' | 'usdc' | 'usdz';

/** Every file format Tuft writes, named by its extension: USD, or Alembic (Unreal's groom convention). */
export type ExportFormat = UsdEncoding | 'abc';

export interface DocumentInfo {
  format: string;
  scalp: { vertices: number; faces: number } | null;
  layers: { name: string; scope: Scope; role: Role; curves: number; points: number }[];
  warnings: string[];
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
    return JSON.parse(this.wasm.infoJson()) as DocumentInfo;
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
      return { hairs: r.hairs, layers: r.layers, warnings: JSON.parse(r.warningsJson) as string[] };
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
