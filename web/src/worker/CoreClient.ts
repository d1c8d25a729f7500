/**
 * UI-side handle on the core workers: requests with ids, progress, and
 * replies. Each method sends one request type of `Protocol` and resolves
 * with that type's reply (the worker's handler table is typed by the same map).
 *
 * One worker holds the groom on show and its session: every edit, brush
 * step, pick and playback goes to it. Whole-groom work that layers split is
 * shared with a pool of other workers (each its own wasm instance), and the
 * parts are joined here: a groom being loaded has its render hairs and its
 * style mover's set-up (the surface weights) made by layer across the pool.
 * Where the client keeps them (the standalone app), the other workers then
 * keep the groom (not its render hairs), and a regenerate's whole-groom work
 * (k-means and the new mover's set-up) is shared by layer among them and the
 * main worker, and so is a timeline's playback: each kept worker simulates
 * (and in post-simulation mode styles) the sim layers its part owns, from the
 * main worker's session, and the frame is joined here. Layers are independent,
 * so the result is the same bits with one worker or many.
 */
import { joinRenderHairs } from '../core/shares.js';
import type { MoverMethod, MoverWeights, RegenerateMade, RenderHairArrays } from '../core/types.js';
import { leavesSession, copyFrameLayers, copyHairs, frameTransferables, hairTransferables, weightTransferables, type CompareBody, type FramePart, type FrameReply, type KeptSession, type DemoBody, type EditOp, type ExportFormat, type FileBytes, type GroomPayload, type GroomSource, type LayerKey, type OpenBody, type PickBody, type PlaybackOp, type PlaybackSource, type Protocol, type ReplyOf, type RequestType, type WorkerRequest, type WorkerResponse } from './protocol.js';

export type Progress = (stage: string, fraction: number) => void;

const quiet: Progress = () => {};

/** The most workers a pool takes (a setting above it is lowered to it). */
export const MAX_WORKERS = 64;

/**
 * The pool's other workers alive on this page, across every Tuft on it: a dashboard with several
 * `<tuft-picker>`s loading at once shares the cores instead of starting a pool each.
 */
let helpersOnPage = 0;

/** Workers by default: one per core the browser reports. */
export function defaultWorkers(): number {
  const n = typeof navigator === 'undefined' ? 1 : navigator.hardwareConcurrency;
  return clampWorkers(n || 1);
}

/** A worker count as the pool uses it: a whole number from 1 to {@link MAX_WORKERS}. */
export function clampWorkers(n: number): number {
  return Number.isFinite(n) ? Math.min(MAX_WORKERS, Math.max(1, Math.round(n))) : 1;
}

/** The typed arrays' buffers of a groom file and its scalp, transferred (not copied) to the worker. */
function openTransfer(o: OpenBody): Transferable[] {
  const transfer: Transferable[] = [o.groom.bytes.buffer as ArrayBuffer];
  const s = o.scalp;
  if (s && 'bytes' in s) transfer.push(s.bytes.buffer as ArrayBuffer);
  if (s && 'mesh' in s) transfer.push(s.mesh.faceOffsets.buffer as ArrayBuffer, s.mesh.faceVertices.buffer as ArrayBuffer, s.mesh.positions.buffer as ArrayBuffer);
  return transfer;
}

/** The files of `o` in buffers of their own (kept for the pool while the originals are transferred). */
function copyOpen(o: OpenBody): OpenBody {
  const s = o.scalp;
  const scalp = !s ? undefined : 'bytes' in s ? { name: s.name, bytes: s.bytes.slice() } : { name: s.name, mesh: { faceOffsets: s.mesh.faceOffsets.slice(), faceVertices: s.mesh.faceVertices.slice(), positions: s.mesh.positions.slice() } };
  return { ...o, groom: { name: o.groom.name, bytes: o.groom.bytes.slice() }, ...(scalp ? { scalp } : {}) };
}

/** One core worker: its requests in flight, their progress and replies. */
class Channel {
  readonly #worker: Worker;
  #next = 1;
  readonly #pending = new Map<number, { resolve: (r: ReplyOf<RequestType>) => void; reject: (e: Error) => void; progress: Progress }>();

  constructor(onNotice: (message: string) => void) {
    this.#worker = new Worker(new URL('./core.worker.ts', import.meta.url), { type: 'module' });
    this.#worker.onmessage = (ev: MessageEvent<WorkerResponse>) => {
      const m = ev.data;
      if (m.type === 'notice') return onNotice(m.message);
      const p = this.#pending.get(m.id);
      if (!p) return;
      if (m.type === 'progress') return p.progress(m.stage, m.fraction);
      this.#pending.delete(m.id);
      if (m.type === 'reply') p.resolve(m.reply);
      else p.reject(new Error(m.message));
    };
    this.#worker.onerror = (ev) => {
      for (const p of this.#pending.values()) p.reject(new Error(`core worker failed: ${ev.message}`));
      this.#pending.clear();
    };
  }

  /** Sends a request of type `type`; resolves with that type's reply. */
  request<K extends RequestType>(type: K, body: Protocol[K]['body'], progress: Progress = quiet, transfer: Transferable[] = []): Promise<ReplyOf<K>> {
    const id = this.#next++;
    return new Promise<ReplyOf<K>>((resolve, reject) => {
      this.#pending.set(id, { resolve: resolve as (r: ReplyOf<RequestType>) => void, reject, progress });
      this.#worker.postMessage({ ...body, type, id } as WorkerRequest<K>, transfer);
    });
  }

  terminate(): void {
    this.#worker.terminate();
    for (const p of this.#pending.values()) p.reject(new Error('core worker stopped'));
    this.#pending.clear();
  }
}

export class CoreClient {
  readonly #main: Channel;
  /** The pool's other workers: they live for one shared job (their wasm memory goes with them). */
  #helpers: Channel[] = [];
  /** A copy of the files `check` read: the pool's other workers read them at `commit`. */
  #checked: OpenBody | null = null;
  /**
   * How many workers share whole-groom work, this one included (1: the worker showing the groom
   * does all of it). A change applies from the next load.
   */
  workers: number;
  /**
   * What the pool made of the last load shown with one: the workers, and the layers whose mover
   * set-up other workers made (known once the session is set up). Null after a load on one worker.
   */
  lastPool: { workers: number; moverLayers: number } | null = null;
  /**
   * The last regenerate: the workers that made its style guides and set-up (1: the main worker
   * alone), its time to the reply, the time its parts took (0 on one worker), and the edit's core time.
   */
  lastRegenerate: { workers: number; ms: number; partsMs: number; editMs: number } | null = null;
  /**
   * The load's other workers once its parts are in: each keeps the groom (not its render hairs) for
   * the whole-groom work of a regenerate. Dropped at the next load, or when their groom no longer is
   * the one on show (a layer split).
   */
  #keepers: Channel[] = [];
  /** Loads asked so far: a load's workers are kept only while it is the last. */
  #loads = 0;
  /** The session's method as the last reply said (what the keepers set up for). */
  #method: MoverMethod = 'mover';
  /** The regenerate the main worker has ready (`previewRegenerate` made it; a `regenerate` with the same arguments reuses it). */
  #previewed: { percent: number; seed: number } | null = null;
  /**
   * The playback shared with the kept workers (null: none, or the main worker plays it all): its
   * source, the workers, and the session revision the kept workers play from.
   */
  #shared: SharedPlayback | null = null;
  /** Requests sent to the main worker that may change its session (a shared playback's kept workers then take it again). */
  #touched = 0;
  /** The last playback frame: the workers that made it (1: the main worker alone), the sim layers each played and the core time each took, the main worker's first. */
  lastPlayback: { workers: number; layers: number[][]; ms: number[] } | null = null;
  /** Told what the worker says of the groom on show outside a reply (e.g. sculpting on a fallback method). */
  onNotice: (message: string) => void = () => {};

  /** Whether a load's other workers stay as keepers (see {@link CoreClient.constructor}). */
  readonly #keep: boolean;

  /** `keep`: a load's other workers keep its groom for regenerates (else they stop once its parts are in). */
  constructor(options: { workers?: number; keep?: boolean } = {}) {
    this.workers = clampWorkers(options.workers ?? defaultWorkers());
    this.#keep = options.keep ?? false;
    this.#main = new Channel((m) => this.onNotice(m));
  }

  #request<K extends RequestType>(type: K, body: Protocol[K]['body'], progress: Progress = quiet, transfer: Transferable[] = []): Promise<ReplyOf<K>> {
    if (!leavesSession(type, body)) this.#touched++;
    return this.#main.request(type, body, progress, transfer);
  }

  /**
   * Up to `n` other workers for one shared job (started alongside the main worker's part): no
   * more than the page's cores leave, one being this main worker's (and none when others hold them).
   */
  #pool(n: number): Channel[] {
    const free = Math.max(0, Math.max(this.workers, defaultWorkers()) - 1 - helpersOnPage);
    const made = Array.from({ length: Math.min(n, free) }, () => new Channel(() => {}));
    helpersOnPage += made.length;
    this.#helpers.push(...made);
    return made;
  }

  /** Stops the other workers of a job (a worker still busy is stopped too: its part is no longer wanted). */
  #release(pool: Channel[]): void {
    pool.forEach((h) => h.terminate());
    helpersOnPage -= pool.length;
    this.#helpers = this.#helpers.filter((h) => !pool.includes(h));
    this.#keepers = this.#keepers.filter((h) => !pool.includes(h));
  }

  /** Stops the workers that kept the groom for regenerates. */
  #dropKeepers(): void {
    this.#shared = null;
    this.#release([...this.#keepers]);
  }

  /**
   * Shows a groom: `type` to the worker that keeps it, with its part of the render hairs when
   * the pool shares them; the other workers make the rest from `source` (posted first, so that
   * the files are copied to them before they are transferred to the main worker). The caller
   * asks for one load at a time (`GroomLoader` shows each before it asks for the next), so the
   * main worker settles a shared load before another replaces it.
   */
  async #show(type: 'demo' | 'open' | 'commit', body: Protocol['demo' | 'open' | 'commit']['body'], source: GroomSource | null, progress: Progress, transfer: Transferable[] = []): Promise<GroomPayload> {
    this.#dropKeepers();
    this.#previewed = null;
    const load = ++this.#loads;
    const pool = source && this.workers > 1 ? this.#pool(this.workers - 1) : [];
    const n = pool.length + 1;
    if (n <= 1 || !source) {
      this.lastPool = null;
      return this.#seen(await this.#main.request(type, body as never, progress, transfer));
    }
    const parts = pool.map((h, i) => h.request('renderHairsShare', { source, share: { index: i + 1, of: n }, keep: true }).catch(() => null));
    let payload: GroomPayload;
    try {
      payload = await this.#main.request(type, { ...body, share: { index: 0, of: n } } as never, progress, transfer);
    } catch (e) {
      this.#release(pool);
      throw e;
    }
    // The other workers share the mover's set-up (each once its render hairs are made, with the
    // main worker's style guides) while the main worker indexes the pick scene, the other long
    // step after the first frame; it holds its next requests until `adoptMover` brings the set-up
    // (a part that fails leaves its layers to the main worker).
    const styleGuides = payload.styleGuides;
    const movers = pool.map((h, i) => h.request('moverShare', { share: { index: i, of: pool.length }, styleGuides, keep: true }).catch(() => null));
    this.lastPool = { workers: n, moverLayers: 0 };
    this.#seen(payload);
    void Promise.all(movers).then((w) => {
      // A worker whose part failed is stopped; the others keep the groom for regenerates (where this
      // client keeps them), unless another load was asked meanwhile (their groom is no longer on show).
      const keep = pool.filter((_, i) => this.#keep && w[i] && load === this.#loads);
      this.#release(pool.filter((h) => !keep.includes(h)));
      this.#keepers = keep;
      const weights = w.flatMap((x) => x ?? []);
      this.#main
        .request('adoptMover', { weights }, quiet, weightTransferables(weights))
        .then((r) => (this.lastPool = { workers: n, moverLayers: r.layers }))
        .catch(() => {});
    });
    progress('binding render hairs (other workers)', 0.97);
    const got = await Promise.all(parts);
    let hairs: RenderHairArrays | null = null;
    if (got.every((x) => x !== null)) {
      try {
        hairs = joinRenderHairs([payload.renderHairs, ...(got as RenderHairArrays[])]);
      } catch {
        hairs = null;
      }
    }
    if (hairs) {
      // The main worker indexes its pick scene from a copy; requests after this wait behind it.
      const copy = copyHairs(hairs);
      void this.#main.request('adoptHairs', { hairs: copy }, quiet, hairTransferables(copy)).catch(() => {});
      payload.renderHairs = hairs;
    } else {
      // A part failed: the main worker makes them all.
      const r = await this.#main.request('adoptHairs', { hairs: null });
      payload.renderHairs = r.hairs!;
    }
    return payload;
  }

  demo(opts: DemoBody, progress: Progress): Promise<ReplyOf<'demo'>> {
    return this.#show('demo', opts, { kind: 'demo', demo: opts }, progress);
  }

  /** Opens a groom file (and optionally a scalp); the bytes are transferred. */
  open(opts: OpenBody, progress: Progress): Promise<ReplyOf<'open'>> {
    return this.#show('open', opts, { kind: 'files', files: opts }, progress, openTransfer(opts));
  }

  /** Reads and checks a groom file (as `open`) without showing it: `commit` shows it, `discard` drops it. */
  check(opts: OpenBody, progress: Progress): Promise<ReplyOf<'check'>> {
    this.#checked = this.workers > 1 ? copyOpen(opts) : null;
    return this.#request('check', opts, progress, openTransfer(opts));
  }

  /** Shows the groom `check` read. */
  commit(progress: Progress): Promise<ReplyOf<'commit'>> {
    const files = this.#checked;
    this.#checked = null;
    return this.#show('commit', {}, files && { kind: 'files', files }, progress);
  }

  /** Drops the groom `check` read. */
  async discard(): Promise<void> {
    this.#checked = null;
    await this.#request('discard', {});
  }

  exportUsd(encoding: ExportFormat): Promise<FileBytes> {
    return this.#request('export', { encoding });
  }

  /** What a reply says of the session: its method (a payload's or an edit's history). */
  #seen<T extends { history: { method: MoverMethod } }>(r: T): T {
    this.#method = r.history.method;
    return r;
  }

  /**
   * A sculpting-session edit (stroke step, undo, style-guide change…); resolves with what changed. A
   * regenerate's style guides and set-up are shared with the workers that kept the groom, when there
   * are any.
   */
  async edit(op: EditOp, progress: Progress = quiet): Promise<ReplyOf<'edit'>> {
    const ready = op.op === 'regenerate' && this.#previewed?.percent === op.percent && this.#previewed.seed === op.seed;
    this.#previewed = null;
    if ((op.op === 'previewRegenerate' || (op.op === 'regenerate' && !ready)) && !op.made) {
      const t0 = performance.now();
      const n = this.#keepers.length + 1;
      const made = n > 1 ? await this.#regenerateParts(op.percent, op.seed, progress) : null;
      const partsMs = performance.now() - t0;
      const transfer = made ? [...new Set([...made.styleGuides.map((x) => x.buffer as ArrayBuffer), ...weightTransferables(made.weights)])] : [];
      const r = await this.#request('edit', made ? { ...op, made } : op, progress, transfer);
      this.lastRegenerate = { workers: made ? n : 1, ms: performance.now() - t0, partsMs: made ? partsMs : 0, editMs: r.ms };
      if (op.op === 'previewRegenerate') this.#previewed = { percent: op.percent, seed: op.seed };
      return this.#seen(r);
    }
    return this.#seen(await this.#request('edit', op, progress));
  }

  /**
   * Every part of a regenerate at `percent` % (the main worker makes part 0 on the groom on show,
   * each keeper its own on the groom it kept), joined by layer; null when a part failed or was of
   * another groom (the main worker then makes it all; the keepers are dropped when theirs did).
   */
  async #regenerateParts(percent: number, seed: number, progress: Progress): Promise<RegenerateMade | null> {
    const keepers = [...this.#keepers];
    const of = keepers.length + 1;
    const body = { percent, seed, method: this.#method };
    const theirs = keepers.map((k, i) => k.request('regenerateShare', { ...body, share: { index: i + 1, of } }).catch(() => null));
    const mine = await this.#main.request('regenerateShare', { ...body, share: { index: 0, of } }, progress).catch(() => null);
    const others = await Promise.all(theirs);
    if (!mine) return null;
    const made = joinRegenerate([mine, ...others], mine.layers, mine.method);
    if (!made) this.#dropKeepers();
    return made;
  }

  /**
   * Starts a playback or goes to a frame (resolves with the frame to draw). Where workers kept the
   * groom, they play the sim layers their parts own and the frame is
   * joined; a kept worker that fails or holds another groom is stopped, and the main worker plays
   * it all again from the same frame (the same bits).
   */
  async playback(op: PlaybackOp): Promise<ReplyOf<'playback'>> {
    if (op.op === 'start') {
      this.#endShared();
      const keepers = [...this.#keepers];
      if (keepers.length) {
        try {
          return await this.#startShared(op.source, keepers);
        } catch (e) {
          if (e instanceof MainFailed) throw e.cause;
          this.#dropKeepers();
        }
      }
      return this.#played(await this.#request('playback', op));
    }
    const shared = this.#shared;
    if (shared) {
      try {
        return await this.#sharedFrame(shared, op, op);
      } catch (e) {
        if (e instanceof MainFailed) throw e.cause;
        // A kept worker failed: the main worker plays every layer again, from the same frame.
        this.#dropKeepers();
        await this.#request('playback', { op: 'start', source: shared.source });
      }
    }
    return this.#played(await this.#request('playback', op));
  }

  #played(f: FrameReply, parts?: { layers: number[][]; ms: number[] }): FrameReply {
    this.lastPlayback = { workers: f.workers, ...(parts ?? { layers: [f.layers.map((l) => l.layer)], ms: [f.ms] }) };
    return f;
  }

  /** Starts a playback shared with `keepers` (they take the session on show first). */
  async #startShared(source: PlaybackSource, keepers: Channel[]): Promise<FrameReply> {
    const shared: SharedPlayback = { source, keepers, revision: -1, touched: this.#touched };
    shared.revision = await this.#syncKept(keepers);
    this.#shared = shared;
    const op: PlaybackOp = { op: 'start', source };
    return this.#sharedFrame(shared, op, { ...op, share: { index: 0, of: keepers.length + 1 } });
  }

  /**
   * A frame of the shared playback (`op`; `body`: the main worker's request): the kept workers take
   * the session first where a request since may have changed it, and again (then play the frame
   * again) where the main worker's frame says it changed without this client knowing.
   */
  async #sharedFrame(shared: SharedPlayback, op: PlaybackOp, body: Protocol['playback']['body']): Promise<FrameReply> {
    if (this.#touched !== shared.touched) {
      shared.touched = this.#touched;
      shared.revision = await this.#syncKept(shared.keepers);
    }
    const of = shared.keepers.length + 1;
    const ask = () => shared.keepers.map((k, i) => k.request('playbackPart', { op, share: { index: i + 1, of } }));
    let parts = ask();
    let mine: FrameReply;
    try {
      mine = await this.#request('playback', body);
    } catch (e) {
      await Promise.allSettled(parts);
      throw new MainFailed(e);
    }
    if (mine.revision !== shared.revision) {
      await Promise.allSettled(parts);
      shared.revision = await this.#syncKept(shared.keepers);
      parts = ask();
    }
    return this.#joinFrame(mine, await Promise.all(parts));
  }

  /**
   * The main worker's frame `f` (its part's layers) with the kept workers' parts joined in layer
   * order; their layers are also handed to the main worker (a copy, and in post-simulation mode
   * their unstyled sim guides), whose pick scene and edits follow the frame.
   */
  #joinFrame(f: FrameReply, got: (FramePart | null)[]): FrameReply {
    const parts: FramePart[] = [];
    for (const p of got) {
      if (!p) throw new Error("a kept worker's part of the frame is missing");
      if (p.frame !== f.frame) throw new Error(`a kept worker played frame ${p.frame}, not ${f.frame}`);
      parts.push(p);
    }
    const others = parts.flatMap((p) => p.layers);
    const layers = [...f.layers, ...others].sort((a, b) => a.layer - b.layer);
    if (layers.some((l, i) => i > 0 && layers[i - 1].layer === l.layer)) throw new Error('two workers played the same layer');
    const copy = copyFrameLayers(others);
    const sim = parts.flatMap((p) => p.sim);
    void this.#main.request('frameParts', { layers: copy, sim }, quiet, [...frameTransferables({ layers: copy }), ...sim.map((x) => x.points.buffer as ArrayBuffer)]).catch(() => {});
    const joined = { ...f, layers, steps: Math.max(f.steps, ...parts.map((p) => p.steps)), ms: Math.max(f.ms, ...parts.map((p) => p.ms)), workers: parts.length + 1 };
    return this.#played(joined, { layers: [f.layers.map((l) => l.layer), ...parts.map((p) => p.layers.map((l) => l.layer))], ms: [f.ms, ...parts.map((p) => p.ms)] });
  }

  /**
   * The kept workers take the session on show (a new set-up from the main worker's surface weights
   * where theirs is of other style guides); resolves with its revision. Rejects where one cannot.
   */
  async #syncKept(keepers: Channel[]): Promise<number> {
    let s: KeptSession & { revision: number };
    try {
      s = await this.#main.request('keptSession', { weights: false });
    } catch (e) {
      throw new MainFailed(e);
    }
    const ready = await Promise.all(keepers.map((k) => k.request('keepSession', s)));
    const behind = keepers.filter((_, i) => !ready[i].ready);
    if (behind.length) {
      try {
        s = await this.#main.request('keptSession', { weights: true });
      } catch (e) {
        throw new MainFailed(e);
      }
      const again = await Promise.all(behind.map((k) => k.request('keepSession', s)));
      if (again.some((r) => !r.ready)) throw new Error('a kept worker could not take the session');
    }
    return s.revision;
  }

  /** The shared playback ends: the kept workers drop their parts. */
  #endShared(): void {
    const shared = this.#shared;
    this.#shared = null;
    shared?.keepers.forEach((k) => void k.request('playbackPart', { op: { op: 'stop' }, share: { index: 0, of: 1 } }).catch(() => {}));
  }

  /** Ends the playback: back to the rest pose (resolves with every layer to redraw). */
  async stopPlayback(): Promise<ReplyOf<'stopPlayback'>> {
    this.#endShared();
    return this.#seen(await this.#request('stopPlayback', {}));
  }

  /** Shows frame `frame` of shot `shot`: its keyed emote weights, on its motion. */
  async shotFrame(shot: string, frame: number): Promise<ReplyOf<'shotFrame'>> {
    this.#endShared();
    return this.#seen(await this.#request('shotFrame', { shot, frame }));
  }

  /** Compares two sides of the groom on show at rest (methods, sessions, shot frames), with progress. */
  compare(body: CompareBody, progress: Progress): Promise<ReplyOf<'compare'>> {
    return this.#request('compare', body, progress);
  }

  /** Picks the curve under the cursor in the worker (the core's BVHs of what is drawn). */
  pick(view: PickBody['view'], request: PickBody['request']): Promise<ReplyOf<'pick'>> {
    return this.#request('pick', { view, request });
  }

  dispose(): void {
    this.#main.terminate();
    this.#release([...this.#helpers]);
  }
}

/** A playback shared with kept workers: its source, the workers, and the session revision they play from. */
interface SharedPlayback {
  source: PlaybackSource;
  keepers: Channel[];
  /** The main worker's count of session-changing requests when the kept workers took its session. */
  revision: number;
  /** This client's count of them then. */
  touched: number;
}

/** The main worker's own request failed (its error is the playback's, not a kept worker's). */
class MainFailed extends Error {
  constructor(readonly cause: unknown) {
    super(cause instanceof Error ? cause.message : String(cause));
  }
}

/**
 * A regenerate's parts joined by layer: every layer's style guides from the one part that picked
 * them, and the weights made with the session's `method`. Null when a part is missing, names other
 * layers than `layers` (the groom on show), or a layer was picked by none or by two.
 */
function joinRegenerate(parts: (ReplyOf<'regenerateShare'> | null)[], layers: LayerKey, method: MoverMethod): RegenerateMade | null {
  const key = JSON.stringify(layers);
  const styleGuides: (Uint32Array | undefined)[] = layers.map(() => undefined);
  const weights: MoverWeights[] = [];
  for (const p of parts) {
    if (!p || JSON.stringify(p.layers) !== key) return null;
    for (const s of p.styleGuides) {
      if (s.layer >= layers.length || styleGuides[s.layer]) return null;
      styleGuides[s.layer] = s.sources;
    }
    // Weights made for another method are left out (those layers are set up by the session).
    if (p.method === method) weights.push(...p.weights);
  }
  return styleGuides.every((s) => s) ? { styleGuides: styleGuides as Uint32Array[], weights } : null;
}
