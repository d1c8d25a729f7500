/**
 * Tuft's main screen, composed of parts with one job each: the viewport,
 * the groom on screen and its hair picker (`app/GroomView`), the groom
 * loader, session I/O and the autosave, the settings panel, the tool bar and
 * shortcuts, the stroke pipeline (`sculpt/StrokeController`), the timeline,
 * the stats readout and the messages; plus the typed automation API on
 * `window.tuft` (`app/testApi`). The composer owns the order of edits (one
 * chain into the core worker) and the undo history.
 */
import type { MoverMethod, Scope, ExportFormat } from './core/tuft.js';
import { clampWorkers, CoreClient, defaultWorkers } from './worker/CoreClient.js';
import type { EditOp, EditReply, EmoteOp, FileBytes, GroomPayload, HistoryInfo, ShotFrameReply, ShotOp } from './worker/protocol.js';
import type { SessionShot } from './core/session.js';
import { Timeline } from './ui/Timeline.js';
import { ProgressBar } from './ui/ProgressBar.js';
import { StatsReadout } from './ui/StatsReadout.js';
import { Viewport } from './viewport/Viewport.js';
import type { CurveRef, SelectMode } from './picker/PickerModel.js';
import { PointerTool } from './sculpt/PointerTool.js';
import { StrokeController } from './sculpt/StrokeController.js';
import type { GroomRef } from './persist/sessionFile.js';
import type { AppEnvironment, AppOptions, AppState, BrushSettings, TuftApi, TuftEventMap } from './app/api.js';
import { EmotesPanel } from './app/EmotesPanel.js';
import { ShotsPanel } from './app/ShotsPanel.js';
import { NotesPanel } from './app/NotesPanel.js';
import { ComparePanel } from './app/ComparePanel.js';
import { Pictures } from './app/Pictures.js';
import { GroomLoader, SAMPLES, type SampleId } from './app/GroomLoader.js';
import { GroomView } from './app/GroomView.js';
import { Messages } from './app/Messages.js';
import { SessionIO } from './app/SessionIO.js';
import { ShareIO } from './app/ShareIO.js';
import { SettingsPanel, type StyleSettings } from './app/SettingsPanel.js';
import { askRegenerate, boxSelect, pickAt } from './app/picking.js';
import { makeApi } from './app/testApi.js';
import { Toolbar } from './app/Toolbar.js';
import { download, message } from './app/util.js';

export * from './app/api.js';
export { localTime } from './app/util.js';

export class App {
  readonly viewport: Viewport;
  readonly api: TuftApi;
  readonly core: CoreClient;
  /** The Performance settings: workers sharing whole-groom work (from the next load). */
  readonly #performance: { workers: number };
  readonly view: GroomView;
  readonly messages: Messages;
  readonly loader: GroomLoader;
  readonly session: SessionIO;
  readonly settings: SettingsPanel;
  readonly emotesPanel: EmotesPanel;
  readonly shots: ShotsPanel;
  readonly notes: NotesPanel;
  readonly compare: ComparePanel;
  readonly pictures: Pictures;
  readonly share: ShareIO;
  readonly toolbar: Toolbar;
  readonly tool: PointerTool;
  readonly strokes: StrokeController;
  readonly timeline: Timeline;
  // Defaults that visibly move hair on a first stroke at the demo's framing.
  readonly brush: BrushSettings = { radius: 100, strength: 0.7, falloff: 0.5, bend: 0, shrink: false, symmetry: false };
  /** The latest pick's and brush step's timings (`state().timings`). */
  readonly timings: { pickMs?: number; pickCoreMs?: number; brushCoreMs?: number; brushFrameMs?: number } = {};
  readonly #style: StyleSettings = { percent: 5, seed: 1, method: 'mover', mode: 'pre' };
  readonly #root: HTMLElement;
  readonly #stats: StatsReadout;
  #source = 'demo creature';
  #warnings: string[] = [];
  #history: HistoryInfo | null = null;
  #savedRevision = 0;
  #editChain: Promise<unknown> = Promise.resolve();
  readonly #events: EventTarget;
  /** Undoes every listener on the page or the host (dispose). */
  readonly #cleanup: (() => void)[] = [];
  #disposed = false;

  /**
   * Builds the screen inside `host` (an element of the page, or a shadow
   * root): the viewport, the picker, the tools and the settings panel.
   */
  constructor(host: HTMLElement | ShadowRoot, public options: AppOptions, env: AppEnvironment = {}) {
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
    this.messages = new Messages(root, new ProgressBar(root), (text) => this.#emit('tuft-error', { message: text }));
    this.#performance = { workers: clampWorkers(options.workers ?? storedWorkers() ?? defaultWorkers()) };
    this.core = new CoreClient({ workers: this.#performance.workers, keep: env.keepPool });
    this.core.onNotice = (text) => this.messages.showError(text);
    this.#stats = new StatsReadout(root);
    this.#style.percent = options.stylePercent;
    this.#style.seed = options.seed;
    const refresh = () => this.settings.refresh();
    this.view = new GroomView(root, this.viewport, options, {
      refreshSettings: refresh,
      selectionChanged: (selection) => this.#emit('tuft-selection-change', { selection }),
      renameLayer: (l, name) => void this.setLayer(l, { name }).catch(() => {}),
      setLayerScope: (l, scope) => void this.setLayer(l, { scope }).catch(() => {}),
      layerParts: (l) => this.layerParts(l),
      splitLayer: (l, to) => this.splitLayer(l, to),
    });
    this.strokes = new StrokeController(this.viewport, this.brush, {
      edit: (op) => this.#edit(op),
      targets: () => this.view.brushTargets(),
      anyStyleSelected: () => this.view.anyStyleSelected(),
    }, this.timings);
    this.tool = new PointerTool(this.viewport.renderer.domElement, this.viewport.controls as never, {
      pick: (x, y, mode) => void this.pickAt(x, y, mode),
      box: (x0, y0, x1, y1, mode) => void this.boxSelect(x0, y0, x1, y1, mode),
      strokeBegin: (kind, x, y, invert, pressure) => (this.compare.end(), this.strokes.begin(kind, x, y, invert, pressure)),
      strokeMove: (x, y, pressure) => this.strokes.move(x, y, pressure),
      strokeEnd: () => void this.strokes.end(),
      brushRadius: () => this.brush.radius,
      adjust: (what, value) => {
        this.brush[what] = what === 'radius' ? Math.round(value) : Math.round(value * 100) / 100;
        refresh();
      },
    });
    this.toolbar = new Toolbar(root, this.tool, this.brush, {
      undo: () => void this.undo(),
      redo: () => void this.redo(),
      selectNone: () => this.view.model?.selectNone(),
      shotKey: (what) => (what === 'key' ? this.timeline.keyAction('key') : void this.timeline.toKey(what === 'prev' ? -1 : 1).catch(() => {})),
    });
    this.timeline = new Timeline(
      root,
      {
        start: async (source) => this.view.drawFrame(await this.#playback(() => this.core.playback({ op: 'start', source }))),
        seek: async (frame) => this.view.drawFrame(await this.#playback(() => this.core.playback({ op: 'seek', frame }))),
        stop: async () => {
          const r = await this.#playback(() => this.core.stopPlayback());
          this.view.restoreScalp();
          this.view.applyChange(r.change);
          this.view.fitBounds();
        },
        shotFrame: (f) => this.shots.frame(f),
        key: (what, f) => void this.shots.key(what, f).catch(() => {}),
      },
      (e) => this.messages.showError(`Playback failed: ${message(e)}`),
    );
    this.session = new SessionIO(
      {
        edit: (op) => this.#edit(op),
        layerNames: () => (this.view.payload ? this.view.fileLayerNames : null),
        setMethod: (method, mode) => this.setMethod(method, mode),
        showMethod: (method, mode) => {
          this.#style.method = method;
          this.#style.mode = mode;
          refresh();
        },
        markSaved: (revision = this.#history?.revision ?? 0) => void (this.#savedRevision = revision),
      },
      this.messages,
      options.autosave,
    );
    this.pictures = new Pictures(this.viewport, this.messages, () => this.#source.split(' + ')[0].replace(/\.[^.]*$/, '').replace(/\s+/g, '-') || 'groom');
    this.settings = this.#buildSettings();
    this.emotesPanel = new EmotesPanel(this.settings.emotes, (op) => void this.editEmotes(op).catch(() => {}), (name, w) => void this.shots.key('key', this.timeline.state.frame, { [name]: w }).catch(() => {}));
    const share = { sessionJson: () => this.session.json(), importSession: (j: string, n: string) => this.importSession(j, n), hasWork: () => !!this.#history?.canUndo };
    this.share = new ShareIO({ ...share, viewport: this.viewport, view: this.view, timeline: this.timeline, messages: this.messages, groom: () => ({ ref: this.session.groom, urls: this.loader.sourceUrls, renderHairs: this.options.renderHairs }) });
    this.shots = new ShotsPanel(this.settings.shots, this.core, this.timeline, { edit: (op) => this.#edit(op), inOrder: (f) => this.#playback(f), draw: (r) => this.#drawShot(r) });
    const notesHost = { edit: (op: EditOp) => this.#edit(op), selection: () => this.view.model?.selection() ?? [], showError: (t: string) => this.messages.showError(t) };
    this.notes = new NotesPanel(this.settings.notes, viewportEl, this.viewport, this.timeline, notesHost);
    this.compare = new ComparePanel(this.settings.compare, viewportEl, this.viewport, {
      ...notesHost,
      compare: (body) => this.#playback(() => this.core.compare(body, (s, f) => this.messages.progress.show(s, f))).finally(() => this.messages.hideProgress()),
      sessionState: async (text) => ((s) => ({ state: s.state, method: s.method }))(this.session.checked(await this.share.sessionText(text), 'the compared session')),
      method: () => this.#history?.method ?? 'mover',
      shots: () => this.#history?.shots ?? [],
      layerName: (l) => this.view.payload?.layers[l]?.name ?? `layer ${l}`,
      toRest: () => (this.timeline.posed ? this.timeline.rest() : Promise.resolve()),
      select: (refs) => this.view.model?.select(refs, 'replace'),
    });
    // A narrow embed starts with the settings folded, so the groom is visible.
    if (root.clientWidth > 0 && root.clientWidth <= 960) this.settings.close();
    this.viewport.onFrame = () => {
      this.#stats.update(this.view.statsValues());
      this.notes.place();
    };
    this.#cleanup.push(this.toolbar.installKeys(env.keys ?? root));
    if (options.confirmLeave) {
      const leave = (e: BeforeUnloadEvent) => {
        if (!this.unsaved) return;
        e.preventDefault();
        e.returnValue = '';
      };
      window.addEventListener('beforeunload', leave);
      this.#cleanup.push(() => window.removeEventListener('beforeunload', leave));
    }
    this.loader = new GroomLoader(root, this.core, options, this.messages, {
      unsaved: () => this.unsaved,
      show: (g, ref, files) => this.#show(g, ref, files),
      importSession: (json, name) => this.importSession(json, name),
      lastFiles: () => this.session.lastFiles(),
    });
    this.api = makeApi(this, this.loader.start());
  }

  #buildSettings(): SettingsPanel {
    const v = this.view;
    const look = this.viewport.look;
    return new SettingsPanel(this.#root, { lod: v.lod, brush: this.brush, style: this.#style, budget: this.viewport.budget, look, pictures: this.pictures.settings, performance: this.#performance }, {
      setWorkers: (n) => this.setWorkers(n),
      setLook: () => this.viewport.setLook(look),
      saveImage: () => void this.pictures.downloadImage(),
      recordTurntable: () => void this.pictures.downloadTurntable(),
      setVisible: (k, on) => v.setVisible(k, on),
      visibleScopes: (k) => v.visibleScopes(k),
      setLod: (l) => v.setLod(l),
      setMethod: () => void this.setMethod(this.#style.method, this.#style.mode),
      regenerate: () => void this.regenerateStyleGuides(this.#style.percent, this.#style.seed, true),
      addStyleGuides: () => void this.addSelectedAsStyleGuides(),
      removeStyleGuides: () => void this.removeSelectedStyleGuides(),
      resetSculpt: () => void this.resetSculpt(),
      open: () => this.loader.chooseGroom(),
      samples: this.options.samplesUrl ? SAMPLES : [],
      openSample: (id) => void this.loader.openSample(id as SampleId).catch(() => {}),
      export: (f) => void this.download(f),
      exportSession: () => void this.session.download(this.#source),
      copyLink: () => void this.share.copy(),
      importSession: () => this.loader.chooseSession(),
    });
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
    this.tool.dispose();
    this.settings.dispose();
    this.timeline.dispose();
    this.view.dispose();
    this.viewport.dispose();
    this.core.dispose();
    this.#root.remove();
  }

  get unsaved(): boolean {
    return (this.#history?.revision ?? 0) !== this.#savedRevision;
  }

  /** Puts a loaded groom on screen, with a fresh picker, and restores its autosave. */
  async #show(g: GroomPayload, ref: GroomRef, files: FileBytes[] | null): Promise<void> {
    this.compare.end();
    this.messages.report('uploading to the GPU', 0.97);
    this.session.setGroom(ref, files);
    this.#source = g.source;
    this.#warnings = g.warnings;
    this.#history = g.history;
    this.#savedRevision = g.history.revision;
    const name = this.#root.querySelector('.tuft-groom-name');
    if (name) name.textContent = g.source;
    this.timeline.reset(g.animation.frames, g.animation.fps, g.motionFrames);
    this.view.show(g);
    this.#refreshPanels();
    await this.viewport.nextFrame();
    this.messages.hideProgress();
    if (this.options.restore) await this.session.restore();
    // A share link opens once, on the first groom.
    const [share, src] = [this.options.share ?? null, this.options.sessionSrc ?? null];
    this.options = { ...this.options, share: undefined, sessionSrc: undefined };
    await this.share.apply(share, src);
    this.#emit('tuft-ready', { source: g.source, layers: g.layers });
  }

  pickAt(x: number, y: number, mode: SelectMode = 'replace'): Promise<CurveRef | null> {
    return pickAt(this, x, y, mode);
  }

  boxSelect(x0: number, y0: number, x1: number, y1: number, mode: SelectMode = 'replace'): Promise<CurveRef[]> {
    return boxSelect(this, x0, y0, x1, y1, mode);
  }

  // ---- edits -------------------------------------------------------------------------

  /** Renames a layer or puts it under another scope; undoable, autosaved, saved with the groom. */
  async setLayer(layer: number, to: { name?: string; scope?: Scope }): Promise<void> {
    await this.#edit({ op: 'setLayer', layer, ...to });
    this.viewport.requestRender();
  }

  async splitLayer(layer: number, to: { name: string; curves?: number[]; part?: number }): Promise<{ layer: number; added: number[] }> {
    const curves = to.part === undefined ? (to.curves ?? [...(this.view.model?.selected('simGuides', layer) ?? [])]) : undefined;
    const r = await this.#edit({ op: 'splitLayer', layer, name: to.name, ...(curves ? { curves } : { part: to.part }) });
    const added = r.added ?? [0, 0];
    const g = this.view.payload;
    const name = g?.layers[layer + 1]?.name ?? to.name;
    const n = g ? g.curves[layer + 1].offsets.length - 1 : 0;
    const extra = added[0] + added[1];
    this.messages.showNotice(`Split ${n.toLocaleString()} sim guides off to ${name}${extra ? `; ${extra} became style guides to keep the sculpt` : ''}. Undo puts them back.`);
    return { layer: layer + 1, added };
  }

  async layerParts(layer: number): Promise<{ part: number; curves: number; faces: number }[]> {
    return (await this.#edit({ op: 'layerParts', layer })).parts ?? [];
  }

  /** Runs an edit in the worker (in order with every other edit) and shows what changed. */
  #edit(op: EditOp): Promise<EditReply> {
    const run = async () => {
      const showProgress = op.op === 'regenerate' || op.op === 'setMethod' || op.op === 'splitLayer';
      if (this.#disposed) throw new Error('this Tuft view was removed (disposed)');
      const r = await this.core.edit(op, showProgress ? (s, f) => this.messages.progress.show(s, f) : undefined);
      if (showProgress) this.messages.hideProgress();
      const revised = r.history.revision !== this.#history?.revision;
      this.#history = r.history;
      // A comparison is of the state it was made on.
      if (r.groom || r.change.layers.length) this.compare.end();
      if (r.groom) this.view.reshow(r.groom);
      this.view.applyChange(r.change);
      this.view.relayer(r.layers);
      // A brush step changes no panel and leaves the moved layers unculled: the stroke's end
      // refreshes the panels and fits the bounds once (each step cost the UI thread a layout).
      if (op.op !== 'strokeStep') {
        this.#refreshPanels();
        this.view.fitBounds();
      }
      if (revised && op.op !== 'strokeBegin' && op.op !== 'state')
        this.#emit('tuft-sculpt-change', {
          label: op.op,
          revision: r.history.revision,
          layers: r.change.layers.map((c) => c.layer),
          canUndo: r.history.canUndo,
          canRedo: r.history.canRedo,
        });
      if (r.change.layers.length || r.groom || ['strokeEnd', 'undo', 'redo', 'setLayer', 'setActiveShot'].includes(op.op)) this.session.schedule();
      return r;
    };
    // Pre-simulation sculpts set the rest the simulation runs from, so they
    // are made at rest; a new mover (method, mode, style guides) starts at rest too.
    const atRestOnly = op.op === 'setMethod' || op.op === 'regenerate' || (this.#history?.mode === 'pre' && op.op !== 'state' && !op.op.includes('Shot') && op.op !== 'deleteKey');
    if (atRestOnly && this.timeline.posed) void this.timeline.rest();
    const p = this.#editChain.then(run, run);
    this.#editChain = p.catch(() => {});
    return p.catch((e) => {
      this.messages.hideProgress();
      this.messages.showError(`Could not ${op.op.replace(/([A-Z])/g, ' $1').toLowerCase()}: ${message(e)}`);
      throw e;
    });
  }

  #refreshPanels(): void {
    if (!this.#history) return;
    this.toolbar.refreshHistory(this.#history);
    this.emotesPanel.refresh(this.#history.emotes);
    this.shots.refresh(this.#history);
    this.notes.refresh(this.#history.notes);
    this.compare.refresh();
  }

  /** Draws a shot's frame (its blend posed, on its motion) and the weights it has. */
  #drawShot(r: ShotFrameReply): void {
    if (r.frame) this.view.drawFrame(r.frame);
    else if (r.change) this.view.applyChange(r.change);
    this.emotesPanel.refresh((this.#history = r.history).emotes);
  }

  /** Runs a playback request in order with the edits. */
  #playback<T>(f: () => Promise<T>): Promise<T> {
    if (this.#disposed) return Promise.reject(new Error('this Tuft view was removed (disposed)'));
    const p = this.#editChain.then(f, f);
    this.#editChain = p.catch(() => {});
    return p;
  }

  /** Resolves when every edit queued so far is done and the autosave has written it. */
  async settled(): Promise<void> {
    await this.#editChain;
    await this.session.autosave.idle;
  }

  exportSession(): Promise<string> {
    return this.session.exportJson();
  }

  importSession(json: string, name = 'session file'): Promise<void> {
    return this.session.import(json, name);
  }

  /** Runs an edit, then waits for the frame that shows it. */
  async #editAndDraw(op: EditOp): Promise<void> {
    await this.#edit(op);
    await this.viewport.nextFrame();
  }

  undo(): Promise<void> {
    return this.#editAndDraw({ op: 'undo' });
  }

  redo(): Promise<void> {
    return this.#editAndDraw({ op: 'redo' });
  }

  /** Re-picks the style guides and carries the sculpt to them; with `ask` (the panel's button), asks first when the carry is rough. */
  async regenerateStyleGuides(percent: number, seed: number, ask = false): Promise<void> {
    Object.assign(this.#style, { percent, seed });
    this.settings.refresh();
    if (ask && !(await askRegenerate((op) => this.#edit(op), this.view.model?.layerInfo ?? [], percent, seed))) return;
    await this.#editAndDraw({ op: 'regenerate', percent, seed });
  }

  /** Adds (or removes) the selected sim guides as style guides, layer by layer; says so when none is selected. */
  async #editSelected(add: boolean): Promise<void> {
    const m = this.view.model;
    if (!m) return;
    let any = false;
    for (let l = 0; l < m.layerInfo.length; l++) {
      const styles = new Set(this.view.styleSources[l]);
      const sims = add ? [...m.selected('simGuides', l)] : [...m.selected('styleGuides', l), ...[...m.selected('simGuides', l)].filter((s) => styles.has(s))];
      if (!sims.length) continue;
      any = true;
      await this.#edit({ op: add ? 'addStyleGuides' : 'removeStyleGuides', layer: l, sims });
    }
    if (!any)
      this.messages.showError(
        add ? 'Select sim guides first (make sim guides visible and pickable, then click or box-select them)' : 'Select style guides (or the sim guides they come from) first',
      );
    await this.viewport.nextFrame();
  }

  addSelectedAsStyleGuides(): Promise<void> {
    return this.#editSelected(true);
  }

  removeSelectedStyleGuides(): Promise<void> {
    return this.#editSelected(false);
  }

  resetSculpt(): Promise<void> {
    return this.#editAndDraw({ op: 'resetSculpt' });
  }

  editEmotes(op: EmoteOp): Promise<void> {
    return this.#editAndDraw(op);
  }

  editShots(op: ShotOp): Promise<void> {
    return this.#editAndDraw(op);
  }

  editNotes(op: EditOp): Promise<void> {
    return this.#editAndDraw(op);
  }

  shotList(): { shots: SessionShot[]; active: string | null } {
    return { shots: this.#history?.shots ?? [], active: this.#history?.shot ?? null };
  }

  async setMethod(method: MoverMethod | 'kernel', mode: 'pre' | 'post'): Promise<void> {
    // "kernel" is KB2 with the normal gate (the strongest kernel variant, algorithms.md).
    const m: MoverMethod = method === 'kernel' ? 'kernel-gated' : method;
    this.#style.method = m;
    this.#style.mode = mode;
    this.settings.refresh();
    await this.#editAndDraw({ op: 'setMethod', method: m, mode });
  }

  /** The groom on show as USD or Alembic bytes; what is on show counts as saved. */
  async exportBytes(encoding: ExportFormat): Promise<FileBytes> {
    const f = await this.core.exportUsd(encoding);
    this.#savedRevision = this.#history?.revision ?? 0;
    return f;
  }

  /** Asks for a file download of the groom as USD or Alembic. */
  async download(encoding: ExportFormat): Promise<void> {
    try {
      const f = await this.exportBytes(encoding);
      const mime = { usda: 'text/plain', usdc: 'application/octet-stream', usdz: 'model/vnd.usdz+zip', abc: 'application/octet-stream' }[encoding];
      download(f.name, f.bytes as BlobPart, mime);
    } catch (e) {
      this.messages.showError(`Could not export: ${message(e)}`);
    }
  }

  state(): AppState {
    const v = this.view;
    const m = v.model;
    const clone = <T>(x: T): T => JSON.parse(JSON.stringify(x)) as T;
    return {
      loaded: this.viewport.groom !== null,
      source: this.#source,
      warnings: [...this.#warnings],
      layers: m?.layerInfo ?? v.payload?.layers ?? [],
      visible: {
        scalp: v.showScalp,
        renderHairs: v.visibleEverywhere('renderHairs'),
        simGuides: v.visibleEverywhere('simGuides'),
        styleGuides: v.visibleEverywhere('styleGuides'),
      },
      picker: m ? { scopes: clone(m.scopes), layers: clone(m.layers), isolated: m.isolated } : { scopes: {} as never, layers: [], isolated: null },
      selection: m?.selection() ?? [],
      styleGuides: v.styleSources.map((s) => Array.from(s)),
      tool: this.tool.tool,
      brush: { ...this.brush },
      history: this.#history,
      unsaved: this.unsaved,
      lod: { ...v.lod },
      look: { ...this.viewport.look },
      stats: v.statsValues(),
      timings: v.payload ? { ...v.payload.timings, ...this.timings } : null,
      error: this.messages.error,
      progress: [...this.messages.progressLog],
      notice: this.messages.notice,
      highlightedScope: this.viewport.groom?.scalp.highlighted ?? null,
      workers: this.core.workers,
      pool: this.core.lastPool && { ...this.core.lastPool },
      regenerate: this.core.lastRegenerate && { ...this.core.lastRegenerate },
      playback: this.core.lastPlayback && { ...this.core.lastPlayback },
    };
  }

  /** Workers that share whole-groom work from the next load; remembered in this browser. */
  setWorkers(n: number): void {
    if (!Number.isFinite(n) || n < 1) throw new Error(`workers must be a number of at least 1, got ${n}`);
    this.core.workers = this.#performance.workers = clampWorkers(n);
    try {
      localStorage.setItem(WORKERS_KEY, String(this.core.workers));
    } catch {
      // Storage refused (a sandboxed embed): the setting holds for this page only.
    }
    this.settings.refresh();
  }
}

const WORKERS_KEY = 'tuft.workers';

/** The worker count the user chose last in this browser, if any. */
function storedWorkers(): number | undefined {
  try {
    const v = Number(localStorage.getItem(WORKERS_KEY) ?? NaN);
    return Number.isFinite(v) && v >= 1 ? v : undefined;
  } catch {
    return undefined;
  }
}
