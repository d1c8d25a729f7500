/**
 * The app's public surface: its options, state, events and the `TuftApi`
 * that `window.tuft`, `<tuft-picker>` and the postMessage bridge expose.
 */
import type { BrushKind, BrushStep, CurveKind, Ease, ExportFormat, LayerInfo, MoverMethod, Scope, ShotMotion } from '../core/tuft.js';
import type { SessionNote, SessionShot } from '../core/session.js';
import type { CurveRef, SelectMode, Toggle } from '../picker/PickerModel.js';
import type { Tool } from '../sculpt/PointerTool.js';
import type { StatsValues } from '../ui/StatsReadout.js';
import type { TimelineSource, TimelineState } from '../ui/Timeline.js';
import type { FileBytes, HistoryInfo } from '../worker/protocol.js';
import { shareFragment } from '../persist/share.js';
import type { CompareOptions, CompareSummary } from './ComparePanel.js';
import type { Look } from '../viewport/Viewport.js';

export type { Look, Background } from '../viewport/Viewport.js';
export type { LightPreset } from '../viewport/RenderHairMaterial.js';

export type { CompareOptions, CompareSideInput, CompareSummary } from './ComparePanel.js';

export interface AppOptions {
  /** Fraction of the production-size demo (1 = 12,000 sim guides). */
  size: number;
  seed: number;
  /** Render hairs to scatter. */
  renderHairs: number;
  /** Fraction of render hairs drawn. */
  lod: number;
  pointsPerHair: number;
  stylePercent: number;
  /** Restore the autosave on start (`?restore=0` turns it off). */
  restore: boolean;
  /** Write an autosave after every edit (IndexedDB). */
  autosave: boolean;
  /** Ask before the page is left with edits not exported. */
  confirmLeave: boolean;
  /** Open this groom (and scalp) URL instead of the demo creature. */
  groomUrl?: string;
  scalpUrl?: string;
  /** A share link's state (the `#tuft=` fragment's value), opened on the first groom. */
  share?: string;
  /** A session file to open on the first groom (a share link too large for its URL). */
  sessionSrc?: string;
  /** Initial visibility per kind (the rest keep their defaults). */
  visible?: Partial<Record<DrawableKind, boolean>>;
  /** Where the sample grooms are (File → Open sample), relative to the page; absent: none are offered. */
  samplesUrl?: string;
  /** Which panels show (all by default); a viewport-only embed turns them off. */
  panels?: Partial<Record<PanelName, boolean>>;
  /**
   * Workers that share whole-groom work (`?workers=N`); absent: the Performance setting the user
   * chose last, else one per core (`navigator.hardwareConcurrency`).
   */
  workers?: number;
}

export type PanelName = 'picker' | 'tools' | 'settings' | 'stats' | 'timeline';

/** Where the app sends its DOM events and listens for keyboard shortcuts. */
export interface AppEnvironment {
  /** Receives `tuft-ready`, `tuft-selection-change`, `tuft-sculpt-change` and `tuft-error` (CustomEvents). */
  events?: EventTarget;
  /** Where Ctrl+Z and friends listen: the page for the standalone app, the element when embedded. */
  keys?: EventTarget;
  /**
   * Whether the pool's other workers keep the groom after a load, for the whole-groom work of a
   * regenerate: the standalone app's do; an embedded picker's do not (a dashboard's many pickers
   * would each hold an idle wasm instance for an edit they rarely make).
   */
  keepPool?: boolean;
}

/** The events an app dispatches, with their `detail`. */
export interface TuftEventMap {
  'tuft-ready': { source: string; layers: LayerInfo[] };
  'tuft-selection-change': { selection: CurveRef[] };
  'tuft-sculpt-change': { label: string; revision: number; layers: number[]; canUndo: boolean; canRedo: boolean };
  'tuft-error': { message: string };
}

export function readOptions(q: URLSearchParams, hash = ''): AppOptions {
  const num = (k: string, d: number) => {
    const v = q.get(k);
    const x = v === null ? NaN : Number(v);
    return Number.isFinite(x) ? x : d;
  };
  const size = Math.min(1, Math.max(1e-4, num('size', 1)));
  const renderHairs = Math.max(0, Math.round(num('hairs', 2_000_000 * size)));
  return {
    size,
    seed: Math.max(0, Math.round(num('seed', 2022))),
    renderHairs,
    lod: Math.min(1, Math.max(0, num('lod', Math.min(1, 500_000 / Math.max(1, renderHairs))))),
    pointsPerHair: Math.min(64, Math.max(2, Math.round(num('points', 16)))),
    stylePercent: Math.min(100, Math.max(0.01, num('style', 5))),
    restore: q.get('restore') !== '0',
    autosave: true,
    confirmLeave: true,
    samplesUrl: 'samples/',
    ...(q.get('groom') ? { groomUrl: q.get('groom')! } : {}),
    ...(q.get('scalp') ? { scalpUrl: q.get('scalp')! } : {}),
    ...(q.get('session-src') ? { sessionSrc: q.get('session-src')! } : {}),
    ...(q.get('workers') ? { workers: num('workers', 1) } : {}),
    ...(shareFragment(hash) ? { share: shareFragment(hash)! } : {}),
  };
}

export type DrawableKind = 'scalp' | 'renderHairs' | 'simGuides' | 'styleGuides';

export interface BrushSettings {
  /** Pixels. */
  radius: number;
  strength: number;
  falloff: number;
  /** Rotate/bend: 0 rigid … 1 bend. */
  bend: number;
  /** Grow/shrink: shrink instead of grow (ctrl inverts while stroking). */
  shrink: boolean;
  symmetry: boolean;
}

export interface AppState {
  loaded: boolean;
  /** What is on show: "demo creature" or the opened file names. */
  source: string;
  /** Warnings from reading and binding the groom. */
  warnings: string[];
  layers: LayerInfo[];
  /** Per kind, whether it is shown in every scope (the Display panel's master switches). */
  visible: Record<DrawableKind, boolean>;
  picker: { scopes: Record<Scope, Record<CurveKind, Toggle>>; layers: Record<CurveKind, Toggle>[]; isolated: Scope | null };
  selection: CurveRef[];
  /** Per layer, the style guides (source sim guides). */
  styleGuides: number[][];
  tool: Tool;
  brush: BrushSettings;
  history: HistoryInfo | null;
  /** Edits not yet exported (as a session file or USD). */
  unsaved: boolean;
  lod: { fraction: number; pointsPerHair: number };
  /** The light rig and background. */
  look: Look;
  stats: StatsValues;
  timings: {
    generateMs: number;
    /** Scattering and binding the render hairs in the worker that shows the groom: with a pool of workers, its own share of the layers. */
    renderHairsMs: number;
    /** The last pick (click): round trip to the core worker; and the core's own time in it. */
    pickMs?: number;
    pickCoreMs?: number;
    /** The last brush step: core time in the worker, and pointer-to-frame time. */
    brushCoreMs?: number;
    brushFrameMs?: number;
  } | null;
  error: string | null;
  /** Every progress report shown while loading, in order. */
  progress: { stage: string; fraction: number }[];
  /** A notice such as "restored the autosave". */
  notice: string | null;
  /** The scope highlighted in the viewport (hovering the silhouette or a scope row). */
  highlightedScope: Scope | null;
  /** Workers that share whole-groom work from the next load (the Performance setting). */
  workers: number;
  /** What the pool made of the groom on show: its workers, and the layers whose mover set-up other workers made (null: one worker). */
  pool: { workers: number; moverLayers: number } | null;
  /**
   * The last regenerate (null: none yet): the workers that made its style guides and set-up, its time
   * to the reply, the time the pool's parts took (0 on one worker) and the edit's core time, in ms.
   */
  regenerate: { workers: number; ms: number; partsMs: number; editMs: number } | null;
  /** The last playback frame: the workers that made it (1: the main worker alone), the sim layers each played and the core time each took (ms), the main worker's first. */
  playback: { workers: number; layers: number[][]; ms: number[] } | null;
}

/** One recorded brush step, as sent to the core (to replay it elsewhere). */
export interface StrokeRecord {
  targets: { layer: number; sources: number[] }[];
  brush: BrushStep;
  view: { viewProj: number[]; width: number; height: number };
  /** Core time of the step in the worker, and pointer-to-frame time (filled in when it lands). */
  coreMs?: number;
  frameMs?: number;
}

/** The automation API on `window.tuft`. */
export interface TuftApi {
  /** Resolves when the groom is shown (rejects if loading failed). */
  ready: Promise<void>;
  state(): AppState;
  /** Shows or hides a kind in every scope (or the scalp). */
  setVisible(kind: DrawableKind, visible: boolean): Promise<void>;
  setScopeToggle(scope: Scope, kind: CurveKind, what: keyof Toggle, on: boolean): Promise<void>;
  setLayerToggle(layer: number, kind: CurveKind, what: keyof Toggle, on: boolean): Promise<void>;
  /** Shows only one scope (null restores). */
  isolate(scope: Scope | null): Promise<void>;
  setLod(lod: { fraction?: number; pointsPerHair?: number }): Promise<void>;
  /**
   * The interactive level of detail: while a stroke or an orbit is in progress, render hairs are drawn at a
   * scale of the level of detail that keeps a frame's GPU time within `budgetMs` (default 33); `enabled:
   * false` always draws the full level of detail.
   */
  setFrameBudget(b: { enabled?: boolean; budgetMs?: number }): void;
  /** Orbits the camera: azimuth 0 looks at the creature's front; degrees. */
  setView(view: { azimuth: number; elevation: number }): Promise<void>;
  /**
   * How the render hairs are lit and what they are seen against: `light` (`studio` key, fill and
   * rim; `rim` back-lit; `flat`, unlit and full width, for counting hairs) and `background`
   * (`dark`, `grey`, `light`). Resolves after the next frame.
   */
  setLook(look: Partial<Look>): Promise<void>;
  /** The view as PNG bytes, at the canvas's size or `width` × `height` pixels (16 to 8192, within the GPU's limits). */
  saveImage(size?: { width?: number; height?: number }): Promise<Uint8Array>;
  /**
   * One turn of the camera around the target (`frames`, default 36): PNG frames (`format: 'png'`)
   * or a WebM recording through MediaRecorder (`webm`, the default; `fps` default 24), at the
   * canvas's size or `width` × `height`. The camera ends where it started.
   */
  turntable(options?: { frames?: number; width?: number; height?: number; format?: 'png' | 'webm'; fps?: number }): Promise<Uint8Array | Uint8Array[]>;
  /** Renders a frame and resolves after it. */
  frame(): Promise<void>;
  /**
   * The last frame: draw calls and primitives, the frame count, GPU resources alive; `gpuFrameMs`, the GPU
   * time of the last measured frame (fence), and `interactiveScale`, the frame budget's scale of the level
   * of detail it was drawn at (below 1 only during a stroke or an orbit on a GPU too slow for the budget).
   */
  renderInfo(): {
    calls: number;
    lines: number;
    points: number;
    triangles: number;
    frame: number;
    geometries: number;
    textures: number;
    gpuFrameMs: number;
    interactiveScale: number;
  };
  /** Picks the curve under a viewport pixel (CSS px) and applies it to the selection like a click. */
  pickAt(x: number, y: number, mode?: SelectMode): Promise<CurveRef | null>;
  boxSelect(x0: number, y0: number, x1: number, y1: number, mode?: SelectMode): Promise<CurveRef[]>;
  select(refs: CurveRef[], mode?: SelectMode): void;
  selectAll(layer: number): void;
  selectNone(layer?: number): void;
  invertSelection(layer: number): void;
  /** The camera as brushes see it: world → clip (column-major) and the viewport size in CSS px. */
  camera(): { viewProj: number[]; width: number; height: number };
  /** The middle of a scope's region in the picker's silhouette (CSS px of the canvas). */
  silhouettePoint(scope: Scope): { x: number; y: number } | null;
  /** Where a curve's point is on screen (CSS px of the viewport), for scripted clicks. */
  screenPoint(ref: CurveRef, point: number): { x: number; y: number } | null;
  setTool(tool: Tool): void;
  setBrush(b: Partial<BrushSettings>): void;
  /** Runs a stroke of the tool along viewport points (CSS px), one brush step per point after the first. */
  stroke(tool: BrushKind, points: [number, number][], brush?: Partial<BrushSettings>): Promise<StrokeRecord[]>;
  /** Sim-guide points of a layer as drawn. */
  simGuidePoints(layer: number): Float32Array;
  /** The scalp's vertex positions as drawn (posed during a playback). */
  scalpPoints(): Float32Array;
  /** A layer's style guides and their sculpts as drawn. */
  styleGuidePoints(layer: number): { sources: number[]; points: Float32Array };
  /** The render hairs as drawn: layer ranges and the instance data (triangle, uv, guides, weights), copies. */
  renderHairData(): { layerStart: Uint32Array; triangle: Uint32Array; uv: Uint16Array; guides: Uint16Array; weights: Uint16Array; dropped: number } | null;
  /** Workers that share whole-groom work (loads' render hairs); applies from the next load and is remembered in this browser. */
  setWorkers(n: number): void;
  undo(): Promise<void>;
  redo(): Promise<void>;
  regenerateStyleGuides(percent: number, seed: number): Promise<void>;
  addSelectedAsStyleGuides(): Promise<void>;
  removeSelectedStyleGuides(): Promise<void>;
  resetSculpt(): Promise<void>;
  /** The emotes (named sculpts) and their weights in the sculpt on show. */
  emotes(): { name: string; weight: number }[];
  /** Saves the sculpt on show as emote `name` (its weight becomes 1, the others' 0; undoable, autosaved, in session files). */
  saveEmote(name: string): Promise<void>;
  removeEmote(name: string): Promise<void>;
  /** Renames an emote (its weight goes with it); undoable. */
  renameEmote(name: string, to: string): Promise<void>;
  /** Copies an emote as `<name> copy` at weight 0; undoable. */
  duplicateEmote(name: string): Promise<void>;
  /**
   * Sets emote weights (name → weight; others keep theirs): the sculpt on show becomes their
   * per-segment log-space blend on top of what strokes made since, computed in the core.
   * `commit: false` previews (a slider dragging); the default records one undo step.
   */
  setEmoteWeights(weights: Record<string, number>, commit?: boolean): Promise<void>;
  /**
   * A URL that reopens the view on show in a fresh browser: the groom (the demo's size and seed,
   * or its URL), the session (style guides, sculpt, emotes, shots), camera, toggles, level of
   * detail, frame and selection, compressed in the fragment. Over 32 KB the session goes to
   * `publish` (the dashboard serves it; its URL goes in the link as `session-src`).
   */
  shareLink(options?: { publish?: (sessionJson: string) => Promise<string>; base?: string }): Promise<string>;
  /**
   * Compares two sides of the groom on show at rest and shows them with one camera, side by side
   * or as a wipe, with the difference map (sim guides and scalp coloured by displacement; a colour
   * bar in scene units) and the guides that differ most. Each side is the sculpt on show
   * (`current`), a method (`mover`, `kernel`, `kernel-world`, `kernel-rotated`, `kernel-gated`,
   * `kernel-shape`), or `{ session?, shot?, frame?, method? }`: a session (its JSON, a share link
   * or a URL serving the file) and/or a shot's frame. Resolves with the core's figures (see
   * `tuft_core::compare`); `compare(null)` ends the comparison. Sculpting or any edit ends it too.
   */
  compare(options?: CompareOptions | null): Promise<CompareSummary | null>;
  /** The review notes: text, author, time, frame, where each is pinned and the view it was written in. */
  notes(): SessionNote[];
  /**
   * Pins a review note at `frame` (default: the frame shown) to a point (scene units) or to a sim
   * or style guide, written by the name in Notes → Your name, with the camera as it is; undoable,
   * autosaved, in session files, share links and USD (`customData["tuftNotes"]` on `/Groom`).
   * Resolves with its id.
   */
  addNote(note: { text: string; frame?: number; at: { point: number[] } | { curve: CurveRef } }): Promise<string>;
  removeNote(id: string): Promise<void>;
  /** Goes to a note: its frame and the view it was written in. */
  goToNote(id: string): Promise<void>;
  /** The shots (frames, mode, motion, keys) and the one on the timeline. */
  shots(): { shots: SessionShot[]; active: string | null };
  /**
   * Adds a shot (frames `start`..`end`; mode default `post`, motion default `none`) and puts it on
   * the timeline; undoable, autosaved, in session files and USD exports (`/Groom/Shots`).
   */
  addShot(shot: { name: string; start: number; end: number; mode?: 'pre' | 'post'; motion?: ShotMotion }): Promise<void>;
  /** Changes a shot's name, frames, mode or motion; undoable. */
  setShot(name: string, to: Partial<{ name: string; start: number; end: number; mode: 'pre' | 'post'; motion: ShotMotion }>): Promise<void>;
  /** Copies a shot (with its keys) as `<name> copy` and puts the copy on the timeline; undoable. */
  duplicateShot(name: string): Promise<void>;
  removeShot(name: string): Promise<void>;
  /** Puts a shot on the timeline (null: none); its frames then show its keyed blend. Not an undo step. */
  setActiveShot(name: string | null): Promise<void>;
  /**
   * Keys the shot on the timeline (or `shot`) at the frame shown (or `frame`): `weights` (default:
   * every emote's weight on show), `ease` (linear or smooth) for the way to the next key; undoable.
   */
  keyShot(options?: { frame?: number; weights?: Record<string, number>; ease?: Ease; shot?: string }): Promise<void>;
  /** Deletes the key at the frame shown (or `frame`) of the shot on the timeline (or `shot`); undoable. */
  deleteKey(frame?: number, shot?: string): Promise<void>;
  /**
   * Renames a layer (`name`: not empty, not another layer's) or puts it under another `scope`
   * (imported grooms land every layer in head); undoable, autosaved, kept in session files and
   * written to USD and Alembic exports.
   */
  setLayer(layer: number, to: { name?: string; scope?: Scope }): Promise<void>;
  /**
   * Splits sim guides of sim layer `layer` off to a new layer `name`, placed right after it with
   * the same scope: the given `curves` (sim-guide indices in the layer; the selection's when
   * neither is given) or every one rooted on scalp `part` (see `layerParts`). The sculpt is kept:
   * sim guides it moved across the cut become style guides sculpted as they were (within 1 % of
   * their length). Undoable, autosaved, kept in session files and written to exports. Resolves
   * with the new layer's index and how many style guides were added on each side.
   */
  splitLayer(layer: number, to: { name: string; curves?: number[]; part?: number }): Promise<{ layer: number; added: number[] }>;
  /** The connected scalp parts holding roots of `layer`, with how many of its sim guides each holds. */
  layerParts(layer: number): Promise<{ part: number; curves: number; faces: number }[]>;
  /**
   * The interpolation: the hair style mover or a kernel baseline (`kernel-world` KB1,
   * `kernel-rotated` KB2, `kernel-gated` KB3, `kernel-shape` KB4; `kernel` is `kernel-gated`), and
   * the mode (pre- or post-simulation). Sculpts are kept.
   */
  setMethod(method: MoverMethod | 'kernel', mode: 'pre' | 'post'): Promise<void>;
  /** The session (groom reference, style guides, sculpt) as JSON text. */
  exportSession(): Promise<string>;
  importSession(json: string): Promise<void>;
  /** Resolves when the autosave has written the latest edit. */
  autosaved(): Promise<void>;
  /**
   * Opens a groom file, optionally with a separate scalp mesh (.obj, .ply,
   * .tfxmesh, .gltf/.glb or a USD groom). Which file is the scalp is decided
   * by extension. Rejects with the error shown to the user; the groom on
   * show stays if a file is bad. Grooms opened before the last one has
   * loaded open in turn, in the order asked: the last one stays on show.
   */
  open(files: (File | FileBytes)[]): Promise<void>;
  /**
   * The groom on show, with its style guides and moved sim guides, as file
   * bytes: USD (`usda`, the default; `usdc`; `usdz`) or Alembic (`abc`).
   */
  exportUsd(encoding?: ExportFormat): Promise<Uint8Array>;
  /**
   * The timeline: choose what plays (a demo motion run by the solver in the
   * worker, or "file" for the groom's own time samples), go to a frame
   * (drawn when it resolves), play, pause, set the frame range, and go back
   * to the rest pose. In post-simulation mode each frame carries the sculpt.
   */
  timeline: {
    state(): TimelineState;
    setSource(source: TimelineSource): Promise<FrameInfo>;
    seek(frame: number): Promise<FrameInfo>;
    play(): Promise<void>;
    pause(): void;
    rest(): Promise<void>;
    /** The shot's key before (after) the frame shown, drawn; nothing when there is none. */
    previousKey(): Promise<void>;
    nextKey(): Promise<void>;
  };
}

/** A frame the timeline drew: its index, the solver steps and core time it took. */
export interface FrameInfo {
  frame: number;
  frameCount: number;
  steps: number;
  ms: number;
}
