/**
 * A/B comparison in the app: the Compare folder of the settings panel (sides A and B — the
 * sculpt on show, any method the core has, a shot's frame, or a session file or link — the
 * layout, the wipe, the difference map), the figures the core computed and the guides that
 * differ most (click one to select it and look at it), and over the viewport the side labels,
 * the wipe line and the colour bar with its units.
 */
import type GUI from 'lil-gui';
import { METHOD_LABELS, MOVER_METHODS, type MoverMethod } from '../core/types.js';
import type { CompareFigures, SideSpec } from '../core/compare.js';
import type { SessionShot, StyleState } from '../core/session.js';
import type { CurveRef } from '../picker/PickerModel.js';
import { CompareView, rampGradient, type CompareLayout } from '../viewport/CompareView.js';
import type { Viewport } from '../viewport/Viewport.js';
import type { CompareBody, CompareReply } from '../worker/protocol.js';

/** A side of `compare()`: the sculpt on show, a method, or a session and/or one of its shots' frames. */
export type CompareSideInput =
  | 'current'
  | MoverMethod
  | 'kernel'
  | {
      /** The method (default: the one on show, or the session file's). */
      method?: MoverMethod | 'kernel';
      /** A session: its file's JSON, a share link, or a URL the session file is served at. */
      session?: string;
      /** A shot (of the session on show, or of `session`), posed at `frame` (default its first). */
      shot?: string;
      frame?: number;
    };

export interface CompareOptions {
  /** Default: the sculpt on show. */
  a?: CompareSideInput;
  /** Default: the kernel baseline (KB3) when the mover is on show, else the mover. */
  b?: CompareSideInput;
  /** Two halves with one camera, or a wipe across one view (default side by side). */
  layout?: CompareLayout;
  /** The wipe's place, from the left, in [0, 1] (default 0.5). */
  wipe?: number;
  /** Colour sim guides and scalp by displacement (default true). */
  map?: boolean;
}

/** What `compare()` returns: the core's figures, the sides' names and the most displaced guides. */
export interface CompareSummary extends CompareFigures {
  a: string;
  b: string;
  largest: { layer: number; guide: number; displacement: number }[];
  /** Core time of the comparison, ms. */
  ms: number;
}

export interface CompareHost {
  /** Runs the comparison in the worker (in order with edits), showing its progress. */
  compare(body: CompareBody): Promise<CompareReply>;
  /** A session file's state for the groom on show (throws, saying why, when it is another groom's). */
  sessionState(text: string): Promise<{ state: StyleState; method: MoverMethod }>;
  method(): MoverMethod;
  shots(): SessionShot[];
  layerName(layer: number): string;
  /** Goes back to the rest pose (a comparison is at rest). */
  toRest(): Promise<void>;
  select(refs: CurveRef[]): void;
  showError(text: string): void;
}

/** What the folder's controls hold for one side. */
interface SideForm {
  what: string;
  frame: number;
  session: string;
}

const fmt = (x: number) => (x === 0 ? '0' : Math.abs(x) >= 0.01 ? x.toFixed(4) : x.toExponential(2));

export class ComparePanel {
  #view: CompareView | null = null;
  #summary: CompareSummary | null = null;
  #reply: CompareReply | null = null;
  readonly #form = {
    a: { what: 'current', frame: 1, session: '' } as SideForm,
    b: { what: 'method:kernel-gated', frame: 1, session: '' } as SideForm,
    layout: 'side-by-side' as CompareLayout,
    wipe: 0.5,
    map: true,
    run: () => void this.run().catch(() => {}),
    end: () => this.end(),
  };
  readonly #folder: GUI;
  readonly #sideControls: GUI['controllers'][number][] = [];
  readonly #results: HTMLDivElement;
  readonly #overlay: HTMLDivElement;

  constructor(
    folder: GUI,
    viewportEl: HTMLElement,
    private readonly viewport: Viewport,
    private readonly host: CompareHost,
  ) {
    this.#folder = folder;
    for (const side of ['a', 'b'] as const) {
      const f = this.#form[side];
      const S = side.toUpperCase();
      this.#sideControls.push(folder.add(f, 'what', this.#choices()).name(`Side ${S}`));
      folder.add(f, 'frame', 0, 10000, 1).name(`Side ${S} shot frame`);
      folder.add(f, 'session').name(`Side ${S} session (link or URL)`);
      folder.add({ choose: () => this.#chooseSession(side) }, 'choose').name(`Side ${S} session file…`);
    }
    folder
      .add(this.#form, 'layout', { 'Side by side': 'side-by-side', Wipe: 'wipe' })
      .name('Compare layout')
      .onChange(() => this.#restyle());
    folder.add(this.#form, 'wipe', 0, 1, 0.01).name('Wipe position').onChange(() => this.#restyle());
    folder.add(this.#form, 'map').name('Difference map').onChange(() => this.#restyle());
    folder.add(this.#form, 'run').name('Compare');
    folder.add(this.#form, 'end').name('End comparison');
    this.#results = Object.assign(document.createElement('div'), { className: 'tuft-compare-results' });
    this.#results.setAttribute('role', 'region');
    this.#results.setAttribute('aria-label', 'Comparison figures');
    folder.$children.append(this.#results);
    this.#overlay = Object.assign(document.createElement('div'), { className: 'tuft-compare-overlay' });
    this.#overlay.hidden = true;
    viewportEl.append(this.#overlay);
    new ResizeObserver(() => this.#restyle()).observe(viewportEl);
    this.#label();
  }

  /** Picks a session file from disk for a side and compares with it. */
  #chooseSession(side: 'a' | 'b'): void {
    const input = Object.assign(document.createElement('input'), { type: 'file', accept: '.json,application/json' });
    input.addEventListener('change', () => {
      const file = input.files?.[0];
      if (!file) return;
      void file.text().then((json) => {
        Object.assign(this.#form[side], { what: 'session', session: json });
        this.#folder.controllersRecursive().forEach((c) => c.updateDisplay());
        return this.run();
      }).catch(() => {});
    });
    input.click();
  }

  /** The sides' menu: the sculpt on show, every method, every shot, a session. */
  #choices(): Record<string, string> {
    const c: Record<string, string> = { 'Sculpt on show': 'current' };
    for (const m of MOVER_METHODS) c[METHOD_LABELS[m]] = `method:${m}`;
    for (const s of this.host.shots()) c[`Shot ${s.name}`] = `shot:${s.name}`;
    c['Session (link or URL below)'] = 'session';
    return c;
  }

  /** Follows the session's shots (the sides' menus list them). */
  refresh(): void {
    const choices = this.#choices();
    for (const c of this.#sideControls) {
      const now = c.getValue() as string;
      c.options(choices);
      if (Object.values(choices).includes(now)) c.setValue(now);
    }
    this.#label();
  }

  get active(): boolean {
    return this.#view !== null;
  }

  get summary(): CompareSummary | null {
    return this.#summary;
  }

  /** Runs the comparison the folder describes. */
  run(): Promise<CompareSummary> {
    const side = (f: SideForm): CompareSideInput => {
      if (f.what === 'current') return 'current';
      if (f.what.startsWith('method:')) return f.what.slice(7) as MoverMethod;
      if (f.what.startsWith('shot:')) return { shot: f.what.slice(5), frame: f.frame };
      return { session: f.session };
    };
    return this.compare({ a: side(this.#form.a), b: side(this.#form.b), layout: this.#form.layout, wipe: this.#form.wipe, map: this.#form.map });
  }

  /** What a side's input means for the worker, and its name. */
  async #resolve(s: CompareSideInput): Promise<{ spec: SideSpec; label: string }> {
    const kernel = (m: MoverMethod | 'kernel'): MoverMethod => (m === 'kernel' ? 'kernel-gated' : m);
    if (s === 'current') return { spec: { method: this.host.method() }, label: `Sculpt on show (${METHOD_LABELS[this.host.method()]})` };
    if (typeof s === 'string') {
      const m = kernel(s);
      if (!MOVER_METHODS.includes(m)) throw new Error(`'${s}' is not a side: expected current, kernel or one of ${MOVER_METHODS.join(', ')}`);
      return { spec: { method: m }, label: METHOD_LABELS[m] };
    }
    const parts: string[] = [];
    let spec: SideSpec = { method: this.host.method() };
    if (s.session !== undefined) {
      if (!s.session.trim()) throw new Error('the session side needs a session: paste a share link or a session file URL');
      const got = await this.host.sessionState(s.session.trim());
      spec = { state: got.state, method: got.method };
      parts.push('session');
    }
    if (s.method) spec.method = kernel(s.method);
    parts.push(METHOD_LABELS[spec.method]);
    if (s.shot !== undefined) {
      spec = { ...spec, shot: s.shot, ...(s.frame !== undefined ? { frame: s.frame } : {}) };
      parts.unshift(`Shot ${s.shot}${s.frame !== undefined ? ` frame ${s.frame}` : ''}`);
    }
    return { spec, label: parts.join(', ') };
  }

  /** Compares two sides and shows them; resolves with the core's figures. */
  async compare(o: CompareOptions = {}): Promise<CompareSummary> {
    try {
      const a = await this.#resolve(o.a ?? 'current');
      const b = await this.#resolve(o.b ?? (this.host.method() === 'mover' ? 'kernel-gated' : 'mover'));
      await this.host.toRest();
      const r = await this.host.compare({ a: a.spec, b: b.spec, largest: 10 });
      const d = this.viewport.groom;
      if (!d) throw new Error('no groom is shown');
      this.#drop();
      this.#reply = r;
      this.#view = new CompareView(d, { a: r.a, b: r.b, perGuide: r.result.perGuide, scalp: r.result.scalp, scale: r.result.maxDisplacement });
      this.viewport.compare = this.#view;
      if (o.layout) this.#form.layout = o.layout;
      if (o.wipe !== undefined) this.#form.wipe = Math.min(1, Math.max(0, o.wipe));
      if (o.map !== undefined) this.#form.map = o.map;
      const { perGuide: _p, scalp: _s, largest, ...figures } = r.result;
      this.#summary = { ...figures, a: a.label, b: b.label, largest, ms: r.ms };
      this.#folder.controllersRecursive().forEach((c) => c.updateDisplay());
      this.#show();
      this.#restyle();
      await this.viewport.nextFrame();
      return this.#summary;
    } catch (e) {
      this.host.showError(`Could not compare: ${e instanceof Error ? e.message : String(e)}`);
      throw e;
    }
  }

  /** Ends the comparison: one view of the groom on show again. */
  end(): void {
    if (!this.#view) return;
    this.#drop();
    this.#summary = null;
    this.#results.replaceChildren();
    this.#overlay.hidden = true;
    this.viewport.requestRender();
  }

  #drop(): void {
    this.viewport.compare = null;
    this.#view?.dispose();
    this.#view = null;
    this.#reply = null;
  }

  /** Layout, wipe and map changed: the view and the overlay follow. */
  #restyle(): void {
    const v = this.#view;
    if (!v) return;
    v.layout = this.#form.layout;
    v.wipe = this.#form.wipe;
    v.map = this.#form.map;
    const r = this.#region();
    const width = this.#overlay.clientWidth || 1;
    v.region = { x0: r.x0 / width, x1: r.x1 / width };
    const o = this.#overlay;
    o.dataset.layout = v.layout;
    o.style.setProperty('--wipe', String(v.wipe));
    o.style.setProperty('--x0', `${r.x0}px`);
    o.style.setProperty('--x1', `${r.x1}px`);
    o.querySelector<HTMLElement>('.tuft-compare-bar')!.hidden = !v.map;
    this.viewport.requestRender();
  }

  /** The part of the viewport no panel covers (the picker and tools on the left, the settings on the right). */
  #region(): { x0: number; x1: number } {
    const box = this.#overlay.getBoundingClientRect();
    const mid = box.left + box.width / 2;
    let [x0, x1] = [box.left, box.right];
    const root = this.#overlay.closest('.tuft-app') ?? document;
    for (const e of root.querySelectorAll<HTMLElement>('.tuft-picker, .tuft-toolbar, .tuft-app > .lil-gui')) {
      const r = e.getBoundingClientRect();
      if (!r.width || !r.height || getComputedStyle(e).display === 'none' || r.top > box.top + box.height / 2) continue;
      if (r.right < mid) x0 = Math.max(x0, r.right);
      else if (r.left > mid) x1 = Math.min(x1, r.left);
    }
    if (x1 - x0 < 0.3 * box.width) [x0, x1] = [box.left, box.right];
    return { x0: x0 - box.left, x1: x1 - box.left };
  }

  /** The figures, the largest differences and the overlay for the comparison on show. */
  #show(): void {
    const s = this.#summary!;
    const row = (k: string, v: string) => {
      const tr = document.createElement('tr');
      tr.append(Object.assign(document.createElement('th'), { textContent: k }), Object.assign(document.createElement('td'), { textContent: v }));
      return tr;
    };
    const table = document.createElement('table');
    table.append(
      row('A', s.a),
      row('B', s.b),
      row('Max displacement', `${fmt(s.maxDisplacement)} units`),
      row('Mean displacement', `${fmt(s.meanDisplacement)} units`),
      row('95th percentile', `${fmt(s.p95Displacement)} units`),
      row('Max length change', `${(100 * s.lengthChangeMax).toFixed(2)} %`),
      row('Guides moved (> 1 % of length)', `${s.guidesMoved} of ${s.guides}`),
    );
    const list = document.createElement('ol');
    list.setAttribute('aria-label', 'Largest differences');
    for (const x of s.largest) {
      const b = Object.assign(document.createElement('button'), { type: 'button', textContent: `${this.host.layerName(x.layer)} #${x.guide}: ${fmt(x.displacement)}` });
      b.setAttribute('aria-label', `Go to sim guide ${x.guide} of ${this.host.layerName(x.layer)}, displaced ${fmt(x.displacement)} units`);
      b.addEventListener('click', () => this.goTo(x.layer, x.guide));
      const li = document.createElement('li');
      li.append(b);
      list.append(li);
    }
    this.#results.replaceChildren(table, Object.assign(document.createElement('h4'), { textContent: 'Largest differences' }), list);
    const bar = Object.assign(document.createElement('div'), { className: 'tuft-compare-bar' });
    bar.setAttribute('role', 'img');
    bar.setAttribute('aria-label', `Colour scale: displacement from 0 to ${fmt(s.maxDisplacement)} scene units`);
    const ramp = Object.assign(document.createElement('div'), { className: 'tuft-compare-ramp' });
    ramp.style.background = rampGradient();
    bar.append(
      Object.assign(document.createElement('span'), { textContent: '0' }),
      ramp,
      Object.assign(document.createElement('span'), { textContent: `${fmt(s.maxDisplacement)} units` }),
    );
    this.#overlay.replaceChildren(
      Object.assign(document.createElement('div'), { className: 'tuft-compare-label tuft-compare-a', textContent: `A: ${s.a}` }),
      Object.assign(document.createElement('div'), { className: 'tuft-compare-label tuft-compare-b', textContent: `B: ${s.b}` }),
      Object.assign(document.createElement('div'), { className: 'tuft-compare-wipe' }),
      bar,
    );
    this.#overlay.hidden = false;
  }

  /** Selects a sim guide of the comparison and turns the camera to it. */
  goTo(layer: number, guide: number): void {
    this.host.select([{ kind: 'simGuides', layer, index: guide }]);
    const p = this.#reply?.a[layer];
    const off = this.viewport.groom?.simGuides.offsets[layer];
    if (p && off) {
      const [s, e] = [off[guide], off[guide + 1]];
      const m = 3 * Math.floor((s + e) / 2);
      const cam = this.viewport.camera;
      const target = this.viewport.controls.target;
      const dir = cam.position.clone().sub(target);
      target.set(p[m], p[m + 1], p[m + 2]);
      cam.position.copy(target).add(dir.multiplyScalar(0.6));
      this.viewport.controls.update();
    }
    this.viewport.requestRender();
  }

  /** Every input gets the accessible name it shows. */
  #label(): void {
    for (const c of this.#folder.controllersRecursive()) {
      for (const input of c.domElement.querySelectorAll('input, select')) input.setAttribute('aria-label', c._name);
    }
  }
}
