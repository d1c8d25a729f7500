/**
 * Messages between the UI thread and the core worker. `Protocol` maps each
 * request type to its body and its reply: `CoreClient` can only ask for a
 * request's own reply, and the worker's handler table must return it.
 */
import type { BrushStep, BrushView, CurveArrays, LayerInfo, MotionName, MoverMethod, MoverWeights, RegenerateMade, RegenerateParts, Scope, PickRequest, PickResult, PickStats, PickView, RenderHairArrays, ScalpArrays, ExportFormat, ScalpPart } from '../core/tuft.js';
import type { Change, SessionNote, SessionShot, StyleState } from '../core/session.js';
import type { Ease } from '../core/tuft.js';
import type { SplitRecord } from '../core/workbench.js';
import type { CompareResult, SideSpec } from '../core/compare.js';
import type { Share } from '../core/shares.js';

export interface DemoBody {
  size: number;
  seed: number;
  renderHairs: number;
  stylePercent: number;
  /** This worker's part of the render hairs where a pool shares them (absent: all of them). */
  share?: Share;
}

export type { ExportFormat };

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

/** A groom file to open (or only check: `check`), with optionally its scalp. */
export interface OpenBody {
  groom: FileBytes;
  /** A separate scalp: a mesh file, or a mesh already turned into arrays. */
  scalp?: FileBytes | { name: string; mesh: MeshArrays };
  seed: number;
  renderHairs: number;
  /** Style guides to pick where the file has none. */
  stylePercent: number;
  /** This worker's part of the render hairs where a pool shares them (absent: all of them). */
  share?: Share;
}

/** Where a pool's other workers get the groom whose render hairs they share: the demo, or the same files. */
export type GroomSource = { kind: 'demo'; demo: DemoBody } | { kind: 'files'; files: OpenBody };

/** What a held (checked, not yet shown) groom holds. */
export interface CheckedGroom {
  source: string;
  layers: number;
  curves: number;
}


/** Style guides to brush: source sim guides per layer. */
export interface StrokeTargets {
  layer: number;
  sources: Uint32Array;
}

/** Edits of the sculpting session; each answers with a `change`. */
/** Edits of the emotes: save the sculpt on show as one (undoable; its weight becomes 1, the others' 0), delete one, or set weights (`commit: false` while a slider drags, `true` on release: one undo entry). */
export type EmoteOp =
  | { op: 'saveEmote'; name: string }
  | { op: 'removeEmote'; name: string }
  | { op: 'renameEmote'; name: string; to: string }
  | { op: 'duplicateEmote'; name: string }
  | { op: 'setEmoteWeights'; weights: Record<string, number>; commit: boolean };

/** Edits of the shots (each undoable but `setActiveShot`, which chooses what the timeline plays). */
export type ShotOp =
  | { op: 'addShot'; shot: Omit<SessionShot, 'keys'> }
  | { op: 'setShot'; name: string; to: Partial<Omit<SessionShot, 'keys'>> }
  | { op: 'duplicateShot'; name: string }
  | { op: 'removeShot'; name: string }
  | { op: 'setActiveShot'; name: string | null }
  /** Keys `weights` (default: every emote's weight on show) on `shot` at `frame`. */
  | { op: 'keyShot'; shot: string; frame: number; weights?: Record<string, number>; ease?: Ease }
  | { op: 'deleteKey'; shot: string; frame: number };

export type EditOp =
  | { op: 'strokeBegin'; label: string }
  | { op: 'strokeStep'; targets: StrokeTargets[]; brush: BrushStep; view: BrushView }
  | { op: 'strokeEnd' }
  | { op: 'undo' }
  | { op: 'redo' }
  /** `made`: the new style guides and mover weights a worker pool made (`regenerateShare`); else made here. */
  | { op: 'regenerate'; percent: number; seed: number; made?: RegenerateMade }
  /** What a regenerate would keep of the sculpt (`carry` in the reply); nothing changes yet. */
  | { op: 'previewRegenerate'; percent: number; seed: number; made?: RegenerateMade }
  | { op: 'cancelRegenerate' }
  /** Renames a layer or moves it to another scope (undoable). */
  | { op: 'setLayer'; layer: number; name?: string; scope?: Scope }
  /**
   * Splits sim guides of a layer off to a new layer `name` right after it: the given `curves`, or
   * every one rooted on scalp part `part` (undoable; the reply carries the new groom).
   */
  | { op: 'splitLayer'; layer: number; curves?: number[]; part?: number; name: string }
  /** The connected scalp parts holding roots of a layer (`parts` in the reply). */
  | { op: 'layerParts'; layer: number }
  | { op: 'addStyleGuides'; layer: number; sims: number[] }
  | { op: 'removeStyleGuides'; layer: number; sims: number[] }
  | { op: 'resetSculpt'; layers?: number[] }
  | { op: 'setMethod'; method: MoverMethod; mode: 'pre' | 'post' }
  | EmoteOp
  | ShotOp
  /** Pins a review note, or deletes one (undoable). */
  | { op: 'addNote'; note: SessionNote }
  | { op: 'removeNote'; note: string }
  /** Loads a session state; `splits` first makes the groom the one they make from the groom as loaded. */
  | { op: 'load'; state: StyleState; label?: string; splits?: SplitRecord[] }
  | { op: 'state' };


/** Where playback frames come from: Tuft's solver under a named motion, or the file's time samples. */
export type PlaybackSource = { kind: 'sim'; motion: MotionName; fps: number; frames?: number } | { kind: 'cache' };

/** Playback of the sim guides over time (timeline): start, or go to a frame (`stopPlayback` ends it). */
export type PlaybackOp = { op: 'start'; source: PlaybackSource } | { op: 'seek'; frame: number };

/**
 * The session a pool's kept worker plays its part of a playback from (`keepSession`): the main
 * worker's state, method and mode, and the mover's surface weights when the kept worker's set-up
 * is of other style guides (null until it says so).
 */
export interface KeptSession {
  state: StyleState;
  method: MoverMethod;
  mode: 'pre' | 'post';
  weights: MoverWeights[] | null;
  /** The groom on show's layers: a kept groom of others (a layer split) refuses the session. */
  layers: SimKey;
}

/** A groom's layers as a shared playback's parts name them (their curves and roles decide who plays which). */
export type SimKey = { curves: number; role: string }[];

/** A kept worker's part of a playback frame: the layers it plays, as {@link FrameReply} has them. */
export interface FramePart {
  frame: number;
  steps: number;
  ms: number;
  layers: FrameReply['layers'];
  /** Post-simulation: the sim guides of its styled layers before styling (the main worker styles them before an edit; an unstyled layer's `points` are its own). */
  sim: FrameSim;
}

/** Sim layers' guides at a frame as the solver (or the file) has them, before any styling. */
export type FrameSim = { layer: number; points: Float32Array }[];

/**
 * Frame `frame` of shot `shot`: the keys' blend posed, on the shot's motion when it has one (a
 * `frame` to draw), else at rest (a `change` to draw).
 */
export interface ShotFrameReply {
  frame?: FrameReply;
  change?: Change;
  history: HistoryInfo;
  /** Core time in ms (posing, solver and styling). */
  ms: number;
}

/** Two sides to compare (see core/compare.ts) and how many of the most displaced guides to list. */
export interface CompareBody {
  a: SideSpec;
  b: SideSpec;
  largest?: number;
}

/** A comparison: the core's figures and maps, and each side's sim guides (per groom layer; null: not a sim layer). */
export interface CompareReply {
  result: CompareResult;
  a: (Float32Array | null)[];
  b: (Float32Array | null)[];
  /** Core time in ms (both sides evaluated and compared). */
  ms: number;
}

/** The curve under the cursor, picked on the CPU by the core (BVHs of what is drawn). */
export interface PickBody {
  view: PickView;
  request: PickRequest;
}

export interface PickReply {
  hit: PickResult | null;
  stats: PickStats;
  /** Core time in the worker, ms (refit + pick). */
  ms: number;
}


/** One frame of a playback as the viewport draws it. */
export interface FrameReply {
  frame: number;
  frameCount: number;
  fps: number;
  isCache: boolean;
  /** Solver steps this request took (0 for a cache). */
  steps: number;
  /** Core time in ms (solver + styling). */
  ms: number;
  /** The scalp's positions and vertex normals at this frame. */
  scalp: Float32Array;
  scalpNormals: Float32Array;
  /** Every sim layer's guides as drawn (the simulation; post-simulation: with the sculpt on it), their root normals, and its style guides. */
  layers: { layer: number; points: Float32Array; rootNormals: Float32Array; styleSources: Uint32Array; stylePoints: Float32Array }[];
  /** How many requests that may change the session the worker had taken when it made the frame (a shared playback's kept workers must play from the same). */
  revision: number;
  /** The workers that made the frame (1: the main worker alone; more: its layers shared with kept workers). */
  workers: number;
}

/** The undo history as the UI shows it. */
export interface HistoryInfo {
  canUndo: boolean;
  canRedo: boolean;
  undoLabel: string | null;
  redoLabel: string | null;
  length: number;
  revision: number;
  method: MoverMethod;
  mode: 'pre' | 'post';
  /** The emotes and their weights in the sculpt on show. */
  emotes: { name: string; weight: number }[];
  /** The shots and the one the timeline plays. */
  shots: SessionShot[];
  shot: string | null;
  /** The review notes. */
  notes: SessionNote[];
}

export interface EditReply {
  change: Change;
  history: HistoryInfo;
  /** Only for `state`. */
  state?: StyleState;
  /** Only for `state`: the layer splits from the groom as loaded to the one on show. */
  splits?: SplitRecord[];
  /** Only for `layerParts`. */
  parts?: ScalpPart[];
  /** After a layer split, or its undo or redo: the groom on show now (the viewport reloads it, keeping the view). */
  groom?: GroomPayload;
  /** Only for `splitLayer`: style guides added on each side (kept layer, new layer) to keep the sculpted shape. */
  added?: number[];
  /** Only for `previewRegenerate`: per sculpted layer, the farthest a sim guide's point would move, in % of its length. */
  carry?: { layer: number; worstPercent: number }[];
  /** Every layer's name and scope after the edit (a rename, a rescope, or their undo). */
  layers: { name: string; scope: Scope }[];
  /** Core time of the edit in ms. */
  ms: number;
}

export interface GroomPayload {
  /** What was loaded: "demo creature" or the file names. */
  source: string;
  layers: LayerInfo[];
  scalp: ScalpArrays;
  curves: CurveArrays[];
  styleGuides: Uint32Array[];
  /** Per layer, the current sculpt of each style guide (concatenated, `styleGuides` order). */
  stylePoints: Float32Array[];
  renderHairs: RenderHairArrays;
  history: HistoryInfo;
  warnings: string[];
  timings: { generateMs: number; renderHairsMs: number };
  /** The file's animation: frames and rate (0 frames when still). */
  animation: { frames: number; fps: number };
  /** Frames of each demo motion's playback at 24 fps (what the timeline's End shows before the first Play). */
  motionFrames: Record<string, number>;
}

/** A groom's layers as a pool's parts name them: parts of one regenerate must be of the same groom. */
export type LayerKey = { name: string; curves: number }[];

/** Every request: its body (what is sent besides `type` and `id`) and the reply it gets. */
export interface Protocol {
  /** Generates the demo creature and shows it. */
  demo: { body: DemoBody; reply: GroomPayload };
  /** Reads a groom file (and its scalp), binds the roots and shows it. */
  open: { body: OpenBody; reply: GroomPayload };
  /**
   * Reads and binds as `open`, but keeps the result in the worker and says what it holds; `commit`
   * then shows it (the groom on show is untouched until then), `discard` drops it. Lets the UI ask
   * before replacing work, once it knows the file opens.
   */
  check: { body: OpenBody; reply: CheckedGroom };
  commit: { body: { share?: Share }; reply: GroomPayload };
  discard: { body: Record<never, never>; reply: null };
  /** The groom on show as file bytes. */
  export: { body: { encoding: ExportFormat }; reply: FileBytes };
  /** An edit of the sculpting session. */
  edit: { body: EditOp; reply: EditReply };
  /** Starts a playback or goes to a frame; a start with `share` plays only that part's sim layers (the rest are kept workers'). */
  playback: { body: PlaybackOp & { share?: Share }; reply: FrameReply };
  /** The session on show as a kept worker plays from it (with the mover's surface weights if `weights`), and its revision. */
  keptSession: { body: { weights: boolean }; reply: KeptSession & { revision: number } };
  /** The kept workers' layers of the frame on show (a shared playback's): the pick scene follows them too. */
  frameParts: { body: { layers: FrameReply['layers']; sim: FrameSim }; reply: null };
  /**
   * A pool's kept worker: its session becomes `body`'s (on the groom it kept). `ready` false: its
   * set-up is of other style guides and `weights` was null (send them). Throws for another groom's layers.
   */
  keepSession: { body: KeptSession; reply: { ready: boolean } };
  /** A pool's kept worker: part `share` of a playback (start, seek or stop: null), from the session `keepSession` gave. */
  playbackPart: { body: { op: PlaybackOp | { op: 'stop' }; share: Share }; reply: FramePart | null };
  /** Ends the playback: back to the rest pose, every layer to redraw. */
  stopPlayback: { body: Record<never, never>; reply: EditReply };
  /** Shows a frame of a shot (its keyed emote weights, on its motion). */
  shotFrame: { body: { shot: string; frame: number }; reply: ShotFrameReply };
  pick: { body: PickBody; reply: PickReply };
  /**
   * A pool's other worker: part `share` of the render hairs of the groom `source` makes (which it
   * then drops). The worker showing the groom made part 0; `adoptHairs` hands it the parts joined.
   */
  renderHairsShare: { body: { source: GroomSource; share: Share; keep?: boolean }; reply: RenderHairArrays };
  /**
   * A pool's other worker, after `renderHairsShare` with `keep`: part `share` of the style mover's
   * set-up for the groom it kept, with the style guides the main worker chose (its surface weights;
   * the groom is dropped after, unless `keep`: then it stays for `regenerateShare`). The other workers share the set-up among themselves (the main
   * worker indexes the pick scene meanwhile); `adoptMover` hands it their parts.
   */
  moverShare: { body: { share: Share; styleGuides: Uint32Array[]; keep?: boolean }; reply: MoverWeights[] };
  /**
   * Part `share` of a regenerate at `percent` % (a pool's: the worker showing the groom makes part 0
   * on it, the others on the groom they kept): the style guides k-means picks on the layers the part
   * owns and, for `method` "mover", their surface weights. Changes nothing. The reply names the
   * groom's layers and the method the part used (the worker showing the groom: its session's).
   */
  regenerateShare: { body: { percent: number; seed: number; method: MoverMethod; share: Share }; reply: RegenerateParts & { method: MoverMethod; layers: LayerKey } };
  /**
   * The other workers' parts of the mover's set-up of the groom just shown with a `share`: its
   * session is made from them (layers without weights, where a part failed, are set up here).
   * Requests that come before it wait for it. Replies with the layers the other parts set up and
   * the time the session's set-up took here.
   */
  adoptMover: { body: { weights: MoverWeights[] }; reply: { layers: number; ms: number } };
  /**
   * The render hairs of the groom just shown with a `share`, joined from every part: its pick scene
   * is indexed from them. `null`: a part failed, and this worker makes them all (`hairs` in the reply).
   */
  adoptHairs: { body: { hairs: RenderHairArrays | null }; reply: { hairs: RenderHairArrays | null } };
  /** Compares two sides (methods, sessions, shot frames) of the groom on show at rest. */
  compare: { body: CompareBody; reply: CompareReply };
}

export type RequestType = keyof Protocol;

/** Request types that leave the session on show as it is. */
const LEAVES_SESSION: ReadonlySet<RequestType> = new Set(['playback', 'pick', 'frameParts', 'keptSession', 'export', 'compare', 'regenerateShare', 'playbackPart', 'keepSession']);

/**
 * Whether a request leaves the session on show as it is (every other one may change it): a
 * playback shared with kept workers brings them the session again after any other. Reading the
 * state (autosave, a session file) is one.
 */
export function leavesSession(type: RequestType, body: unknown): boolean {
  return LEAVES_SESSION.has(type) || (type === 'edit' && (body as EditOp).op === 'state');
}
export type ReplyOf<K extends RequestType> = Protocol[K]['reply'];
/** A request as posted to the worker (one type per member of `Protocol`). */
export type WorkerRequest<K extends RequestType = RequestType> = K extends RequestType ? Protocol[K]['body'] & { type: K; id: number } : never;

export type WorkerResponse =
  | { type: 'progress'; id: number; stage: string; fraction: number }
  /** Not an answer to a request (id 0): what the user should know about the groom on show. */
  | { type: 'notice'; id: 0; message: string }
  | { type: 'reply'; id: number; reply: ReplyOf<RequestType> }
  | { type: 'error'; id: number; message: string };

/** A worker handler's answer: the reply (its buffers transferred), and what to do once it is posted. */
export interface Answer<R> {
  reply: R;
  transfer?: Transferable[];
  after?: () => void;
}

/** Every typed-array buffer of some mover weights, for a zero-copy transfer. */
export function weightTransferables(w: MoverWeights[]): ArrayBuffer[] {
  return w.flatMap((x) => [x.style, x.offsets, x.indices, x.real, x.complex, x.identity, x.report].map((a) => a.buffer as ArrayBuffer));
}

/** Every typed-array buffer in a payload, for a zero-copy transfer. */
export function transferables(g: GroomPayload): ArrayBuffer[] {
  const out: ArrayBuffer[] = [];
  const add = (a: ArrayBufferView) => out.push(a.buffer as ArrayBuffer);
  Object.values(g.scalp).forEach(add);
  g.curves.forEach((c) => Object.values(c).forEach(add));
  g.styleGuides.forEach(add);
  g.stylePoints.forEach(add);
  out.push(...hairTransferables(g.renderHairs));
  return out;
}

/** The typed-array buffers of render hairs, for a zero-copy transfer. */
export function hairTransferables(r: RenderHairArrays): ArrayBuffer[] {
  return [r.layerStart, r.triangle, r.uv, r.guides, r.weights].map((a) => a.buffer as ArrayBuffer);
}

/** Render hairs with buffers of their own (one copy can be transferred while the other is kept). */
export function copyHairs(r: RenderHairArrays): RenderHairArrays {
  return { ...r, layerStart: r.layerStart.slice(), triangle: r.triangle.slice(), uv: r.uv.slice(), guides: r.guides.slice(), weights: r.weights.slice() };
}

/** Every typed-array buffer of a change, for a zero-copy transfer. */
export function changeTransferables(c: Change): ArrayBuffer[] {
  const set = new Set<ArrayBuffer>();
  for (const l of c.layers) for (const a of [l.rows, l.points, l.styleSources, l.stylePoints]) set.add(a.buffer as ArrayBuffer);
  return [...set];
}

/** Every typed-array buffer of a comparison, for a zero-copy transfer. */
export function compareTransferables(c: CompareReply): ArrayBuffer[] {
  const set = new Set<ArrayBuffer>([c.result.scalp.buffer as ArrayBuffer]);
  for (const a of [...c.result.perGuide, ...c.a, ...c.b]) if (a) set.add(a.buffer as ArrayBuffer);
  return [...set];
}

/** Every typed-array buffer of a frame, for a zero-copy transfer. */
export function frameTransferables(f: Pick<FrameReply, 'layers'> & Partial<Pick<FrameReply, 'scalp' | 'scalpNormals'>>): ArrayBuffer[] {
  const set = new Set<ArrayBuffer>();
  if (f.scalp) set.add(f.scalp.buffer as ArrayBuffer);
  if (f.scalpNormals) set.add(f.scalpNormals.buffer as ArrayBuffer);
  for (const l of f.layers) for (const a of [l.points, l.rootNormals, l.styleSources, l.stylePoints]) set.add(a.buffer as ArrayBuffer);
  return [...set];
}

/** Frame layers in buffers of their own (a copy to hand on while the originals are drawn). */
export function copyFrameLayers(layers: FrameReply['layers']): FrameReply['layers'] {
  return layers.map((l) => ({ layer: l.layer, points: l.points.slice(), rootNormals: l.rootNormals.slice(), styleSources: l.styleSources.slice(), stylePoints: l.stylePoints.slice() }));
}
