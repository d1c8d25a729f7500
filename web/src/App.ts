/**
 * Tuft's main screen: the viewport, the display and level-of-detail panel,
 * the stats readout and a progress bar; plus a typed automation API on
 * `window.tuft` used by the Playwright tests and by embedders.
 */
import GUI from 'lil-gui';
import type { LayerInfo } from './core/tuft';
import { CoreClient } from './worker/CoreClient';
import type { FileBytes, GroomPayload, OpenRequest } from './worker/protocol';
import { GLTF_EXTENSIONS, gltfScalp } from './files/gltfScalp';
import { ProgressBar } from './ui/ProgressBar';
import { StatsReadout, type StatsValues } from './ui/StatsReadout';
import { Viewport } from './viewport/Viewport';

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
}

export function readOptions(q: URLSearchParams): AppOptions {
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
  };
}

export type DrawableKind = 'scalp' | 'renderHairs' | 'simGuides' | 'styleGuides';

export interface AppState {
  loaded: boolean;
  /** What is on show: "demo creature" or the opened file names. */
  source: string;
  /** Warnings from reading and binding the groom. */
  warnings: string[];
  layers: LayerInfo[];
  visible: Record<DrawableKind, boolean>;
  lod: { fraction: number; pointsPerHair: number };
  stats: StatsValues;
  timings: { generateMs: number; renderHairsMs: number } | null;
  error: string | null;
  /** Every progress report shown while loading, in order. */
  progress: { stage: string; fraction: number }[];
}

/** The automation API on `window.tuft`. */
export interface TuftApi {
  /** Resolves when the groom is shown (rejects if loading failed). */
  ready: Promise<void>;
  state(): AppState;
  setVisible(kind: DrawableKind, visible: boolean): Promise<void>;
  setLod(lod: { fraction?: number; pointsPerHair?: number }): Promise<void>;
  /** Orbits the camera: azimuth 0 looks at the creature's front; degrees. */
  setView(view: { azimuth: number; elevation: number }): Promise<void>;
  /** Renders a frame and resolves after it. */
  frame(): Promise<void>;
  /**
   * Opens a groom file, optionally with a separate scalp mesh (.obj, .ply,
   * .tfxmesh, .gltf/.glb or a USD groom). Which file is the scalp is decided
   * by extension. Rejects with the error shown to the user; the groom on
   * show stays if a file is bad.
   */
  open(files: (File | FileBytes)[]): Promise<void>;
  /** The groom on show, with its style guides, as USD bytes. */
  exportUsd(encoding?: 'usda' | 'usdz'): Promise<Uint8Array>;
}

/** Extensions of files that can only be a scalp. */
const MESH_EXTENSIONS = ['obj', 'ply', 'tfxmesh', ...GLTF_EXTENSIONS];
const OPEN_ACCEPT = '.usda,.usdc,.usdz,.usd,.hair,.data,.tfx,.obj,.ply,.tfxmesh,.gltf,.glb';

const extension = (name: string) => (name.includes('.') ? name.slice(name.lastIndexOf('.') + 1).toLowerCase() : '');

export class App {
  readonly viewport: Viewport;
  readonly api: TuftApi;
  readonly #core = new CoreClient();
  readonly #progress: ProgressBar;
  readonly #stats: StatsReadout;
  readonly #gui: GUI;
  #payload: GroomPayload | null = null;
  #error: string | null = null;
  readonly #progressLog: { stage: string; fraction: number }[] = [];
  readonly #visible: Record<DrawableKind, boolean> = { scalp: true, renderHairs: true, simGuides: false, styleGuides: true };
  readonly #lod: { fraction: number; pointsPerHair: number };

  constructor(root: HTMLElement, readonly options: AppOptions) {
    this.viewport = new Viewport(root.querySelector('#viewport') as HTMLElement);
    this.#progress = new ProgressBar(root);
    this.#stats = new StatsReadout(root);
    this.#lod = { fraction: options.lod, pointsPerHair: options.pointsPerHair };
    this.#gui = this.#buildPanel();
    this.viewport.onFrame = () => this.#updateStats();
    const ready = this.#load();
    this.api = {
      ready,
      state: () => this.state(),
      setVisible: (k, v) => {
        this.setVisible(k, v);
        return this.viewport.nextFrame();
      },
      setLod: (l) => {
        this.setLod(l);
        return this.viewport.nextFrame();
      },
      setView: (v) => {
        this.viewport.setView(v.azimuth, v.elevation);
        return this.viewport.nextFrame();
      },
      frame: () => this.viewport.nextFrame(),
      open: (files) => this.open(files),
      exportUsd: async (encoding = 'usda') => (await this.#core.exportUsd(encoding)).bytes,
    };
    this.#installFileInput(root);
  }

  #fileInput!: HTMLInputElement;
  #source = 'demo creature';
  #warnings: string[] = [];
  #errorBox: HTMLElement | null = null;

  #installFileInput(root: HTMLElement): void {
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
    // Drag and drop anywhere on the page.
    const overlay = document.createElement('div');
    overlay.className = 'tuft-drop';
    overlay.textContent = 'Drop a groom file (and its scalp mesh) to open it';
    overlay.hidden = true;
    root.appendChild(overlay);
    let depth = 0;
    window.addEventListener('dragenter', (e) => {
      if (!e.dataTransfer?.types.includes('Files')) return;
      depth++;
      overlay.hidden = false;
    });
    window.addEventListener('dragleave', () => {
      depth = Math.max(0, depth - 1);
      if (depth === 0) overlay.hidden = true;
    });
    window.addEventListener('dragover', (e) => e.preventDefault());
    window.addEventListener('drop', (e) => {
      e.preventDefault();
      depth = 0;
      overlay.hidden = true;
      const files = Array.from(e.dataTransfer?.files ?? []);
      if (files.length) this.open(files).catch(() => {});
    });
  }

  /** Opens a groom (and optionally its scalp); see TuftApi.open. */
  async open(files: (File | FileBytes)[]): Promise<void> {
    const read = async (f: File | FileBytes): Promise<FileBytes> =>
      f instanceof File ? { name: f.name, bytes: new Uint8Array(await f.arrayBuffer()) } : { name: f.name, bytes: f.bytes.slice() };
    const show = (stage: string, fraction: number) => this.#report(stage, fraction);
    this.#clearError();
    this.#progressLog.length = 0;
    try {
      if (files.length === 0 || files.length > 2) throw new Error('open one groom file, and optionally one scalp mesh');
      const all = await Promise.all(files.map(read));
      const meshes = all.filter((f) => MESH_EXTENSIONS.includes(extension(f.name)));
      const grooms = all.filter((f) => !MESH_EXTENSIONS.includes(extension(f.name)));
      // Two grooms: the second one's mesh is the scalp (a USD scalp file).
      const groom = grooms[0] ?? null;
      const scalpFile = meshes[0] ?? grooms[1] ?? null;
      if (!groom) throw new Error(`${all.map((f) => f.name).join(', ')}: a scalp mesh alone is not a groom; open it together with a groom file`);
      show(`reading ${groom.name}`, 0);
      let scalp: OpenRequest['scalp'];
      if (scalpFile && GLTF_EXTENSIONS.includes(extension(scalpFile.name))) {
        scalp = { name: scalpFile.name, mesh: await gltfScalp(scalpFile.bytes, scalpFile.name) };
      } else if (scalpFile) {
        scalp = scalpFile;
      }
      const o = this.options;
      const g = await this.#core.open({ groom, scalp, seed: o.seed, renderHairs: o.renderHairs, stylePercent: o.stylePercent }, show);
      await this.#show(g);
    } catch (e) {
      this.#progress.hide();
      this.#showError(`Could not open: ${e instanceof Error ? e.message : String(e)}`);
      throw e;
    }
  }

  /** Asks for a file download of the groom as USD. */
  async download(encoding: 'usda' | 'usdz'): Promise<void> {
    try {
      const f = await this.#core.exportUsd(encoding);
      const url = URL.createObjectURL(new Blob([f.bytes as BlobPart], { type: encoding === 'usda' ? 'text/plain' : 'model/vnd.usdz+zip' }));
      const a = document.createElement('a');
      a.href = url;
      a.download = f.name;
      a.click();
      setTimeout(() => URL.revokeObjectURL(url), 10_000);
    } catch (e) {
      this.#showError(`Could not export: ${e instanceof Error ? e.message : String(e)}`);
    }
  }

  #showError(message: string): void {
    this.#clearError();
    const box = document.createElement('div');
    box.className = 'tuft-error';
    box.setAttribute('role', 'alert');
    box.textContent = message;
    const close = document.createElement('button');
    close.textContent = 'Dismiss';
    close.addEventListener('click', () => this.#clearError());
    box.appendChild(close);
    document.body.appendChild(box);
    this.#errorBox = box;
  }

  #clearError(): void {
    this.#errorBox?.remove();
    this.#errorBox = null;
  }

  /** Shows a progress report and records it for `state().progress`. */
  #report(stage: string, fraction: number): void {
    this.#progressLog.push({ stage, fraction });
    this.#progress.show(stage, fraction);
  }

  /** Puts a loaded groom on screen. */
  async #show(g: GroomPayload): Promise<void> {
    this.#report('uploading to the GPU', 0.97);
    this.#payload = g;
    this.#source = g.source;
    this.#warnings = g.warnings;
    const name = document.getElementById('groom-name');
    if (name) name.textContent = g.source;
    const d = this.viewport.setGroom(g);
    d.renderHairs.setFraction(this.#lod.fraction);
    d.renderHairs.setPointsPerHair(this.#lod.pointsPerHair);
    this.#applyVisibility();
    await this.viewport.nextFrame();
    this.#progress.hide();
  }

  #buildPanel(): GUI {
    const gui = new GUI({ title: 'Tuft' });
    const display = gui.addFolder('Display');
    const labels: Record<DrawableKind, string> = {
      scalp: 'Scalp mesh',
      renderHairs: 'Render hairs',
      simGuides: 'Sim guides',
      styleGuides: 'Style guides',
    };
    for (const k of Object.keys(labels) as DrawableKind[]) {
      display.add(this.#visible, k).name(labels[k]).onChange((v: boolean) => this.setVisible(k, v));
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
    const file = gui.addFolder('File');
    const actions = {
      open: () => this.#fileInput.click(),
      usda: () => this.download('usda'),
      usdz: () => this.download('usdz'),
    };
    file.add(actions, 'open').name('Open groom…');
    file.add(actions, 'usda').name('Export USD (.usda)');
    file.add(actions, 'usdz').name('Export USD (.usdz)');
    // Give every input the accessible name it shows.
    for (const c of gui.controllersRecursive()) {
      const input = c.domElement.querySelector('input');
      input?.setAttribute('aria-label', c._name);
    }
    return gui;
  }

  async #load(): Promise<void> {
    const o = this.options;
    const show = (stage: string, fraction: number) => this.#report(stage, fraction);
    show('generating demo creature', 0);
    try {
      const g = await this.#core.demo(
        { size: o.size, seed: o.seed, renderHairs: o.renderHairs, stylePercent: o.stylePercent },
        show,
      );
      await this.#show(g);
    } catch (e) {
      this.#progress.hide();
      this.#error = e instanceof Error ? e.message : String(e);
      this.#showError(`Could not load the groom: ${this.#error}`);
      throw e;
    }
  }

  #applyVisibility(): void {
    const d = this.viewport.groom;
    if (!d) return;
    d.scalp.mesh.visible = this.#visible.scalp;
    d.renderHairs.group.visible = this.#visible.renderHairs;
    d.simGuides.group.visible = this.#visible.simGuides;
    d.styleGuides.group.visible = this.#visible.styleGuides;
  }

  setVisible(kind: DrawableKind, visible: boolean): void {
    this.#visible[kind] = visible;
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
    return {
      loaded: this.viewport.groom !== null,
      source: this.#source,
      warnings: [...this.#warnings],
      layers: this.#payload?.layers ?? [],
      visible: { ...this.#visible },
      lod: { ...this.#lod },
      stats: this.#statsValues(),
      timings: this.#payload?.timings ?? null,
      error: this.#error,
      progress: [...this.#progressLog],
    };
  }
}
