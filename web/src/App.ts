/**
 * Tuft's main screen: the viewport, the hair picker, the tools and brushes,
 * the action panel, the stats readout and a progress bar; plus a typed
 * automation API on `window.tuft` used by the Playwright tests and by
 * embedders (see `TuftApi`).
 */
import GUI from 'lil-gui';
import * as THREE from 'three';
import { CURVE_KINDS, SCOPES, type BrushKind, type BrushStep, type BrushView, type MoverMethod, type Scope, type ExportFormat } from './core/tuft.js';
import type { Change, StyleState } from './core/session.js';
import { CoreClient } from './worker/CoreClient.js';
import type { EditOp, EditReply, FileBytes, FrameReply, GroomPayload, HistoryInfo, OpenRequest, StrokeTargets } from './worker/protocol.js';
import { Timeline } from './ui/Timeline.js';
import { GLTF_EXTENSIONS, gltfScalp } from './files/gltfScalp.js';
import { ProgressBar } from './ui/ProgressBar.js';
import { StatsReadout, type StatsValues } from './ui/StatsReadout.js';
import { Viewport } from './viewport/Viewport.js';
import type { PickHit } from './viewport/GpuPicker.js';
import { PickerModel, type CurveRef, type SelectMode } from './picker/PickerModel.js';
import { PickerPanel } from './picker/PickerPanel.js';
import { PointerTool, TOOL_LABELS, type Tool } from './sculpt/PointerTool.js';
import { Autosave, type AutosaveRecord } from './persist/Autosave.js';
import { describeGroom, fromJson, groomKey, hashBytes, toJson, type GroomRef, type SessionFile } from './persist/sessionFile.js';
import type { AppEnvironment, AppOptions, AppState, BrushSettings, DrawableKind, FrameInfo, StrokeRecord, TuftApi, TuftEventMap } from './app/api.js';
import { download, extension, fetchFile, localTime, message } from './app/util.js';

export * from './app/api.js';
export { localTime } from './app/util.js';

/** Regenerate asks first when a carried sim guide would end farther than this (% of its length) from where it is. */
const CARRY_WARN_PERCENT = 25;

const frameInfo = (f: FrameReply): FrameInfo => ({ frame: f.frame, frameCount: f.frameCount, steps: f.steps, ms: f.ms });

/** Extensions of files that can only be a scalp. */
const MESH_EXTENSIONS = ['obj', 'ply', 'tfxmesh', ...GLTF_EXTENSIONS];
const OPEN_ACCEPT = '.usda,.usdc,.usdz,.usd,.abc,.hair,.data,.tfx,.bin,.obj,.ply,.tfxmesh,.gltf,.glb';
const BRUSHES: BrushKind[] = ['comb', 'grow', 'puff', 'smooth', 'rotate'];


/** The tools in toolbar order (number keys 1–7). */
const TOOLS = Object.keys(TOOL_LABELS) as Tool[];

interface StrokeState {
  kind: BrushKind;
  invert: boolean;
  /** The pen's pressure at the latest event (1 for a mouse). */
  pressure: number;
  /** Pixels travelled since the last step (grow, puff, smooth: spaced steps). */
  travel: number;
  /** The pointer's latest position. */
  at: [number, number];
  last: [number, number];
  pending: [number, number] | null;
  inflight: Promise<void> | null;
  record: StrokeRecord[];
  /** Pointer time of the oldest event in the step being sent. */
  t0: number;
}

export class App {
  readonly viewport: Viewport;
  readonly api: TuftApi;
  readonly #core = new CoreClient();
  readonly #root: HTMLElement;
  readonly #progress: ProgressBar;
  readonly #stats: StatsReadout;
  readonly #gui: GUI;
  readonly #tool: PointerTool;
  readonly #autosave = new Autosave();
  #payload: GroomPayload | null = null;
  /** The groom's layer names as its file has them (what a session file is checked against). */
  #fileLayerNames: string[] = [];
  #groomRef: GroomRef | null = null;
  #groomFiles: FileBytes[] | null = null;
  /** The groom key whose file bytes are already in the autosave. */
  #filesSavedFor: string | null = null;
  #model: PickerModel | null = null;
  #panel: PickerPanel | null = null;
  #styleSources: Uint32Array[] = [];
  #history: HistoryInfo | null = null;
  #savedRevision = 0;
  #error: string | null = null;
  #notice: string | null = null;
  #stroke: StrokeState | null = null;
  #editChain: Promise<unknown> = Promise.resolve();
  #timings: { pickMs?: number; pickCoreMs?: number; brushCoreMs?: number; brushFrameMs?: number } = {};
  readonly #progressLog: { stage: string; fraction: number }[] = [];
  #showScalp = true;
  readonly #lod: { fraction: number; pointsPerHair: number };
  // Defaults that visibly move hair on a first stroke at the demo's framing.
  readonly #brush: BrushSettings = { radius: 100, strength: 0.7, falloff: 0.5, bend: 0, shrink: false, symmetry: false };
  readonly #styleUi = { percent: 5, seed: 1, method: 'mover' as 'mover' | 'kernel', mode: 'pre' as 'pre' | 'post' };
  readonly #toolButtons = new Map<Tool, HTMLButtonElement>();
  #undoButton!: HTMLButtonElement;
  #redoButton!: HTMLButtonElement;
  readonly #timeline: Timeline;
  /** The scalp's rest positions and normals (restored after a playback). */
  #scalpRest: { positions: Float32Array; normals: Float32Array } | null = null;
  #allRows: Uint32Array[] = [];

  readonly #events: EventTarget;
  /** Undoes every listener on the page or the host (dispose). */
  readonly #cleanup: (() => void)[] = [];
  #disposed = false;

  /**
   * Builds the screen inside `host` (an element of the page, or a shadow
   * root): the viewport, the picker, the tools and the settings panel.
   */
  constructor(host: HTMLElement | ShadowRoot, readonly options: AppOptions, env: AppEnvironment = {}) {
    const root = document.createElement('div');
    root.className = 'tuft-app';
    const viewportEl = Object.assign(document.createElement('div'), { className: 'tuft-viewport' });
    const title = Object.assign(document.createElement('header'), { className: 'tuft-title' });
    title.append(Object.assign(document.createElement('b'), { textContent: 'Tuft' }), ' ');
    title.append(Object.assign(document.createElement('span'), { className: 'tuft-groom-name', textContent: 'loading…' }));
    root.append(viewportEl, title);
    for (const [p, on] of Object.entries(options.panels ?? {})) root.classList.toggle(`tuft-no-${p}`, on === false);
    host.append(root);
    this.#root = root;
    this.#events = env.events ?? root;
    this.viewport = new Viewport(viewportEl);
    this.#progress = new ProgressBar(root);
    this.#stats = new StatsReadout(root);
    this.#lod = { fraction: options.lod, pointsPerHair: options.pointsPerHair };
    this.#styleUi.percent = options.stylePercent;
    this.#styleUi.seed = options.seed;
    this.#tool = new PointerTool(this.viewport.renderer.domElement, this.viewport.controls as never, {
      pick: (x, y, mode) => void this.pickAt(x, y, mode),
      box: (x0, y0, x1, y1, mode) => void this.boxSelect(x0, y0, x1, y1, mode),
      strokeBegin: (kind, x, y, invert, pressure) => this.#strokeBegin(kind, x, y, invert, pressure),
      strokeMove: (x, y, pressure) => this.#strokeMove(x, y, pressure),
      strokeEnd: () => void this.#strokeEnd(),
      brushRadius: () => this.#brush.radius,
      adjust: (what, value) => {
        this.#brush[what] = what === 'radius' ? Math.round(value) : Math.round(value * 100) / 100;
        this.#gui.controllersRecursive().forEach((c) => c.updateDisplay());
      },
    });
    this.#buildToolbar(root);
    this.#timeline = new Timeline(
      root,
      {
        start: async (source) => this.#drawFrame(await this.#playback(() => this.#core.playback({ op: 'start', source }))),
        seek: async (frame) => this.#drawFrame(await this.#playback(() => this.#core.playback({ op: 'seek', frame }))),
        stop: async () => {
          const r = await this.#playback(() => this.#core.stopPlayback());
          this.#restoreScalp();
          this.#applyChange(r.change);
        },
      },
      (e) => this.#showError(`Playback failed: ${message(e)}`),
    );
    this.#gui = this.#buildPanel();
    // A narrow embed starts with the settings folded, so the groom is visible.
    if (root.clientWidth > 0 && root.clientWidth <= 960) this.#gui.close();
    this.viewport.onFrame = () => this.#updateStats();
    this.#installKeys(env.keys ?? root);
    this.#autosave.onSaved = (r) => {
      if (r.files) this.#filesSavedFor = r.key;
    };
    if (options.confirmLeave)
      this.#listen(window, 'beforeunload', (e) => {
        if (this.unsaved) {
          e.preventDefault();
          (e as BeforeUnloadEvent).returnValue = '';
        }
      });
    const ready = this.#start();
    this.api = this.#makeApi(ready);
    this.#installFileInputs(root);
  }

  #listen(target: EventTarget, type: string, f: (e: Event) => void, capture = false): void {
    target.addEventListener(type, f, capture);
    this.#cleanup.push(() => target.removeEventListener(type, f, capture));
  }

  #emit<K extends keyof TuftEventMap>(type: K, detail: TuftEventMap[K]): void {
    if (!this.#disposed) this.#events.dispatchEvent(new CustomEvent(type, { detail, bubbles: true }));
  }

  /**
   * Frees everything: GPU buffers, textures and the WebGL context, the core
   * worker, the panels and every listener on the page. The app is unusable
   * after; API calls reject.
   */
  dispose(): void {
    if (this.#disposed) return;
    this.#disposed = true;
    for (const f of this.#cleanup.splice(0)) f();
    this.#tool.dispose();
    this.#gui.destroy();
    this.#timeline.dispose();
    this.#panel?.root.remove();
    this.viewport.dispose();
    this.#core.dispose();
    this.#root.remove();
  }

  get unsaved(): boolean {
    return (this.#history?.revision ?? 0) !== this.#savedRevision;
  }

  // ---- loading ---------------------------------------------------------------

  #fileInput!: HTMLInputElement;
  #sessionInput!: HTMLInputElement;
  #source = 'demo creature';
  #warnings: string[] = [];
  #errorBox: HTMLElement | null = null;

  #installFileInputs(root: HTMLElement): void {
    const input = document.createElement('input');
    input.type = 'file';
    input.multiple = true;
    input.accept = OPEN_ACCEPT;
    input.hidden = true;
    input.setAttribute('aria-label', 'Open groom files');
    input.addEventListener('change', () => {
      const files = Array.from(input.files ?? []);
      input.value = '';
      if (files.length) this.open(files).catch(() => {});
    });
    root.appendChild(input);
    this.#fileInput = input;
    const session = document.createElement('input');
    session.type = 'file';
    session.accept = '.json,application/json';
    session.hidden = true;
    session.setAttribute('aria-label', 'Import session file');
    session.addEventListener('change', async () => {
      const f = session.files?.[0];
      session.value = '';
      if (f) await this.importSession(await f.text(), f.name).catch(() => {});
    });
    root.appendChild(session);
    this.#sessionInput = session;
    // Drag and drop anywhere on the page.
    const overlay = document.createElement('div');
    overlay.className = 'tuft-drop';
    overlay.textContent = 'Drop a groom file (and its scalp mesh) to open it';
    overlay.hidden = true;
    root.appendChild(overlay);
    let depth = 0;
    root.addEventListener('dragenter', (e) => {
      if (!e.dataTransfer?.types.includes('Files')) return;
      depth++;
      overlay.hidden = false;
    });
    root.addEventListener('dragleave', () => {
      depth = Math.max(0, depth - 1);
      if (depth === 0) overlay.hidden = true;
    });
    root.addEventListener('dragover', (e) => e.preventDefault());
    root.addEventListener('drop', (e) => {
      e.preventDefault();
      depth = 0;
      overlay.hidden = true;
      const files = Array.from(e.dataTransfer?.files ?? []);
      if (files.length) this.open(files).catch(() => {});
    });
  }

  /** Opens a groom (and optionally its scalp); see TuftApi.open. */
  async open(files: (File | FileBytes)[], askIfUnsaved = true): Promise<void> {
    const read = async (f: File | FileBytes): Promise<FileBytes> =>
      f instanceof File ? { name: f.name, bytes: new Uint8Array(await f.arrayBuffer()) } : { name: f.name, bytes: f.bytes.slice() };
    const show = (stage: string, fraction: number) => this.#report(stage, fraction);
    this.#clearError();
    this.#progressLog.length = 0;
    let groomFile: FileBytes | null = null;
    try {
      if (files.length === 0 || files.length > 2) throw new Error('open one groom file, and optionally one scalp mesh');
      const all = await Promise.all(files.map(read));
      const meshes = all.filter((f) => MESH_EXTENSIONS.includes(extension(f.name)));
      const grooms = all.filter((f) => !MESH_EXTENSIONS.includes(extension(f.name)));
      // Two grooms: the second one's mesh is the scalp (a USD scalp file).
      const groom = grooms[0] ?? null;
      const scalpFile = meshes[0] ?? grooms[1] ?? null;
      if (!groom) throw new Error(`${all.map((f) => f.name).join(', ')}: a scalp mesh alone is not a groom; open it together with a groom file`);
      groomFile = { name: groom.name, bytes: groom.bytes.slice() };
      // Kept for the autosave (the worker receives transferred copies).
      const keep = [groom, ...(scalpFile ? [scalpFile] : [])].map((f) => ({ name: f.name, bytes: f.bytes.slice() }));
      const ref: GroomRef = {
        kind: 'file',
        name: groom.name,
        bytes: groom.bytes.length,
        hash: hashBytes(groom.bytes),
        ...(scalpFile ? { scalp: { name: scalpFile.name, bytes: scalpFile.bytes.length, hash: hashBytes(scalpFile.bytes) } } : {}),
      };
      show(`reading ${groom.name}`, 0);
      let scalp: OpenRequest['scalp'];
      if (scalpFile && GLTF_EXTENSIONS.includes(extension(scalpFile.name))) {
        scalp = { name: scalpFile.name, mesh: await gltfScalp(scalpFile.bytes, scalpFile.name) };
      } else if (scalpFile) {
        scalp = scalpFile;
      }
      const o = this.options;
      const req = { groom, scalp, seed: o.seed, renderHairs: o.renderHairs, stylePercent: o.stylePercent };
      let g: GroomPayload;
      if (askIfUnsaved && this.unsaved) {
        // Asked once the file is known to open (and what it holds), never for one that fails.
        const c = await this.#core.check(req, show);
        this.#progress.hide();
        const what = `${c.source} (${c.curves.toLocaleString()} curves in ${c.layers} layer${c.layers === 1 ? '' : 's'})`;
        if (!window.confirm(`Open ${what}? The sculpt on the groom on show is autosaved but not exported.`)) {
          await this.#core.discard();
          return;
        }
        g = await this.#core.commit(show);
      } else {
        g = await this.#core.open(req, show);
      }
      this.#groomFiles = keep;
      await this.#show(g, ref);
    } catch (e) {
      this.#progress.hide();
      const m = message(e);
      if (groomFile && /: no scalp mesh/.test(m)) {
        // Said in the browser's terms: the fix is a second file, chosen here.
        const g = groomFile;
        this.#showError(`${g.name} has no scalp mesh, the surface its hair grows from. Choose the mesh to open it with (.obj, .ply, .usd or .glb).`, {
          label: 'Choose scalp mesh…',
          run: () => this.#chooseScalpFor(g),
        });
      } else {
        this.#showError(`Could not open: ${m}`);
      }
      throw e;
    }
  }

  /** Asks for a scalp mesh file and opens `groom` with it. */
  #chooseScalpFor(groom: FileBytes): void {
    const input = document.createElement('input');
    input.type = 'file';
    input.accept = [...MESH_EXTENSIONS, 'usd', 'usda', 'usdc', 'usdz'].map((e) => `.${e}`).join(',');
    input.addEventListener('change', () => {
      const f = input.files?.[0];
      if (f) this.open([groom, f], false).catch(() => {});
    });
    input.click();
  }

  async #start(): Promise<void> {
    const o = this.options;
    if (o.groomUrl) {
      const urls = [o.groomUrl, ...(o.scalpUrl ? [o.scalpUrl] : [])];
      let files: FileBytes[];
      try {
        files = await Promise.all(urls.map(fetchFile));
      } catch (e) {
        this.#error = message(e);
        this.#showError(`Could not open: ${this.#error}`);
        throw e;
      }
      await this.open(files, false);
      return;
    }
    // Reopen the groom edited last when it was a file (its bytes are in the autosave).
    if (this.options.restore) {
      const last = await this.#autosave.last().catch(() => undefined);
      if (last?.files?.length && last.session.groom.kind === 'file') {
        try {
          await this.open(last.files, false);
          return;
        } catch {
          // Fall back to the demo; the error is on screen.
        }
      }
    }
    await this.#loadDemo();
  }

  async #loadDemo(): Promise<void> {
    const o = this.options;
    const show = (stage: string, fraction: number) => this.#report(stage, fraction);
    show('generating demo creature', 0);
    try {
      const g = await this.#core.demo({ size: o.size, seed: o.seed, renderHairs: o.renderHairs, stylePercent: o.stylePercent }, show);
      this.#groomFiles = null;
      await this.#show(g, { kind: 'demo', size: o.size, seed: o.seed, stylePercent: o.stylePercent });
    } catch (e) {
      this.#progress.hide();
      this.#error = message(e);
      this.#showError(`Could not load the groom: ${this.#error}`);
      throw e;
    }
  }

  /** Puts a loaded groom on screen, with a fresh picker, and restores its autosave. */
  async #show(g: GroomPayload, ref: GroomRef): Promise<void> {
    this.#report('uploading to the GPU', 0.97);
    this.#payload = g;
    this.#groomRef = ref;
    this.#source = g.source;
    this.#warnings = g.warnings;
    this.#history = g.history;
    this.#savedRevision = g.history.revision;
    this.#styleSources = g.styleGuides.map((s) => Uint32Array.from(s));
    const name = this.#root.querySelector('.tuft-groom-name');
    if (name) name.textContent = g.source;
    this.#timeline.reset(g.animation.frames, g.animation.fps, g.motionFrames);
    this.#scalpRest = { positions: g.scalp.positions.slice(), normals: g.scalp.normals.slice() };
    this.#allRows = g.curves.map((c) => Uint32Array.from({ length: c.offsets.length - 1 }, (_, i) => i));
    const d = this.viewport.setGroom(g);
    d.renderHairs.setFraction(this.#lod.fraction);
    d.renderHairs.setPointsPerHair(this.#lod.pointsPerHair);
    this.#buildPicker(g);
    for (const [k, on] of Object.entries(this.options.visible ?? {})) if (on !== undefined) this.setVisible(k as DrawableKind, on);
    this.#applyVisibility();
    this.#refreshHistory();
    await this.viewport.nextFrame();
    this.#progress.hide();
    if (this.options.restore) await this.#restoreAutosave();
    this.#emit('tuft-ready', { source: g.source, layers: g.layers });
  }

  /**
   * Puts the groom a layer split (or its undo or redo) made on screen: the
   * view, the scope toggles and the toggles of layers it still has (by name)
   * stay; the file, its autosave and its layer names (for session files) are
   * the groom's as loaded.
   */
  #reshow(g: GroomPayload): void {
    const cam = this.viewport.camera;
    const view = { position: cam.position.clone(), target: this.viewport.controls.target.clone(), near: cam.near, far: cam.far };
    const old = this.#model;
    const names = this.#fileLayerNames;
    this.#payload = g;
    this.#styleSources = g.styleGuides.map((s) => Uint32Array.from(s));
    this.#scalpRest = { positions: g.scalp.positions.slice(), normals: g.scalp.normals.slice() };
    this.#allRows = g.curves.map((c) => Uint32Array.from({ length: c.offsets.length - 1 }, (_, i) => i));
    const d = this.viewport.setGroom(g);
    cam.position.copy(view.position);
    this.viewport.controls.target.copy(view.target);
    cam.near = view.near;
    cam.far = view.far;
    cam.updateProjectionMatrix();
    this.viewport.controls.update();
    d.renderHairs.setFraction(this.#lod.fraction);
    d.renderHairs.setPointsPerHair(this.#lod.pointsPerHair);
    this.#buildPicker(g);
    this.#fileLayerNames = names;
    const m = this.#model;
    if (old && m) {
      for (const sc of SCOPES) for (const k of CURVE_KINDS) Object.assign(m.scopes[sc][k], old.scopes[sc][k]);
      old.layerInfo.forEach((l, i) => {
        const j = m.layerInfo.findIndex((x) => x.name === l.name);
        if (j >= 0) for (const k of CURVE_KINDS) Object.assign(m.layers[j][k], old.layers[i][k]);
      });
      this.#panel?.refreshToggles();
    }
    this.#applyVisibility();
    this.viewport.requestRender();
  }

  async #restoreAutosave(): Promise<void> {
    if (!this.#groomRef || !this.#payload) return;
    const rec = await this.#autosave.load(groomKey(this.#groomRef)).catch(() => undefined);
    if (!rec) return;
    try {
      this.#checkSession(rec.session);
      await this.#edit({ op: 'setMethod', method: rec.session.method, mode: rec.session.mode });
      await this.#edit({ op: 'load', state: rec.session.state, label: 'restore autosave', splits: rec.session.splits ?? [] });
      this.#styleUi.method = rec.session.method === 'mover' ? 'mover' : 'kernel';
      this.#styleUi.mode = rec.session.mode;
      this.#gui.controllersRecursive().forEach((c) => c.updateDisplay());
      // Restored work is still not exported.
      this.#savedRevision = -1;
      this.#notice = `Restored the autosaved sculpt from ${localTime(rec.session.savedAt) ?? 'the last session'}`;
      this.#showNotice(this.#notice);
    } catch (e) {
      this.#showError(`Could not restore the autosave: ${message(e)}`);
    }
  }

  #buildPicker(g: GroomPayload): void {
    this.#panel?.root.remove();
    const rhCounts = g.layers.map((_, l) => g.renderHairs.layerStart[l + 1] - g.renderHairs.layerStart[l]);
    // The picker's own copy of the layers (renames and rescopes change it; the payload keeps the file's names).
    this.#fileLayerNames = g.layers.map((l) => l.name);
    const model = new PickerModel(g.layers.map((l) => ({ ...l })), (kind, l) =>
      kind === 'renderHairs' ? rhCounts[l] : kind === 'simGuides' ? g.curves[l].offsets.length - 1 : this.#styleSources[l].length,
    );
    this.#model = model;
    model.onChange((what) => {
      if (what === 'toggles') this.#applyVisibility();
      else {
        this.#applySelection();
        this.#emit('tuft-selection-change', { selection: model.selection() });
      }
      this.#gui.controllersRecursive().forEach((c) => c.updateDisplay());
      this.viewport.requestRender();
    });
    this.#panel = new PickerPanel(this.#root, model, {
      styleSources: (l) => this.#styleSources[l],
      counts: (l) => ({ renderHairs: rhCounts[l], simGuides: g.curves[l].offsets.length - 1, styleGuides: this.#styleSources[l].length }),
      hoverScope: (s) => {
        this.viewport.groom?.scalp.setHighlight(s);
        this.viewport.requestRender();
      },
      selectScope: (s) => {
        for (const l of model.layersOf(s)) model.selectAll(l, this.#styleSources[l]);
      },
      renameLayer: (l, name) => void this.setLayer(l, { name }).catch(() => {}),
      setLayerScope: (l, scope) => void this.setLayer(l, { scope }).catch(() => {}),
      layerParts: (l) => this.layerParts(l),
      splitLayer: (l, to) => this.splitLayer(l, to),
    });
    this.#panel.silhouette.draw(this.viewport.renderer, g);
  }

  // ---- errors and notices ------------------------------------------------------

  #showError(text: string, action?: { label: string; run: () => void }): void {
    this.#clearError();
    const box = document.createElement('div');
    box.className = 'tuft-error';
    box.setAttribute('role', 'alert');
    box.textContent = text;
    if (action) {
      const b = document.createElement('button');
      b.textContent = action.label;
      b.addEventListener('click', () => {
        this.#clearError();
        action.run();
      });
      box.appendChild(b);
    }
    const close = document.createElement('button');
    close.textContent = 'Dismiss';
    close.addEventListener('click', () => this.#clearError());
    box.appendChild(close);
    this.#root.appendChild(box);
    this.#errorBox = box;
    this.#emit('tuft-error', { message: text });
  }

  #clearError(): void {
    this.#errorBox?.remove();
    this.#errorBox = null;
  }

  #showNotice(text: string): void {
    const n = document.createElement('div');
    n.className = 'tuft-notice';
    n.setAttribute('role', 'status');
    n.textContent = text;
    this.#root.appendChild(n);
    setTimeout(() => n.remove(), 6000);
  }

  /** Shows a progress report and records it for `state().progress`. */
  #report(stage: string, fraction: number): void {
    this.#progressLog.push({ stage, fraction });
    this.#progress.show(stage, fraction);
  }

  // ---- panels --------------------------------------------------------------------

  #buildToolbar(root: HTMLElement): void {
    const bar = document.createElement('div');
    bar.className = 'tuft-toolbar';
    bar.setAttribute('role', 'toolbar');
    bar.setAttribute('aria-label', 'Tools');
    for (const t of TOOLS) {
      const b = document.createElement('button');
      b.type = 'button';
      b.textContent = TOOL_LABELS[t];
      b.setAttribute('aria-pressed', String(t === 'orbit'));
      b.addEventListener('click', () => this.setTool(t));
      this.#toolButtons.set(t, b);
      bar.append(b);
    }
    const sep = document.createElement('span');
    sep.className = 'tuft-sep';
    bar.append(sep);
    this.#undoButton = Object.assign(document.createElement('button'), { type: 'button', textContent: 'Undo', disabled: true });
    this.#redoButton = Object.assign(document.createElement('button'), { type: 'button', textContent: 'Redo', disabled: true });
    this.#undoButton.addEventListener('click', () => void this.undo());
    this.#redoButton.addEventListener('click', () => void this.redo());
    bar.append(this.#undoButton, this.#redoButton);
    root.append(bar);
  }

  #installKeys(target: EventTarget): void {
    // Captured: lil-gui stops keydown from leaving its panel, so Ctrl+Z after
    // clicking a panel button (Reset sculpt, Regenerate) would never arrive.
    this.#listen(target, 'keydown', (ev) => {
      const e = ev as KeyboardEvent;
      // Inside a shadow root the event's target is the host; the real one is first in the path.
      const t = (e.composedPath()[0] ?? e.target) as HTMLElement | null;
      if (t && (t.tagName === 'INPUT' || t.tagName === 'SELECT' || t.tagName === 'TEXTAREA') && (t as HTMLInputElement).type !== 'checkbox') return;
      const mod = e.ctrlKey || e.metaKey;
      if (mod && e.key.toLowerCase() === 'z') {
        e.preventDefault();
        void (e.shiftKey ? this.redo() : this.undo());
      } else if (mod && e.key.toLowerCase() === 'y') {
        e.preventDefault();
        void this.redo();
      } else if (e.key === 'Escape') {
        if (!this.#tool.endAdjust(false) && !this.#closeBrushMenu()) this.#model?.selectNone();
      } else if (e.key === 'Enter' && this.#tool.adjusting) {
        this.#tool.endAdjust(true);
      } else if (!mod && !e.altKey && (e.key === 'f' || e.key === 'F')) {
        // Blender's F (radius) and Shift+F (strength): move the pointer sideways, click to set.
        e.preventDefault();
        const what = e.shiftKey ? 'strength' : 'radius';
        this.#tool.beginAdjust(what, this.#brush[what]);
      } else if (!mod && !e.altKey && (e.key === 'e' || e.key === 'E')) {
        e.preventDefault();
        this.#openBrushMenu();
      } else if (!mod && !e.altKey && /^[1-7]$/.test(e.key)) {
        // Number keys pick the tools in toolbar order.
        this.setTool(TOOLS[Number(e.key) - 1]);
      }
    }, true);
  }

  #buildPanel(): GUI {
    // Styles come with Tuft's own stylesheet (injected into the page or the shadow root), never into <head>.
    const gui = new GUI({ title: 'Tuft', container: this.#root, injectStyles: false });
    const display = gui.addFolder('Display');
    const master = {
      scalp: true,
      renderHairs: true,
      simGuides: false,
      styleGuides: true,
    };
    const labels: Record<DrawableKind, string> = { scalp: 'Scalp mesh', renderHairs: 'Render hairs', simGuides: 'Sim guides', styleGuides: 'Style guides' };
    for (const k of Object.keys(labels) as DrawableKind[]) {
      const c = display.add(master, k).name(labels[k]).onChange((v: boolean) => this.setVisible(k, v));
      // Reflect the picker: checked when the kind is shown in every scope.
      c.updateDisplay = () => {
        // Checked when the kind is shown wherever anything is (an isolated
        // scope counts alone); mixed when only some of those scopes show it.
        const shown = this.#visibleScopes(k);
        const input = c.domElement.querySelector('input') as HTMLInputElement;
        input.checked = shown === 'all';
        input.indeterminate = shown === 'some';
        (master as Record<string, boolean>)[k] = shown === 'all';
        return c;
      };
    }
    const lod = gui.addFolder('Level of detail');
    lod
      .add(this.#lod, 'fraction', 0.001, 1, 0.001)
      .name('Hairs drawn')
      .onChange((v: number) => this.setLod({ fraction: v }));
    lod
      .add(this.#lod, 'pointsPerHair', 2, 32, 1)
      .name('Points per hair')
      .onChange((v: number) => this.setLod({ pointsPerHair: v }));
    // While a stroke or an orbit runs, fewer render hairs are drawn when a full frame would miss the budget.
    lod.add(this.viewport.budget, 'enabled').name('Fewer hairs while interacting');
    lod.add(this.viewport.budget, 'budgetMs', 8, 200, 1).name('Interactive frame budget (ms)');
    const brush = gui.addFolder('Brush');
    brush.add(this.#brush, 'radius', 5, 300, 1).name('Radius (px)');
    brush.add(this.#brush, 'strength', 0, 1, 0.01).name('Strength');
    brush.add(this.#brush, 'falloff', 0, 1, 0.01).name('Falloff');
    brush.add(this.#brush, 'bend', 0, 1, 0.01).name('Bend (rotate)');
    brush.add(this.#brush, 'shrink').name('Shrink (grow tool)');
    brush.add(this.#brush, 'symmetry').name('Mirror symmetry');
    const style = gui.addFolder('Style guides');
    const actions = {
      regenerate: () => void this.regenerateStyleGuides(this.#styleUi.percent, this.#styleUi.seed, true),
      add: () => void this.addSelectedAsStyleGuides(),
      remove: () => void this.removeSelectedStyleGuides(),
      reset: () => void this.resetSculpt(),
      open: () => this.#fileInput.click(),
      usda: () => void this.download('usda'),
      usdc: () => void this.download('usdc'),
      usdz: () => void this.download('usdz'),
      abc: () => void this.download('abc'),
      exportSession: () => void this.downloadSession(),
      importSession: () => this.#sessionInput.click(),
    };
    style.add(this.#styleUi, 'percent', 0.5, 50, 0.5).name('Style guides (%)');
    style.add(this.#styleUi, 'seed', 0, 9999, 1).name('Seed');
    style.add(actions, 'regenerate').name('Regenerate style guides');
    style.add(actions, 'add').name('Add selected sim guides as style guides');
    style.add(actions, 'remove').name('Remove selected style guides');
    style
      .add(this.#styleUi, 'method', { 'Hair style mover': 'mover', 'Kernel interpolation': 'kernel' })
      .name('Interpolation')
      .onChange(() => void this.setMethod(this.#styleUi.method, this.#styleUi.mode));
    style
      .add(this.#styleUi, 'mode', { 'Pre-simulation': 'pre', 'Post-simulation': 'post' })
      .name('Mode')
      .onChange(() => void this.setMethod(this.#styleUi.method, this.#styleUi.mode));
    style.add(actions, 'reset').name('Reset sculpt');
    const file = gui.addFolder('File');
    file.add(actions, 'open').name('Open groom…');
    file.add(actions, 'usda').name('Export USD (.usda)');
    file.add(actions, 'usdc').name('Export USD (.usdc)');
    file.add(actions, 'usdz').name('Export USD (.usdz)');
    file.add(actions, 'abc').name('Export Alembic (.abc)');
    file.add(actions, 'exportSession').name('Export session…');
    file.add(actions, 'importSession').name('Import session…');
    // Give every input the accessible name it shows.
    for (const c of gui.controllersRecursive()) {
      for (const input of c.domElement.querySelectorAll('input, select')) input.setAttribute('aria-label', c._name);
    }
    return gui;
  }

  setTool(t: Tool): void {
    this.#tool.setTool(t);
    for (const [k, b] of this.#toolButtons) b.setAttribute('aria-pressed', String(k === t));
  }

  #brushMenu: HTMLElement | null = null;

  /** E: the brushes as a menu at the pointer (Blender's brush menu). */
  #openBrushMenu(): void {
    this.#closeBrushMenu();
    const menu = Object.assign(document.createElement('div'), { className: 'tuft-brush-menu' });
    menu.setAttribute('role', 'menu');
    menu.setAttribute('aria-label', 'Brushes');
    const at = this.#tool.last;
    const canvas = this.viewport.renderer.domElement.getBoundingClientRect();
    const host = this.#root.getBoundingClientRect();
    Object.assign(menu.style, { left: `${canvas.left - host.left + at.x}px`, top: `${canvas.top - host.top + at.y}px` });
    TOOLS.forEach((t, i) => {
      const b = Object.assign(document.createElement('button'), { type: 'button', textContent: `${i + 1}  ${TOOL_LABELS[t]}` });
      b.setAttribute('role', 'menuitem');
      b.addEventListener('click', () => {
        this.setTool(t);
        this.#closeBrushMenu();
      });
      menu.append(b);
    });
    this.#root.append(menu);
    this.#brushMenu = menu;
    (menu.querySelector('button') as HTMLButtonElement).focus();
  }

  #closeBrushMenu(): boolean {
    const m = this.#brushMenu;
    this.#brushMenu = null;
    m?.remove();
    return m !== null;
  }

  #refreshHistory(): void {
    const h = this.#history;
    this.#undoButton.disabled = !h?.canUndo;
    this.#redoButton.disabled = !h?.canRedo;
    this.#undoButton.title = h?.undoLabel ? `Undo ${h.undoLabel} (Ctrl+Z)` : 'Nothing to undo';
    this.#redoButton.title = h?.redoLabel ? `Redo ${h.redoLabel} (Ctrl+Shift+Z)` : 'Nothing to redo';
  }

  // ---- visibility and selection ------------------------------------------------------

  #visibleEverywhere(k: DrawableKind): boolean {
    if (k === 'scalp') return this.#showScalp;
    const m = this.#model;
    return m ? SCOPES.every((s) => m.scopes[s][k].visible) : true;
  }

  /** Whether `k` shows in every scope in view (only the isolated one while isolating), some, or none. */
  #visibleScopes(k: DrawableKind): 'all' | 'some' | 'none' {
    if (k === 'scalp') return this.#showScalp ? 'all' : 'none';
    const m = this.#model;
    if (!m) return 'all';
    const inView = m.isolated ? [m.isolated] : SCOPES;
    const n = inView.filter((s) => m.scopes[s][k].visible).length;
    return n === inView.length ? 'all' : n > 0 ? 'some' : 'none';
  }

  #applyVisibility(): void {
    const d = this.viewport.groom;
    const m = this.#model;
    if (!d || !m) return;
    d.scalp.mesh.visible = this.#showScalp;
    m.layerInfo.forEach((_, l) => {
      d.renderHairs.layers[l].visible = m.isVisible('renderHairs', l) && d.renderHairs.layerCounts[l] > 0;
      d.simGuides.layers[l].visible = m.isVisible('simGuides', l);
      d.styleGuides.layers[l].group.visible = m.isVisible('styleGuides', l);
    });
  }

  #applySelection(): void {
    const d = this.viewport.groom;
    const m = this.#model;
    if (!d || !m) return;
    m.layerInfo.forEach((_, l) => {
      d.simGuides.setSelection(l, m.selected('simGuides', l));
      d.styleGuides.setSelection(l, m.selected('styleGuides', l));
      d.renderHairs.setSelection(l, m.selected('renderHairs', l));
    });
  }

  setVisible(kind: DrawableKind, visible: boolean): void {
    if (kind === 'scalp') this.#showScalp = visible;
    // While a scope is isolated the panel's switch is that scope's.
    else for (const s of this.#model?.isolated ? [this.#model.isolated] : SCOPES) this.#model?.setScope(s, kind, 'visible', visible);
    this.#applyVisibility();
    this.#gui.controllersRecursive().forEach((c) => c.updateDisplay());
    this.viewport.requestRender();
  }

  setLod(l: { fraction?: number; pointsPerHair?: number }): void {
    if (l.fraction !== undefined) this.#lod.fraction = Math.min(1, Math.max(0, l.fraction));
    if (l.pointsPerHair !== undefined) this.#lod.pointsPerHair = Math.min(64, Math.max(2, Math.round(l.pointsPerHair)));
    const r = this.viewport.groom?.renderHairs;
    r?.setFraction(this.#lod.fraction);
    r?.setPointsPerHair(this.#lod.pointsPerHair);
    this.#gui.controllersRecursive().forEach((c) => c.updateDisplay());
    this.viewport.requestRender();
  }

  #hitRef(h: Pick<PickHit, 'kind' | 'layer' | 'index'>): CurveRef {
    return { kind: h.kind, layer: h.layer, index: h.kind === 'styleGuides' ? this.#styleSources[h.layer][h.index] : h.index };
  }

  async pickAt(x: number, y: number, mode: SelectMode = 'replace'): Promise<CurveRef | null> {
    const d = this.viewport.groom;
    const m = this.#model;
    if (!d || !m) return null;
    // Picked on the CPU in the core worker, from its BVHs of what is drawn.
    const cam = this.viewport.camera;
    cam.updateMatrixWorld();
    const viewProj = this.#viewProj.multiplyMatrices(cam.projectionMatrix, cam.matrixWorldInverse);
    const size = this.viewport.cssSize();
    const layers = d.simGuides.layers.length;
    const pickable = Array.from({ length: layers }, (_, l) => ({
      renderHairs: m.isPickable('renderHairs', l),
      simGuides: m.isPickable('simGuides', l),
      styleGuides: m.isPickable('styleGuides', l),
    }));
    const hairsDrawn = d.renderHairs.layers.map((h) => h.geometry.instanceCount);
    const t0 = performance.now();
    const r = await this.#core.pick(
      { viewProj: viewProj.elements.slice(), width: size.x, height: size.y },
      { x, y, radius: 8, scalpOccludes: this.#showScalp, pickable, hairsDrawn, pointsPerHair: d.renderHairs.pointsPerHair },
    );
    this.#timings.pickMs = performance.now() - t0;
    this.#timings.pickCoreMs = r.ms;
    const ref = r.hit ? this.#hitRef(r.hit) : null;
    if (ref) m.select([ref], mode);
    else if (mode === 'replace') m.selectNone();
    await this.viewport.nextFrame();
    return ref;
  }

  async boxSelect(x0: number, y0: number, x1: number, y1: number, mode: SelectMode = 'replace'): Promise<CurveRef[]> {
    const p = this.viewport.picker;
    const m = this.#model;
    if (!p || !m) return [];
    const hits = await p.pickBox(x0, y0, x1, y1, this.viewport.cssSize(), (k, l) => m.isPickable(k, l), this.#showScalp);
    this.#timings.pickMs = p.lastMs;
    const refs = hits.map((h) => this.#hitRef(h));
    m.select(refs, mode);
    await this.viewport.nextFrame();
    return refs;
  }

  // ---- edits -------------------------------------------------------------------------

  /** Runs an edit in the worker (in order with every other edit) and shows what changed. */
  /** Renames a layer or puts it under another scope; undoable, autosaved, saved with the groom. */
  async setLayer(layer: number, to: { name?: string; scope?: Scope }): Promise<void> {
    await this.#edit({ op: 'setLayer', layer, ...to });
    this.viewport.requestRender();
  }

  async splitLayer(layer: number, to: { name: string; curves?: number[]; part?: number }): Promise<{ layer: number; added: number[] }> {
    const curves = to.part === undefined ? (to.curves ?? [...(this.#model?.selected('simGuides', layer) ?? [])]) : undefined;
    const r = await this.#edit({ op: 'splitLayer', layer, name: to.name, ...(curves ? { curves } : { part: to.part }) });
    const added = r.added ?? [0, 0];
    const name = this.#payload?.layers[layer + 1]?.name ?? to.name;
    const n = this.#payload ? this.#payload.curves[layer + 1].offsets.length - 1 : 0;
    const extra = added[0] + added[1];
    this.#notice = `Split ${n.toLocaleString()} sim guides off to ${name}${extra ? `; ${extra} became style guides to keep the sculpt` : ''}. Undo puts them back.`;
    this.#showNotice(this.#notice);
    return { layer: layer + 1, added };
  }

  async layerParts(layer: number): Promise<{ part: number; curves: number; faces: number }[]> {
    return (await this.#edit({ op: 'layerParts', layer })).parts ?? [];
  }

  /** Follows the core's layer names and scopes (after a rename, a rescope or their undo). */
  #relayer(layers: { name: string; scope: Scope }[]): void {
    const m = this.#model;
    const g = this.#payload;
    if (!m || !g || !layers) return;
    const changed = layers.some((x, l) => m.layerInfo[l] && (m.layerInfo[l].name !== x.name || m.layerInfo[l].scope !== x.scope));
    if (!changed) return;
    layers.forEach((x, l) => {
      if (!m.layerInfo[l]) return;
      m.layerInfo[l].name = x.name;
      m.layerInfo[l].scope = x.scope;
    });
    // The scalp's scope regions, the silhouette and the layer table follow.
    const now = { ...g, layers: m.layerInfo };
    this.viewport.groom?.scalp.rescope(now);
    this.#panel?.relayer();
    if (this.#panel) this.#panel.silhouette.draw(this.viewport.renderer, now);
    this.#applyVisibility();
  }

  #edit(op: EditOp): Promise<EditReply> {
    const run = async () => {
      const showProgress = op.op === 'regenerate' || op.op === 'setMethod' || op.op === 'splitLayer';
      if (this.#disposed) throw new Error('this Tuft view was removed (disposed)');
      const r = await this.#core.edit(op, showProgress ? (s, f) => this.#progress.show(s, f) : undefined);
      if (showProgress) this.#progress.hide();
      const revised = r.history.revision !== this.#history?.revision;
      this.#history = r.history;
      if (r.groom) this.#reshow(r.groom);
      this.#applyChange(r.change);
      this.#relayer(r.layers);
      this.#refreshHistory();
      if (revised && op.op !== 'strokeBegin' && op.op !== 'state')
        this.#emit('tuft-sculpt-change', {
          label: op.op,
          revision: r.history.revision,
          layers: r.change.layers.map((c) => c.layer),
          canUndo: r.history.canUndo,
          canRedo: r.history.canRedo,
        });
      if (r.change.layers.length || r.groom || op.op === 'strokeEnd' || op.op === 'undo' || op.op === 'redo' || op.op === 'setLayer') this.#scheduleAutosave();
      return r;
    };
    // Pre-simulation sculpts set the rest the simulation runs from, so they
    // are made at rest; a new mover (method, mode, style guides) starts at rest too.
    const atRestOnly = op.op === 'setMethod' || op.op === 'regenerate' || (this.#history?.mode === 'pre' && op.op !== 'state');
    if (atRestOnly && this.#timeline.posed) void this.#timeline.rest();
    const p = this.#editChain.then(run, run);
    this.#editChain = p.catch(() => {});
    return p.catch((e) => {
      this.#progress.hide();
      this.#showError(`Could not ${op.op.replace(/([A-Z])/g, ' $1').toLowerCase()}: ${message(e)}`);
      throw e;
    });
  }

  /** Runs a playback request in order with the edits. */
  #playback<T>(f: () => Promise<T>): Promise<T> {
    if (this.#disposed) return Promise.reject(new Error('this Tuft view was removed (disposed)'));
    const p = this.#editChain.then(f, f);
    this.#editChain = p.catch(() => {});
    return p;
  }

  /** Draws a playback frame: every sim layer's guides (render hairs follow), its style guides, the posed scalp. */
  #drawFrame(f: FrameReply): FrameReply {
    const d = this.viewport.groom;
    const g = this.#payload;
    if (!d || !g) return f;
    for (const l of f.layers) {
      d.simGuides.updateRows(l.layer, this.#allRows[l.layer], l.points);
      d.textures.updateGuides(l.layer, this.#allRows[l.layer], l.points, g.curves[l.layer].offsets);
      d.textures.updateRootNormals(l.layer, l.rootNormals);
      d.styleGuides.setLayer(l.layer, l.styleSources, l.stylePoints, this.#model?.selected('styleGuides', l.layer) ?? []);
    }
    d.scalp.setPositions(f.scalp, f.scalpNormals);
    d.textures.updateScalp(f.scalp, f.scalpNormals);
    this.viewport.requestRender();
    return f;
  }

  #restoreScalp(): void {
    const d = this.viewport.groom;
    if (!d || !this.#scalpRest) return;
    d.scalp.setPositions(this.#scalpRest.positions, this.#scalpRest.normals);
    d.textures.updateScalp(this.#scalpRest.positions, this.#scalpRest.normals);
    this.#payload?.curves.forEach((c, l) => d.textures.updateRootNormals(l, c.rootNormals));
  }

  #applyChange(c: Change): void {
    const d = this.viewport.groom;
    const g = this.#payload;
    if (!d || !g) return;
    for (const lc of c.layers) {
      d.simGuides.updateRows(lc.layer, lc.rows, lc.points);
      d.textures.updateGuides(lc.layer, lc.rows, lc.points, g.curves[lc.layer].offsets);
      this.#styleSources[lc.layer] = lc.styleSources;
      if (c.styleSetsChanged) this.#model?.pruneStyle(lc.layer, lc.styleSources);
      d.styleGuides.setLayer(lc.layer, lc.styleSources, lc.stylePoints, this.#model?.selected('styleGuides', lc.layer) ?? []);
    }
    if (c.styleSetsChanged) this.#panel?.refreshCounts();
    this.viewport.requestRender();
  }

  #scheduleAutosave(): void {
    if (!this.options.autosave) return;
    this.#autosave.schedule(async () => {
      const s = await this.#sessionFile();
      if (!s) return null;
      const rec: AutosaveRecord = { key: groomKey(s.groom), session: s };
      // A groom's file bytes are written with its first autosave only, not on every edit.
      if (this.#groomFiles && this.#filesSavedFor !== rec.key) rec.files = this.#groomFiles;
      return rec;
    });
  }

  async #sessionFile(): Promise<SessionFile | null> {
    if (!this.#groomRef || !this.#payload) return null;
    const r = await this.#edit({ op: 'state' });
    return {
      format: 'tuft-session',
      version: 1,
      groom: this.#groomRef,
      layers: this.#fileLayerNames,
      method: r.history.method,
      mode: r.history.mode,
      state: r.state as StyleState,
      ...(r.splits?.length ? { splits: r.splits } : {}),
      savedAt: new Date().toISOString(),
    };
  }

  #checkSession(s: SessionFile): void {
    const ref = this.#groomRef;
    if (!ref || !this.#payload) throw new Error('no groom is loaded');
    if (groomKey(s.groom) !== groomKey(ref))
      throw new Error(`the session is for ${describeGroom(s.groom)}, but ${describeGroom(ref)} is open; open that groom first`);
    const names = this.#fileLayerNames;
    if (s.layers.join('\n') !== names.join('\n')) throw new Error(`the session's layers (${s.layers.join(', ')}) are not this groom's (${names.join(', ')})`);
  }

  async exportSession(): Promise<string> {
    const s = await this.#sessionFile();
    if (!s) throw new Error('no groom is loaded');
    this.#savedRevision = this.#history?.revision ?? 0;
    return toJson(s);
  }

  async downloadSession(): Promise<void> {
    try {
      const json = await this.exportSession();
      const base = this.#source.split(' + ')[0].replace(/\.[^.]*$/, '') || 'groom';
      download(`${base.replace(/\s+/g, '-')}.tuft-session.json`, json, 'application/json');
    } catch (e) {
      this.#showError(`Could not export the session: ${message(e)}`);
    }
  }

  async importSession(json: string, name = 'session file'): Promise<void> {
    try {
      const s = fromJson(json, name);
      this.#checkSession(s);
      await this.setMethod(s.method === 'mover' ? 'mover' : 'kernel', s.mode);
      await this.#edit({ op: 'load', state: s.state, label: `import ${name}`, splits: s.splits ?? [] });
    } catch (e) {
      this.#showError(`Could not import: ${message(e)}`);
      throw e;
    }
  }

  async undo(): Promise<void> {
    await this.#edit({ op: 'undo' });
    await this.viewport.nextFrame();
  }

  async redo(): Promise<void> {
    await this.#edit({ op: 'redo' });
    await this.viewport.nextFrame();
  }

  /**
   * Re-picks the style guides and carries the sculpt to them. With `ask` (the panel's button), when
   * the new set would keep some layer's sculpt only roughly (a sim guide more than
   * CARRY_WARN_PERCENT of its length from where it is), it says so and asks before anything changes.
   */
  async regenerateStyleGuides(percent: number, seed: number, ask = false): Promise<void> {
    this.#styleUi.percent = percent;
    this.#styleUi.seed = seed;
    this.#gui.controllersRecursive().forEach((c) => c.updateDisplay());
    if (ask) {
      const r = await this.#edit({ op: 'previewRegenerate', percent, seed });
      const names = this.#model?.layerInfo ?? [];
      const rough = (r.carry ?? []).filter((c) => c.worstPercent > CARRY_WARN_PERCENT);
      if (rough.length) {
        const list = rough.map((c) => `${names[c.layer]?.name ?? `layer ${c.layer}`} (a guide up to ${Math.round(c.worstPercent)} % of its length off)`).join(', ');
        const go = window.confirm(`At ${percent} % the new style guides keep the sculpt only roughly on ${list}. Regenerate anyway? (Undo brings the current sculpt back.)`);
        if (!go) {
          await this.#edit({ op: 'cancelRegenerate' });
          return;
        }
      }
    }
    await this.#edit({ op: 'regenerate', percent, seed });
    await this.viewport.nextFrame();
  }

  async addSelectedAsStyleGuides(): Promise<void> {
    const m = this.#model;
    if (!m) return;
    let any = false;
    for (let l = 0; l < m.layerInfo.length; l++) {
      const sims = [...m.selected('simGuides', l)];
      if (!sims.length) continue;
      any = true;
      await this.#edit({ op: 'addStyleGuides', layer: l, sims });
    }
    if (!any) this.#showError('Select sim guides first (make sim guides visible and pickable, then click or box-select them)');
    await this.viewport.nextFrame();
  }

  async removeSelectedStyleGuides(): Promise<void> {
    const m = this.#model;
    if (!m) return;
    let any = false;
    for (let l = 0; l < m.layerInfo.length; l++) {
      const styles = new Set(this.#styleSources[l]);
      const sims = [...m.selected('styleGuides', l), ...[...m.selected('simGuides', l)].filter((s) => styles.has(s))];
      if (!sims.length) continue;
      any = true;
      await this.#edit({ op: 'removeStyleGuides', layer: l, sims });
    }
    if (!any) this.#showError('Select style guides (or the sim guides they come from) first');
    await this.viewport.nextFrame();
  }

  async resetSculpt(): Promise<void> {
    await this.#edit({ op: 'resetSculpt' });
    await this.viewport.nextFrame();
  }

  async setMethod(method: 'mover' | 'kernel', mode: 'pre' | 'post'): Promise<void> {
    this.#styleUi.method = method;
    this.#styleUi.mode = mode;
    this.#gui.controllersRecursive().forEach((c) => c.updateDisplay());
    // The kernel baseline is KB2 with the normal gate (the strongest kernel variant, algorithms.md).
    const m: MoverMethod = method === 'mover' ? 'mover' : 'kernel-gated';
    await this.#edit({ op: 'setMethod', method: m, mode });
    await this.viewport.nextFrame();
  }

  // ---- strokes -----------------------------------------------------------------------

  /** Style guides a brush acts on: the selected ones if any are selected, else every pickable one. */
  #targets(): StrokeTargets[] {
    const m = this.#model;
    if (!m) return [];
    const anySelected = m.layerInfo.some((_, l) => m.selected('styleGuides', l).size > 0);
    const out: StrokeTargets[] = [];
    m.layerInfo.forEach((_, l) => {
      if (!m.isPickable('styleGuides', l) || !this.#styleSources[l].length) return;
      const sources = anySelected ? Uint32Array.from(this.#styleSources[l].filter((s) => m.selected('styleGuides', l).has(s))) : this.#styleSources[l];
      if (sources.length) out.push({ layer: l, sources });
    });
    return out;
  }

  /** Scratch for the camera's projection × view (each pick and brush step), allocated once. */
  readonly #viewProj = new THREE.Matrix4();

  #view(): BrushView & { viewProj: number[] } {
    const cam = this.viewport.camera;
    cam.updateMatrixWorld();
    const m = this.#viewProj.multiplyMatrices(cam.projectionMatrix, cam.matrixWorldInverse);
    const s = this.viewport.cssSize();
    return { viewProj: m.elements.slice(), width: s.x, height: s.y };
  }

  #strokeBegin(kind: BrushKind, x: number, y: number, invert: boolean, pressure = 1): void {
    if (!this.#stroke) this.viewport.beginInteraction();
    this.#stroke = { kind, invert, pressure, travel: 0, at: [x, y], last: [x, y], pending: null, inflight: null, record: [], t0: performance.now() };
    void this.#edit({ op: 'strokeBegin', label: TOOL_LABELS[kind].toLowerCase() }).catch(() => {});
    // Brushes that act where they are (not by dragging) act on the press too.
    if (kind !== 'comb' && kind !== 'rotate') this.#sendStep([x, y], [x, y]);
  }

  /** Pixels between the steps of grow, puff and smooth (a quarter of the radius). */
  #spacing(): number {
    return Math.max(2, this.#brush.radius / 4);
  }

  #strokeMove(x: number, y: number, pressure = 1): void {
    const s = this.#stroke;
    if (!s) return;
    s.pressure = pressure;
    if (s.kind !== 'comb' && s.kind !== 'rotate') {
      // Spaced by distance, not by events: a fast drag acts as much as a slow one.
      s.travel += Math.hypot(x - s.at[0], y - s.at[1]);
      s.at = [x, y];
      if (s.travel < this.#spacing()) return;
    }
    if (!s.pending) s.t0 = performance.now();
    s.pending = [x, y];
    this.#pump();
  }

  #pump(): void {
    const s = this.#stroke;
    if (!s || s.inflight || !s.pending) return;
    const to = s.pending;
    s.pending = null;
    this.#sendStep(s.last, to);
  }

  #sendStep(from: [number, number], to: [number, number]): void {
    const s = this.#stroke!;
    const b = this.#brush;
    const targets = this.#targets();
    const rotateSelection = s.kind === 'rotate' && this.#model!.layerInfo.some((_, l) => this.#model!.selected('styleGuides', l).size > 0);
    const sign = s.kind === 'grow' && b.shrink !== s.invert ? -1 : 1;
    const drag = s.kind === 'comb' || s.kind === 'rotate';
    const brush: BrushStep = {
      kind: s.kind,
      // Dragging brushes act from where the pointer was; the others where it is.
      center: drag ? from : to,
      delta: [to[0] - from[0], to[1] - from[1]],
      radius: b.radius,
      // Grow's own step bound (4 % × strength a step) sets its pace; a pen's pressure scales it.
      strength: sign * b.strength * s.pressure,
      falloff: b.falloff,
      bend: b.bend,
      ignoreRadius: rotateSelection,
      symmetry: b.symmetry,
    };
    if (!drag && s.travel > 0) {
      const n = Math.min(16, Math.max(1, Math.floor(s.travel / this.#spacing())));
      s.travel = Math.max(0, s.travel - n * this.#spacing());
      brush.repeat = n;
    }
    s.last = to;
    const view = this.#view();
    s.record.push({ targets: targets.map((t) => ({ layer: t.layer, sources: Array.from(t.sources) })), brush: { ...brush }, view });
    const t0 = s.t0;
    const record = s.record[s.record.length - 1];
    s.inflight = this.#edit({ op: 'strokeStep', targets, brush, view })
      .then(async (r) => {
        this.#timings.brushCoreMs = record.coreMs = r.ms;
        await this.viewport.nextFrame();
        this.#timings.brushFrameMs = record.frameMs = performance.now() - t0;
      })
      .catch(() => {})
      .finally(() => {
        s.inflight = null;
        s.t0 = performance.now();
        this.#pump();
      });
  }

  async #strokeEnd(): Promise<StrokeRecord[]> {
    const s = this.#stroke;
    if (!s) return [];
    while (s.inflight || s.pending) {
      if (s.inflight) await s.inflight;
      else this.#pump();
    }
    this.#stroke = null;
    this.viewport.endInteraction();
    await this.#edit({ op: 'strokeEnd' });
    await this.viewport.nextFrame();
    return s.record;
  }

  async stroke(tool: BrushKind, points: [number, number][], brush: Partial<BrushSettings> = {}): Promise<StrokeRecord[]> {
    if (!BRUSHES.includes(tool)) throw new Error(`'${tool}' is not a brush; expected ${BRUSHES.join(', ')}`);
    if (points.length < 1) throw new Error('a stroke needs at least one point');
    Object.assign(this.#brush, brush);
    this.#strokeBegin(tool, points[0][0], points[0][1], false);
    for (const p of points.slice(1)) {
      this.#strokeMove(p[0], p[1]);
      // One step per point: wait for it before the next.
      while (this.#stroke?.inflight) await this.#stroke.inflight;
    }
    return this.#strokeEnd();
  }

  /** Asks for a file download of the groom as USD or Alembic. */
  async download(encoding: ExportFormat): Promise<void> {
    try {
      const f = await this.#core.exportUsd(encoding);
      const mime = { usda: 'text/plain', usdc: 'application/octet-stream', usdz: 'model/vnd.usdz+zip', abc: 'application/octet-stream' }[encoding];
      download(f.name, f.bytes as BlobPart, mime);
      this.#savedRevision = this.#history?.revision ?? 0;
    } catch (e) {
      this.#showError(`Could not export: ${message(e)}`);
    }
  }

  // ---- state and API -------------------------------------------------------------------

  #statsValues(): StatsValues {
    const d = this.viewport.groom;
    const p = this.#payload;
    return {
      frameMs: this.viewport.avgFrameMs,
      renderHairsDrawn: d?.renderHairs.drawn ?? 0,
      renderHairsTotal: d?.renderHairs.total ?? 0,
      pointsPerHair: d?.renderHairs.pointsPerHair ?? this.#lod.pointsPerHair,
      simGuidesDrawn: d?.simGuides.drawn ?? 0,
      styleGuidesDrawn: d?.styleGuides.drawn ?? 0,
      scalpVertices: p ? p.scalp.positions.length / 3 : 0,
      scalpFaces: p ? p.scalp.faceOffsets.length - 1 : 0,
      gpuBytesPerHair: d && d.renderHairs.total > 0 ? d.renderHairs.instanceBytes / d.renderHairs.total : 0,
    };
  }

  #updateStats(): void {
    this.#stats.update(this.#statsValues());
  }

  state(): AppState {
    const m = this.#model;
    const clone = <T>(x: T): T => JSON.parse(JSON.stringify(x)) as T;
    return {
      loaded: this.viewport.groom !== null,
      source: this.#source,
      warnings: [...this.#warnings],
      layers: this.#model?.layerInfo ?? this.#payload?.layers ?? [],
      visible: {
        scalp: this.#showScalp,
        renderHairs: this.#visibleEverywhere('renderHairs'),
        simGuides: this.#visibleEverywhere('simGuides'),
        styleGuides: this.#visibleEverywhere('styleGuides'),
      },
      picker: m ? { scopes: clone(m.scopes), layers: clone(m.layers), isolated: m.isolated } : { scopes: {} as never, layers: [], isolated: null },
      selection: m?.selection() ?? [],
      styleGuides: this.#styleSources.map((s) => Array.from(s)),
      tool: this.#tool.tool,
      brush: { ...this.#brush },
      history: this.#history,
      unsaved: this.unsaved,
      lod: { ...this.#lod },
      stats: this.#statsValues(),
      timings: this.#payload ? { ...this.#payload.timings, ...this.#timings } : null,
      error: this.#error,
      progress: [...this.#progressLog],
      notice: this.#notice,
      highlightedScope: this.viewport.groom?.scalp.highlighted ?? null,
    };
  }

  #makeApi(ready: Promise<void>): TuftApi {
    const frame = () => this.viewport.nextFrame();
    const model = () => {
      if (!this.#model) throw new Error('no groom is loaded');
      return this.#model;
    };
    return {
      ready,
      state: () => this.state(),
      setVisible: (k, v) => {
        this.setVisible(k, v);
        return frame();
      },
      setScopeToggle: (s, k, w, on) => {
        model().setScope(s, k, w, on);
        return frame();
      },
      setLayerToggle: (l, k, w, on) => {
        model().setLayer(l, k, w, on);
        return frame();
      },
      isolate: (s) => {
        model().isolate(s);
        return frame();
      },
      setLod: (l) => {
        this.setLod(l);
        return frame();
      },
      setFrameBudget: (b) => {
        const fb = this.viewport.budget;
        if (b.enabled !== undefined) fb.enabled = b.enabled;
        if (b.budgetMs !== undefined) {
          if (!(b.budgetMs > 0)) throw new Error(`frame budget must be a positive number of ms, got ${b.budgetMs}`);
          fb.budgetMs = b.budgetMs;
        }
        this.#gui.controllersRecursive().forEach((c) => c.updateDisplay());
      },
      setView: (v) => {
        this.viewport.setView(v.azimuth, v.elevation);
        return frame();
      },
      frame,
      renderInfo: () => ({
        ...this.viewport.lastInfo,
        frame: this.viewport.frames,
        ...this.viewport.memory(),
        gpuFrameMs: this.viewport.budget.lastGpuMs,
        interactiveScale: this.viewport.budget.lastScale,
      }),
      pickAt: (x, y, mode) => this.pickAt(x, y, mode),
      boxSelect: (x0, y0, x1, y1, mode) => this.boxSelect(x0, y0, x1, y1, mode),
      select: (refs, mode) => model().select(refs, mode),
      selectAll: (l) => model().selectAll(l, this.#styleSources[l]),
      selectNone: (l) => model().selectNone(l),
      invertSelection: (l) => model().invert(l, this.#styleSources[l]),
      screenPoint: (ref, point) => this.#screenPoint(ref, point),
      camera: () => this.#view(),
      silhouettePoint: (scope) => {
        const s = this.#panel?.silhouette;
        const c = s?.centerOf(scope);
        if (!s || !c) return null;
        return { x: (c.x / s.width) * s.canvas.clientWidth, y: (c.y / s.height) * s.canvas.clientHeight };
      },
      setTool: (t) => this.setTool(t),
      setBrush: (b) => {
        Object.assign(this.#brush, b);
        this.#gui.controllersRecursive().forEach((c) => c.updateDisplay());
      },
      stroke: (tool, points, brush) => this.stroke(tool, points, brush),
      simGuidePoints: (l) => this.viewport.groom!.simGuides.curvePointsAll(l),
      scalpPoints: () => ((this.viewport.groom!.scalp.mesh.geometry.getAttribute('position') as THREE.BufferAttribute).array as Float32Array).slice(),
      styleGuidePoints: (l) => {
        const s = this.viewport.groom!.styleGuides.layers[l];
        return { sources: Array.from(s.sources), points: s.points.slice() };
      },
      undo: () => this.undo(),
      redo: () => this.redo(),
      regenerateStyleGuides: (p, s) => this.regenerateStyleGuides(p, s),
      addSelectedAsStyleGuides: () => this.addSelectedAsStyleGuides(),
      removeSelectedStyleGuides: () => this.removeSelectedStyleGuides(),
      resetSculpt: () => this.resetSculpt(),
      setLayer: (l, to) => this.setLayer(l, to),
      splitLayer: (l, to) => this.splitLayer(l, to),
      layerParts: (l) => this.layerParts(l),
      setMethod: (m, mode) => this.setMethod(m, mode),
      exportSession: () => this.exportSession(),
      importSession: (j) => this.importSession(j),
      autosaved: async () => {
        await this.#editChain;
        await this.#autosave.idle;
      },
      open: (files) => this.open(files, false),
      exportUsd: async (encoding = 'usda') => {
        const f = await this.#core.exportUsd(encoding);
        this.#savedRevision = this.#history?.revision ?? 0;
        return f.bytes;
      },
      timeline: {
        state: () => this.#timeline.state,
        setSource: async (s) => frameInfo(await this.#timeline.setSource(s)),
        seek: async (f) => frameInfo(await this.#timeline.seek(f)),
        play: () => this.#timeline.play(),
        pause: () => this.#timeline.pause(),
        rest: () => this.#timeline.rest(),
      },
    };
  }

  #screenPoint(ref: CurveRef, point: number): { x: number; y: number } | null {
    const d = this.viewport.groom;
    if (!d) return null;
    let p: THREE.Vector3;
    if (ref.kind === 'simGuides') {
      const pts = d.simGuides.curvePoints(ref.layer, ref.index);
      const i = Math.min(point, pts.length / 3 - 1);
      p = new THREE.Vector3(pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]);
    } else if (ref.kind === 'styleGuides') {
      const s = d.styleGuides.layers[ref.layer];
      const g = Array.from(s.sources).indexOf(ref.index);
      if (g < 0) return null;
      const i = Math.min(point, s.per - 1);
      const k = 3 * (g * s.per + i);
      p = new THREE.Vector3(s.points[k], s.points[k + 1], s.points[k + 2]);
    } else {
      return null;
    }
    p.project(this.viewport.camera);
    const s = this.viewport.cssSize();
    return { x: ((p.x + 1) / 2) * s.x, y: ((1 - p.y) / 2) * s.y };
  }
}
