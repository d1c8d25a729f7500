/**
 * What a sculpting session's state is made of (style guides, sculpts, emotes, shots) and what an
 * edit changed, with the plain functions over them: copies, a state after a layer split, M1.
 */
import { copyShot, setKey, type SessionShot } from './shots.js';
import type { Scope } from './types.js';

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
  /** Shots: frame ranges with keyed emote weights (absent in sessions from before shots). */
  shots?: SessionShot[];
  /** The shot the timeline plays (absent or null: none). */
  shot?: string | null;
  /** Review notes pinned to the groom (absent in sessions from before notes). */
  notes?: SessionNote[];
  /** While a shot's own style-guide set is in use (`styleGuides` is that set): the rig's set, and which set is in use (`setKey`). */
  rig?: { styleGuides: Uint32Array[]; key: string };
}

/** A review note: text, who and when, the frame, where it is pinned, and the view it was written in. */
export interface SessionNote {
  id: string;
  text: string;
  author: string;
  /** When it was written (ISO 8601). */
  time: string;
  frame: number;
  /** Pinned to a point (scene units) or to a curve (`index`: its sim guide). */
  at: { point: [number, number, number] } | { curve: { kind: 'simGuides' | 'styleGuides'; layer: number; index: number } };
  /** Where the marker is drawn: the point, or the curve's root. */
  position: [number, number, number];
  /** The camera it was written with: going to the note goes back there. */
  view?: { position: number[]; target: number[]; fov: number };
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

/** A deep copy of an emote under `name` (sessions hand out and take in copies, never their own arrays). */
export function copyEmote(e: SessionEmote, name: string): SessionEmote {
  return { name, layers: e.layers.map((x) => ({ layer: x.layer, sources: [...x.sources], points: x.points.slice() })) };
}

/**
 * The sculpts of an old set that a new set keeps: for each style guide of `sources` (sim-guide
 * indices) that `old.sources` has too, its index in the new set and its old points (`per` floats
 * each). Null when none is kept.
 */
export function keptSculpts(old: { sources: Uint32Array; points: Float32Array }, sources: Uint32Array, per: number): { indices: Uint32Array; points: Float32Array } | null {
  const at = new Map(Array.from(old.sources, (x, i) => [x, i]));
  const indices: number[] = [];
  const pts: Float32Array[] = [];
  sources.forEach((x, g) => {
    const i = at.get(x);
    if (i === undefined) return;
    indices.push(g);
    pts.push(old.points.subarray(i * per, (i + 1) * per));
  });
  return indices.length ? { indices: Uint32Array.from(indices), points: concat(pts) } : null;
}

export function concat(parts: Float32Array[]): Float32Array {
  const out = new Float32Array(parts.reduce((s, p) => s + p.length, 0));
  let o = 0;
  for (const p of parts) {
    out.set(p, o);
    o += p.length;
  }
  return out;
}

export function equal(a: ArrayLike<number>, b: ArrayLike<number>): boolean {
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
  // Any per-layer list of style guides (sim-guide indices) splits the same way.
  const splitSets = (lists: ArrayLike<number>[]): Uint32Array[] => {
    const sides: number[][] = [[], []];
    for (const c of Array.from(lists[l] ?? [])) {
      const p = place.get(c);
      if (p) sides[p[0]].push(p[1]);
    }
    const out = lists.map((x) => Uint32Array.from(x as ArrayLike<number>));
    out.splice(l, 1, Uint32Array.from(sides[0]), Uint32Array.from(sides[1]));
    return out;
  };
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
  const shots = s.shots?.map((x) => {
    const c = copyShot(x);
    if (c.set?.styleGuides) c.set.styleGuides = splitSets(c.set.styleGuides).map((a) => Array.from(a));
    return c;
  });
  // Notes pinned to a curve go with it; layers after the split move down one.
  const notes = s.notes?.map((n) => {
    if (!('curve' in n.at)) return { ...n };
    const c = n.at.curve;
    const p = c.layer === l ? place.get(c.index) : undefined;
    const curve = c.layer > l ? { ...c, layer: c.layer + 1 } : p ? { ...c, layer: l + p[0], index: p[1] } : { ...c };
    return { ...n, at: { curve } };
  });
  const active = shots?.find((x) => x.name === s.shot)?.set;
  const rig = s.rig ? { styleGuides: splitSets(s.rig.styleGuides), key: active ? setKey(active) : s.rig.key } : undefined;
  return {
    styleGuides,
    sculpts: out,
    ...(emotes ? { emotes, weights: { ...s.weights } } : {}),
    ...(shots ? { shots, shot: s.shot ?? null } : {}),
    ...(rig ? { rig } : {}),
    ...(notes ? { notes } : {}),
  };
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
