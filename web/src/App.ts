/**
 * Tuft's main screen: the viewport, the display and level-of-detail panel,
 * the stats readout and a progress bar; plus a typed automation API on
 * `window.tuft` used by the Playwright tests and by embedders.
 */
import GUI from 'lil-gui';
import type { LayerInfo } from './core/tuft';
import { CoreClient } from './worker/CoreClient';
import type { GroomPayload } from './worker/protocol';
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
}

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
    };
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
    // Give every input the accessible name it shows.
    for (const c of gui.controllersRecursive()) {
      const input = c.domElement.querySelector('input');
      input?.setAttribute('aria-label', c._name);
    }
    return gui;
  }

  async #load(): Promise<void> {
    const o = this.options;
    const show = (stage: string, fraction: number) => {
      this.#progressLog.push({ stage, fraction });
      this.#progress.show(stage, fraction);
    };
    show('generating demo creature', 0);
    try {
      const g = await this.#core.demo(
        { size: o.size, seed: o.seed, renderHairs: o.renderHairs, stylePercent: o.stylePercent },
        show,
      );
      show('uploading to the GPU', 0.97);
      this.#payload = g;
      const d = this.viewport.setGroom(g);
      d.renderHairs.setFraction(this.#lod.fraction);
      d.renderHairs.setPointsPerHair(this.#lod.pointsPerHair);
      this.#applyVisibility();
      await this.viewport.nextFrame();
      this.#progress.hide();
    } catch (e) {
      this.#progress.hide();
      this.#error = e instanceof Error ? e.message : String(e);
      const box = document.createElement('div');
      box.className = 'tuft-error';
      box.setAttribute('role', 'alert');
      box.textContent = `Could not load the groom: ${this.#error}`;
      document.body.appendChild(box);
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
