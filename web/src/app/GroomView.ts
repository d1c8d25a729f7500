/**
 * The groom on screen: its payload from the core worker, the style guides'
 * sources, the hair picker (model and panel), what is visible, the level of
 * detail, and the GPU buffers an edit or a playback frame updates.
 */
import { CURVE_KINDS, SCOPES, type Scope } from '../core/tuft.js';
import type { Change } from '../core/session.js';
import { PickerModel, type CurveRef } from '../picker/PickerModel.js';
import { PickerPanel, type PickerPanelHooks } from '../picker/PickerPanel.js';
import type { PickHit } from '../viewport/GpuPicker.js';
import type { Viewport } from '../viewport/Viewport.js';
import type { StatsValues } from '../ui/StatsReadout.js';
import type { FrameReply, GroomPayload, StrokeTargets } from '../worker/protocol.js';
import type { AppOptions, DrawableKind } from './api.js';

/** What the groom view asks of the app around it. */
export interface GroomViewHooks extends Pick<PickerPanelHooks, 'renameLayer' | 'setLayerScope' | 'layerParts' | 'splitLayer'> {
  /** The settings panel's switches follow a change of visibility or level of detail. */
  refreshSettings(): void;
  /** The selection changed (the `tuft-selection-change` event). */
  selectionChanged(selection: CurveRef[]): void;
}

export class GroomView {
  payload: GroomPayload | null = null;
  /** The groom's layer names as its file has them (what a session file is checked against). */
  fileLayerNames: string[] = [];
  /** Per layer, the sim guides that are style guides. */
  styleSources: Uint32Array[] = [];
  model: PickerModel | null = null;
  panel: PickerPanel | null = null;
  showScalp = true;
  readonly lod: { fraction: number; pointsPerHair: number };
  /** The scalp's rest positions and normals (restored after a playback). */
  #scalpRest: { positions: Float32Array; normals: Float32Array } | null = null;
  /** Per layer, every sim guide's row (a playback frame updates them all). */
  #allRows: Uint32Array[] = [];

  constructor(
    readonly root: HTMLElement,
    readonly viewport: Viewport,
    readonly options: Pick<AppOptions, 'lod' | 'pointsPerHair' | 'visible'>,
    readonly hooks: GroomViewHooks,
  ) {
    this.lod = { fraction: options.lod, pointsPerHair: options.pointsPerHair };
  }

  /** Puts a freshly loaded groom on screen with a fresh picker. */
  show(g: GroomPayload): void {
    this.#setGroom(g);
    for (const [k, on] of Object.entries(this.options.visible ?? {})) if (on !== undefined) this.setVisible(k as DrawableKind, on);
    this.applyVisibility();
  }

  /**
   * Puts the groom a layer split (or its undo or redo) made on screen: the
   * view, the scope toggles and the toggles of layers it still has (by name)
   * stay; the layer names of the file (for session files) are the groom's as loaded.
   */
  reshow(g: GroomPayload): void {
    const cam = this.viewport.camera;
    const controls = this.viewport.controls;
    const view = { position: cam.position.clone(), target: controls.target.clone(), near: cam.near, far: cam.far };
    const old = this.model;
    const names = this.fileLayerNames;
    this.#setGroom(g);
    cam.position.copy(view.position);
    controls.target.copy(view.target);
    cam.near = view.near;
    cam.far = view.far;
    cam.updateProjectionMatrix();
    controls.update();
    this.fileLayerNames = names;
    const m = this.model;
    if (old && m) {
      for (const sc of SCOPES) for (const k of CURVE_KINDS) Object.assign(m.scopes[sc][k], old.scopes[sc][k]);
      old.layerInfo.forEach((l, i) => {
        const j = m.layerInfo.findIndex((x) => x.name === l.name);
        if (j >= 0) for (const k of CURVE_KINDS) Object.assign(m.layers[j][k], old.layers[i][k]);
      });
      this.panel?.refreshToggles();
    }
    this.applyVisibility();
    this.viewport.requestRender();
  }

  #setGroom(g: GroomPayload): void {
    this.payload = g;
    this.styleSources = g.styleGuides.map((s) => Uint32Array.from(s));
    this.#scalpRest = { positions: g.scalp.positions.slice(), normals: g.scalp.normals.slice() };
    this.#allRows = g.curves.map((c) => Uint32Array.from({ length: c.offsets.length - 1 }, (_, i) => i));
    const d = this.viewport.setGroom(g);
    d.renderHairs.setFraction(this.lod.fraction);
    d.renderHairs.setPointsPerHair(this.lod.pointsPerHair);
    this.#buildPicker(g);
  }

  #buildPicker(g: GroomPayload): void {
    this.panel?.root.remove();
    const rhCounts = g.layers.map((_, l) => g.renderHairs.layerStart[l + 1] - g.renderHairs.layerStart[l]);
    // The picker's own copy of the layers (renames and rescopes change it; the payload keeps the file's names).
    this.fileLayerNames = g.layers.map((l) => l.name);
    const sims = (l: number) => g.curves[l].offsets.length - 1;
    const model = new PickerModel(g.layers.map((l) => ({ ...l })), (kind, l) =>
      kind === 'renderHairs' ? rhCounts[l] : kind === 'simGuides' ? sims(l) : this.styleSources[l].length,
    );
    this.model = model;
    model.onChange((what) => {
      if (what === 'toggles') this.applyVisibility();
      else {
        this.applySelection();
        this.hooks.selectionChanged(model.selection());
      }
      this.hooks.refreshSettings();
      this.viewport.requestRender();
    });
    const h = this.hooks;
    this.panel = new PickerPanel(this.root, model, {
      styleSources: (l) => this.styleSources[l],
      counts: (l) => ({ renderHairs: rhCounts[l], simGuides: sims(l), styleGuides: this.styleSources[l].length }),
      hoverScope: (s) => {
        this.viewport.groom?.scalp.setHighlight(s);
        this.viewport.requestRender();
      },
      selectScope: (s) => {
        for (const l of model.layersOf(s)) model.selectAll(l, this.styleSources[l]);
      },
      renameLayer: (l, name) => h.renameLayer(l, name),
      setLayerScope: (l, scope) => h.setLayerScope(l, scope),
      layerParts: (l) => h.layerParts(l),
      splitLayer: (l, to) => h.splitLayer(l, to),
    });
    this.panel.silhouette.draw(this.viewport.renderer, g);
  }

  // ---- visibility, selection and level of detail ----------------------------------

  /** Whether `k` shows in every scope. */
  visibleEverywhere(k: DrawableKind): boolean {
    if (k === 'scalp') return this.showScalp;
    const m = this.model;
    return m ? SCOPES.every((s) => m.scopes[s][k].visible) : true;
  }

  /** Whether `k` shows in every scope in view (only the isolated one while isolating), some, or none. */
  visibleScopes(k: DrawableKind): 'all' | 'some' | 'none' {
    if (k === 'scalp') return this.showScalp ? 'all' : 'none';
    const m = this.model;
    if (!m) return 'all';
    const inView = m.isolated ? [m.isolated] : SCOPES;
    const n = inView.filter((s) => m.scopes[s][k].visible).length;
    return n === inView.length ? 'all' : n > 0 ? 'some' : 'none';
  }

  applyVisibility(): void {
    const d = this.viewport.groom;
    const m = this.model;
    if (!d || !m) return;
    d.scalp.mesh.visible = this.showScalp;
    m.layerInfo.forEach((_, l) => {
      d.renderHairs.layers[l].visible = m.isVisible('renderHairs', l) && d.renderHairs.layerCounts[l] > 0;
      d.simGuides.layers[l].visible = m.isVisible('simGuides', l);
      d.styleGuides.layers[l].group.visible = m.isVisible('styleGuides', l);
    });
  }

  applySelection(): void {
    const d = this.viewport.groom;
    const m = this.model;
    if (!d || !m) return;
    m.layerInfo.forEach((_, l) => {
      d.simGuides.setSelection(l, m.selected('simGuides', l));
      d.styleGuides.setSelection(l, m.selected('styleGuides', l));
      d.renderHairs.setSelection(l, m.selected('renderHairs', l));
    });
  }

  setVisible(kind: DrawableKind, visible: boolean): void {
    if (kind === 'scalp') this.showScalp = visible;
    // While a scope is isolated the panel's switch is that scope's.
    else for (const s of this.model?.isolated ? [this.model.isolated] : SCOPES) this.model?.setScope(s, kind, 'visible', visible);
    this.applyVisibility();
    this.hooks.refreshSettings();
    this.viewport.requestRender();
  }

  setLod(l: { fraction?: number; pointsPerHair?: number }): void {
    if (l.fraction !== undefined) this.lod.fraction = Math.min(1, Math.max(0, l.fraction));
    if (l.pointsPerHair !== undefined) this.lod.pointsPerHair = Math.min(64, Math.max(2, Math.round(l.pointsPerHair)));
    const r = this.viewport.groom?.renderHairs;
    r?.setFraction(this.lod.fraction);
    r?.setPointsPerHair(this.lod.pointsPerHair);
    this.hooks.refreshSettings();
    this.viewport.requestRender();
  }

  /** A pick's hit as the picker names curves (a style guide by its sim guide). */
  hitRef(h: Pick<PickHit, 'kind' | 'layer' | 'index'>): CurveRef {
    return { kind: h.kind, layer: h.layer, index: h.kind === 'styleGuides' ? this.styleSources[h.layer][h.index] : h.index };
  }

  /** Whether any style guide is selected. */
  anyStyleSelected(): boolean {
    const m = this.model;
    return !!m && m.layerInfo.some((_, l) => m.selected('styleGuides', l).size > 0);
  }

  /** Style guides a brush acts on: the selected ones if any are selected, else every pickable one. */
  brushTargets(): StrokeTargets[] {
    const m = this.model;
    if (!m) return [];
    const anySelected = this.anyStyleSelected();
    const out: StrokeTargets[] = [];
    m.layerInfo.forEach((_, l) => {
      const all = this.styleSources[l];
      if (!m.isPickable('styleGuides', l) || !all.length) return;
      const sources = anySelected ? all.filter((s) => m.selected('styleGuides', l).has(s)) : all;
      if (sources.length) out.push({ layer: l, sources });
    });
    return out;
  }

  // ---- what edits and playback change ---------------------------------------------------

  /** Draws a playback frame: every sim layer's guides (render hairs follow), its style guides, the posed scalp. */
  drawFrame(f: FrameReply): FrameReply {
    const d = this.viewport.groom;
    const g = this.payload;
    if (!d || !g) return f;
    for (const l of f.layers) {
      d.simGuides.updateRows(l.layer, this.#allRows[l.layer], l.points);
      d.textures.updateGuides(l.layer, this.#allRows[l.layer], l.points, g.curves[l.layer].offsets);
      d.textures.updateRootNormals(l.layer, l.rootNormals);
      d.styleGuides.setLayer(l.layer, l.styleSources, l.stylePoints, this.model?.selected('styleGuides', l.layer) ?? []);
    }
    d.scalp.setPositions(f.scalp, f.scalpNormals);
    d.textures.updateScalp(f.scalp, f.scalpNormals);
    this.viewport.requestRender();
    return f;
  }

  /** Puts the scalp and the root normals back at rest (a playback stopped). */
  restoreScalp(): void {
    const d = this.viewport.groom;
    if (!d || !this.#scalpRest) return;
    d.scalp.setPositions(this.#scalpRest.positions, this.#scalpRest.normals);
    d.textures.updateScalp(this.#scalpRest.positions, this.#scalpRest.normals);
    this.payload?.curves.forEach((c, l) => d.textures.updateRootNormals(l, c.rootNormals));
  }

  /** Shows what an edit changed: the moved sim guides (render hairs follow) and the style guides. */
  applyChange(c: Change): void {
    const d = this.viewport.groom;
    const g = this.payload;
    if (!d || !g) return;
    for (const lc of c.layers) {
      d.simGuides.updateRows(lc.layer, lc.rows, lc.points);
      d.textures.updateGuides(lc.layer, lc.rows, lc.points, g.curves[lc.layer].offsets);
      this.styleSources[lc.layer] = lc.styleSources;
      if (c.styleSetsChanged) this.model?.pruneStyle(lc.layer, lc.styleSources);
      d.styleGuides.setLayer(lc.layer, lc.styleSources, lc.stylePoints, this.model?.selected('styleGuides', lc.layer) ?? []);
    }
    if (c.styleSetsChanged) this.panel?.refreshCounts();
    this.viewport.requestRender();
  }

  /** Fits the bounds of the sim-guide layers moved since the last fit (drawn unculled meanwhile). */
  fitBounds(): void {
    this.viewport.groom?.simGuides.fitBounds();
  }

  /** Follows the core's layer names and scopes (after a rename, a rescope or their undo). */
  relayer(layers: { name: string; scope: Scope }[]): void {
    const m = this.model;
    const g = this.payload;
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
    this.panel?.relayer();
    this.panel?.silhouette.draw(this.viewport.renderer, now);
    this.applyVisibility();
  }

  // ---- readouts ------------------------------------------------------------------------

  statsValues(): StatsValues {
    const d = this.viewport.groom;
    const p = this.payload;
    return {
      frameMs: this.viewport.avgFrameMs,
      renderHairsDrawn: d?.renderHairs.drawn ?? 0,
      renderHairsTotal: d?.renderHairs.total ?? 0,
      pointsPerHair: d?.renderHairs.pointsPerHair ?? this.lod.pointsPerHair,
      simGuidesDrawn: d?.simGuides.drawn ?? 0,
      styleGuidesDrawn: d?.styleGuides.drawn ?? 0,
      scalpVertices: p ? p.scalp.positions.length / 3 : 0,
      scalpFaces: p ? p.scalp.faceOffsets.length - 1 : 0,
      gpuBytesPerHair: d && d.renderHairs.total > 0 ? d.renderHairs.instanceBytes / d.renderHairs.total : 0,
    };
  }

  /** Where a guide's point is on screen (CSS pixels), or null when it is not drawn. */
  screenPoint(ref: CurveRef, point: number): { x: number; y: number } | null {
    const d = this.viewport.groom;
    if (!d) return null;
    if (ref.kind === 'simGuides') {
      const pts = d.simGuides.curvePoints(ref.layer, ref.index);
      const i = Math.min(point, pts.length / 3 - 1);
      return this.viewport.toScreen(pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]);
    }
    if (ref.kind === 'styleGuides') {
      const s = d.styleGuides.layers[ref.layer];
      const g = Array.from(s.sources).indexOf(ref.index);
      if (g < 0) return null;
      const k = 3 * (g * s.per + Math.min(point, s.per - 1));
      return this.viewport.toScreen(s.points[k], s.points[k + 1], s.points[k + 2]);
    }
    return null;
  }

  dispose(): void {
    this.panel?.root.remove();
  }
}
