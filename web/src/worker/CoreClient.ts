/**
 * UI-side handle on the core worker: requests with ids, progress, and
 * replies. Each method sends one request type of `Protocol` and resolves
 * with that type's reply (the worker's handler table is typed by the same map).
 */
import type { CompareBody, DemoBody, EditOp, ExportFormat, FileBytes, OpenBody, PickBody, PlaybackOp, Protocol, ReplyOf, RequestType, WorkerRequest, WorkerResponse } from './protocol.js';

export type Progress = (stage: string, fraction: number) => void;

const quiet: Progress = () => {};

/** The typed arrays' buffers of a groom file and its scalp, transferred (not copied) to the worker. */
function openTransfer(o: OpenBody): Transferable[] {
  const transfer: Transferable[] = [o.groom.bytes.buffer as ArrayBuffer];
  const s = o.scalp;
  if (s && 'bytes' in s) transfer.push(s.bytes.buffer as ArrayBuffer);
  if (s && 'mesh' in s) transfer.push(s.mesh.faceOffsets.buffer as ArrayBuffer, s.mesh.faceVertices.buffer as ArrayBuffer, s.mesh.positions.buffer as ArrayBuffer);
  return transfer;
}

export class CoreClient {
  #worker: Worker;
  #next = 1;
  #pending = new Map<number, { resolve: (r: ReplyOf<RequestType>) => void; reject: (e: Error) => void; progress: Progress }>();
  /** Told what the worker says of the groom on show outside a reply (e.g. sculpting on a fallback method). */
  onNotice: (message: string) => void = () => {};

  constructor() {
    this.#worker = new Worker(new URL('./core.worker.ts', import.meta.url), { type: 'module' });
    this.#worker.onmessage = (ev: MessageEvent<WorkerResponse>) => {
      const m = ev.data;
      if (m.type === 'notice') return this.onNotice(m.message);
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
  #request<K extends RequestType>(type: K, body: Protocol[K]['body'], progress: Progress = quiet, transfer: Transferable[] = []): Promise<ReplyOf<K>> {
    const id = this.#next++;
    return new Promise<ReplyOf<K>>((resolve, reject) => {
      this.#pending.set(id, { resolve: resolve as (r: ReplyOf<RequestType>) => void, reject, progress });
      this.#worker.postMessage({ ...body, type, id } as WorkerRequest<K>, transfer);
    });
  }

  demo(opts: DemoBody, progress: Progress): Promise<ReplyOf<'demo'>> {
    return this.#request('demo', opts, progress);
  }

  /** Opens a groom file (and optionally a scalp); the bytes are transferred. */
  open(opts: OpenBody, progress: Progress): Promise<ReplyOf<'open'>> {
    return this.#request('open', opts, progress, openTransfer(opts));
  }

  /** Reads and checks a groom file (as `open`) without showing it: `commit` shows it, `discard` drops it. */
  check(opts: OpenBody, progress: Progress): Promise<ReplyOf<'check'>> {
    return this.#request('check', opts, progress, openTransfer(opts));
  }

  /** Shows the groom `check` read. */
  commit(progress: Progress): Promise<ReplyOf<'commit'>> {
    return this.#request('commit', {}, progress);
  }

  /** Drops the groom `check` read. */
  async discard(): Promise<void> {
    await this.#request('discard', {});
  }

  exportUsd(encoding: ExportFormat): Promise<FileBytes> {
    return this.#request('export', { encoding });
  }

  /** A sculpting-session edit (stroke step, undo, style-guide change…); resolves with what changed. */
  edit(op: EditOp, progress: Progress = quiet): Promise<ReplyOf<'edit'>> {
    return this.#request('edit', op, progress);
  }

  /** Starts a playback or goes to a frame (resolves with the frame to draw). */
  playback(op: PlaybackOp): Promise<ReplyOf<'playback'>> {
    return this.#request('playback', op);
  }

  /** Ends the playback: back to the rest pose (resolves with every layer to redraw). */
  stopPlayback(): Promise<ReplyOf<'stopPlayback'>> {
    return this.#request('stopPlayback', {});
  }

  /** Shows frame `frame` of shot `shot`: its keyed emote weights, on its motion. */
  shotFrame(shot: string, frame: number): Promise<ReplyOf<'shotFrame'>> {
    return this.#request('shotFrame', { shot, frame });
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
    this.#worker.terminate();
    this.#pending.clear();
  }
}
