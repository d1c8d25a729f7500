/** Plain data the facade takes and gives: scopes and roles, the arrays a groom is drawn from, pick, brush, motion and file options. */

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
  /** Display colour, linear RGB in [0, 1]; the strands' root colour where the file gives colours. */
  color: [number, number, number];
  /** The strands' tip colour where the file gives colours (USD `primvars:displayColor`). */
  tipColor?: [number, number, number];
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

/**
 * One layer's surface weights for the hair style mover: what its set-up solves for, made in one
 * worker of a pool ({@link Groom.moverWeights}) and handed to the worker that sculpts
 * ({@link Groom.styleMover}'s `weights`), where the mover is the same bits as one set up there.
 */
/**
 * Some layers' part of a regenerate (a worker pool's, {@link Groom.regenerateShare}): the style guides
 * k-means picked on them, and their mover's surface weights.
 */
export interface RegenerateParts {
  styleGuides: { layer: number; sources: Uint32Array }[];
  weights: MoverWeights[];
}

/**
 * A regenerate's whole-groom work made by a worker pool (every part's {@link RegenerateParts}
 * joined): every layer's new style guides, in layer order, and the mover weights of the layers
 * whose set-up was made (the others are set up where the session is).
 */
export interface RegenerateMade {
  styleGuides: Uint32Array[];
  weights: MoverWeights[];
}

export interface MoverWeights {
  layer: number;
  /** The style guides (sim-guide indices) they were made for. */
  style: Uint32Array;
  /** Row offsets over the layer's sim roots (sim roots + 1). */
  offsets: Uint32Array;
  /** Each influence's style guide (an index into `style`). */
  indices: Uint32Array;
  /** Each influence's real weight. */
  real: Float64Array;
  /** Each influence's complex weight, (re, im) pairs. */
  complex: Float64Array;
  /** 1 for each sim root without any influence. */
  identity: Uint8Array;
  /** The domain's vertices, faces, inserted vertices, edge splits, merged duplicates and identity roots. */
  report: Float64Array;
}

export interface MeshSummary {
  vertices: number;
  faces: number;
  triangles: number;
  quads: number;
  ngons: number;
}

export interface KMeansResult {
  inertia: number;
  iterations: number;
  labels: Uint32Array;
}

export interface DemoOptions {
  /** Fraction of production scale in (0, 1]: 1 = 12,000 sim guides of 32 points. */
  size?: number;
  seed?: number;
  onProgress?: ProgressFn;
}

/** A connected part of the scalp holding roots of a layer. */
export interface ScalpPart {
  part: number;
  /** The layer's curves rooted on it. */
  curves: number;
  faces: number;
}

/** What a groom's memo of surface weights holds ({@link Groom.weightsMemo}). */
export interface WeightsMemoInfo {
  bytes: number;
  /** Layers' weights kept. */
  layers: number;
  /** Layers' set-ups it spared since the groom was made. */
  hits: number;
}

/** The demo's scalp motions. */
export type MotionName = 'still' | 'head-turn' | 'nod' | 'shake' | 'jump';

export const MOTIONS: readonly MotionName[] = ['still', 'head-turn', 'nod', 'shake', 'jump'];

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

export type CurveKind = 'renderHairs' | 'simGuides' | 'styleGuides';

export const CURVE_KINDS: readonly CurveKind[] = ['renderHairs', 'simGuides', 'styleGuides'];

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
   * A step of a stroke still being dragged: the sim guides get only the brushed style guides'
   * change, equal to the full refresh up to rounding, until `StyleMover.settle` (the stroke's end)
   * makes them exact. `SculptSession` sets it within a stroke and settles at `endStroke`.
   */
  drag?: boolean;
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

/** Every method the core's mover offers: the hair style mover and the four kernel baselines. */
export const MOVER_METHODS: readonly MoverMethod[] = ['mover', 'kernel-world', 'kernel-rotated', 'kernel-gated', 'kernel-shape'];

/** What a method is called in menus and labels. */
export const METHOD_LABELS: Record<MoverMethod, string> = {
  mover: 'Hair style mover',
  'kernel-world': 'Kernel, world offsets (KB1)',
  'kernel-rotated': 'Kernel, rotated offsets (KB2)',
  'kernel-gated': 'Kernel, rotated and gated (KB3)',
  'kernel-shape': 'Kernel, shape (KB4)',
};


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

/** How emote weights go from a key to the next: straight, or easing out of one key and into the next. */
export type Ease = 'linear' | 'smooth';

/** What moves underneath a shot: nothing, one of the demo motions (Tuft's solver simulates it), or the file's time samples. */
export type ShotMotion = 'none' | MotionName | 'file';

/** An emote (a named sculpt): the sim layers it sculpts and how many style guides it holds. */
export interface EmoteInfo {
  name: string;
  layers: string[];
  styleGuides: number;
}

/** A key of a shot: at `frame`, these emote weights (an emote not named weighs 0 there). */
export interface ShotKey {
  frame: number;
  weights: Record<string, number>;
  ease: Ease;
}

/** A shot: its frames, mode, motion, style-guide set (the rig's, or on-demand by percent and seed) and keys. */
export interface ShotInfo {
  name: string;
  frames: [number, number];
  mode: 'pre' | 'post';
  motion: ShotMotion;
  styleGuides: 'rig' | { percent: number; seed: number };
  keys: ShotKey[];
}

