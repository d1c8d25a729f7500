/**
 * Shots of a sculpting session: a frame range, what moves underneath, the mode, and keys of
 * emote weights. The weights between keys are the core's (`tuft_core::emote::weights_at`); the
 * edits here are plain list edits, so a session records them as undoable states.
 */
import { keyedWeights as wasmKeyedWeights } from './pkg/tuft_wasm.js';
import type { Ease, ShotKey, ShotMotion } from './types.js';
import { requireReady } from './wasm.js';

/** A shot as a session holds it (the style guides are the session's: see ARCHITECTURE.md). */
export interface SessionShot {
  name: string;
  /** First and last frame (whole frames, start ≤ end). */
  start: number;
  end: number;
  mode: 'pre' | 'post';
  motion: ShotMotion;
  /**
   * Its own style guides (k-means at `percent` %, nesting the rig's set; `styleGuides`, per groom
   * layer, once style guides were added or removed by hand on it), or null: the rig's.
   */
  set?: { percent: number; seed: number; styleGuides?: number[][] } | null;
  /** Keys sorted by frame, at most one per frame. */
  keys: ShotKey[];
}

/** Every emote any key names, in the order first named. */
export function keyedEmotes(keys: readonly ShotKey[]): string[] {
  const out: string[] = [];
  for (const k of keys) for (const n of Object.keys(k.weights)) if (!out.includes(n)) out.push(n);
  return out;
}

/**
 * The emote weights at `frame`: a key's own at its frame, exactly; the first key's before it and
 * the last's after; between two keys, as the earlier key's ease says (computed in the core).
 */
export function weightsAt(keys: readonly ShotKey[], frame: number): Record<string, number> {
  if (!keys.length) return {};
  requireReady();
  const names = keyedEmotes(keys);
  const w = Float64Array.from(keys.flatMap((k) => names.map((n) => k.weights[n] ?? 0)));
  const out = wasmKeyedWeights(
    Float64Array.from(keys, (k) => k.frame),
    keys.map((k) => k.ease),
    names,
    w,
    frame,
  );
  return Object.fromEntries(names.map((n, i) => [n, out[i]]));
}

/**
 * Keys `weights` at `frame`: a key already there takes them (its other weights stay); a new key
 * starts from the weights the keys give there, so nothing else jumps. Returns the new key list.
 */
export function withKey(keys: readonly ShotKey[], frame: number, weights: Record<string, number>, ease?: Ease): ShotKey[] {
  if (!Number.isFinite(frame)) throw new Error(`frame ${frame} is not a number`);
  for (const [n, w] of Object.entries(weights)) if (!Number.isFinite(w)) throw new Error(`emote '${n}': weight ${w} is not a number`);
  const f = Math.round(frame);
  const out = keys.map((k) => ({ ...k, weights: { ...k.weights } }));
  let i = out.findIndex((k) => k.frame >= f);
  if (i < 0) i = out.length;
  if (out[i]?.frame !== f) out.splice(i, 0, { frame: f, weights: weightsAt(keys, f), ease: out[i - 1]?.ease ?? 'linear' });
  Object.assign(out[i].weights, weights);
  if (ease) out[i].ease = ease;
  return out;
}

/** The key list without the key at `frame` (an error names the frame when there is none). */
export function withoutKey(keys: readonly ShotKey[], frame: number): ShotKey[] {
  if (!keys.some((k) => k.frame === frame)) throw new Error(`there is no key at frame ${frame}`);
  return keys.filter((k) => k.frame !== frame).map(copyKey);
}

/** The key frame before (`-1`) or after (`+1`) `frame`, or null when there is none. */
export function adjacentKey(keys: readonly ShotKey[], frame: number, dir: -1 | 1): number | null {
  const frames = keys.map((k) => k.frame);
  const f = dir < 0 ? frames.filter((x) => x < frame).at(-1) : frames.find((x) => x > frame);
  return f ?? null;
}

/** Checks a shot's fields; returns it with whole frames. */
export function checkedShot(s: SessionShot): SessionShot {
  const name = s.name.trim();
  if (!name) throw new Error('a shot needs a name');
  if (!Number.isFinite(s.start) || !Number.isFinite(s.end)) throw new Error(`shot '${name}': frames ${s.start}-${s.end} are not numbers`);
  const start = Math.round(s.start);
  const end = Math.round(s.end);
  if (end < start) throw new Error(`shot '${name}': frames ${start}-${end} are out of order (the first frame comes first)`);
  if (s.mode !== 'pre' && s.mode !== 'post') throw new Error(`shot '${name}': mode '${String(s.mode)}' is not pre or post`);
  if (!SHOT_MOTIONS.includes(s.motion)) throw new Error(`shot '${name}': motion '${String(s.motion)}' is not one of ${SHOT_MOTIONS.join(', ')}`);
  const set = s.set ?? null;
  if (set && !(Number.isFinite(set.percent) && set.percent > 0 && set.percent <= 100 && Number.isInteger(set.seed) && set.seed >= 0))
    throw new Error(`shot '${name}': its style guides need a percentage in (0, 100] and a whole seed (got ${set.percent} %, seed ${set.seed})`);
  if (set?.styleGuides && !set.styleGuides.every((l) => Array.isArray(l) && l.every((x) => Number.isInteger(x) && x >= 0)))
    throw new Error(`shot '${name}': its hand-picked style guides must be lists of sim-guide indices, one per layer`);
  return { name, start, end, mode: s.mode, motion: s.motion, set: set ? copySet(set) : null, keys: s.keys.map(copyKey) };
}

export const SHOT_MOTIONS: readonly ShotMotion[] = ['none', 'head-turn', 'nod', 'shake', 'jump', 'still', 'file'];

function copyKey(k: ShotKey): ShotKey {
  return { frame: k.frame, weights: { ...k.weights }, ease: k.ease };
}

/** A deep copy of a shot under `name`. */
export function copyShot(s: SessionShot, name = s.name): SessionShot {
  return { ...s, name, set: s.set ? copySet(s.set) : null, keys: s.keys.map(copyKey) };
}

function copySet(set: NonNullable<SessionShot['set']>): NonNullable<SessionShot['set']> {
  return { percent: set.percent, seed: set.seed, ...(set.styleGuides ? { styleGuides: set.styleGuides.map((l) => [...l]) } : {}) };
}

/** Which style-guide set a shot's `set` is ('' for the rig's). */
export function setKey(set: SessionShot['set']): string {
  return set ? JSON.stringify([set.percent, set.seed, set.styleGuides ?? null]) : '';
}

/** The key list with emote `name` renamed to `to`, or removed when `to` is null. */
export function renamedInKeys(keys: readonly ShotKey[], name: string, to: string | null): ShotKey[] {
  return keys.map((k) => {
    const weights: Record<string, number> = {};
    for (const [n, w] of Object.entries(k.weights)) {
      if (n !== name) weights[n] = w;
      else if (to !== null) weights[to] = w;
    }
    return { ...k, weights };
  });
}
