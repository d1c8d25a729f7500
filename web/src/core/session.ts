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
import { checkedShot, copyShot, keyedEmotes, renamedInKeys, setKey, weightsAt, withKey, withoutKey, type SessionShot } from './shots.js';
import { History } from './history.js';
import { concat, copyEmote, curveM1, equal, keptSculpts, type Change, type LayerChange, type LayerSculpt, type SessionEmote, type SessionNote, type StyleState } from './sessionState.js';

export * from './sessionState.js';
export * from './shots.js';
import type { BrushStep, BrushView, Ease, Groom, MoverMethod, MoverWeights, ProgressFn, RegenerateMade, Scope, StyleMover } from './tuft.js';

type Entry =
  | { kind: 'sculpt'; label: string; layers: Map<number, { sources: number[]; before: Float32Array; after: Float32Array }> }
  | { kind: 'state'; label: string; before: StyleState; after: StyleState };

export interface SessionOptions {
  method?: MoverMethod;
  mode?: 'pre' | 'post';
  /** Undo steps kept (oldest dropped first); default 2000. */
  historyLimit?: number;
  onProgress?: ProgressFn;
  /** Some layers' mover weights made already (a worker pool's parts: {@link Groom.moverWeights}). */
  weights?: MoverWeights[];
  /** A session on the same groom whose mover's surface weights this one's reuses where the style guides are the same. */
  from?: SculptSession;
}

/**
 * A session over `groom` with the hair style mover; where the mover cannot be set up on it (its
 * Poisson solve fails on the scalp), one with the kernel baseline (KB2 + normal gate, which has no
 * solve to fail) instead, and `onFallback` says why. Sculpting stays possible on any groom that
 * opens; the method can be changed later like any other.
 */
export function openSession(groom: Groom, onFallback: (message: string) => void, make: (options: SessionOptions) => SculptSession = (o) => new SculptSession(groom, o)): SculptSession {
  try {
    return make({});
  } catch (e) {
    const why = e instanceof Error ? e.message : String(e);
    const s = make({ method: 'kernel-gated' });
    onFallback(`The hair style mover could not be set up on this groom (${why}); sculpting uses the kernel baseline (KB2 + normal gate) instead.`);
    return s;
  }
}

export class SculptSession {
  #mover: StyleMover;
  /** A regenerated set `previewRegenerate` made, waiting for `regenerate` or `cancelRegenerate`. */
  #preview: { percent: number; seed: number; mover: StyleMover; sets: Uint32Array[] } | null = null;
  #method: MoverMethod;
  #mode: 'pre' | 'post';
  readonly #history: History<Entry>;
  #stroke: Map<number, Map<number, Float32Array>> | null = null;
  #emotes: SessionEmote[] = [];
  #weights: Record<string, number> = {};
  #shots: SessionShot[] = [];
  #shot: string | null = null;
  #notes: SessionNote[] = [];
  /** While a shot's own style-guide set is in use: the rig's set, and which set is in use (`setKey`). */
  #rig: { styleGuides: Uint32Array[]; key: string } | null = null;
  /** Emotes carried to other sets (core `carry`), by emote layer and set. */
  readonly #carriedEmotes = new Map<string, Float32Array>();
  /**
   * While a slider drags: the state before it (null after a shot frame posed the weights: taken
   * when a drag starts) and, per layer, the correction under the blend.
   */
  #blend: { revision: number; before: StyleState | null; base: (Float32Array | null)[]; rest: (Float32Array | null)[] } | null = null;
  /** While a kernel baseline is in use: the mover it replaced, whose surface weights a switch back reuses. */
  #surface: StyleMover | null = null;
  #strokeLabel = '';
  #strokeId = 0;
  /** Increases with every edit, undo and redo (for autosave and "unsaved changes"). */
  revision = 0;

  constructor(readonly groom: Groom, options: SessionOptions = {}) {
    this.#method = options.method ?? 'mover';
    this.#mode = options.mode ?? 'pre';
    this.#history = new History(Math.max(1, options.historyLimit ?? 2000));
    const from = options.from && options.from.groom === groom ? (options.from.#surface ?? options.from.#mover) : undefined;
    this.#mover = groom.styleMover({ method: this.#method, mode: this.#mode, onProgress: options.onProgress, weights: options.weights, from });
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
    return this.#history.canUndo;
  }
  get canRedo(): boolean {
    return this.#history.canRedo;
  }
  get undoLabel(): string | null {
    return this.#history.undoLabel;
  }
  get redoLabel(): string | null {
    return this.#history.redoLabel;
  }
  get historyLength(): number {
    return this.#history.length;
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
    this.#history.push(e);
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
        // Dragged within a stroke (settled exact at `endStroke`); a lone step is exact at once.
        const r = this.groom.brush(this.#mover, t.layer, guides, { ...brush, stroke: brush.stroke ?? this.#strokeId, drag: !implicit }, view);
        r.rows.forEach((x) => rows.add(x));
        touched ||= r.rows.length > 0 || r.style.length > 0;
      }
      if (touched) layers.push(this.#change(t.layer, Uint32Array.from([...rows].sort((a, b) => a - b))));
    }
    if (implicit) this.endStroke();
    return { styleSetsChanged: false, layers };
  }

  /** The stroke's dragged sim guides made exact (`BrushStep.drag`): those that changed, to redraw. */
  settleStroke(): Change {
    const settled = [...(this.#stroke?.keys() ?? [])].map((l) => [l, this.#mover.settle(l)] as const);
    return { styleSetsChanged: false, layers: settled.filter(([, r]) => r.length).map(([l, r]) => this.#change(l, r)) };
  }

  /** Ends the stroke (settled first); returns whether it changed anything (and so became an undo entry). */
  endStroke(): boolean {
    for (const l of this.#stroke?.keys() ?? []) this.#mover.settle(l);
    const stroke = this.#stroke;
    this.#stroke = null;
    if (!stroke) return false;
    const layers = new Map<number, { sources: number[]; before: Float32Array; after: Float32Array }>();
    for (const [layer, before] of stroke) {
      if (!before.size) continue;
      const sources = [...before.keys()];
      const beforeFlat = concat([...before.values()]);
      const after = this.#mover.sculpts(layer, this.#indices(layer, sources));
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
      shots: this.#shots.map((x) => copyShot(x)),
      shot: this.#shot,
      notes: this.#notes.map((n) => structuredClone(n)),
      ...(this.#rig ? { rig: { styleGuides: this.#rig.styleGuides.map((x) => x.slice()), key: this.#rig.key } } : {}),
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
    // Keys name only emotes the session has (a session file may name others).
    const known = new Set(this.#emotes.map((e) => e.name));
    this.#shots = (s.shots ?? []).map((x) => {
      let keys = x.keys;
      for (const n of keyedEmotes(keys)) if (!known.has(n)) keys = renamedInKeys(keys, n, null);
      return copyShot({ ...x, keys });
    });
    this.#shot = s.shot && this.#shots.some((x) => x.name === s.shot) ? s.shot : null;
    this.#notes = (s.notes ?? []).map((n) => structuredClone(n));
    this.#rig = s.rig ? { styleGuides: s.rig.styleGuides.map((x) => x.slice()), key: s.rig.key } : null;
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
  regenerate(percent: number, seed: number, onProgress?: ProgressFn, made?: RegenerateMade): Change {
    this.#rigOnly('cannot regenerate style guides');
    const before = this.state();
    const p = this.#preview?.percent === percent && this.#preview.seed === seed ? this.#preview : this.#carried(percent, seed, onProgress, undefined, made);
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
   * `cancelRegenerate` drops it. `made`: the new style guides and weights a worker pool made for
   * `percent` and `seed` (`Groom.regenerateShare`: the same bits as those made here).
   */
  previewRegenerate(percent: number, seed: number, onProgress?: ProgressFn, made?: RegenerateMade): { layer: number; worstPercent: number }[] {
    this.#rigOnly('cannot regenerate style guides');
    this.cancelRegenerate();
    const now = this.#results();
    const p = this.#carried(percent, seed, onProgress, now, made);
    this.#preview = p;
    return now.flatMap((a, l) => (a ? [{ layer: l, worstPercent: Math.max(0, ...curveM1(this.groom.curves(l).offsets, a, p.mover.apply(l))) }] : []));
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
   * its sim guide; the groom's style guides become the new ones (`sets`: the ones before, put back
   * where no mover can be made). `made`: the same made for `percent` and `seed` by a worker pool.
   */
  #carried(percent: number, seed: number, onProgress?: ProgressFn, results = this.#results(), made?: RegenerateMade): { percent: number; seed: number; mover: StyleMover; sets: Uint32Array[] } {
    const sets = this.groom.layers.map((_, l) => this.groom.styleGuides(l));
    let mover: StyleMover;
    try {
      if (made && made.styleGuides.length !== sets.length) throw new Error(`regenerate: style guides for ${made.styleGuides.length} layers; the groom has ${sets.length}`);
      if (made) made.styleGuides.forEach((x, l) => this.groom.setStyleGuides(l, x));
      else this.groom.selectStyleGuides(percent, seed);
      mover = this.groom.styleMover({ method: this.#method, mode: this.#mode, onProgress, weights: made?.weights });
    } catch (e) {
      sets.forEach((x, l) => this.groom.setStyleGuides(l, x));
      throw e;
    }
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
      this.#pickedOnShot();
    });
  }

  /** Removes style guides (by source sim guide) from a layer. */
  removeStyleGuides(layer: number, sims: ArrayLike<number>): Change {
    this.cancelRegenerate();
    const drop = new Set(Array.from(sims));
    const keep = Array.from(this.#sources(layer)).filter((s) => !drop.has(s));
    return this.#record(`remove ${drop.size} style guide${drop.size === 1 ? '' : 's'}`, () => {
      this.groom.setLayerStyleGuides(this.#mover, layer, Uint32Array.from(keep));
      this.#pickedOnShot();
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
      for (const x of this.#shots) x.keys = renamedInKeys(x.keys, name, n);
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
      for (const x of this.#shots) x.keys = renamedInKeys(x.keys, name, null);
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
      parts.push({ points: this.#emoteOn(l, saved, sources), weight: w });
    }
    return parts;
  }

  /**
   * An emote's points for style guides `sources` of layer `l`: its own where they are the set it
   * was made on; else its mover field read at `sources` (the core's `carry`, once per set).
   */
  #emoteOn(l: number, saved: SessionEmote['layers'][number], sources: Uint32Array): Float32Array {
    const per = this.#mover.pointsPerStyleGuide(l);
    if (equal(saved.sources, sources) && saved.points.length === 3 * per * sources.length) return saved.points;
    let sum = 0;
    for (let i = 0; i < saved.points.length; i += 7) sum += saved.points[i] * (i + 1);
    const key = `${l}|${saved.sources.join(',')}|${sum}|${sources.join(',')}`;
    let out = this.#carriedEmotes.get(key);
    if (!out) {
      const savedPer = saved.points.length / Math.max(1, 3 * saved.sources.length);
      out = this.groom.carrySculpt(l, Uint32Array.from(saved.sources), saved.points, savedPer, sources, per);
      if (this.#carriedEmotes.size > 64) this.#carriedEmotes.clear();
      this.#carriedEmotes.set(key, out);
    }
    return out;
  }

  /**
   * Sets emote weights: the sculpt on show becomes the blend of the emotes at `weights` on top of
   * the correction under the current blend (what strokes made since), so a slider never loses a
   * stroke. Call with `commit: false` while a slider drags and `commit: true` on release: one undo
   * entry per drag.
   */
  setEmoteWeights(weights: Record<string, number>, commit = true): Change {
    const change = this.#blendTo(weights);
    if (commit) {
      this.#push({ kind: 'state', label: 'emote weights', before: this.#blend!.before!, after: this.state() });
      this.#blend = null;
    }
    return change;
  }

  /**
   * Shows the blend at `weights` without recording it: a shot's frame (the keys give the weights;
   * what is on show is not an edit). The next slider drag records from here.
   */
  poseWeights(weights: Record<string, number>): Change {
    const change = this.#blendTo(weights);
    this.#blend!.before = null;
    return change;
  }

  #blendTo(weights: Record<string, number>): Change {
    for (const [n, w] of Object.entries(weights)) {
      if (!this.#emotes.some((e) => e.name === n)) throw new Error(`there is no emote '${n}'`);
      if (!Number.isFinite(w)) throw new Error(`emote '${n}': weight ${w} is not a number`);
    }
    this.cancelRegenerate();
    if (this.#blend && this.#blend.revision === this.revision && this.#blend.before === null) this.#blend.before = this.state();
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
    return { styleSetsChanged: false, layers };
  }

  // ---- notes -------------------------------------------------------------------

  /** The review notes (copies). */
  notes(): SessionNote[] {
    return this.#notes.map((n) => structuredClone(n));
  }

  /** Pins a review note (undoable); its id must be new. */
  addNote(note: SessionNote): Change {
    if (!note.text.trim()) throw new Error('a note needs some text');
    if (this.#notes.some((n) => n.id === note.id)) throw new Error(`there is already a note '${note.id}'`);
    return this.#record(`add note '${note.text.slice(0, 24)}'`, () => this.#notes.push(structuredClone(note)));
  }

  removeNote(id: string): Change {
    if (!this.#notes.some((n) => n.id === id)) throw new Error(`there is no note '${id}'`);
    return this.#record('delete note', () => (this.#notes = this.#notes.filter((n) => n.id !== id)));
  }

  // ---- shots -------------------------------------------------------------------

  /** The shots (copies) and the one the timeline plays. */
  shots(): SessionShot[] {
    return this.#shots.map((x) => copyShot(x));
  }
  get activeShot(): string | null {
    return this.#shot;
  }

  #shotNamed(name: string): SessionShot {
    const x = this.#shots.find((s) => s.name === name);
    if (!x) throw new Error(`there is no shot '${name}'${this.#shots.length ? ` (the session has ${this.#shots.map((s) => s.name).join(', ')})` : ''}`);
    return x;
  }

  /** Adds a shot (undoable); it becomes the one the timeline plays. */
  addShot(shot: Omit<SessionShot, 'keys'> & { keys?: SessionShot['keys'] }): Change {
    const s = checkedShot({ keys: [], ...shot });
    if (this.#shots.some((x) => x.name === s.name)) throw new Error(`there is already a shot '${s.name}'`);
    return this.#record(`add shot '${s.name}'`, () => {
      this.#shots.push(s);
      this.#useShot(s.name);
    });
  }

  /** Changes a shot's name, frames, mode or motion (undoable). */
  setShot(name: string, to: Partial<Omit<SessionShot, 'keys'>>): Change {
    const s = checkedShot({ ...this.#shotNamed(name), ...to });
    if (s.name !== name && this.#shots.some((x) => x.name === s.name)) throw new Error(`there is already a shot '${s.name}'`);
    return this.#record(`change shot '${name}'`, () => {
      this.#shots = this.#shots.map((x) => (x.name === name ? s : x));
      if (this.#shot === name) this.#useShot(s.name);
    });
  }

  /** Copies a shot as `<name> copy` (or `copy 2`, …) with its keys; returns the copy's name (undoable). */
  duplicateShot(name: string): { change: Change; name: string } {
    const s = this.#shotNamed(name);
    let copy = `${name} copy`;
    for (let k = 2; this.#shots.some((x) => x.name === copy); k++) copy = `${name} copy ${k}`;
    const change = this.#record(`duplicate shot '${name}'`, () => {
      this.#shots.push(copyShot(s, copy));
      this.#useShot(copy);
    });
    return { change, name: copy };
  }

  removeShot(name: string): Change {
    this.#shotNamed(name);
    return this.#record(`delete shot '${name}'`, () => {
      if (this.#shot === name) this.#useShot(null);
      this.#shots = this.#shots.filter((x) => x.name !== name);
    });
  }

  /**
   * Chooses the shot the timeline plays (null: none). When that changes the style guides in use (a
   * shot with its own set, or back to the rig's), the sculpt on show is carried to them and it is
   * an undoable edit (returns what changed); else it is the view, saved with the session (null).
   */
  setActiveShot(name: string | null): Change | null {
    const want = name === null ? null : (this.#shotNamed(name).set ?? null);
    if (!this.#setsDiffer(want)) {
      this.#shot = name;
      return null;
    }
    this.cancelRegenerate();
    return this.#record(want ? `style guides of shot '${name}' (${want.percent} %)` : "the rig's style guides", () => this.#useShot(name));
  }

  #setsDiffer(want: SessionShot['set']): boolean {
    return setKey(want) !== (this.#rig?.key ?? '');
  }

  /** Puts shot `name` on the timeline, switching to its style guides (or the rig's) with the sculpt on show carried. */
  #useShot(name: string | null): void {
    const want = name === null ? null : (this.#shotNamed(name).set ?? null);
    if (this.#setsDiffer(want)) {
      const rig = this.#rig?.styleGuides ?? this.groom.layers.map((_, l) => this.#sources(l).slice());
      const sets = want ? (want.styleGuides?.map((x) => Uint32Array.from(x)) ?? this.#nestedSets(want.percent, want.seed, rig)) : rig;
      this.#rig = want ? { styleGuides: rig, key: setKey(want) } : null;
      this.#carryTo(sets);
    }
    this.#shot = name;
  }

  /** The style guides k-means picks at `percent` %, each layer nesting the rig's set (levels of detail round-trip). */
  #nestedSets(percent: number, seed: number, rig: Uint32Array[]): Uint32Array[] {
    const now = this.groom.layers.map((_, l) => this.groom.styleGuides(l));
    const fine = this.groom.selectStyleGuides(percent, seed);
    now.forEach((x, l) => this.groom.setStyleGuides(l, x));
    return fine.map((f, l) => (this.groom.layers[l].role === 'sim' ? this.groom.nestedStyleGuides(l, f, rig[l]) : f));
  }

  /**
   * A new mover on `sets`: a style guide of both sets keeps its sculpt (so levels of detail that
   * nest go there and back bit for bit), a new one is sculpted as the result on show has its sim guide.
   */
  #carryTo(sets: Uint32Array[]): void {
    const results = this.#results();
    const old = this.groom.layers.map((_, l) => ({ sources: this.#sources(l).slice(), points: this.stylePoints(l) }));
    sets.forEach((x, l) => this.groom.setStyleGuides(l, x));
    // Layers whose set did not change keep their weights (no solve).
    const mover = this.groom.styleMover({ method: this.#method, mode: this.#mode, from: this.#mover });
    results.forEach((r, l) => {
      if (!r || mover.styleCount(l) === 0) return;
      mover.sculptFrom(l, r);
      const kept = keptSculpts(old[l], mover.styleSources(l), 3 * mover.pointsPerStyleGuide(l));
      if (kept) mover.setSculpts(l, kept.indices, kept.points);
    });
    this.#mover.dispose();
    this.#mover = mover;
    this.#applyAll();
  }

  /** Refuses to regenerate while a shot's own set is in use (change the shot's percentage instead). */
  #rigOnly(what: string): void {
    if (this.#rig) throw new Error(`${what}: shot '${this.#shot}' uses its own style guides; change its percentage in the Shots panel, or take it off the timeline to regenerate the rig's`);
  }

  /** After style guides were added or removed by hand on a shot's own set: the shot keeps them. */
  #pickedOnShot(): void {
    const shot = this.#shots.find((x) => x.name === this.#shot);
    if (!this.#rig || !shot?.set) return;
    shot.set = { percent: shot.set.percent, seed: shot.set.seed, styleGuides: this.groom.layers.map((_, l) => Array.from(this.#sources(l))) };
    this.#rig.key = setKey(shot.set);
  }

  /**
   * Keys shot `shot` at `frame` (undoable): `weights` (default: every emote's weight on show), and
   * `ease` for the way to the next key when given.
   */
  keyShot(shot: string, frame: number, weights?: Record<string, number>, ease?: Ease): Change {
    const s = this.#shotNamed(shot);
    const w = weights ?? Object.fromEntries(this.#emotes.map((e) => [e.name, this.#weights[e.name] ?? 0]));
    for (const n of Object.keys(w)) if (!this.#emotes.some((e) => e.name === n)) throw new Error(`there is no emote '${n}'`);
    const keys = withKey(s.keys, frame, w, ease);
    return this.#record(`key shot '${shot}' at frame ${Math.round(frame)}`, () => {
      this.#shotNamed(shot).keys = keys;
    });
  }

  /** Deletes shot `shot`'s key at `frame` (undoable). */
  deleteKey(shot: string, frame: number): Change {
    const keys = withoutKey(this.#shotNamed(shot).keys, frame);
    return this.#record(`delete key at frame ${frame} of shot '${shot}'`, () => {
      this.#shotNamed(shot).keys = keys;
    });
  }

  /**
   * Poses the sculpt as shot `shot`'s keys give it at `frame` (not an edit; every emote no key
   * names at 0). Returns what changed; nothing when the shot has no keys.
   */
  poseShotFrame(shot: string, frame: number): Change {
    const s = this.#shotNamed(shot);
    if (!s.keys.length) return { styleSetsChanged: false, layers: [] };
    const keyed = weightsAt(s.keys, frame);
    const w = Object.fromEntries(this.#emotes.map((e) => [e.name, keyed[e.name] ?? 0]));
    return this.poseWeights(w);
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
    this.#history.dropRedo();
  }

  /** Switches the method (mover or a kernel baseline) or mode; sculpts are kept. Not an edit. */
  setMethod(method: MoverMethod, mode: 'pre' | 'post', onProgress?: ProgressFn): Change {
    this.cancelRegenerate();
    if (method === this.#method && mode === this.#mode) return { styleSetsChanged: false, layers: [] };
    const s = this.state();
    // The surface weights are the same in either mode and stay right for the same style guides: the
    // mover on show or the one a kernel baseline replaced lends them (layers changed since solve anew).
    const next = this.groom.styleMover({ method, mode, onProgress, from: method === 'mover' ? (this.#surface ?? this.#mover) : undefined });
    if (this.#method === 'mover' && method !== 'mover') [this.#surface, this.#mover] = [this.#mover, next];
    else {
      this.#mover.dispose();
      this.#mover = next;
    }
    if (method === 'mover') this.#dropSurface();
    this.#method = method;
    this.#mode = mode;
    return this.#setState(s);
  }

  // ---- history ---------------------------------------------------------------

  undo(): Change | null {
    this.cancelRegenerate();
    const e = this.#history.undo();
    if (!e) return null;
    this.revision++;
    return this.#replay(e, 'before');
  }

  redo(): Change | null {
    this.cancelRegenerate();
    const e = this.#history.redo();
    if (!e) return null;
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

  #dropSurface(): void {
    this.#surface?.dispose();
    this.#surface = null;
  }

  dispose(): void {
    this.cancelRegenerate();
    this.#mover.dispose();
    this.#dropSurface();
  }
}

