/**
 * The settings panel (lil-gui): display switches, level of detail, the
 * brush, style guides and interpolation, and the File menu. It edits the
 * settings objects it is given in place and calls `actions` for the rest.
 */
import GUI from 'lil-gui';
import type { ExportFormat, MoverMethod } from '../core/tuft.js';
import { METHOD_LABELS, MOVER_METHODS } from '../core/types.js';
import type { FrameBudget } from '../viewport/FrameBudget.js';
import type { Look } from '../viewport/Viewport.js';
import type { PictureSettings } from './Pictures.js';
import type { BrushSettings, DrawableKind } from './api.js';

/** The style-guide and interpolation settings the panel shows. */
export interface StyleSettings {
  percent: number;
  seed: number;
  method: MoverMethod;
  mode: 'pre' | 'post';
}

/** What the panel's switches and buttons do. */
export interface SettingsActions {
  setVisible(kind: DrawableKind, visible: boolean): void;
  /** Whether `kind` shows in every scope in view, some or none (the switch is checked, mixed or clear). */
  visibleScopes(kind: DrawableKind): 'all' | 'some' | 'none';
  setLod(l: { fraction?: number; pointsPerHair?: number }): void;
  /** The method or mode changed (the settings hold the new ones). */
  setMethod(): void;
  regenerate(): void;
  addStyleGuides(): void;
  removeStyleGuides(): void;
  resetSculpt(): void;
  open(): void;
  /** The samples offered in File → Open sample (none: no such menu). */
  samples: readonly { id: string; label: string }[];
  openSample(id: string): void;
  export(format: ExportFormat): void;
  exportSession(): void;
  importSession(): void;
  /** Copies a share link of the view on show. */
  copyLink(): void;
  /** The light rig or background changed (the settings hold the new ones). */
  setLook(): void;
  /** Workers sharing whole-groom work, from the next load. */
  setWorkers(n: number): void;
  saveImage(): void;
  recordTurntable(): void;
}

const LABELS: Record<DrawableKind, string> = { scalp: 'Scalp mesh', renderHairs: 'Render hairs', simGuides: 'Sim guides', styleGuides: 'Style guides' };

export class SettingsPanel {
  readonly gui: GUI;
  /** The Emotes folder (after Style guides), which `EmotesPanel` fills. */
  readonly emotes: GUI;
  /** The Shots folder (after Emotes), which `ShotsPanel` fills. */
  readonly shots: GUI;
  /** The Notes folder (after Shots), which `NotesPanel` fills. */
  readonly notes: GUI;
  readonly compare: GUI;

  constructor(
    container: HTMLElement,
    settings: { lod: { fraction: number; pointsPerHair: number }; brush: BrushSettings; style: StyleSettings; budget: FrameBudget; look: Look; pictures: PictureSettings; performance: { workers: number } },
    a: SettingsActions,
  ) {
    // Styles come with Tuft's own stylesheet (injected into the page or the shadow root), never into <head>.
    const gui = new GUI({ title: 'Tuft', container, injectStyles: false });
    this.gui = gui;
    const display = gui.addFolder('Display');
    const master: Record<DrawableKind, boolean> = { scalp: true, renderHairs: true, simGuides: false, styleGuides: true };
    for (const k of Object.keys(LABELS) as DrawableKind[]) {
      const c = display.add(master, k).name(LABELS[k]).onChange((v: boolean) => a.setVisible(k, v));
      // Checked when the kind is shown wherever anything is (an isolated
      // scope counts alone); mixed when only some of those scopes show it.
      c.updateDisplay = () => {
        const shown = a.visibleScopes(k);
        const input = c.domElement.querySelector('input') as HTMLInputElement;
        input.checked = shown === 'all';
        input.indeterminate = shown === 'some';
        master[k] = shown === 'all';
        return c;
      };
    }
    const look = gui.addFolder('Look');
    look.add(settings.look, 'light', { Studio: 'studio', Rim: 'rim', 'Flat (count hairs)': 'flat' }).name('Light rig').onChange(() => a.setLook());
    look.add(settings.look, 'background', { Dark: 'dark', Grey: 'grey', Light: 'light' }).name('Background').onChange(() => a.setLook());
    look.add(settings.pictures, 'width', 0, 8192, 1).name('Image width (px, 0 = window)');
    look.add(settings.pictures, 'height', 0, 8192, 1).name('Image height (px, 0 = window)');
    look.add({ save: () => a.saveImage() }, 'save').name('Save image (PNG)');
    look.add(settings.pictures, 'frames', 2, 720, 1).name('Turntable frames');
    look.add({ rec: () => a.recordTurntable() }, 'rec').name('Record turntable (WebM)');
    const lod = gui.addFolder('Level of detail');
    lod
      .add(settings.lod, 'fraction', 0.001, 1, 0.001)
      .name('Hairs drawn')
      .onChange((v: number) => a.setLod({ fraction: v }));
    lod
      .add(settings.lod, 'pointsPerHair', 2, 32, 1)
      .name('Points per hair')
      .onChange((v: number) => a.setLod({ pointsPerHair: v }));
    // While a stroke or an orbit runs, fewer render hairs are drawn when a full frame would miss the budget.
    lod.add(settings.budget, 'enabled').name('Fewer hairs while interacting');
    lod.add(settings.budget, 'budgetMs', 8, 200, 1).name('Interactive frame budget (ms)');
    const performance = gui.addFolder('Performance');
    // Loads share the render hairs' binding by layer between this many workers (the same result with any number).
    const cores = Math.max(1, (typeof navigator !== 'undefined' && navigator.hardwareConcurrency) || 1);
    performance
      .add(settings.performance, 'workers', 1, Math.max(cores, settings.performance.workers, 2), 1)
      .name('Workers (from the next load)')
      .onFinishChange((v: number) => a.setWorkers(v));
    const brush = gui.addFolder('Brush');
    brush.add(settings.brush, 'radius', 5, 300, 1).name('Radius (px)');
    brush.add(settings.brush, 'strength', 0, 1, 0.01).name('Strength');
    brush.add(settings.brush, 'falloff', 0, 1, 0.01).name('Falloff');
    brush.add(settings.brush, 'bend', 0, 1, 0.01).name('Bend (rotate)');
    brush.add(settings.brush, 'shrink').name('Shrink (grow tool)');
    brush.add(settings.brush, 'symmetry').name('Mirror symmetry');
    const style = gui.addFolder('Style guides');
    const buttons = {
      regenerate: () => a.regenerate(),
      add: () => a.addStyleGuides(),
      remove: () => a.removeStyleGuides(),
      reset: () => a.resetSculpt(),
      open: () => a.open(),
      usda: () => a.export('usda'),
      usdc: () => a.export('usdc'),
      usdz: () => a.export('usdz'),
      abc: () => a.export('abc'),
      exportSession: () => a.exportSession(),
      importSession: () => a.importSession(),
      copyLink: () => a.copyLink(),
    };
    style.add(settings.style, 'percent', 0.5, 50, 0.5).name('Style guides (%)');
    style.add(settings.style, 'seed', 0, 9999, 1).name('Seed');
    style.add(buttons, 'regenerate').name('Regenerate style guides');
    style.add(buttons, 'add').name('Add selected sim guides as style guides');
    style.add(buttons, 'remove').name('Remove selected style guides');
    style
      .add(settings.style, 'method', Object.fromEntries(MOVER_METHODS.map((m) => [METHOD_LABELS[m], m])))
      .name('Interpolation')
      .onChange(() => a.setMethod());
    style
      .add(settings.style, 'mode', { 'Pre-simulation': 'pre', 'Post-simulation': 'post' })
      .name('Mode')
      .onChange(() => a.setMethod());
    style.add(buttons, 'reset').name('Reset sculpt');
    this.emotes = gui.addFolder('Emotes');
    this.shots = gui.addFolder('Shots');
    this.notes = gui.addFolder('Notes');
    this.compare = gui.addFolder('Compare');
    const file = gui.addFolder('File');
    file.add(buttons, 'open').name('Open groom…');
    if (a.samples.length) {
      const samples = file.addFolder('Open sample');
      for (const s of a.samples) samples.add({ open: () => a.openSample(s.id) }, 'open').name(s.label);
    }
    file.add(buttons, 'usda').name('Export USD (.usda)');
    file.add(buttons, 'usdc').name('Export USD (.usdc)');
    file.add(buttons, 'usdz').name('Export USD (.usdz)');
    file.add(buttons, 'abc').name('Export Alembic (.abc)');
    file.add(buttons, 'exportSession').name('Export session…');
    file.add(buttons, 'importSession').name('Import session…');
    file.add(buttons, 'copyLink').name('Copy link');
    // Give every input the accessible name it shows.
    for (const c of gui.controllersRecursive()) {
      for (const input of c.domElement.querySelectorAll('input, select')) input.setAttribute('aria-label', c._name);
    }
  }

  /** Every control shows its setting's current value. */
  refresh(): void {
    this.gui.controllersRecursive().forEach((c) => c.updateDisplay());
  }

  close(): void {
    this.gui.close();
  }

  dispose(): void {
    this.gui.destroy();
  }
}
