/**
 * What a pool's other worker keeps between requests, and the frames a playback draws: the groom it
 * kept from a load, the main worker's session on it (`keepSession`) and its part of a shared
 * playback (`playbackPart`), styled as the main worker styles its own part (`frameLayers`).
 */
import { type Groom, type Playback, type Share } from '../core/tuft.js';
import { SculptSession } from '../core/session.js';
import { frameTransferables, type Answer, type FrameReply, type KeptSession, type PlaybackSource, type ReplyOf, type SimKey, type WorkerRequest } from './protocol.js';

/** What a frame draws of each sim layer `pb` plays (the styled points in post-simulation mode), after `applyTo` there. */
export function frameLayers(pb: Playback, session: SculptSession): FrameReply['layers'] {
  return pb.layers.map((i) => {
    const styled = session.mode === 'post' && session.mover.styleCount(i) > 0;
    return {
      layer: i,
      points: styled ? session.mover.moved(i) : pb.points(i),
      rootNormals: pb.rootNormals(i),
      styleSources: session.styleSources(i),
      // Where the frame has them (a pre-simulation sculpt is the rest, not the frame).
      stylePoints: pb.stylePoints(session.mover, i),
    };
  });
}

/** A groom's layers as a shared playback's parts must agree on (curves and roles decide who plays which). */
export function simKey(groom: Groom): SimKey {
  return groom.layers.map((l) => ({ curves: l.curves, role: l.role }));
}

/** A playback of `source` on `groom` (`share`: one part of it, the sim layers that part plays). */
export function startPlayback(groom: Groom, source: PlaybackSource, share: Share | null): Playback {
  const s = share ?? undefined;
  return source.kind === 'cache' ? groom.cachePlayback(s) : groom.playback({ motion: source.motion, fps: source.fps, frames: source.frames, share: s });
}

/** The groom a pool's other worker kept from `renderHairsShare` for its `moverShare`. */
let kept: Groom | null = null;

/** The groom this worker kept (null: none). */
export function keptGroom(): Groom | null {
  return kept;
}

/** Keeps `groom` (null: none); the one kept before is not disposed (its owner does that). */
export function setKept(groom: Groom | null): void {
  kept = groom;
}

/** Drops the kept groom and the session and playback part on it. */
export function dropKept(): void {
  dropKeeper();
  kept?.dispose();
  kept = null;
}

/**
 * A kept worker's session on its groom (`keepSession`: the main worker's state), its revision
 * here (each `keepSession` is one), and its part of a shared playback with the revision and mover
 * its pre-simulation rest was set from.
 */
let keeper: { session: SculptSession; revision: number; pb: Playback | null; restRevision: number } | null = null;

/** Sessions a kept worker has taken (each its own revision: a pre-simulation part sets its rest again). */
let keptSessions = 0;

function dropKeeper(): void {
  keeper?.pb?.dispose();
  keeper?.session.dispose();
  keeper = null;
}

/**
 * A kept worker takes the main worker's session (see `keepSession`): a new set-up where its style
 * guides, method or mode differ (from the weights sent, so nothing is solved here), then the state.
 */
export function keepSession(req: KeptSession): Answer<ReplyOf<'keepSession'>> {
  const groom = kept;
  if (!groom) throw new Error('no groom kept to play from');
  if (JSON.stringify(simKey(groom)) !== JSON.stringify(req.layers)) throw new Error('the groom kept here is not the one on show (its layers differ)');
  const s = keeper?.session;
  const same = s && s.method === req.method && s.mode === req.mode && req.state.styleGuides.every((g, l) => sameArray(s.styleSources(l), g));
  if (!same) {
    if (req.method === 'mover' && !req.weights) return { reply: { ready: false } };
    // The part of a playback stays (a switch of mode mid-playback plays on from the new session).
    const pb = keeper?.pb ?? null;
    keeper?.session.dispose();
    req.state.styleGuides.forEach((g, l) => groom.setStyleGuides(l, g));
    keeper = { session: new SculptSession(groom, { method: req.method, mode: req.mode, weights: req.weights ?? undefined }), revision: 0, pb, restRevision: -1 };
  }
  keeper!.session.adopt(req.state);
  keeper!.revision = ++keptSessions;
  return { reply: { ready: true } };
}

function sameArray(a: ArrayLike<number>, b: ArrayLike<number>): boolean {
  if (a.length !== b.length) return false;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) return false;
  return true;
}

/** A kept worker's part of a shared playback, styled as the main worker styles its own (`frameReply`). */
export function playbackPart(req: WorkerRequest<'playbackPart'>): Answer<ReplyOf<'playbackPart'>> {
  const t0 = performance.now();
  const op = req.op;
  if (op.op === 'stop') {
    keeper?.pb?.dispose();
    if (keeper) keeper.pb = null;
    return { reply: null };
  }
  const k = keeper;
  const groom = kept;
  if (!k || !groom) throw new Error('no session kept to play from (keepSession first)');
  if (op.op === 'start') {
    k.pb?.dispose();
    k.pb = startPlayback(groom, op.source, req.share);
    k.restRevision = -1;
  }
  const pb = k.pb;
  if (!pb) throw new Error('no playback part: start one first');
  const { session } = k;
  if (session.mode === 'pre' && !pb.isCache && k.restRevision !== k.revision) {
    pb.setRest(session.mover);
    k.restRevision = k.revision;
  }
  const steps = op.op === 'seek' ? pb.seek(op.frame) : 0;
  const post = session.mode === 'post';
  if (post) pb.applyTo(session.mover);
  const layers = frameLayers(pb, session);
  // The styled layers' sim guides before styling (an unstyled layer's drawn points are its own).
  const sim = post ? pb.layers.filter((l) => session.mover.styleCount(l) > 0).map((layer) => ({ layer, points: pb.points(layer) })) : [];
  const transfer = [...frameTransferables({ layers }), ...sim.map((x) => x.points.buffer as ArrayBuffer)];
  return { reply: { frame: pb.frame, steps, ms: performance.now() - t0, layers, sim }, transfer };
}
