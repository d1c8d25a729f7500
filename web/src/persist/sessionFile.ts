/**
 * The session file: which groom, the style-guide sets and the sculpt, as
 * JSON. Float32 sculpt points survive the trip exactly (a float32 widened to
 * a double prints and parses back to the same double).
 */
import { SCOPES, type MoverMethod, type Scope } from '../core/tuft.js';
import { checkedShot, type SessionEmote, type SessionNote, type SessionShot, type StyleState } from '../core/session.js';
import type { SplitRecord } from '../core/workbench.js';

/** Which groom a session belongs to. */
export type GroomRef =
  | { kind: 'demo'; size: number; seed: number; stylePercent: number }
  | { kind: 'file'; name: string; bytes: number; hash: string; scalp?: { name: string; bytes: number; hash: string } };

export interface SessionFile {
  format: 'tuft-session';
  version: 1;
  groom: GroomRef;
  /** The groom's own layer names (as its file has them), to check the session against the groom it is loaded into. */
  layers: string[];
  method: MoverMethod;
  mode: 'pre' | 'post';
  /** Per layer of the groom on show (after `splits`): style guides, sculpts, names and scopes. */
  state: StyleState;
  /** Layer splits from the groom as loaded to the one the state is for, in order (absent: none). */
  splits?: SplitRecord[];
  savedAt: string;
}

export function groomKey(g: GroomRef): string {
  return g.kind === 'demo'
    ? `demo size=${g.size} seed=${g.seed} style=${g.stylePercent}`
    : `file ${g.name} ${g.bytes} ${g.hash}${g.scalp ? ` + ${g.scalp.name} ${g.scalp.bytes} ${g.scalp.hash}` : ''}`;
}

export function describeGroom(g: GroomRef): string {
  return g.kind === 'demo' ? `the demo creature (size ${g.size}, seed ${g.seed})` : g.scalp ? `${g.name} + ${g.scalp.name}` : g.name;
}

/** FNV-1a 32 over the bytes, hex (identifies a file; not cryptographic). */
export function hashBytes(b: Uint8Array): string {
  let h = 0x811c9dc5;
  for (let i = 0; i < b.length; i++) h = Math.imul(h ^ b[i], 0x01000193);
  return (h >>> 0).toString(16).padStart(8, '0');
}

export function toJson(s: SessionFile): string {
  return JSON.stringify(
    {
      ...s,
      state: {
        styleGuides: s.state.styleGuides.map((a) => Array.from(a)),
        sculpts: s.state.sculpts.map((l) => ({ sources: l.sources, points: Array.from(l.points) })),
        ...(s.state.layers ? { layers: s.state.layers } : {}),
        ...(s.state.emotes?.length
          ? { emotes: s.state.emotes.map((e) => ({ name: e.name, layers: e.layers.map((x) => ({ layer: x.layer, sources: x.sources, points: Array.from(x.points) })) })) }
          : {}),
        ...(s.state.weights && Object.keys(s.state.weights).length ? { weights: s.state.weights } : {}),
        ...(s.state.shots?.length ? { shots: s.state.shots, shot: s.state.shot ?? null } : {}),
        ...(s.state.notes?.length ? { notes: s.state.notes } : {}),
        ...(s.state.rig ? { rig: { styleGuides: s.state.rig.styleGuides.map((a) => Array.from(a)), key: s.state.rig.key } } : {}),
      },
    },
    null,
    1,
  );
}

/** Parses and checks a session file; throws an Error naming what is wrong. */
export function fromJson(text: string, name = 'session file'): SessionFile {
  let o: unknown;
  try {
    o = JSON.parse(text);
  } catch (e) {
    throw new Error(`${name}: not JSON (${e instanceof Error ? e.message : String(e)})`);
  }
  const f = o as Partial<SessionFile> & { state?: { styleGuides?: unknown; sculpts?: unknown; layers?: unknown; emotes?: unknown; weights?: unknown; shots?: unknown; shot?: unknown; rig?: unknown; notes?: unknown } };
  if (!f || typeof f !== 'object' || f.format !== 'tuft-session') throw new Error(`${name}: not a Tuft session file (no "format": "tuft-session")`);
  if (f.version !== 1) throw new Error(`${name}: session version ${String(f.version)} is not supported (expected 1)`);
  if (!f.groom || (f.groom.kind !== 'demo' && f.groom.kind !== 'file')) throw new Error(`${name}: "groom" is missing or unknown`);
  if (!Array.isArray(f.layers)) throw new Error(`${name}: "layers" is missing`);
  let splits: SplitRecord[] | undefined;
  if (f.splits !== undefined) {
    const sp = f.splits as unknown;
    const ok = (x: { layer?: unknown; curves?: unknown; name?: unknown }) =>
      Number.isInteger(x?.layer) && (x.layer as number) >= 0 && Array.isArray(x.curves) && x.curves.every((c) => Number.isInteger(c) && c >= 0) && typeof x.name === 'string';
    if (!Array.isArray(sp) || !sp.every(ok)) throw new Error(`${name}: "splits" must be a list of { layer, curves, name } (a layer index, sim-guide indices, a name)`);
    splits = sp.map((x: SplitRecord) => ({ layer: x.layer, curves: [...x.curves], name: x.name }));
  }
  const count = f.layers.length + (splits?.length ?? 0);
  const st = f.state;
  if (!st || !Array.isArray(st.styleGuides) || !Array.isArray(st.sculpts) || st.styleGuides.length !== count || st.sculpts.length !== count)
    throw new Error(`${name}: "state" must hold styleGuides and sculpts for each of the ${count} layers${splits?.length ? ` (${f.layers.length} and ${splits.length} split off)` : ''}`);
  const ints = (a: unknown, what: string) => {
    if (!Array.isArray(a) || a.some((x) => !Number.isInteger(x) || x < 0)) throw new Error(`${name}: ${what} must be a list of non-negative integers`);
    return a as number[];
  };
  const styleGuides = (st.styleGuides as unknown[]).map((a, l) => Uint32Array.from(ints(a, `styleGuides of layer ${l}`)));
  const sculpts = (st.sculpts as { sources?: unknown; points?: unknown }[]).map((s, l) => {
    const sources = ints(s?.sources, `sculpt sources of layer ${l}`);
    const pts = s?.points;
    if (!Array.isArray(pts) || pts.some((x) => typeof x !== 'number' || !Number.isFinite(x)))
      throw new Error(`${name}: sculpt points of layer ${l} must be finite numbers`);
    if (sources.length ? pts.length % (3 * sources.length) !== 0 : pts.length !== 0)
      throw new Error(`${name}: layer ${l} has ${pts.length} sculpt numbers for ${sources.length} style guides`);
    return { sources, points: Float32Array.from(pts as number[]) };
  });
  // Renamed or rescoped layers (optional: sessions from before have none).
  let layers: { name: string; scope: Scope }[] | undefined;
  if (st.layers !== undefined) {
    const ls = st.layers;
    if (!Array.isArray(ls) || ls.length !== count || ls.some((l) => typeof l?.name !== 'string' || !(SCOPES as readonly string[]).includes(l?.scope)))
      throw new Error(`${name}: "state.layers" must give a name and a scope (${SCOPES.join(', ')}) for each of the ${count} layers`);
    layers = ls.map((l: { name: string; scope: Scope }) => ({ name: l.name, scope: l.scope }));
  }
  // Emotes and their weights (optional: sessions from before have none).
  let emotes: SessionEmote[] | undefined;
  if (st.emotes !== undefined) {
    if (!Array.isArray(st.emotes)) throw new Error(`${name}: "state.emotes" must be a list of { name, layers }`);
    emotes = (st.emotes as { name?: unknown; layers?: unknown }[]).map((e, k) => {
      if (typeof e?.name !== 'string' || !e.name || !Array.isArray(e.layers)) throw new Error(`${name}: emote ${k} needs a name and layers`);
      const en = e.name;
      return {
        name: en,
        layers: (e.layers as { layer?: unknown; sources?: unknown; points?: unknown }[]).map((x) => {
          if (!Number.isInteger(x?.layer) || (x.layer as number) < 0 || (x.layer as number) >= count) throw new Error(`${name}: emote '${en}' names layer ${String(x?.layer)}, which is not one of the ${count} layers`);
          const sources = ints(x.sources, `sources of emote '${en}'`);
          const pts = x.points;
          if (!Array.isArray(pts) || pts.some((v) => typeof v !== 'number' || !Number.isFinite(v)) || (sources.length ? pts.length % (3 * sources.length) !== 0 : pts.length !== 0))
            throw new Error(`${name}: emote '${en}' has ${Array.isArray(pts) ? pts.length : 'no'} point numbers for ${sources.length} style guides`);
          return { layer: x.layer as number, sources, points: Float32Array.from(pts as number[]) };
        }),
      };
    });
  }
  let weights: Record<string, number> | undefined;
  if (st.weights !== undefined) {
    const w = st.weights as Record<string, unknown>;
    if (!w || typeof w !== 'object' || Object.values(w).some((x) => typeof x !== 'number' || !Number.isFinite(x))) throw new Error(`${name}: "state.weights" must map emote names to numbers`);
    weights = w as Record<string, number>;
  }
  const shots = st.shots === undefined ? undefined : parseShots(st.shots, name);
  const shot = typeof st.shot === 'string' && shots?.some((x) => x.name === st.shot) ? st.shot : null;
  const notes = st.notes === undefined ? undefined : parseNotes(st.notes, name);
  let rig: StyleState['rig'];
  if (st.rig !== undefined) {
    const r = st.rig as { styleGuides?: unknown; key?: unknown };
    if (!r || !Array.isArray(r.styleGuides) || r.styleGuides.length !== count || typeof r.key !== 'string')
      throw new Error(`${name}: "state.rig" must hold the rig's styleGuides for each of the ${count} layers and which set is in use`);
    rig = { styleGuides: r.styleGuides.map((a, l) => Uint32Array.from(ints(a, `rig styleGuides of layer ${l}`))), key: r.key };
  }
  return {
    format: 'tuft-session',
    version: 1,
    groom: f.groom,
    layers: f.layers,
    method: f.method ?? 'mover',
    mode: f.mode ?? 'pre',
    state: { styleGuides, sculpts, ...(layers ? { layers } : {}), ...(emotes ? { emotes } : {}), ...(weights ? { weights } : {}), ...(shots ? { shots, shot } : {}), ...(rig ? { rig } : {}), ...(notes ? { notes } : {}) },
    ...(splits?.length ? { splits } : {}),
    savedAt: f.savedAt ?? '',
  };
}

/** A session file's notes, checked (text, a frame, a position). */
function parseNotes(v: unknown, name: string): SessionNote[] {
  if (!Array.isArray(v)) throw new Error(`${name}: "state.notes" must be a list of notes`);
  return v.map((n: Partial<SessionNote>, k) => {
    const p = n?.position;
    if (!n || typeof n.id !== 'string' || typeof n.text !== 'string' || !Number.isFinite(n.frame) || !Array.isArray(p) || p.length !== 3 || !p.every(Number.isFinite) || !n.at)
      throw new Error(`${name}: note ${k} needs an id, text, a frame, a position and what it is pinned to`);
    return { id: n.id, text: n.text, author: typeof n.author === 'string' ? n.author : '', time: typeof n.time === 'string' ? n.time : '', frame: n.frame as number, at: n.at, position: [p[0], p[1], p[2]], ...(n.view ? { view: n.view } : {}) };
  });
}

/** A session file's shots, checked (frames in order, a known mode and motion, keys with numeric weights). */
function parseShots(v: unknown, name: string): SessionShot[] {
  if (!Array.isArray(v)) throw new Error(`${name}: "state.shots" must be a list of { name, start, end, mode, motion, keys }`);
  return v.map((x: Partial<SessionShot>, k) => {
    const what = `${name}: shot ${typeof x?.name === 'string' ? `'${x.name}'` : k}`;
    if (!x || typeof x.name !== 'string' || typeof x.start !== 'number' || typeof x.end !== 'number' || !Array.isArray(x.keys))
      throw new Error(`${what} needs a name, start and end frames and keys`);
    const keys = x.keys.map((key: Partial<SessionShot['keys'][number]>) => {
      const w = key?.weights as Record<string, unknown> | undefined;
      if (!key || !Number.isFinite(key.frame) || !w || typeof w !== 'object' || Object.values(w).some((y) => typeof y !== 'number' || !Number.isFinite(y)))
        throw new Error(`${what}: a key needs a frame and weights (emote names to numbers)`);
      return { frame: key.frame as number, weights: w as Record<string, number>, ease: key.ease === 'smooth' ? ('smooth' as const) : ('linear' as const) };
    });
    keys.sort((a, b) => a.frame - b.frame);
    try {
      return checkedShot({ name: x.name, start: x.start, end: x.end, mode: x.mode ?? 'pre', motion: x.motion ?? 'none', set: x.set ?? null, keys });
    } catch (e) {
      throw new Error(`${name}: ${e instanceof Error ? e.message : String(e)}`);
    }
  });
}
