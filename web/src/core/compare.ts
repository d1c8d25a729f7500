/**
 * A/B comparison (review sessions): two states of the groom on show — a method (the mover or a
 * kernel baseline), a session, or a shot's frame — evaluated to sim guides at rest and compared in
 * the core (`tuft_core::compare`): displacement and length change per guide, the figures a review
 * reads, the guides that differ most, and a difference map on the scalp.
 */
import { WasmComparison } from './pkg/tuft_wasm.js';
import { requireReady } from './wasm.js';
import { SculptSession } from './session.js';
import type { StyleState } from './sessionState.js';
import type { Groom, MoverMethod, ProgressFn } from './tuft.js';

/** One side of a comparison, as the worker evaluates it. */
export interface SideSpec {
  /** A session's state on this groom (absent: the session on show). */
  state?: StyleState;
  method: MoverMethod;
  /** A shot of that state, posed at `frame` (default its first) with its keyed emote weights. */
  shot?: string;
  frame?: number;
}

/** The figures of a comparison (scene units; `lengthChangeMax` relative). */
export interface CompareFigures {
  /** The largest per-guide displacement (a guide's is its largest point distance). */
  maxDisplacement: number;
  meanDisplacement: number;
  /** The sorted displacements' element at round(0.95 · (n − 1)). */
  p95Displacement: number;
  /** The largest |L_b / L_a − 1| over the guides. */
  lengthChangeMax: number;
  /** Guides displaced by over 1 % of their length. */
  guidesMoved: number;
  /** Guides compared. */
  guides: number;
}

export interface CompareResult extends CompareFigures {
  /** Per groom layer: each sim guide's displacement (empty for layers not compared). */
  perGuide: Float32Array[];
  /** The guides that differ most, largest first. */
  largest: { layer: number; guide: number; displacement: number }[];
  /** Per scalp vertex, the displacement of the guides rooted nearby (NaN where bare). */
  scalp: Float32Array;
}

/** The sim layers of a groom (what a comparison covers). */
export function simLayers(groom: Groom): number[] {
  return groom.layers.flatMap((l, i) => (l.role === 'sim' ? [i] : []));
}

/**
 * A side's sim guides at rest, per groom layer (null for layers that are not sim layers). `base`
 * is the session on show: a side that is its state with its method is read from it; any other is
 * evaluated by a session of its own, which leaves the groom's style-guide sets as they were.
 */
export function evaluateSide(base: SculptSession, side: SideSpec, onProgress?: ProgressFn): (Float32Array | null)[] {
  const groom = base.groom;
  const layers = simLayers(groom);
  const out = (s: SculptSession) => groom.layers.map((_, l) => (layers.includes(l) ? s.simPoints(l).slice() : null));
  if (!side.state && side.method === base.method && side.shot === undefined) return out(base);
  const sets = groom.layers.map((_, l) => groom.styleGuides(l).slice());
  const s = new SculptSession(groom, { method: side.method, mode: base.mode, onProgress, from: base });
  try {
    s.adopt(side.state ?? base.state());
    if (side.shot !== undefined) {
      const shot = s.shots().find((x) => x.name === side.shot);
      if (!shot) throw new Error(`no shot is called '${side.shot}' (shots: ${s.shots().map((x) => x.name).join(', ') || 'none'})`);
      s.setActiveShot(shot.name);
      s.poseShotFrame(shot.name, side.frame ?? shot.start);
    }
    return out(s);
  } finally {
    s.dispose();
    sets.forEach((g, l) => groom.setStyleGuides(l, g));
  }
}

/**
 * Compares two states' sim guides (per groom layer; null layers are skipped) in the core. `scalp`
 * gives the difference map's vertices and regions (`groom.scalp()`); `largest` how many of the
 * most displaced guides to list (default 10).
 */
export function compareGuides(
  groom: Groom,
  a: (Float32Array | null)[],
  b: (Float32Array | null)[],
  options: { largest?: number } = {},
): CompareResult {
  requireReady();
  const c = new WasmComparison();
  try {
    const perGuide = groom.layers.map((_, l) => {
      const pa = a[l];
      const pb = b[l];
      if (!pa || !pb) return new Float32Array(0);
      return c.addLayer(l, pa, pb, groom.curves(l).offsets);
    });
    const f = c.figures();
    const figures: CompareFigures = {
      maxDisplacement: f.maxDisplacement,
      meanDisplacement: f.meanDisplacement,
      p95Displacement: f.p95Displacement,
      lengthChangeMax: f.lengthChangeMax,
      guidesMoved: f.guidesMoved,
      guides: f.guides,
    };
    f.free();
    const top = c.largest(options.largest ?? 10);
    const largest = Array.from({ length: top.length / 3 }, (_, i) => ({ layer: top[3 * i], guide: top[3 * i + 1], displacement: top[3 * i + 2] }));
    const scalp = groom.scalp();
    return { ...figures, perGuide, largest, scalp: c.scalpMap(scalp.positions, scalp.regions) };
  } finally {
    c.free();
  }
}
