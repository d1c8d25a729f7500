/// <reference lib="webworker" />
/**
 * The Web Worker that owns the wasm core: the UI thread sends commands and
 * receives typed arrays (transferred, not copied), so the core never blocks
 * rendering or input. It keeps the groom on show, for export.
 */
import { Groom, GroomDocument, initTuft, MOTIONS, motionFrames, type MoverWeights, type PickScene, type Playback, type RenderHairArrays, type Share } from '../core/tuft.js';
import { openSession, SculptSession, type Change, type SessionShot } from '../core/session.js';
import { Workbench } from '../core/workbench.js';
import { compareGuides, evaluateSide } from '../core/compare.js';
import { PickSync } from './PickSync.js';
import { dropKept, frameLayers, keepSession, keptGroom, playbackPart, setKept, simKey, startPlayback } from './kept.js';
import {
  changeTransferables,
  leavesSession,
  compareTransferables,
  copyHairs,
  frameTransferables,
  hairTransferables,
  transferables,
  weightTransferables,
  type Answer,
  type FrameReply,
  type EditOp,
  type EditReply,
  type GroomPayload,
  type HistoryInfo,
  type OpenBody,
  type FrameSim,
  type ReplyOf,
  type RequestType,
  type WorkerRequest,
  type WorkerResponse,
} from './protocol.js';

const post = (m: WorkerResponse, transfer: Transferable[] = []) => (self as DedicatedWorkerGlobalScope).postMessage(m, transfer);


/**
 * The groom on show, the name it came from, its sculpting session, and what
 * the viewport draws of it for picking (kept in step with every reply).
 */
let current: {
  groom: Groom;
  source: string;
  session: SculptSession;
  pick: PickScene;
  /** The groom and session above, with the layer splits that led to them (undoable). */
  bench: Workbench;
  /** What the render hairs were made with (a split remakes them alike). */
  req: { seed: number; renderHairs: number };
  warnings: string[];
  generateMs: number;
} | null = null;

/** Increases with every change of the groom or its sculpt (autosave, "unsaved changes"). */
let revision = 0;
let seen: { session: SculptSession | null; revision: number } = { session: null, revision: -1 };

/** The pick scene kept in step with what is drawn (see PickSync): a shared playback's frame has the kept workers' layers too. */
const sync = new PickSync(() => current, (pb) => [...frameLayers(pb, current!.session), ...(playback?.others ?? [])]);

/**
 * The playback on show (timeline), and for pre-simulation mode the session
 * revision and mover whose output it runs from (a new sculpt restarts it).
 * `share`: the part of a playback shared with kept workers that this one plays
 * (null: all of it); `others`: their layers of the frame on show (`frameParts`), `othersSim` the
 * styled ones' sim guides before styling, and `settled` whether they are in the session's mover.
 */
let playback: { pb: Playback; restRevision: number; restMover: unknown; shot?: string; share: Share | null; others: FrameReply['layers']; othersSim: FrameSim; settled: boolean } | null = null;

/**
 * Post-simulation, while a playback is shared: styles the kept workers' layers of the frame on
 * show into the session's mover (their sim guides as sent), so that an edit, a comparison or an
 * export finds the whole frame there, as on one worker. Once per frame.
 */
function settleShared(): void {
  const p = playback;
  if (!p || !current || p.settled || current.session.mode !== 'post') return;
  const sim = new Map(p.othersSim.map((l) => [l.layer, l.points]));
  // An unstyled layer's drawn points are its sim guides.
  for (const l of p.others) p.pb.applyGiven(current.session.mover, l.layer, sim.get(l.layer) ?? l.points);
  p.settled = true;
}

function stopPlayback(): void {
  sync.dropFrame();
  playback?.pb.dispose();
  playback = null;
}

function frameReply(pb: Playback, steps: number, t0: number, of = 1): FrameReply {
  const { session } = current!;
  if (session.mode === 'post') pb.applyTo(session.mover);
  const layers = frameLayers(pb, session);
  return { frame: pb.frame, frameCount: pb.frameCount, fps: pb.fps, isCache: pb.isCache, steps, ms: performance.now() - t0, scalp: pb.scalp(), scalpNormals: pb.scalpNormals(), layers, revision: epoch, workers: of };
}

/** Ends the playback: the sim guides back at rest, every layer to redraw. */
function backToRest(): Answer<ReplyOf<'stopPlayback'>> {
  if (!current) throw new Error('no groom is loaded');
  const t0 = performance.now();
  const { groom, session } = current;
  stopPlayback();
  session.mover.atRest(groom);
  const change = session.fullChange();
  sync.rest();
  sync.change(change);
  const layers = groom.layers.map((l) => ({ name: l.name, scope: l.scope }));
  return { reply: { change, history: history(session), layers, ms: performance.now() - t0 }, transfer: changeTransferables(change) };
}

function playbackOp(req: WorkerRequest<'playback'>): Answer<ReplyOf<'playback'>> {
  if (!current) throw new Error('no groom is loaded');
  const t0 = performance.now();
  const { groom, session } = current;
  if (req.op === 'start') {
    stopPlayback();
    const share = req.share && req.share.of > 1 ? req.share : null;
    playback = { pb: startPlayback(groom, req.source, share), restRevision: -1, restMover: null, share, others: [], othersSim: [], settled: true };
  }
  if (!playback) throw new Error('no playback: start one first');
  const p = playback;
  // Pre-simulation: the sculpted sim guides at rest are what the solver runs from.
  if (session.mode === 'pre' && !p.pb.isCache && (p.restRevision !== session.revision || p.restMover !== session.mover)) {
    p.pb.setRest(session.mover);
    p.restRevision = session.revision;
    p.restMover = session.mover;
  }
  const steps = req.op === 'seek' ? p.pb.seek(req.frame) : 0;
  // The kept workers' layers of the last frame are no longer on show.
  p.others = [];
  p.othersSim = [];
  p.settled = true;
  const reply = frameReply(p.pb, steps, t0, p.share?.of);
  sync.framePlayed(p.pb);
  return { reply, transfer: frameTransferables(reply) };
}

/**
 * Frame `f` of a shot: the keys' weights posed on the sculpt, and the shot's motion underneath. A
 * pre-simulation shot's rest changes frame by frame: the solver steps one frame at a time, each
 * toward that frame's blend (going back starts over from the shot's first frame); a
 * post-simulation shot styles each simulated (or cached) frame with the frame's blend.
 */
function shotFrame(req: WorkerRequest<'shotFrame'>): Answer<ReplyOf<'shotFrame'>> {
  if (!current) throw new Error('no groom is loaded');
  const t0 = performance.now();
  const { groom } = current;
  const shot = current.session.shots().find((x) => x.name === req.shot);
  if (!shot) throw new Error(`there is no shot '${req.shot}'`);
  const f = Math.max(shot.start, Math.min(shot.end, Math.round(req.frame)));
  let session = current.session;
  let restored: Change | null = null;
  if (session.mode !== shot.mode) {
    stopPlayback();
    restored = session.setMethod(session.method, shot.mode);
  }
  if (shot.motion === 'none') {
    if (playback) {
      stopPlayback();
      session.mover.atRest(groom);
      sync.rest();
      restored = session.fullChange();
    }
    const posed = session.poseShotFrame(shot.name, f);
    const change = restored ? session.fullChange() : posed;
    sync.change(change);
    return { reply: { change, history: history(session), ms: performance.now() - t0 }, transfer: changeTransferables(change) };
  }
  if (shot.motion === 'file' && groom.animation.times.length === 0) throw new Error(`shot '${shot.name}' moves with the file's animation, and this groom has none (choose another motion)`);
  const key = `${shot.name}\u0000${shot.motion}\u0000${shot.mode}`;
  if (!playback || playback.shot !== key) {
    stopPlayback();
    const pb = shot.motion === 'file' ? groom.cachePlayback() : groom.playback({ motion: shot.motion, fps: 24 });
    playback = { pb, restRevision: -1, restMover: null, shot: key, share: null, others: [], othersSim: [], settled: true };
  }
  const p = playback;
  // The motion's frame: the file's time sample at or before f, or frames from the shot's start.
  const times = groom.animation.times;
  const at = shot.motion === 'file' ? Math.max(0, times.filter((t) => t <= f).length - 1) : f - shot.start;
  const m = Math.max(0, Math.min(p.pb.frameCount - 1, at));
  const pose = (frame: number) => {
    if (session.mode === 'post') session.mover.atRest(groom);
    session.poseShotFrame(shot.name, frame);
  };
  let steps = 0;
  if (session.mode === 'pre' && !p.pb.isCache) {
    if (p.restMover !== session.mover || p.restRevision !== session.revision || m < p.pb.frame) {
      pose(shot.start);
      p.pb.setRest(session.mover);
      p.restRevision = session.revision;
      p.restMover = session.mover;
    }
    while (p.pb.frame < m) {
      pose(shot.start + p.pb.frame + 1);
      p.pb.restyle(session.mover);
      steps += p.pb.seek(p.pb.frame + 1);
    }
    pose(f);
  } else {
    pose(f);
    steps = p.pb.seek(m);
  }
  session = current.session;
  const reply = frameReply(p.pb, steps, t0);
  sync.framePlayed(p.pb);
  return { reply: { frame: reply, history: history(session), ms: performance.now() - t0 }, transfer: frameTransferables(reply) };
}

function history(s: SculptSession): HistoryInfo {
  if (seen.session !== s || seen.revision !== s.revision) {
    revision++;
    seen = { session: s, revision: s.revision };
  }
  const b = current?.bench;
  return {
    canUndo: b ? b.canUndo : s.canUndo,
    canRedo: b ? b.canRedo : s.canRedo,
    undoLabel: b ? b.undoLabel : s.undoLabel,
    redoLabel: b ? b.redoLabel : s.redoLabel,
    length: b ? b.historyLength : s.historyLength,
    revision,
    method: s.method,
    mode: s.mode,
    emotes: s.emotes(),
    shots: s.shots(),
    shot: s.activeShot,
    notes: s.notes(),
  };
}

/** Edits that are not undo or redo forget undone splits, as they forget undone edits. */
const KEEPS_FUTURE = new Set(['undo', 'redo', 'state', 'layerParts', 'previewRegenerate', 'cancelRegenerate', 'strokeStep', 'strokeEnd', 'setActiveShot']);

/** After a split (or its undo or redo): the groom on show is the workbench's; its payload and pick scene are remade. */
function restructured(id: number): GroomPayload {
  const c = current!;
  stopPlayback();
  c.groom = c.bench.groom;
  c.session = c.bench.session;
  const { payload, pick } = build(id, c.groom, c.session, c.source, c.warnings, c.generateMs, c.req, false);
  c.pick.dispose();
  // `c.req` has no share: this worker made every render hair, so the pick scene is ready.
  c.pick = pick!(c.session);
  return payload;
}

function edit(id: number, op: EditOp): Answer<ReplyOf<'edit'>> {
  if (!current) throw new Error('no groom is loaded');
  settleShared();
  const s = current.session;
  const t0 = performance.now();
  const progress = (stage: string, f: number) => post({ type: 'progress', id, stage, fraction: f });
  const none: Change = { styleSetsChanged: false, layers: [] };
  let change: Change = none;
  let state;
  let carry;
  let splits;
  let parts;
  let groom: GroomPayload | undefined;
  let added: number[] | undefined;
  const b = current.bench;
  if (!KEEPS_FUTURE.has(op.op)) b.dropFuture();
  // A structural step answers with the new groom and every layer as sculpted.
  const restructure = () => {
    groom = restructured(id);
    change = current!.session.fullChange(true);
  };
  const structural = (step: ReturnType<Workbench['undo']>) => {
    if (step?.kind === 'edit') change = step.change;
    else if (step) restructure();
  };
  switch (op.op) {
    case 'strokeBegin':
      s.beginStroke(op.label);
      break;
    case 'strokeStep':
      change = s.strokeStep(op.targets, op.brush, op.view);
      break;
    case 'strokeEnd':
      // The stroke's steps were dragged: its sim guides, exact now, are redrawn.
      change = s.settleStroke();
      s.endStroke();
      break;
    case 'undo':
      structural(b.undo());
      break;
    case 'redo':
      structural(b.redo());
      break;
    case 'splitLayer': {
      const curves = op.part !== undefined ? current.groom.curvesOnPart(op.layer, op.part) : (op.curves ?? []);
      progress(`splitting ${current.groom.layers[op.layer]?.name ?? `layer ${op.layer}`}`, 0.1);
      b.split(op.layer, curves, op.name);
      added = b.lastSplitAdded;
      restructure();
      break;
    }
    case 'layerParts':
      parts = current.groom.layerParts(op.layer);
      break;
    case 'regenerate':
      change = s.regenerate(op.percent, op.seed, progress, op.made);
      break;
    case 'previewRegenerate':
      carry = s.previewRegenerate(op.percent, op.seed, progress, op.made);
      break;
    case 'cancelRegenerate':
      s.cancelRegenerate();
      break;
    case 'setLayer':
      change = s.setLayer(op.layer, { name: op.name, scope: op.scope });
      break;
    case 'addStyleGuides':
      change = s.addStyleGuides(op.layer, op.sims);
      break;
    case 'removeStyleGuides':
      change = s.removeStyleGuides(op.layer, op.sims);
      break;
    case 'resetSculpt':
      change = s.resetSculpt(op.layers);
      break;
    case 'setMethod':
      change = s.setMethod(op.method, op.mode, progress);
      break;
    case 'saveEmote':
      change = s.saveEmote(op.name);
      break;
    case 'removeEmote':
      change = s.removeEmote(op.name);
      break;
    case 'renameEmote':
      change = s.renameEmote(op.name, op.to);
      break;
    case 'duplicateEmote':
      change = s.duplicateEmote(op.name).change;
      break;
    case 'setEmoteWeights':
      change = s.setEmoteWeights(op.weights, op.commit);
      break;
    case 'addShot':
      change = s.addShot(op.shot);
      break;
    case 'setShot':
      change = s.setShot(op.name, op.to);
      break;
    case 'duplicateShot':
      change = s.duplicateShot(op.name).change;
      break;
    case 'removeShot':
      change = s.removeShot(op.name);
      break;
    case 'setActiveShot':
      change = s.setActiveShot(op.name) ?? none;
      if (change.styleSetsChanged) stopPlayback();
      break;
    case 'keyShot':
      change = s.keyShot(op.shot, op.frame, op.weights, op.ease);
      break;
    case 'deleteKey':
      change = s.deleteKey(op.shot, op.frame);
      break;
    case 'addNote':
      change = s.addNote(op.note);
      break;
    case 'removeNote':
      change = s.removeNote(op.note);
      break;
    case 'load':
      if (op.splits && b.resplit(op.splits)) restructure();
      change = current.session.load(op.state, op.label);
      break;
    case 'state':
      state = s.state();
      splits = b.splits;
      break;
  }
  const now = current.session;
  sync.change(change);
  const layers = now.groom.layers.map((l) => ({ name: l.name, scope: l.scope }));
  const reply: EditReply = { change, history: history(now), state, splits, parts, carry, groom, added, layers, ms: performance.now() - t0 };
  return { reply, transfer: [...changeTransferables(change), ...(groom ? transferables(groom) : [])] };
}

/** The history of a session not set up yet: a new one's (`show` sets it up after the first frame). */
function freshHistory(): HistoryInfo {
  revision++;
  return { canUndo: false, canRedo: false, undoLabel: null, redoLabel: null, length: 0, revision, method: 'mover', mode: 'pre', emotes: [], shots: [], shot: null, notes: [] };
}

/**
 * The payload the UI draws of a groom, and its pick scene (indexed from a
 * copy of the render hairs, which the post transfers). `choose`: pick style
 * guides where the groom has none. With no `session` the payload is a new
 * session's (the style guides at rest, an empty history), so the groom can
 * be drawn before its mover is set up.
 */
function build(
  id: number,
  groom: Groom,
  session: SculptSession | null,
  source: string,
  warnings: string[],
  generateMs: number,
  req: { seed: number; renderHairs: number; stylePercent?: number; share?: Share },
  choose: boolean,
): { payload: GroomPayload; pick: ((s: SculptSession) => PickScene) | null } {
  const progress = (stage: string, f: number, lo: number, hi: number) => post({ type: 'progress', id, stage, fraction: lo + (hi - lo) * f });
  const t1 = performance.now();
  let styleGuides = groom.layers.map((_, i) => groom.styleGuides(i));
  if (choose && styleGuides.every((s) => s.length === 0)) {
    post({ type: 'progress', id, stage: 'choosing style guides', fraction: 0.5 });
    styleGuides = groom.selectStyleGuides(req.stylePercent ?? 5, req.seed);
  }
  // A groom with no style guides at all (no sim layer) cannot be sculpted: refused, as the mover refuses it.
  if (!session && styleGuides.every((x) => x.length === 0)) groom.styleMover().dispose();
  const share = req.share && req.share.of > 1 ? req.share : undefined;
  const renderHairs = groom.renderHairs(req.renderHairs, req.seed, (s, f) => progress(s, f, 0.5, 0.95), share);
  const s = session;
  styleGuides = groom.layers.map((_, i) => (s ? s.styleSources(i) : groom.styleGuides(i)));
  const t2 = performance.now();
  const payload: GroomPayload = {
    source,
    layers: groom.layers,
    scalp: groom.scalp(),
    curves: groom.layers.map((_, i) => groom.curves(i)),
    styleGuides,
    stylePoints: groom.layers.map((_, i) => (s ? s.stylePoints(i) : groom.restStylePoints(i))),
    renderHairs,
    history: s ? history(s) : freshHistory(),
    warnings,
    timings: { generateMs, renderHairsMs: t2 - t1 },
    animation: { frames: groom.animation.times.length, fps: groom.animation.fps },
    motionFrames: Object.fromEntries(MOTIONS.map((m) => [m, motionFrames(m, 24)])),
  };
  // A share's pick scene waits for every part (`adoptHairs`).
  const hairs = share ? null : copyHairs(renderHairs);
  return { payload, pick: hairs && ((s: SculptSession) => pickScene(groom, hairs, s)) };
}

/** The pick scene of `groom` with these render hairs, and the session's style guides. */
function pickScene(groom: Groom, hairs: RenderHairArrays, s: SculptSession): PickScene {
  return withStyle(groom, groom.pickScene(hairs), s);
}

/** `p` with the session's style guides. */
function withStyle(groom: Groom, p: PickScene, s: SculptSession): PickScene {
  groom.layers.forEach((_, i) => p.setStyle(i, s.styleSources(i).length, s.stylePoints(i)));
  return p;
}

/**
 * A groom shown with a share of the pool's work, until `adoptHairs` brings the other parts of its
 * render hairs and `adoptMover` its mover's set-up from the other workers: only then is it the
 * groom on show.
 */
let awaiting: {
  groom: Groom;
  source: string;
  req: { seed: number; renderHairs: number };
  warnings: string[];
  generateMs: number;
  /** The pick scene of the joined render hairs, once `adoptHairs` brought them (the style guides' part waits for the session). */
  pick: PickScene | null;
  /** Whether `adoptMover` came; `session` is then the session (or null where it could not be set up). */
  moverIn: boolean;
  session: SculptSession | null;
} | null = null;

/** Requests that came while the groom just shown waits for its mover's parts: run once they are in. */
const waiting: WorkerRequest[] = [];

/** `groom` becomes the groom on show, with its session and pick scene; its floor builds once the worker is free. */
function settle(groom: Groom, source: string, session: SculptSession, pick: PickScene, req: { seed: number; renderHairs: number }, warnings: string[], generateMs: number): void {
  // The payload's history was this new session's.
  seen = { session, revision: session.revision };
  current = { groom, source, session, pick, bench: new Workbench(groom, session), req, warnings, generateMs };
  sync.refitWhenIdle(300);
  // The scalp's floor (brushes, sculpts) builds after the first frame too,
  // unless an edit in the queue needs it first.
  setTimeout(() => {
    if (current?.groom === groom) current.session.mover.prepareFloor();
  }, 0);
}

function dropAwaiting(): void {
  awaiting?.session?.dispose();
  awaiting?.pick?.dispose();
  awaiting?.groom.dispose();
  awaiting = null;
}

function show(id: number, groom: Groom, source: string, warnings: string[], generateMs: number, req: { seed: number; renderHairs: number; stylePercent: number; share?: Share }): Answer<ReplyOf<'open'>> {
  const { payload, pick } = build(id, groom, null, source, warnings, generateMs, req, true);
  // The new groom replaces the old only once it has loaded: a bad file
  // leaves what the user had.
  stopPlayback();
  current?.bench.dispose();
  current?.pick.dispose();
  current = null;
  dropAwaiting();
  // What a layer split remakes the render hairs with (all of them, here).
  const made = { seed: req.seed, renderHairs: req.renderHairs };
  return {
    reply: payload,
    transfer: transferables(payload),
    // The sculpting session (the mover's set-up) and the pick scene are made
    // after the groom is posted: the first frame does not wait on them, and
    // a request waits in the queue behind them.
    after: () => {
      if (pick) {
        const session = sessionOf(groom, source, []);
        if (session) settle(groom, source, session, pick(session), made, warnings, generateMs);
        return;
      }
      // The other workers make the mover's set-up (`adoptMover` brings it) while this one
      // indexes the pick scene from the joined render hairs (`adoptHairs`).
      awaiting = { groom, source, req: made, warnings, generateMs, pick: null, moverIn: false, session: null };
    },
  };
}

/** The sculpting session on `groom`, with some layers' mover weights made already (null, said, where none can be set up). */
function sessionOf(groom: Groom, source: string, weights: MoverWeights[]): SculptSession | null {
  try {
    // A fallback method (`o.method`) has no use for the mover's weights.
    return openSession(groom, (message) => post({ type: 'notice', id: 0, message }), (o) => new SculptSession(groom, { ...o, weights: o.method ? undefined : weights }));
  } catch (e) {
    post({ type: 'notice', id: 0, message: `${source}: sculpting cannot be set up on this groom (${e instanceof Error ? e.message : String(e)}); open another groom.` });
    return null;
  }
}

/** The groom awaited becomes the groom on show once its render hairs and its session are in. */
function settleAwaiting(): void {
  const w = awaiting;
  if (!w || !w.pick || !w.moverIn) return;
  awaiting = null;
  if (w.session) settle(w.groom, w.source, w.session, withStyle(w.groom, w.pick, w.session), w.req, w.warnings, w.generateMs);
  else {
    w.pick.dispose();
    w.groom.dispose();
  }
}

/** The joined render hairs of the groom shown with a share (or, where a part failed, all of them made here). */
function adoptHairs(req: WorkerRequest<'adoptHairs'>): Answer<ReplyOf<'adoptHairs'>> {
  const w = awaiting;
  if (!w || w.pick) throw new Error('no groom is waiting for its render hairs');
  const made = req.hairs ? null : w.groom.renderHairs(w.req.renderHairs, w.req.seed);
  // Indexed now, while the other workers set up the mover.
  w.pick = w.groom.pickScene(req.hairs ?? copyHairs(made!));
  settleAwaiting();
  return { reply: { hairs: made }, transfer: made ? hairTransferables(made) : [] };
}

/** The other workers' parts of the awaited groom's mover set-up: its session is made from them (any layer they lack is set up here). */
function adoptMover(req: WorkerRequest<'adoptMover'>): Answer<ReplyOf<'adoptMover'>> {
  const w = awaiting;
  if (!w || w.moverIn) throw new Error('no groom is waiting for its mover');
  const t0 = performance.now();
  w.session = sessionOf(w.groom, w.source, req.weights);
  w.moverIn = true;
  settleAwaiting();
  return { reply: { layers: req.weights.length, ms: performance.now() - t0 } };
}

/** Part `share` of the render hairs of the groom `source` makes (a pool's other worker; the groom is dropped after). */
function renderHairsShare(req: WorkerRequest<'renderHairsShare'>): Answer<ReplyOf<'renderHairsShare'>> {
  dropKept();
  const src = req.source;
  const groom = src.kind === 'demo' ? Groom.demo({ size: src.demo.size, seed: src.demo.seed }) : read({ ...src.files, type: 'open', id: req.id }).groom;
  try {
    const body = src.kind === 'demo' ? src.demo : src.files;
    const r = groom.renderHairs(body.renderHairs, body.seed, undefined, req.share);
    if (req.keep) setKept(groom);
    return { reply: r, transfer: hairTransferables(r) };
  } finally {
    if (keptGroom() !== groom) groom.dispose();
  }
}

/**
 * Part `share` of the mover's set-up of the groom `renderHairsShare` kept, with the main worker's
 * style guides (the groom is dropped after, unless `keep`: it stays for `regenerateShare`).
 */
function moverShare(req: WorkerRequest<'moverShare'>): Answer<ReplyOf<'moverShare'>> {
  const groom = keptGroom();
  if (!req.keep) setKept(null);
  if (!groom) throw new Error('no groom kept for the mover\'s set-up');
  try {
    if (req.styleGuides.length !== groom.layers.length) throw new Error(`style guides for ${req.styleGuides.length} layers; the groom has ${groom.layers.length}`);
    req.styleGuides.forEach((s, l) => groom.setStyleGuides(l, s));
    const w = groom.moverWeights(req.share);
    return { reply: w, transfer: weightTransferables(w) };
  } finally {
    if (keptGroom() !== groom) groom.dispose();
  }
}

/**
 * Part `share` of a regenerate: on the groom on show (the session's method; nothing changes), or in
 * a pool's other worker on the groom it kept.
 */
function regenerateShare(req: WorkerRequest<'regenerateShare'>): Answer<ReplyOf<'regenerateShare'>> {
  const groom = current?.groom ?? keptGroom();
  if (!groom) throw new Error('no groom to regenerate style guides on');
  const method = current ? current.session.method : req.method;
  const progress = (stage: string, f: number) => post({ type: 'progress', id: req.id, stage, fraction: f });
  const r = groom.regenerateShare(req.percent, req.seed, req.share, method, current ? progress : undefined);
  const layers = groom.layers.map((l) => ({ name: l.name, curves: l.curves }));
  return { reply: { ...r, method, layers }, transfer: [...r.styleGuides.map((x) => x.sources.buffer as ArrayBuffer), ...weightTransferables(r.weights)] };
}

/** A groom `check` read, waiting for `commit` or `discard`. */
let held: { groom: Groom; source: string; warnings: string[]; ms: number; req: OpenBody } | null = null;

/** Reads a groom file (and its scalp) and binds the roots; errors name the file. */
function read(req: WorkerRequest<'open' | 'check'>): { groom: Groom; source: string; warnings: string[]; ms: number } {
  try {
    return readFiles(req);
  } catch (e) {
    // Name the groom file unless the message already names a file.
    const m = e instanceof Error ? e.message : String(e);
    throw new Error(req.scalp && m.startsWith(`${req.scalp.name}: `) ? m : `${req.groom.name}: ${m}`);
  }
}

function readFiles(req: WorkerRequest<'open' | 'check'>): { groom: Groom; source: string; warnings: string[]; ms: number } {
  const t0 = performance.now();
  post({ type: 'progress', id: req.id, stage: `reading ${req.groom.name}`, fraction: 0.05 });
  const doc = GroomDocument.read(req.groom.bytes, req.groom.name);
  try {
    const s = req.scalp;
    if (s) {
      post({ type: 'progress', id: req.id, stage: `reading ${s.name}`, fraction: 0.2 });
      try {
        if ('mesh' in s) doc.setScalpMesh(s.mesh.faceOffsets, s.mesh.faceVertices, s.mesh.positions);
        else doc.setScalp(s.bytes, s.name);
      } catch (e) {
        throw new Error(`${s.name}: ${e instanceof Error ? e.message : String(e)}`);
      }
    }
    post({ type: 'progress', id: req.id, stage: 'binding roots to the scalp', fraction: 0.35 });
    const { groom, warnings } = Groom.fromDocument(doc);
    const source = s ? `${req.groom.name} + ${s.name}` : req.groom.name;
    return { groom, source, warnings, ms: performance.now() - t0 };
  } finally {
    doc.dispose();
  }
}

/** One handler per request type, each returning its type's reply. */
const handlers: { [K in RequestType]: (req: WorkerRequest<K>) => Answer<ReplyOf<K>> } = {
  demo: (req) => {
    const t0 = performance.now();
    const groom = Groom.demo({
      size: req.size,
      seed: req.seed,
      onProgress: (s, f) => post({ type: 'progress', id: req.id, stage: s, fraction: 0.45 * f }),
    });
    return show(req.id, groom, 'demo creature', [], performance.now() - t0, req);
  },
  open: (req) => {
    const r = read(req);
    return show(req.id, r.groom, r.source, r.warnings, r.ms, req);
  },
  check: (req) => {
    const r = read(req);
    held?.groom.dispose();
    held = { ...r, req };
    const curves = r.groom.layers.reduce((n, l) => n + l.curves, 0);
    return { reply: { source: r.source, layers: r.groom.layers.length, curves } };
  },
  commit: (req) => {
    if (!held) throw new Error('no checked groom to open');
    const h = held;
    held = null;
    return show(req.id, h.groom, h.source, h.warnings, h.ms, { ...h.req, share: req.share });
  },
  discard: () => {
    held?.groom.dispose();
    held = null;
    return { reply: null };
  },
  edit: (req) => edit(req.id, req),
  playback: (req) => playbackOp(req),
  keptSession: (req) => {
    if (!current) throw new Error('no groom is loaded');
    const { groom, session } = current;
    const weights = req.weights ? session.mover.surfaceWeights() : null;
    const reply = { state: session.state(), method: session.method, mode: session.mode, weights, layers: simKey(groom), revision: epoch };
    return { reply, transfer: weights ? weightTransferables(weights) : [] };
  },
  frameParts: (req) => {
    if (playback) {
      playback.others = req.layers;
      playback.othersSim = req.sim;
      playback.settled = false;
      sync.framePlayed(playback.pb);
    }
    return { reply: null };
  },
  keepSession: (req) => keepSession(req),
  playbackPart: (req) => playbackPart(req),
  stopPlayback: () => backToRest(),
  shotFrame: (req) => shotFrame(req),
  compare: (req) => {
    if (!current) throw new Error('no groom is loaded');
    settleShared();
    const t0 = performance.now();
    const { groom, session } = current;
    const progress = (lo: number) => (stage: string, f: number) => post({ type: 'progress', id: req.id, stage: `side ${lo ? 'B' : 'A'}: ${stage}`, fraction: lo + 0.45 * f });
    const a = evaluateSide(session, req.a, progress(0));
    const b = evaluateSide(session, req.b, progress(0.45));
    post({ type: 'progress', id: req.id, stage: 'comparing', fraction: 0.92 });
    const reply = { result: compareGuides(groom, a, b, { largest: req.largest }), a, b, ms: performance.now() - t0 };
    return { reply, transfer: compareTransferables(reply) };
  },
  pick: (req) => {
    if (!current) throw new Error('no groom is loaded');
    const t0 = performance.now();
    sync.pointsPerHair = req.request.pointsPerHair ?? 16;
    sync.sync();
    const r = current.pick.pick(req.view, req.request);
    return { reply: { ...r, ms: performance.now() - t0 } };
  },
  adoptHairs: (req) => adoptHairs(req),
  adoptMover: (req) => adoptMover(req),
  renderHairsShare: (req) => renderHairsShare(req),
  moverShare: (req) => moverShare(req),
  regenerateShare: (req) => regenerateShare(req),
  export: (req) => {
    if (!current) throw new Error('no groom is loaded');
    settleShared();
    const doc = current.groom.toDocument(current.session.mover);
    try {
      // The session's emotes go with the groom (USD keeps them; Alembic has no place for them).
      for (const e of current.session.state().emotes ?? []) {
        for (const x of e.layers) doc.addEmoteLayer(e.name, current.groom.layers[x.layer].name, Uint32Array.from(x.sources), x.points);
      }
      const notes = current.session.notes();
      if (notes.length) doc.setNotes(JSON.stringify(notes));
      const out = req.encoding === 'abc' ? doc : withShots(doc, current.session.shots());
      const bytes = out.toFile(req.encoding);
      if (out !== doc) out.dispose();
      const base = current.source.split(' + ')[0].replace(/\.[^.]*$/, '') || 'groom';
      return { reply: { name: `${base}.${req.encoding}`, bytes }, transfer: [bytes.buffer as ArrayBuffer] };
    } finally {
      doc.dispose();
    }
  },
};

/** `doc` with the session's shots and their keys (USD keeps them as time samples); a new document. */
function withShots(doc: GroomDocument, shots: SessionShot[]): GroomDocument {
  // (`doc` itself when there are none.)
  let d = doc;
  const step = (next: GroomDocument) => {
    if (d !== doc) d.dispose();
    d = next;
  };
  // A shot with its own set is written as its choice (percent, seed); tools nest it with the rig's.
  for (const x of shots) {
    step(d.withShot(x.name, { start: x.start, end: x.end, mode: x.mode, ...(x.set ? { percent: x.set.percent, seed: x.set.seed } : {}) }));
    step(d.withShotMotion(x.name, x.motion));
    x.set?.styleGuides?.forEach((sources, l) => {
      const layer = current!.groom.layers[l];
      if (layer?.role === 'sim') step(d.withShotStyleGuides(x.name, layer.name, Uint32Array.from(sources)));
    });
    for (const k of x.keys) step(d.withKey(x.name, k.frame, k.weights, k.ease));
  }
  return d;
}

function handle<K extends RequestType>(req: WorkerRequest<K>): Answer<ReplyOf<K>> {
  // The table's type pairs each request with its handler; TypeScript cannot follow that through `req.type`.
  return (handlers[req.type] as unknown as (r: WorkerRequest<K>) => Answer<ReplyOf<K>>)(req);
}

/** Requests that a groom waiting for its pool's parts does not hold back (they bring the parts). */
const PARTS: ReadonlySet<RequestType> = new Set(['adoptHairs', 'adoptMover', 'renderHairsShare', 'moverShare']);

/** Whether the groom just shown still waits for its mover's set-up (requests other than its parts wait too). */
const holding = () => !!awaiting && !awaiting.moverIn;

/** Requests taken so far that may change the session on show (see `leavesSession`). */
let epoch = 0;

function run(req: WorkerRequest): void {
  if (!leavesSession(req.type, req)) epoch++;
  try {
    const a = handle(req);
    post({ type: 'reply', id: req.id, reply: a.reply }, a.transfer ?? []);
    a.after?.();
  } catch (e) {
    post({ type: 'error', id: req.id, message: e instanceof Error ? e.message : String(e) });
  }
}

self.onmessage = async (ev: MessageEvent<WorkerRequest>) => {
  const req = ev.data;
  sync.hold();
  try {
    await initTuft();
    // An edit, a pick or a load sent once the groom was on screen waits for its session.
    if (holding() && !PARTS.has(req.type)) {
      waiting.push(req);
      return;
    }
    run(req);
    while (waiting.length && !holding()) run(waiting.shift()!);
  } finally {
    sync.schedule();
  }
};
