/**
 * The typed automation API (`TuftApi`) that `window.tuft`, `<tuft-picker>`
 * and the postMessage bridge expose: each entry maps onto a part of the app
 * and resolves once what it changed is drawn.
 */
import type * as THREE from 'three';
import type { ExportFormat } from '../core/tuft.js';
import type { SessionNote, SessionShot } from '../core/session.js';
import type { StrokeController } from '../sculpt/StrokeController.js';
import type { ShownFrame, Timeline } from '../ui/Timeline.js';
import type { Viewport } from '../viewport/Viewport.js';
import type { EditOp, EmoteOp, FileBytes, ShotOp } from '../worker/protocol.js';
import type { BrushSettings, FrameInfo, TuftApi } from './api.js';
import type { GroomLoader } from './GroomLoader.js';
import type { GroomView } from './GroomView.js';
import type { ShareIO } from './ShareIO.js';
import type { NotesPanel } from './NotesPanel.js';
import type { ComparePanel } from './ComparePanel.js';
import type { Pictures } from './Pictures.js';
import type { SettingsPanel } from './SettingsPanel.js';
import type { Toolbar } from './Toolbar.js';

type Delegated =
  | 'state'
  | 'setWorkers'
  | 'pickAt'
  | 'boxSelect'
  | 'undo'
  | 'redo'
  | 'regenerateStyleGuides'
  | 'addSelectedAsStyleGuides'
  | 'removeSelectedStyleGuides'
  | 'resetSculpt'
  | 'setLayer'
  | 'splitLayer'
  | 'layerParts'
  | 'setMethod'
  | 'exportSession'
  | 'importSession';

/** What the API is made from: the app's parts and the methods it passes on as they are (the `App` is one). */
export interface ApiHost extends Pick<TuftApi, Delegated> {
  editEmotes(op: EmoteOp): Promise<void>;
  editShots(op: ShotOp): Promise<void>;
  readonly share: ShareIO;
  readonly notes: NotesPanel;
  readonly compare: ComparePanel;
  readonly pictures: Pictures;
  editNotes(op: EditOp): Promise<void>;
  /** The session's shots and the one on the timeline. */
  shotList(): { shots: SessionShot[]; active: string | null };
  readonly viewport: Viewport;
  readonly view: GroomView;
  readonly timeline: Timeline;
  readonly settings: SettingsPanel;
  readonly toolbar: Toolbar;
  readonly strokes: StrokeController;
  readonly loader: GroomLoader;
  readonly brush: BrushSettings;
  /** Resolves when every queued edit is done and autosaved. */
  settled(): Promise<void>;
  exportBytes(encoding: ExportFormat): Promise<FileBytes>;
}

const frameInfo = (f: ShownFrame): FrameInfo => ({ frame: f.frame, frameCount: f.frameCount, steps: f.steps, ms: f.ms });

export function makeApi(app: ApiHost, ready: Promise<void>): TuftApi {
  const { viewport, view, timeline } = app;
  const frame = () => viewport.nextFrame();
  const model = () => {
    if (!view.model) throw new Error('no groom is loaded');
    return view.model;
  };
  const drawn = () => {
    if (!viewport.groom) throw new Error('no groom is loaded');
    return viewport.groom;
  };
  return {
    ready,
    state: () => app.state(),
    setVisible: (k, v) => {
      view.setVisible(k, v);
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
      view.setLod(l);
      return frame();
    },
    setFrameBudget: (b) => {
      const fb = viewport.budget;
      if (b.enabled !== undefined) fb.enabled = b.enabled;
      if (b.budgetMs !== undefined) {
        if (!(b.budgetMs > 0)) throw new Error(`frame budget must be a positive number of ms, got ${b.budgetMs}`);
        fb.budgetMs = b.budgetMs;
      }
      app.settings.refresh();
    },
    setView: (v) => {
      viewport.setView(v.azimuth, v.elevation);
      return frame();
    },
    frame,
    renderInfo: () => ({
      ...viewport.lastInfo,
      frame: viewport.frames,
      ...viewport.memory(),
      gpuFrameMs: viewport.budget.lastGpuMs,
      interactiveScale: viewport.budget.lastScale,
    }),
    pickAt: (x, y, mode) => app.pickAt(x, y, mode),
    boxSelect: (x0, y0, x1, y1, mode) => app.boxSelect(x0, y0, x1, y1, mode),
    select: (refs, mode) => model().select(refs, mode),
    selectAll: (l) => model().selectAll(l, view.styleSources[l]),
    selectNone: (l) => model().selectNone(l),
    invertSelection: (l) => model().invert(l, view.styleSources[l]),
    screenPoint: (ref, point) => view.screenPoint(ref, point),
    camera: () => viewport.view(),
    silhouettePoint: (scope) => {
      const s = view.panel?.silhouette;
      const c = s?.centerOf(scope);
      if (!s || !c) return null;
      return { x: (c.x / s.width) * s.canvas.clientWidth, y: (c.y / s.height) * s.canvas.clientHeight };
    },
    setTool: (t) => app.toolbar.setTool(t),
    setBrush: (b) => {
      Object.assign(app.brush, b);
      app.settings.refresh();
    },
    stroke: (tool, points, brush) => app.strokes.stroke(tool, points, brush),
    simGuidePoints: (l) => drawn().simGuides.curvePointsAll(l),
    scalpPoints: () => ((drawn().scalp.mesh.geometry.getAttribute('position') as THREE.BufferAttribute).array as Float32Array).slice(),
    styleGuidePoints: (l) => {
      const s = drawn().styleGuides;
      return { sources: Array.from(s.layers[l].sources), points: s.drawnPoints(l) };
    },
    renderHairData: () => {
      const r = view.payload?.renderHairs;
      return r ? { layerStart: r.layerStart.slice(), triangle: r.triangle.slice(), uv: r.uv.slice(), guides: r.guides.slice(), weights: r.weights.slice(), dropped: r.dropped } : null;
    },
    setWorkers: (n) => app.setWorkers(n),
    undo: () => app.undo(),
    redo: () => app.redo(),
    regenerateStyleGuides: (p, s) => app.regenerateStyleGuides(p, s),
    addSelectedAsStyleGuides: () => app.addSelectedAsStyleGuides(),
    removeSelectedStyleGuides: () => app.removeSelectedStyleGuides(),
    resetSculpt: () => app.resetSculpt(),
    emotes: () => app.state().history?.emotes ?? [],
    saveEmote: (name) => app.editEmotes({ op: 'saveEmote', name }),
    removeEmote: (name) => app.editEmotes({ op: 'removeEmote', name }),
    renameEmote: (name, to) => app.editEmotes({ op: 'renameEmote', name, to }),
    duplicateEmote: (name) => app.editEmotes({ op: 'duplicateEmote', name }),
    setEmoteWeights: (weights, commit = true) => app.editEmotes({ op: 'setEmoteWeights', weights, commit }),
    shots: () => app.shotList(),
    shareLink: (o) => app.share.link(o),
    notes: () => app.state().history?.notes ?? [],
    addNote: async ({ text, frame, at }) => {
      let position: [number, number, number];
      let pin: SessionNote['at'];
      if ('point' in at) {
        if (at.point.length !== 3 || !at.point.every(Number.isFinite)) throw new Error('a note point needs three finite coordinates');
        position = [at.point[0], at.point[1], at.point[2]];
        pin = { point: position };
      } else {
        if (at.curve.kind === 'renderHairs') throw new Error('pin a note to a sim guide or a style guide (or a point)');
        const p = drawn().simGuides.curvePoints(at.curve.layer, at.curve.index);
        position = [p[0], p[1], p[2]];
        pin = { curve: { kind: at.curve.kind, layer: at.curve.layer, index: at.curve.index } };
      }
      const note = app.notes.note(text, pin, position, frame);
      await app.editNotes({ op: 'addNote', note });
      return note.id;
    },
    removeNote: (id) => app.editNotes({ op: 'removeNote', note: id }),
    goToNote: (id) => app.notes.goTo(id),
    addShot: (shot) => app.editShots({ op: 'addShot', shot: { mode: 'post', motion: 'none', ...shot } }),
    setShot: (name, to) => app.editShots({ op: 'setShot', name, to }),
    duplicateShot: (name) => app.editShots({ op: 'duplicateShot', name }),
    removeShot: (name) => app.editShots({ op: 'removeShot', name }),
    setActiveShot: (name) => app.editShots({ op: 'setActiveShot', name }),
    keyShot: (o = {}) => {
      const shot = o.shot ?? app.shotList().active;
      if (!shot) return Promise.reject(new Error('no shot is on the timeline: add one (addShot) or choose one (setActiveShot)'));
      return app.editShots({ op: 'keyShot', shot, frame: o.frame ?? timeline.state.frame, ...(o.weights ? { weights: o.weights } : {}), ...(o.ease ? { ease: o.ease } : {}) });
    },
    deleteKey: (frame, shot) => {
      const s = shot ?? app.shotList().active;
      if (!s) return Promise.reject(new Error('no shot is on the timeline'));
      return app.editShots({ op: 'deleteKey', shot: s, frame: frame ?? timeline.state.frame });
    },
    setLayer: (l, to) => app.setLayer(l, to),
    splitLayer: (l, to) => app.splitLayer(l, to),
    layerParts: (l) => app.layerParts(l),
    setMethod: (m, mode) => app.setMethod(m, mode),
    setLook: async (l) => {
      app.viewport.setLook(l);
      app.settings.refresh();
      await app.viewport.nextFrame();
    },
    saveImage: (size) => app.pictures.image(size),
    turntable: (o) => app.pictures.turntable(o),
    compare: async (o) => {
      if (o === null) return (app.compare.end(), null);
      return app.compare.compare(o);
    },
    exportSession: () => app.exportSession(),
    importSession: (j) => app.importSession(j),
    autosaved: () => app.settled(),
    open: (files) => app.loader.open(files, false),
    exportUsd: async (encoding = 'usda') => (await app.exportBytes(encoding)).bytes,
    timeline: {
      state: () => timeline.state,
      setSource: async (s) => frameInfo(await timeline.setSource(s)),
      seek: async (f) => frameInfo(await timeline.seek(f)),
      play: () => timeline.play(),
      pause: () => timeline.pause(),
      rest: () => timeline.rest(),
      previousKey: () => timeline.toKey(-1),
      nextKey: () => timeline.toKey(1),
    },
  };
}
