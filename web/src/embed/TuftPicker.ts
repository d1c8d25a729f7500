// <tuft-picker>: Tuft's review screen as a custom element (documented on the class).
import { App, type AppOptions, type DrawableKind, type PanelName, type TuftApi, type TuftEventMap } from '../App.js';
import { adoptTuftStyles } from '../ui/styles.js';
import { installBridge, parseOrigins, type Bridge } from './bridge.js';

const KIND_TOKENS: Record<string, DrawableKind> = {
  scalp: 'scalp',
  'render-hairs': 'renderHairs',
  'sim-guides': 'simGuides',
  'style-guides': 'styleGuides',
};
const PANELS: PanelName[] = ['picker', 'tools', 'settings', 'stats', 'timeline'];
/** Attributes that need a fresh groom when they change. */
const RELOAD = ['src', 'scalp-src', 'size', 'seed', 'hairs', 'style-percent', 'autosave', 'panels', 'workers'];

/** Parses `visible="scalp style-guides"`: listed kinds shown, the others hidden. Throws on an unknown word. */
export function parseVisible(v: string): Record<DrawableKind, boolean> {
  const out: Record<DrawableKind, boolean> = { scalp: false, renderHairs: false, simGuides: false, styleGuides: false };
  for (const t of v.split(/[\s,]+/).filter(Boolean)) {
    const k = KIND_TOKENS[t];
    if (!k) throw new Error(`visible: '${t}' is not a kind (expected ${Object.keys(KIND_TOKENS).join(', ')})`);
    out[k] = true;
  }
  return out;
}

// Importable where there is no DOM (server rendering, Node): the class only needs HTMLElement when defined.
const Base = (typeof HTMLElement === 'undefined' ? class {} : HTMLElement) as typeof HTMLElement;

/**
 * `<tuft-picker>`: Tuft's review screen as a custom element for dashboards
 * and shot trackers. Styles live in its shadow root (nothing is added to the
 * page's <head> or globals); several can share a page; removing one frees
 * its GPU resources, its worker and its listeners.
 *
 * ```html
 * <tuft-picker src="/grooms/hero.usda" visible="scalp style-guides" lod="0.25"></tuft-picker>
 * ```
 *
 * Attributes: `src` and `scalp-src` (groom and scalp URLs; the demo creature
 * without `src`), `visible` (the kinds shown: `scalp render-hairs sim-guides
 * style-guides`), `lod` (fraction of render hairs drawn), `points-per-hair`,
 * `panels` (`picker tools settings stats timeline`, or `none`), `size`, `seed`,
 * `hairs`, `style-percent` (the demo), `workers` (the pool sharing a load's
 * render hairs; default: the Performance setting, else one per core), `autosave` (restore and keep an
 * IndexedDB autosave; on unless `autosave="off"`), `confirm-leave` (warn before leaving with unexported
 * edits), `allowed-origins` (turns on the postMessage API for these exact
 * origins).
 *
 * Events (CustomEvent, bubbling): `tuft-ready`, `tuft-selection-change`,
 * `tuft-sculpt-change`, `tuft-error`; see {@link TuftEventMap}.
 */
export class TuftPicker extends Base {
  static readonly observedAttributes = [...RELOAD, 'visible', 'lod', 'points-per-hair', 'allowed-origins', 'confirm-leave'];

  #shadow: ShadowRoot | null = null;
  #app: App | null = null;
  #bridge: Bridge | null = null;
  #ready!: Promise<void>;
  #settle!: { resolve: () => void; reject: (e: unknown) => void };

  constructor() {
    super();
    this.#resetReady();
  }

  #resetReady(): void {
    this.#ready = new Promise<void>((resolve, reject) => (this.#settle = { resolve, reject }));
    this.#ready.catch(() => {});
  }

  /** Resolves when the groom is on screen; rejects with the loading error. */
  get ready(): Promise<void> {
    return this.#ready;
  }

  /** The full automation API of the screen inside (null while not connected). */
  get api(): TuftApi | null {
    return this.#app?.api ?? null;
  }

  /** Messages refused by the postMessage API because of their origin. */
  get rejectedMessages(): number {
    return this.#bridge?.rejected ?? 0;
  }

  connectedCallback(): void {
    if (this.#app) return;
    if (!this.#shadow) {
      this.#shadow = this.attachShadow({ mode: 'open' });
      adoptTuftStyles(this.#shadow);
      if (!this.hasAttribute('tabindex')) this.tabIndex = -1;
    }
    this.#mount();
  }

  disconnectedCallback(): void {
    // A move in the document disconnects and reconnects at once: keep the groom then.
    queueMicrotask(() => {
      if (!this.isConnected) this.#unmount();
    });
  }

  attributeChangedCallback(name: string, old: string | null, value: string | null): void {
    if (!this.#shadow || !this.isConnected || old === value) return;
    // A mount that failed on a bad attribute retries when an attribute changes.
    if (!this.#app) return this.#mount();
    if (name === 'lod' || name === 'points-per-hair') void this.#app.api.setLod(this.#lod());
    else if (name === 'visible') void this.#applyVisible();
    else {
      this.#unmount();
      this.#mount();
    }
  }

  #num(name: string, d: number): number {
    const v = this.getAttribute(name);
    const x = v === null || v.trim() === '' ? NaN : Number(v);
    return Number.isFinite(x) ? x : d;
  }

  #lod(): { fraction?: number; pointsPerHair?: number } {
    return {
      ...(this.hasAttribute('lod') ? { fraction: this.#num('lod', 1) } : {}),
      ...(this.hasAttribute('points-per-hair') ? { pointsPerHair: this.#num('points-per-hair', 16) } : {}),
    };
  }

  async #applyVisible(): Promise<void> {
    const v = this.getAttribute('visible');
    if (v === null || !this.#app) return;
    for (const [k, on] of Object.entries(parseVisible(v))) await this.#app.api.setVisible(k as DrawableKind, on);
  }

  /** The app's options from the attributes; throws naming a bad attribute. */
  options(): AppOptions {
    const size = Math.min(1, Math.max(1e-4, this.#num('size', 1)));
    const hairs = Math.max(0, Math.round(this.#num('hairs', 2_000_000 * size)));
    const panelsAttr = this.getAttribute('panels');
    let panels: AppOptions['panels'];
    if (panelsAttr !== null) {
      const words = panelsAttr.split(/[\s,]+/).filter(Boolean);
      for (const w of words) if (w !== 'none' && !PANELS.includes(w as PanelName)) throw new Error(`panels: '${w}' is not a panel (expected ${PANELS.join(', ')} or none)`);
      panels = Object.fromEntries(PANELS.map((p) => [p, words.includes(p)]));
    }
    // On by default (an embed that forgets the attribute must not lose a
    // reviewer's sculpt on reload); autosave="off" opts out.
    const autosaveAttr = this.getAttribute('autosave');
    const autosave = autosaveAttr === null || !['off', 'false', 'no', '0'].includes(autosaveAttr.trim().toLowerCase());
    const src = this.getAttribute('src');
    const lod = this.#lod();
    return {
      size,
      seed: Math.max(0, Math.round(this.#num('seed', 2022))),
      renderHairs: hairs,
      lod: Math.min(1, Math.max(0, lod.fraction ?? Math.min(1, 500_000 / Math.max(1, hairs)))),
      pointsPerHair: Math.min(64, Math.max(2, Math.round(lod.pointsPerHair ?? 16))),
      stylePercent: Math.min(100, Math.max(0.01, this.#num('style-percent', 5))),
      restore: autosave,
      autosave,
      confirmLeave: this.hasAttribute('confirm-leave'),
      ...(src ? { groomUrl: src } : {}),
      ...(this.getAttribute('scalp-src') ? { scalpUrl: this.getAttribute('scalp-src')! } : {}),
      ...(this.getAttribute('session-src') ? { sessionSrc: this.getAttribute('session-src')! } : {}),
      ...(this.hasAttribute('visible') ? { visible: parseVisible(this.getAttribute('visible')!) } : {}),
      ...(panels ? { panels } : {}),
      ...(this.hasAttribute('workers') ? { workers: Math.max(1, Math.round(this.#num('workers', 1))) } : {}),
    };
  }

  #mount(): void {
    let options: AppOptions;
    let origins: string[] = [];
    try {
      options = this.options();
      const list = this.getAttribute('allowed-origins');
      if (list !== null) origins = parseOrigins(list);
    } catch (e) {
      this.#settle.reject(e);
      this.dispatchEvent(new CustomEvent('tuft-error', { detail: { message: e instanceof Error ? e.message : String(e) }, bubbles: true }));
      return;
    }
    const app = new App(this.#shadow!, options, { events: this, keys: this.#shadow! });
    this.#app = app;
    if (origins.length) this.#bridge = installBridge({ api: () => this.api, origins, id: () => this.id, events: this, window });
    app.api.ready.then(this.#settle.resolve, this.#settle.reject);
  }

  #unmount(): void {
    this.#bridge?.close();
    this.#bridge = null;
    if (this.#app) {
      this.#app.dispose();
      this.#app = null;
      // `ready` is about the next mount now.
      this.#resetReady();
    }
  }

  #need(): TuftApi {
    const a = this.api;
    if (!a) throw new Error('tuft-picker: not connected to a document');
    return a;
  }

  // The method API: the common calls, straight through to the screen's API.
  /** What is on show, the toggles, the selection, the history (see {@link TuftApi.state}). */
  state(): ReturnType<TuftApi['state']> {
    return this.#need().state();
  }
  setVisible(...a: Parameters<TuftApi['setVisible']>): Promise<void> {
    return this.#need().setVisible(...a);
  }
  setScopeToggle(...a: Parameters<TuftApi['setScopeToggle']>): Promise<void> {
    return this.#need().setScopeToggle(...a);
  }
  setLayerToggle(...a: Parameters<TuftApi['setLayerToggle']>): Promise<void> {
    return this.#need().setLayerToggle(...a);
  }
  isolate(...a: Parameters<TuftApi['isolate']>): Promise<void> {
    return this.#need().isolate(...a);
  }
  setLod(...a: Parameters<TuftApi['setLod']>): Promise<void> {
    return this.#need().setLod(...a);
  }
  setView(...a: Parameters<TuftApi['setView']>): Promise<void> {
    return this.#need().setView(...a);
  }
  select(...a: Parameters<TuftApi['select']>): void {
    this.#need().select(...a);
  }
  selectNone(...a: Parameters<TuftApi['selectNone']>): void {
    this.#need().selectNone(...a);
  }
  undo(): Promise<void> {
    return this.#need().undo();
  }
  /** Renames a layer or puts it under another scope (see TuftApi.setLayer). */
  setLayer(...a: Parameters<TuftApi['setLayer']>): Promise<void> {
    return this.#need().setLayer(...a);
  }
  /** Light rig and background (see TuftApi.setLook). */
  setLook(...a: Parameters<TuftApi['setLook']>): Promise<void> {
    return this.#need().setLook(...a);
  }
  /** The view as PNG bytes (see TuftApi.saveImage). */
  saveImage(...a: Parameters<TuftApi['saveImage']>): Promise<Uint8Array> {
    return this.#need().saveImage(...a);
  }
  /** Compares two sides of the groom on show, with the difference map (see TuftApi.compare). */
  compare(...a: Parameters<TuftApi['compare']>): ReturnType<TuftApi['compare']> {
    return this.#need().compare(...a);
  }
  /** A URL that reopens the view on show (see TuftApi.shareLink). */
  shareLink(...a: Parameters<TuftApi['shareLink']>): ReturnType<TuftApi['shareLink']> {
    return this.#need().shareLink(...a);
  }
  /** Splits sim guides of a layer off to a new layer (see TuftApi.splitLayer). */
  splitLayer(...a: Parameters<TuftApi['splitLayer']>): ReturnType<TuftApi['splitLayer']> {
    return this.#need().splitLayer(...a);
  }
  /** The scalp parts holding roots of a layer (see TuftApi.layerParts). */
  layerParts(...a: Parameters<TuftApi['layerParts']>): ReturnType<TuftApi['layerParts']> {
    return this.#need().layerParts(...a);
  }
  redo(): Promise<void> {
    return this.#need().redo();
  }
  exportSession(): Promise<string> {
    return this.#need().exportSession();
  }
  importSession(json: string): Promise<void> {
    return this.#need().importSession(json);
  }
  exportUsd(...a: Parameters<TuftApi['exportUsd']>): Promise<Uint8Array> {
    return this.#need().exportUsd(...a);
  }
  /** Opens groom files (and a scalp), as a drop on the viewport does. */
  open(...a: Parameters<TuftApi['open']>): Promise<void> {
    return this.#need().open(...a);
  }
}

/**
 * Registers the element (nothing registers on import, so the package stays
 * free of side effects). Returns the class registered under `name`.
 */
export function defineTuftPicker(name = 'tuft-picker'): CustomElementConstructor {
  const existing = customElements.get(name);
  if (existing) return existing;
  // One class can back one name only; other names get a subclass.
  const cls = customElements.getName?.(TuftPicker) ? class extends TuftPicker {} : TuftPicker;
  customElements.define(name, cls);
  return cls;
}

declare global {
  interface HTMLElementTagNameMap {
    'tuft-picker': TuftPicker;
  }
  interface HTMLElementEventMap {
    'tuft-ready': CustomEvent<TuftEventMap['tuft-ready']>;
    'tuft-selection-change': CustomEvent<TuftEventMap['tuft-selection-change']>;
    'tuft-sculpt-change': CustomEvent<TuftEventMap['tuft-sculpt-change']>;
    'tuft-error': CustomEvent<TuftEventMap['tuft-error']>;
  }
}
