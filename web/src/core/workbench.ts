/**
 * The groom on show with its sculpting session, and the structural edits
 * (layer splits) between it and the groom as loaded. A split makes a new
 * groom; the session carries its style guides and sculpts across, and the
 * groom before it is kept, with its own history, so that undoing past the
 * split gives back exactly that groom and session (and redo the split, with
 * what was done after it). History stays one line: an edit after an undone
 * split forgets the split, as it forgets any undone edit.
 */
import { Groom } from './tuft.js';
import { SculptSession, curveM1, splitState, type Change, type SessionOptions } from './session.js';

/** A split as a session file records it: on the groom as it then was. */
export interface SplitRecord {
  layer: number;
  /** The split layer's curves that went to the new layer. */
  curves: number[];
  name: string;
}

interface Stage {
  groom: Groom;
  session: SculptSession;
  /** The splits from the groom as loaded to this one. */
  splits: SplitRecord[];
  /** What made the next stage from this one (for Undo's label). */
  next?: string;
}

export type BenchStep = { kind: 'edit'; change: Change } | { kind: 'structure'; label: string };

export class Workbench {
  #now: Stage;
  readonly #past: Stage[] = [];
  #future: Stage[] = [];
  readonly #options: SessionOptions;
  /** Style guides the last split added on each side to keep the sculpted shape (kept layer, new layer). */
  lastSplitAdded: number[] = [0, 0];

  constructor(groom: Groom, session: SculptSession, options: SessionOptions = {}) {
    this.#now = { groom, session, splits: [] };
    this.#options = options;
  }

  get groom(): Groom {
    return this.#now.groom;
  }
  get session(): SculptSession {
    return this.#now.session;
  }

  /** The splits from the groom as loaded to the one on show, in order. */
  get splits(): SplitRecord[] {
    return this.#now.splits.map((s) => ({ ...s, curves: [...s.curves] }));
  }

  get canUndo(): boolean {
    return this.session.canUndo || this.#past.length > 0;
  }
  get canRedo(): boolean {
    return this.session.canRedo || this.#future.length > 0;
  }
  get undoLabel(): string | null {
    if (this.session.canUndo) return this.session.undoLabel;
    return this.#past.at(-1)?.next ?? null;
  }
  get redoLabel(): string | null {
    if (this.session.canRedo) return this.session.redoLabel;
    return this.#future.length ? (this.#now.next ?? null) : null;
  }
  get historyLength(): number {
    return this.#past.reduce((n, s) => n + s.session.historyLength + 1, 0) + this.session.historyLength;
  }

  /**
   * Splits `curves` of `layer` off to a new layer `name`; the sculpt, the
   * style guides, the method and mode carry over. Undoable.
   */
  split(layer: number, curves: ArrayLike<number>, name: string): void {
    const { groom, session } = this.#now;
    session.cancelRegenerate();
    const r = groom.splitLayer(layer, curves, name);
    let next: SculptSession;
    try {
      const state = splitState(session.state(), r);
      // A side left without style guides gets its own, as dense as the layer's were (k-means),
      // sculpted as the current result has their sim guides: the sculpt is carried, not lost.
      const had = state.styleGuides[layer].length + state.styleGuides[layer + 1].length;
      const bare = [layer, layer + 1].filter((l) => had > 0 && state.styleGuides[l].length === 0);
      if (bare.length) {
        const percent = (100 * had) / groom.layers[layer].curves;
        const picked = r.groom.selectStyleGuides(Math.min(100, percent), 1);
        for (const l of bare) state.styleGuides[l] = picked[l];
      }
      state.styleGuides.forEach((set, l) => r.groom.setStyleGuides(l, set));
      next = new SculptSession(r.groom, { ...this.#options, method: session.method, mode: session.mode });
      next.adopt(state);
      // What the sculpt made of the split layer's sim guides, per side.
      const off = groom.curves(layer).offsets;
      const was = session.simPoints(layer);
      const sides = [r.kept, r.moved].map((cs) => {
        const out = new Float32Array(cs.reduce((n, c) => n + 3 * (off[c + 1] - off[c]), 0));
        let at = 0;
        for (const c of cs) {
          out.set(was.subarray(3 * off[c], 3 * off[c + 1]), at);
          at += 3 * (off[c + 1] - off[c]);
        }
        return out;
      });
      this.lastSplitAdded = [0, 1].map((k) => keepShape(r.groom, next, layer + k, sides[k], bare.includes(layer + k)));
    } catch (e) {
      r.groom.dispose();
      throw e;
    }
    const rec = { layer, curves: Array.from(r.moved), name: r.groom.layers[layer + 1].name };
    this.#advance({ groom: r.groom, session: next, splits: [...this.#now.splits, rec] }, `split off ${rec.name}`);
  }

  /**
   * Makes the groom on show the one `splits` make from the groom as loaded (a
   * session file's), with a fresh session: one undoable step. False (nothing
   * done) when it already is. Named errors from a split that does not fit.
   */
  resplit(splits: SplitRecord[]): boolean {
    const same = (a: SplitRecord[], b: SplitRecord[]) => JSON.stringify(a) === JSON.stringify(b);
    if (same(splits, this.#now.splits)) return false;
    const base = this.#past[0]?.groom ?? this.#now.groom;
    let g = base;
    try {
      for (const sp of splits) {
        const r = g.splitLayer(sp.layer, sp.curves, sp.name);
        if (g !== base) g.dispose();
        g = r.groom;
      }
    } catch (e) {
      if (g !== base) g.dispose();
      throw e;
    }
    const s = this.session;
    const session = new SculptSession(g, { ...this.#options, method: s.method, mode: s.mode });
    this.#advance({ groom: g, session, splits: splits.map((x) => ({ ...x, curves: [...x.curves] })) }, 'split layers as the session did');
    return true;
  }

  /** Moves on to `next` by a structural step called `label` (undoable). */
  #advance(next: Stage, label: string): void {
    this.dropFuture();
    this.session.dropRedo();
    this.#now.next = label;
    this.#past.push(this.#now);
    this.#now = next;
  }

  /** Forgets undone splits (call before any other edit). */
  dropFuture(): void {
    for (const s of this.#future) {
      s.session.dispose();
      s.groom.dispose();
    }
    this.#future = [];
  }

  undo(): BenchStep | null {
    if (this.session.canUndo) return { kind: 'edit', change: this.session.undo()! };
    const back = this.#past.pop();
    if (!back) return null;
    this.#future.push(this.#now);
    this.#now = back;
    return { kind: 'structure', label: back.next ?? 'structure' };
  }

  redo(): BenchStep | null {
    if (this.session.canRedo) return { kind: 'edit', change: this.session.redo()! };
    const next = this.#future.pop();
    if (!next) return null;
    const label = this.#now.next ?? 'structure';
    this.#past.push(this.#now);
    this.#now = next;
    return { kind: 'structure', label };
  }

  dispose(): void {
    this.dropFuture();
    for (const s of [...this.#past, this.#now]) {
      s.session.dispose();
      s.groom.dispose();
    }
    this.#past.length = 0;
  }
}

/** Largest distance a sim guide keeps its shape within, in % of its length (M1). */
export const SPLIT_SHAPE_TOLERANCE_PERCENT = 1;

/**
 * Keeps `layer`'s sim guides at `target` (what they were before a split)
 * within the tolerance: a layer interpolates only its own style guides, so
 * a sculpt that reached across the cut from the other side is lost there.
 * The sim guides off by more become style guides sculpted as they were (a
 * few rounds; each makes the rest nearer). `sculptAll`: every style guide
 * takes its shape from `target` (a side that just got its style guides).
 * Returns how many style guides were added.
 */
function keepShape(groom: Groom, session: SculptSession, layer: number, target: Float32Array, sculptAll: boolean): number {
  const mover = session.mover;
  const off = groom.curves(layer).offsets;
  if (sculptAll && mover.styleCount(layer) > 0) mover.sculptFrom(layer, target);
  let added = 0;
  for (let round = 0; round < 4; round++) {
    const now = mover.styleCount(layer) > 0 ? mover.apply(layer) : groom.curves(layer).points;
    const far = curveM1(off, target, now).flatMap((m, c) => (m > SPLIT_SHAPE_TOLERANCE_PERCENT ? [c] : []));
    if (!far.length) break;
    const set = groom.setLayerStyleGuides(mover, layer, Uint32Array.from(new Set([...session.styleSources(layer), ...far])).sort());
    // The new style guides sculpted as their sim guides were (the others keep their sculpts).
    const at = new Map<number, number>();
    set.forEach((c, i) => at.set(c, i));
    const pts = new Float32Array(far.reduce((n, c) => n + 3 * (off[c + 1] - off[c]), 0));
    let o = 0;
    for (const c of far) {
      pts.set(target.subarray(3 * off[c], 3 * off[c + 1]), o);
      o += 3 * (off[c + 1] - off[c]);
    }
    mover.setSculpts(layer, Uint32Array.from(far, (c) => at.get(c)!), pts);
    added += far.length;
  }
  if (mover.styleCount(layer) > 0) mover.apply(layer);
  return added;
}
