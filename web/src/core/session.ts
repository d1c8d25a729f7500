/**
 * A sculpting session over one groom: its style guides, the style mover
 * carrying their sculpts to the sim guides, and the undo history. Plain
 * TypeScript over the facade (no DOM), so the app's worker and the Node
 * tests drive the same code.
 *
 * Style guides are named by their source sim guide (a layer's style-guide
 * indices shift when guides are added or removed); every edit is an undo
 * entry holding exactly the sculpt points it replaced, so undo restores the
 * prior bits.
 */
import { blendSculpts, unblendSculpts, type SculptPart } from './emotes.js';
import type { BrushStep, BrushView, Groom, MoverMethod, ProgressFn, Scope, StyleMover } from './tuft.js';

/** Sculpted style guides of one layer: source sim guides and their points (xyz, concatenated). */
export interface LayerSculpt {
  sources: number[];
  points: Float32Array;
}

/** Style guides and sculpts: what a session file and the autosave hold. */
export interface StyleState {
  /** Per layer, the sim guides that are style guides (sorted). */
  styleGuides: Uint32Array[];
  /** Per layer, only the style guides whose sculpt differs from the rest. */
  sculpts: LayerSculpt[];
  /** Per layer, its name and scope (as renamed or rescoped; absent in sessions from before). */
  layers?: { name: string; scope: Scope }[];
  /** Named sculpts (absent in sessions from before emotes). */
  emotes?: SessionEmote[];
  /** Each emote's weight in the sculpt on show (absent: 0). */
  weights?: Record<string, number>;
}

/**
 * An emote: a named sculpt, per layer the style guides (source sim guides) of the set it was made
 * on and their points (xyz, concatenated) as saved.
 */
export interface SessionEmote {
  name: string;
  layers: { layer: number; sources: number[]; points: Float32Array }[];
}

/** What an edit changed in one layer: the moved sim guides and every style guide of the layer. */
export interface LayerChange {
  layer: number;
  /** Sim guides whose points changed, and their points (concatenated, the layer's layout). */
  rows: Uint32Array;
  points: Float32Array;
  /** The layer's style guides (source sim guides) and their current sculpts. */
  styleSources: Uint32Array;
  stylePoints: Float32Array;
}

export interface Change {
  /** Set when the style-guide sets changed (the UI rebuilds its style-guide drawing). */
  styleSetsChanged: boolean;
  layers: LayerChange[];
}

type Entry =
  | { kind: 'sculpt'; label: string; layers: Map<number, { sources: number[]; before: Float32Array; after: Float32Array }> }
  | { kind: 'state'; label: string; before: StyleState; after: StyleState };

export interface SessionOptions {
  method?: MoverMethod;
  mode?: 'pre' | 'post';
  /** Undo steps kept (oldest dropped first); default 2000. */
  historyLimit?: number;
  onProgress?: ProgressFn;
}

export class SculptSession {
  #mover: StyleMover;
  /** A regenerated set `previewRegenerate` made, waiting for `regenerate` or `cancelRegenerate`. */
  #preview: { percent: number; seed: number; mover: StyleMover; sets: Uint32Array[] } | null = null;
  #method: MoverMethod;
  #mode: 'pre' | 'post';
  readonly #undo: Entry[] = [];
  readonly #redo: Entry[] = [];
  readonly #limit: number;
  #stroke: Map<number, Map<number, Float32Array>> | null = null;
  #emotes: SessionEmote[] = [];
  #weights: Record<string, number> = {};
  /** While a slider drags: the state before it and, per layer, the correction under the blend. */
  #blend: { revision: number; before: StyleState; base: (Float32Array | null)[]; rest: (Float32Array | null)[] } | null = null;
  #strokeLabel = '';
  #strokeId = 0;
  /** Increases with every edit, undo and redo (for autosave and "unsaved changes"). */
  revision = 0;

  constructor(readonly groom: Groom, options: SessionOptions = {}) {
    this.#method = options.method ?? 'mover';
    this.#mode = options.mode ?? 'pre';
    this.#limit = Math.max(1, options.historyLimit ?? 2000);
    this.#mover = groom.styleMover({ method: this.#method, mode: this.#mode, onProgress: options.onProgress });
    this.#applyAll();
  }

  get mover(): StyleMover {
    return this.#mover;
  }
  get method(): MoverMethod {
    return this.#method;
  }
  get mode(): 'pre' | 'post' {
    return this.#mode;
  }
  get canUndo(): boolean {
    return this.#undo.length > 0;
  }
  get canRedo(): boolean {
    return this.#redo.length > 0;
  }
  get undoLabel(): string | null {
    return this.#undo.at(-1)?.label ?? null;
  }
  get redoLabel(): string | null {
    return this.#redo.at(-1)?.label ?? null;
  }
  get historyLength(): number {
    return this.#undo.length;
  }

  #layerCount(): number {
    return this.groom.layers.length;
  }

  #sources(layer: number): Uint32Array {
    return this.#mover.styleSources(layer);
  }

  /** Style-guide indices of `sources` in `layer` (throws if one is not a style guide). */
  #indices(layer: number, sources: ArrayLike<number>): Uint32Array {
    const all = this.#sources(layer);
    const at = new Map<number, number>();
    all.forEach((s, i) => at.set(s, i));
    return Uint32Array.from(Array.from(sources), (s) => {
      const i = at.get(s);
      if (i === undefined) throw new Error(`sim guide ${s} of layer ${layer} is not a style guide`);
      return i;
    });
  }

  /** The moved sim guides of a layer (all points). */
  simPoints(layer: number): Float32Array {
    return this.#mover.moved(layer);
  }

  /** Current sculpts of a layer's style guides (concatenated, in `styleSources` order). */
  stylePoints(layer: number): Float32Array {
    const n = this.#mover.styleCount(layer);
    return n === 0 ? new Float32Array(0) : this.#mover.sculpts(layer, Uint32Array.from({ length: n }, (_, i) => i));
  }

  styleSources(layer: number): Uint32Array {
    return this.#sources(layer);
  }

  #change(layer: number, rows: Uint32Array): LayerChange {
    return {
      layer,
      rows,
      points: this.#mover.movedRows(layer, rows),
      styleSources: this.#sources(layer),
      stylePoints: this.stylePoints(layer),
    };
  }

  /** Every layer's moved sim guides and style guides (to redraw all). */
  fullChange(styleSetsChanged = false): Change {
    return this.#fullChange(styleSetsChanged);
  }

  #fullChange(styleSetsChanged: boolean): Change {
    const layers: LayerChange[] = [];
    for (let l = 0; l < this.#layerCount(); l++) {
      const n = this.groom.layers[l].curves;
      layers.push(this.#change(l, Uint32Array.from({ length: n }, (_, i) => i)));
    }
    return { styleSetsChanged, layers };
  }

  #applyAll(): void {
    for (let l = 0; l < this.#layerCount(); l++) if (this.#mover.styleCount(l) > 0) this.#mover.apply(l);
  }

  #push(e: Entry): void {
    this.#undo.push(e);
    if (this.#undo.length > this.#limit) this.#undo.shift();
    this.#redo.length = 0;
    this.revision++;
  }

  // ---- strokes -------------------------------------------------------------

  /** Starts a stroke: its steps become one undo entry at `endStroke`. */
  beginStroke(label: string): void {
    this.cancelRegenerate();
    this.#stroke = new Map();
    this.#strokeLabel = label;
    // Numbers the stroke for the core's per-stroke bounds (grow at most doubles a guide).
    this.#strokeId += 1;
  }

  /**
   * One brush step on the given style guides (source sim guides per layer;
   * pass the pickable ones, the core weighs them by screen distance).
   */
  strokeStep(targets: { layer: number; sources: ArrayLike<number> }[], brush: BrushStep, view: BrushView): Change {
    const implicit = this.#stroke === null;
    if (implicit) this.beginStroke(brush.kind);
    const stroke = this.#stroke!;
    const layers: LayerChange[] = [];
    for (const t of targets) {
      if (t.sources.length === 0 || this.#mover.styleCount(t.layer) === 0) continue;
      const guides = this.#indices(t.layer, t.sources);
      let before = stroke.get(t.layer);
      if (!before) stroke.set(t.layer, (before = new Map()));
      // First touch in this stroke: keep the guide's sculpt for undo.
      const fresh = guides.filter((_, k) => !before!.has(t.sources[k]));
      if (fresh.length) {
        const sources = this.#sources(t.layer);
        const pts = this.#mover.sculpts(t.layer, fresh);
        const per = pts.length / fresh.length;
        fresh.forEach((g, k) => before!.set(sources[g], pts.slice(k * per, (k + 1) * per)));
      }
      // `repeat` steps at one place (a fast pointer's spacing, see BrushStep.repeat).
      const rows = new Set<number>();
      let touched = false;
      for (let k = 0; k < Math.max(1, Math.min(16, Math.floor(brush.repeat ?? 1))); k++) {
        const r = this.groom.brush(this.#mover, t.layer, guides, { ...brush, stroke: brush.stroke ?? this.#strokeId }, view);
        r.rows.forEach((x) => rows.add(x));
        touched ||= r.rows.length > 0 || r.style.length > 0;
      }
      if (touched) layers.push(this.#change(t.layer, Uint32Array.from([...rows].sort((a, b) => a - b))));
    }
    if (implicit) this.endStroke();
    return { styleSetsChanged: false, layers };
  }

  /** Ends the stroke; returns whether it changed anything (and so became an undo entry). */
  endStroke(): boolean {
    const stroke = this.#stroke;
    this.#stroke = null;
    if (!stroke) return false;
    const layers = new Map<number, { sources: number[]; before: Float32Array; after: Float32Array }>();
    for (const [layer, before] of stroke) {
      const sources: number[] = [];
      const b: Float32Array[] = [];
      for (const [s, pts] of before) {
        sources.push(s);
        b.push(pts);
      }
      if (!sources.length) continue;
      const after = this.#mover.sculpts(layer, this.#indices(layer, sources));
      const beforeFlat = concat(b);
      if (!equal(beforeFlat, after)) layers.set(layer, { sources, before: beforeFlat, after });
    }
    if (layers.size === 0) return false;
    this.#push({ kind: 'sculpt', label: this.#strokeLabel, layers });
    return true;
  }

  // ---- whole-state edits ---------------------------------------------------

  /** The style guides and the sculpted ones' points. */
  state(): StyleState {
    const styleGuides: Uint32Array[] = [];
    const sculpts: LayerSculpt[] = [];
    for (let l = 0; l < this.#layerCount(); l++) {
      const sources = this.#sources(l);
      styleGuides.push(Uint32Array.from(sources));
      const keep: number[] = [];
      const pts: Float32Array[] = [];
      if (sources.length) {
        const all = this.stylePoints(l);
        const per = all.length / sources.length;
        sources.forEach((s, g) => {
          const sc = all.subarray(g * per, (g + 1) * per);
          const rest = this.#mover.styleRest(l, g);
          if (!equal(sc, rest)) {
            keep.push(s);
            pts.push(sc.slice());
          }
        });
      }
      sculpts.push({ sources: keep, points: concat(pts) });
    }
    return {
      styleGuides,
      sculpts,
      layers: this.groom.layers.map((l) => ({ name: l.name, scope: l.scope })),
      emotes: this.#emotes.map((e) => copyEmote(e, e.name)),
      weights: { ...this.#weights },
    };
  }

  /** Makes `s` the current state (style-guide sets, then sculpts) without recording it. */
  #setState(s: StyleState): Change {
    if (s.styleGuides.length !== this.#layerCount() || s.sculpts.length !== this.#layerCount()) {
      throw new Error(`the session has ${s.styleGuides.length} layers; this groom has ${this.#layerCount()}`);
    }
    let setsChanged = false;
    s.layers?.forEach((m, l) => {
      const now = this.groom.layers[l];
      if (!now) return;
      if (now.scope !== m.scope) this.groom.setLayerScope(l, m.scope);
      if (now.name !== m.name) this.groom.renameLayer(l, m.name);
    });
    for (let l = 0; l < this.#layerCount(); l++) {
      if (!equal(this.#sources(l), s.styleGuides[l])) {
        this.groom.setLayerStyleGuides(this.#mover, l, s.styleGuides[l]);
        setsChanged = true;
      }
      if (this.#mover.styleCount(l) === 0) continue;
      this.#mover.resetSculpt(l);
      const sc = s.sculpts[l];
      if (sc.sources.length) this.#mover.setSculpts(l, this.#indices(l, sc.sources), sc.points);
      this.#mover.apply(l);
    }
    this.#emotes = (s.emotes ?? []).map((e) => copyEmote(e, e.name));
    this.#weights = Object.fromEntries(Object.entries(s.weights ?? {}).filter(([n]) => this.#emotes.some((e) => e.name === n)));
    this.#blend = null;
    return this.#fullChange(setsChanged);
  }

  #record(label: string, edit: () => void): Change {
    const before = this.state();
    edit();
    const after = this.state();
    this.#push({ kind: 'state', label, before, after });
    const change = this.#setState(after);
    change.styleSetsChanged = before.styleGuides.some((b, l) => !equal(b, after.styleGuides[l]));
    return change;
  }

  /**
   * Re-picks style guides by k-means at `percent` % per layer and carries the
   * sculpt to them: each new style guide is sculpted as the current result
   * has its sim guide (the mover's own field at its root), so the groom keeps
   * its shape up to what the new, sparser or denser set can express.
   */
  regenerate(percent: number, seed: number, onProgress?: ProgressFn): Change {
    const before = this.state();
    const p = this.#preview?.percent === percent && this.#preview.seed === seed ? this.#preview : this.#carried(percent, seed, onProgress);
    this.#preview = null;
    this.#mover.dispose();
    this.#mover = p.mover;
    this.#applyAll();
    const after = this.state();
    this.#push({ kind: 'state', label: `regenerate style guides (${percent} %, seed ${seed})`, before, after });
    return this.#fullChange(true);
  }

  /**
   * What regenerating at `percent` % would keep of the sculpt, before anything changes: per sculpted
   * layer, the farthest a sim guide's point would end from where it is now, in % of the guide's length
   * (M1). The new set is kept ready, so a `regenerate` with the same arguments that follows reuses it;
   * `cancelRegenerate` drops it.
   */
  previewRegenerate(percent: number, seed: number, onProgress?: ProgressFn): { layer: number; worstPercent: number }[] {
    this.cancelRegenerate();
    const now = this.#results();
    const p = this.#carried(percent, seed, onProgress, now);
    this.#preview = p;
    const out: { layer: number; worstPercent: number }[] = [];
    now.forEach((a, l) => {
      if (!a) return;
      const b = p.mover.apply(l);
      const worst = Math.max(0, ...curveM1(this.groom.curves(l).offsets, a, b));
      out.push({ layer: l, worstPercent: worst });
    });
    return out;
  }

  /** Drops what `previewRegenerate` prepared (the groom's style guides go back to the current ones). */
  cancelRegenerate(): void {
    const p = this.#preview;
    if (!p) return;
    this.#preview = null;
    p.mover.dispose();
    p.sets.forEach((s, l) => this.groom.setStyleGuides(l, s));
  }

  /**
   * A mover on the style guides k-means picks at `percent` %, each sculpted as the current result has
   * its sim guide; the groom's style guides become the new ones (`sets`: the ones before).
   */
  #carried(
    percent: number,
    seed: number,
    onProgress?: ProgressFn,
    results = this.#results(),
  ): { percent: number; seed: number; mover: StyleMover; sets: Uint32Array[] } {
    const sets = this.groom.layers.map((_, l) => this.groom.styleGuides(l));
    this.groom.selectStyleGuides(percent, seed);
    const mover = this.groom.styleMover({ method: this.#method, mode: this.#mode, onProgress });
    results.forEach((r, l) => {
      if (r && mover.styleCount(l) > 0) mover.sculptFrom(l, r);
    });
    return { percent, seed, mover, sets };
  }

  /** The current result of every sculpted layer (null where nothing is sculpted). */
  #results(): (Float32Array | null)[] {
    return this.state().sculpts.map((sc, l) => (sc.sources.length ? this.#mover.apply(l).slice() : null));
  }

  /** Renames a layer or puts it under another scope; undoable, and kept in session files. */
  setLayer(layer: number, to: { name?: string; scope?: Scope }): Change {
    this.cancelRegenerate();
    const l = this.groom.layers[layer];
    if (!l) throw new Error(`layer ${layer} does not exist (the groom has ${this.groom.layers.length})`);
    const label = to.name !== undefined && to.name !== l.name ? `rename layer ${l.name} to ${to.name.trim()}` : `put layer ${l.name} under ${to.scope}`;
    return this.#record(label, () => {
      if (to.scope !== undefined && to.scope !== l.scope) this.groom.setLayerScope(layer, to.scope);
      if (to.name !== undefined && to.name !== l.name) this.groom.renameLayer(layer, to.name);
    });
  }

  /** Adds sim guides of a layer as style guides. */
  addStyleGuides(layer: number, sims: ArrayLike<number>): Change {
    this.cancelRegenerate();
    const set = new Set(this.#sources(layer));
    Array.from(sims).forEach((s) => set.add(s));
    return this.#record(`add ${sims.length} style guide${sims.length === 1 ? '' : 's'}`, () => {
      this.groom.setLayerStyleGuides(this.#mover, layer, Uint32Array.from([...set].sort((a, b) => a - b)));
    });
  }

  /** Removes style guides (by source sim guide) from a layer. */
  removeStyleGuides(layer: number, sims: ArrayLike<number>): Change {
    this.cancelRegenerate();
    const drop = new Set(Array.from(sims));
    const keep = Array.from(this.#sources(layer)).filter((s) => !drop.has(s));
    return this.#record(`remove ${drop.size} style guide${drop.size === 1 ? '' : 's'}`, () => {
      this.groom.setLayerStyleGuides(this.#mover, layer, Uint32Array.from(keep));
    });
  }

  /** Resets the sculpt of the given layers (default: all). */
  resetSculpt(layers?: number[]): Change {
    this.cancelRegenerate();
    const which = layers ?? Array.from({ length: this.#layerCount() }, (_, i) => i);
    return this.#record('reset sculpt', () => {
      for (const l of which) if (this.#mover.styleCount(l) > 0) this.#mover.resetSculpt(l);
      // The whole sculpt at rest: no emote is on show (so a slider starts from the rest).
      if (!layers) this.#weights = {};
    });
  }

  // ---- emotes ------------------------------------------------------------------

  /** The emotes and their weights in the sculpt on show. */
  emotes(): { name: string; weight: number }[] {
    return this.#emotes.map((e) => ({ name: e.name, weight: this.#weights[e.name] ?? 0 }));
  }

  /**
   * Saves the sculpt on show as emote `name` (undoable). Its weight becomes 1 and every other
   * emote's 0, so nothing on show changes: the emote alone at weight 1 is its sculpt exactly.
   */
  saveEmote(name: string): Change {
    const n = name.trim();
    if (!n) throw new Error('an emote needs a name');
    if (this.#emotes.some((e) => e.name === n)) throw new Error(`there is already an emote '${n}'`);
    this.cancelRegenerate();
    return this.#record(`save emote '${n}'`, () => {
      const layers: SessionEmote['layers'] = [];
      // Every layer with a sculpted style guide, whole (its set, so the emote says what it was made on).
      const sculpted = this.state().sculpts;
      for (let l = 0; l < this.#layerCount(); l++) {
        if (sculpted[l].sources.length) layers.push({ layer: l, sources: Array.from(this.#sources(l)), points: this.stylePoints(l) });
      }
      this.#emotes.push({ name: n, layers });
      this.#weights = { [n]: 1 };
    });
  }

  /** Renames emote `name` to `to` (undoable; its weight goes with it). */
  renameEmote(name: string, to: string): Change {
    const n = to.trim();
    if (!this.#emotes.some((e) => e.name === name)) throw new Error(`there is no emote '${name}'`);
    if (!n) throw new Error('an emote needs a name');
    if (n !== name && this.#emotes.some((e) => e.name === n)) throw new Error(`there is already an emote '${n}'`);
    return this.#record(`rename emote '${name}' to '${n}'`, () => {
      for (const e of this.#emotes) if (e.name === name) e.name = n;
      if (name in this.#weights) {
        this.#weights[n] = this.#weights[name];
        if (n !== name) delete this.#weights[name];
      }
    });
  }

  /** Copies emote `name` as `<name> copy` (or `<name> copy 2`, …) at weight 0 (undoable); returns the copy's name. */
  duplicateEmote(name: string): { change: Change; name: string } {
    const e = this.#emotes.find((x) => x.name === name);
    if (!e) throw new Error(`there is no emote '${name}'`);
    let copy = `${name} copy`;
    for (let k = 2; this.#emotes.some((x) => x.name === copy); k++) copy = `${name} copy ${k}`;
    const change = this.#record(`duplicate emote '${name}'`, () => {
      this.#emotes.push(copyEmote(e, copy));
    });
    return { change, name: copy };
  }

  /** Deletes emote `name` (undoable); the sculpt on show stays as it is. */
  removeEmote(name: string): Change {
    if (!this.#emotes.some((e) => e.name === name)) throw new Error(`there is no emote '${name}'`);
    return this.#record(`delete emote '${name}'`, () => {
      this.#emotes = this.#emotes.filter((e) => e.name !== name);
      delete this.#weights[name];
    });
  }

  /** A layer's parts for `weights`: each weighted emote's points for the current style guides (rest where it has none). */
  #parts(l: number, weights: Record<string, number>): SculptPart[] {
    const sources = this.#sources(l);
    const parts: SculptPart[] = [];
    for (const e of this.#emotes) {
      const w = weights[e.name] ?? 0;
      const saved = e.layers.find((x) => x.layer === l);
      if (w === 0 || !saved) continue;
      const per = saved.points.length / Math.max(1, saved.sources.length);
      const at = new Map(saved.sources.map((s, i) => [s, i]));
      const points = new Float32Array(sources.length * 3 * this.#mover.pointsPerStyleGuide(l));
      const step = points.length / Math.max(1, sources.length);
      sources.forEach((s, g) => {
        const i = at.get(s);
        points.set(i !== undefined && per === step ? saved.points.subarray(i * per, (i + 1) * per) : this.#mover.styleRest(l, g), g * step);
      });
      parts.push({ points, weight: w });
    }
    return parts;
  }

  /**
   * Sets emote weights: the sculpt on show becomes the blend of the emotes at `weights` on top of
   * the correction under the current blend (what strokes made since), so a slider never loses a
   * stroke. Call with `commit: false` while a slider drags and `commit: true` on release: one undo
   * entry per drag.
   */
  setEmoteWeights(weights: Record<string, number>, commit = true): Change {
    for (const [n, w] of Object.entries(weights)) {
      if (!this.#emotes.some((e) => e.name === n)) throw new Error(`there is no emote '${n}'`);
      if (!Number.isFinite(w)) throw new Error(`emote '${n}': weight ${w} is not a number`);
    }
    this.cancelRegenerate();
    if (!this.#blend || this.#blend.revision !== this.revision) {
      const rest = Array.from({ length: this.#layerCount() }, (_, l) => (this.#mover.styleCount(l) && this.#emotes.some((e) => e.layers.some((x) => x.layer === l)) ? this.#restPoints(l) : null));
      const base = rest.map((r, l) => {
        if (!r) return null;
        const parts = this.#parts(l, this.#weights);
        return parts.length ? unblendSculpts(r, this.#mover.pointsPerStyleGuide(l), this.stylePoints(l), parts) : this.stylePoints(l);
      });
      this.#blend = { revision: this.revision, before: this.state(), base, rest };
    }
    const next = { ...this.#weights, ...weights };
    const layers: LayerChange[] = [];
    const { base: bases, rest: rests } = this.#blend;
    bases.forEach((base, l) => {
      const rest = rests[l];
      if (!base || !rest) return;
      const will = this.#parts(l, next);
      // No emote weighted here before or after: the layer is its correction already.
      if (!will.length && !this.#parts(l, this.#weights).length) return;
      const parts = [{ points: base, weight: 1 }, ...will];
      const per = 3 * this.#mover.pointsPerStyleGuide(l);
      const sculpt = blendSculpts(rest, per / 3, parts);
      // Only the style guides whose sculpt changes, so the mover refreshes only the sim guides they reach.
      const now = this.stylePoints(l);
      const changed: number[] = [];
      for (let g = 0; g * per < sculpt.length; g++) {
        if (!equal(sculpt.subarray(g * per, (g + 1) * per), now.subarray(g * per, (g + 1) * per))) changed.push(g);
      }
      if (!changed.length) return;
      const pts = new Float32Array(changed.length * per);
      changed.forEach((g, k) => pts.set(sculpt.subarray(g * per, (g + 1) * per), k * per));
      const rows = this.#mover.setSculpts(l, Uint32Array.from(changed), pts);
      this.#mover.applyRows(l, rows);
      layers.push(this.#change(l, rows));
    });
    this.#weights = Object.fromEntries(Object.entries(next).filter(([, w]) => w !== 0));
    if (commit) {
      const before = this.#blend.before;
      this.#push({ kind: 'state', label: 'emote weights', before, after: this.state() });
      this.#blend = null;
    }
    return { styleSetsChanged: false, layers };
  }

  #restPoints(l: number): Float32Array {
    const n = this.#mover.styleCount(l);
    return concat(Array.from({ length: n }, (_, g) => this.#mover.styleRest(l, g)));
  }

  /** Replaces style guides and sculpts (import a session file); undoable. */
  load(s: StyleState, label = 'import session'): Change {
    this.cancelRegenerate();
    const before = this.state();
    const change = this.#setState(s);
    this.#push({ kind: 'state', label, before, after: this.state() });
    return change;
  }

  /**
   * Makes `s` the state without recording it: a fresh session that carries
   * on another's work (after a layer split). Not an edit.
   */
  adopt(s: StyleState): Change {
    this.cancelRegenerate();
    return this.#setState(s);
  }

  /** Forgets what could be redone (a structural edit was made on top). */
  dropRedo(): void {
    this.#redo.length = 0;
  }

  /** Switches the method (mover or a kernel baseline) or mode; sculpts are kept. Not an edit. */
  setMethod(method: MoverMethod, mode: 'pre' | 'post', onProgress?: ProgressFn): Change {
    this.cancelRegenerate();
    if (method === this.#method && mode === this.#mode) return { styleSetsChanged: false, layers: [] };
    const s = this.state();
    const next = this.groom.styleMover({ method, mode, onProgress });
    this.#mover.dispose();
    this.#mover = next;
    this.#method = method;
    this.#mode = mode;
    return this.#setState(s);
  }

  // ---- history ---------------------------------------------------------------

  undo(): Change | null {
    this.cancelRegenerate();
    const e = this.#undo.pop();
    if (!e) return null;
    this.#redo.push(e);
    this.revision++;
    return this.#replay(e, 'before');
  }

  redo(): Change | null {
    this.cancelRegenerate();
    const e = this.#redo.pop();
    if (!e) return null;
    this.#undo.push(e);
    this.revision++;
    return this.#replay(e, 'after');
  }

  #replay(e: Entry, side: 'before' | 'after'): Change {
    if (e.kind === 'state') return this.#setState(e[side]);
    const layers: LayerChange[] = [];
    for (const [layer, d] of e.layers) {
      const rows = this.#mover.setSculpts(layer, this.#indices(layer, d.sources), d[side]);
      this.#mover.applyRows(layer, rows);
      layers.push(this.#change(layer, rows));
    }
    return { styleSetsChanged: false, layers };
  }

  dispose(): void {
    this.cancelRegenerate();
    this.#mover.dispose();
  }
}

/** A deep copy of an emote under `name` (sessions hand out and take in copies, never their own arrays). */
function copyEmote(e: SessionEmote, name: string): SessionEmote {
  return { name, layers: e.layers.map((x) => ({ layer: x.layer, sources: [...x.sources], points: x.points.slice() })) };
}

function concat(parts: Float32Array[]): Float32Array {
  const out = new Float32Array(parts.reduce((s, p) => s + p.length, 0));
  let o = 0;
  for (const p of parts) {
    out.set(p, o);
    o += p.length;
  }
  return out;
}

function equal(a: ArrayLike<number>, b: ArrayLike<number>): boolean {
  if (a.length !== b.length) return false;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) return false;
  return true;
}

/**
 * A session state after a layer split: the split layer's style guides and
 * sculpts go with their sim guides (`kept` stay in `layer`, `moved` are the
 * new layer `layer + 1`, both in the layer's old curve indices, in order).
 */
export function splitState(s: StyleState, split: { layer: number; kept: ArrayLike<number>; moved: ArrayLike<number> }): StyleState {
  const l = split.layer;
  const place = new Map<number, [number, number]>();
  Array.from(split.kept).forEach((c, i) => place.set(c, [0, i]));
  Array.from(split.moved).forEach((c, i) => place.set(c, [1, i]));
  const sets: number[][] = [[], []];
  for (const c of s.styleGuides[l] ?? []) {
    const p = place.get(c);
    if (p) sets[p[0]].push(p[1]);
  }
  const sc = s.sculpts[l] ?? { sources: [], points: new Float32Array(0) };
  const per = sc.sources.length ? sc.points.length / sc.sources.length : 0;
  const sculpts: { sources: number[]; points: Float32Array[] }[] = [
    { sources: [], points: [] },
    { sources: [], points: [] },
  ];
  sc.sources.forEach((c, g) => {
    const p = place.get(c);
    if (!p) return;
    sculpts[p[0]].sources.push(p[1]);
    sculpts[p[0]].points.push(sc.points.subarray(g * per, (g + 1) * per));
  });
  const styleGuides = s.styleGuides.slice();
  styleGuides.splice(l, 1, Uint32Array.from(sets[0]), Uint32Array.from(sets[1]));
  const out = s.sculpts.slice();
  out.splice(l, 1, ...sculpts.map((x) => ({ sources: x.sources, points: concat(x.points) })));
  // Emotes go with their style guides: layers after the split move down one, the split layer's
  // guides go to the side their sim guide went to.
  const emotes = s.emotes?.map((e) => ({
    name: e.name,
    layers: e.layers.flatMap((x) => {
      if (x.layer !== l) return [{ ...x, layer: x.layer > l ? x.layer + 1 : x.layer }];
      const n = x.sources.length ? x.points.length / x.sources.length : 0;
      const sides = [0, 1].map((k) => ({ layer: l + k, sources: [] as number[], points: [] as Float32Array[] }));
      x.sources.forEach((c, g) => {
        const p = place.get(c);
        if (!p) return;
        sides[p[0]].sources.push(p[1]);
        sides[p[0]].points.push(x.points.subarray(g * n, (g + 1) * n));
      });
      return sides.filter((d) => d.sources.length).map((d) => ({ layer: d.layer, sources: d.sources, points: concat(d.points) }));
    }),
  }));
  // Names and scopes: the split groom's own.
  return { styleGuides, sculpts: out, ...(emotes ? { emotes, weights: { ...s.weights } } : {}) };
}

/**
 * M1 per curve: the farthest a point of curve `c` is between `a` and `b`
 * (points in the layout `offsets`), in % of the curve's length in `a`.
 */
export function curveM1(offsets: ArrayLike<number>, a: ArrayLike<number>, b: ArrayLike<number>): number[] {
  const out: number[] = [];
  for (let c = 0; c + 1 < offsets.length; c++) {
    let len = 0;
    let far = 0;
    for (let i = offsets[c]; i < offsets[c + 1]; i++) {
      if (i > offsets[c]) len += Math.hypot(a[3 * i] - a[3 * i - 3], a[3 * i + 1] - a[3 * i - 2], a[3 * i + 2] - a[3 * i - 1]);
      far = Math.max(far, Math.hypot(a[3 * i] - b[3 * i], a[3 * i + 1] - b[3 * i + 1], a[3 * i + 2] - b[3 * i + 2]));
    }
    out.push((100 * far) / Math.max(len, 1e-12));
  }
  return out;
}
