/**
 * The hair picker's state (talk §4): visibility and pickability of render
 * hairs, sim guides and style guides per scope and per layer, and the
 * selection of single curves. No DOM and no three.js: panels and the
 * viewport listen to it.
 *
 * A kind of a layer is drawn when both its scope's and its layer's
 * "visible" are on, and can be picked (or brushed) when it is drawn and
 * both "pickable" are on. Style guides in the selection are named by their
 * source sim guide, which stays stable when style guides are added or removed.
 */
import { SCOPES, type LayerInfo, type Scope } from '../core/tuft.js';
import { CURVE_KINDS, type CurveKind } from '../core/tuft.js';

export interface Toggle {
  visible: boolean;
  pickable: boolean;
}

export type Toggles = Record<CurveKind, Toggle>;

export const KIND_LABELS: Record<CurveKind, string> = {
  renderHairs: 'Render hairs',
  simGuides: 'Sim guides',
  styleGuides: 'Style guides',
};

export const SCOPE_LABELS: Record<Scope, string> = { head: 'Head', eye: 'Eye', face: 'Face', body: 'Body' };

/** A selected curve. */
export interface CurveRef {
  kind: CurveKind;
  layer: number;
  /** Render hair or sim guide index in the layer; for style guides the source sim guide. */
  index: number;
}

/** Scopes start with render hairs and style guides shown, sim guides hidden, render hairs not pickable. */
const scopeDefaults = (): Toggles => ({
  renderHairs: { visible: true, pickable: false },
  simGuides: { visible: false, pickable: true },
  styleGuides: { visible: true, pickable: true },
});

export type SelectMode = 'replace' | 'add' | 'remove' | 'toggle';

export class PickerModel {
  readonly scopes: Record<Scope, Toggles>;
  readonly layers: Toggles[];
  /** Per kind and layer, the selected curves. */
  readonly #selection: Record<CurveKind, Set<number>[]>;
  readonly #listeners = new Set<(what: 'toggles' | 'selection') => void>();
  /** The scope shown alone, if any (from the silhouette). */
  isolated: Scope | null = null;
  #beforeIsolate: Record<Scope, boolean[]> | null = null;

  constructor(readonly layerInfo: LayerInfo[], readonly counts: (kind: CurveKind, layer: number) => number) {
    this.scopes = Object.fromEntries(SCOPES.map((s) => [s, scopeDefaults()])) as Record<Scope, Toggles>;
    // Layers start all on, so the scope toggles decide until a layer is turned off.
    this.layers = layerInfo.map(() => ({
      renderHairs: { visible: true, pickable: true },
      simGuides: { visible: true, pickable: true },
      styleGuides: { visible: true, pickable: true },
    }));
    this.#selection = Object.fromEntries(CURVE_KINDS.map((k) => [k, layerInfo.map(() => new Set<number>())])) as Record<CurveKind, Set<number>[]>;
  }

  onChange(f: (what: 'toggles' | 'selection') => void): () => void {
    this.#listeners.add(f);
    return () => this.#listeners.delete(f);
  }

  #emit(what: 'toggles' | 'selection'): void {
    this.#listeners.forEach((f) => f(what));
  }

  scopeOf(layer: number): Scope {
    return this.layerInfo[layer].scope;
  }

  layersOf(scope: Scope): number[] {
    return this.layerInfo.flatMap((l, i) => (l.scope === scope ? [i] : []));
  }

  isVisible(kind: CurveKind, layer: number): boolean {
    return this.scopes[this.scopeOf(layer)][kind].visible && this.layers[layer][kind].visible;
  }

  isPickable(kind: CurveKind, layer: number): boolean {
    return this.isVisible(kind, layer) && this.scopes[this.scopeOf(layer)][kind].pickable && this.layers[layer][kind].pickable;
  }

  setScope(scope: Scope, kind: CurveKind, what: keyof Toggle, on: boolean): void {
    this.scopes[scope][kind][what] = on;
    this.#emit('toggles');
  }

  setLayer(layer: number, kind: CurveKind, what: keyof Toggle, on: boolean): void {
    this.layers[layer][kind][what] = on;
    this.#emit('toggles');
  }

  /** Shows only `scope` (all kinds keep their own toggles); again, or null, restores. */
  isolate(scope: Scope | null): void {
    if (this.#beforeIsolate) {
      for (const s of SCOPES) CURVE_KINDS.forEach((k, i) => (this.scopes[s][k].visible = this.#beforeIsolate![s][i]));
      this.#beforeIsolate = null;
    }
    if (scope && scope !== this.isolated) {
      this.#beforeIsolate = Object.fromEntries(SCOPES.map((s) => [s, CURVE_KINDS.map((k) => this.scopes[s][k].visible)])) as Record<Scope, boolean[]>;
      for (const s of SCOPES) {
        if (s === scope) continue;
        for (const k of CURVE_KINDS) this.scopes[s][k].visible = false;
      }
      this.isolated = scope;
    } else {
      this.isolated = null;
    }
    this.#emit('toggles');
  }

  // ---- selection -------------------------------------------------------------

  selected(kind: CurveKind, layer: number): ReadonlySet<number> {
    return this.#selection[kind][layer];
  }

  /** Every selected curve, in kind, layer and index order. */
  selection(): CurveRef[] {
    const out: CurveRef[] = [];
    for (const kind of CURVE_KINDS)
      this.#selection[kind].forEach((set, layer) => [...set].sort((a, b) => a - b).forEach((index) => out.push({ kind, layer, index })));
    return out;
  }

  get selectionSize(): number {
    return CURVE_KINDS.reduce((s, k) => s + this.#selection[k].reduce((a, set) => a + set.size, 0), 0);
  }

  /** Applies picked curves to the selection (replace / shift adds / ctrl removes / toggle). */
  select(refs: CurveRef[], mode: SelectMode = 'replace'): void {
    if (mode === 'replace') this.#clear();
    for (const r of refs) {
      const set = this.#selection[r.kind][r.layer];
      if (mode === 'remove' || (mode === 'toggle' && set.has(r.index))) set.delete(r.index);
      else set.add(r.index);
    }
    this.#emit('selection');
  }

  #clear(): void {
    for (const k of CURVE_KINDS) this.#selection[k].forEach((s) => s.clear());
  }

  /** Clears the whole selection, or one layer's. */
  selectNone(layer?: number): void {
    if (layer === undefined) this.#clear();
    else for (const k of CURVE_KINDS) this.#selection[k][layer].clear();
    this.#emit('selection');
  }

  /**
   * Selects every pickable curve of a layer (`ids` gives the style guides'
   * sources). Kinds that are not pickable are left as they are.
   */
  selectAll(layer: number, styleSources: ArrayLike<number>): void {
    for (const k of CURVE_KINDS) {
      if (!this.isPickable(k, layer)) continue;
      const set = this.#selection[k][layer];
      for (const i of this.#ids(k, layer, styleSources)) set.add(i);
    }
    this.#emit('selection');
  }

  /** Inverts the selection of every pickable kind of a layer. */
  invert(layer: number, styleSources: ArrayLike<number>): void {
    for (const k of CURVE_KINDS) {
      if (!this.isPickable(k, layer)) continue;
      const set = this.#selection[k][layer];
      for (const i of this.#ids(k, layer, styleSources)) {
        if (set.has(i)) set.delete(i);
        else set.add(i);
      }
    }
    this.#emit('selection');
  }

  *#ids(kind: CurveKind, layer: number, styleSources: ArrayLike<number>): Iterable<number> {
    if (kind === 'styleGuides') {
      for (let i = 0; i < styleSources.length; i++) yield styleSources[i];
    } else {
      const n = this.counts(kind, layer);
      for (let i = 0; i < n; i++) yield i;
    }
  }

  /** Drops selected style guides that are no longer style guides. */
  pruneStyle(layer: number, styleSources: ArrayLike<number>): void {
    const keep = new Set(Array.from(styleSources));
    const set = this.#selection.styleGuides[layer];
    let changed = false;
    for (const s of [...set]) if (!keep.has(s)) {
      set.delete(s);
      changed = true;
    }
    if (changed) this.#emit('selection');
  }
}
