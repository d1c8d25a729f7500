/** UI-side handle on the core worker: requests with ids, progress, and replies. */
import type { CheckedGroom, EditOp, EditReply, ExportRequest, FileBytes, FrameReply, GroomPayload, OpenRequest, PickCurveRequest, PickReply, PlaybackOp, WorkerRequest, WorkerResponse } from './protocol.js';

export type Progress = (stage: string, fraction: number) => void;

type Reply = GroomPayload | CheckedGroom | FileBytes | EditReply | FrameReply | PickReply;
type Omit2<T> = T extends unknown ? Omit<T, 'type' | 'id'> : never;

export class CoreClient {
  #worker: Worker;
  #next = 1;
  #pending = new Map<number, { resolve: (r: Reply) => void; reject: (e: Error) => void; progress: Progress }>();

  constructor() {
    this.#worker = new Worker(new URL('./core.worker.ts', import.meta.url), { type: 'module' });
    this.#worker.onmessage = (ev: MessageEvent<WorkerResponse>) => {
      const m = ev.data;
      const p = this.#pending.get(m.id);
      if (!p) return;
      if (m.type === 'progress') p.progress(m.stage, m.fraction);
      else {
        this.#pending.delete(m.id);
        if (m.type === 'groom') p.resolve(m.groom);
        else if (m.type === 'checked') p.resolve(m.checked);
        else if (m.type === 'file') p.resolve(m.file);
        else if (m.type === 'edit' || m.type === 'frame' || m.type === 'pick') p.resolve(m.reply);
        else p.reject(new Error(m.message));
      }
    };
    this.#worker.onerror = (ev) => {
      for (const p of this.#pending.values()) p.reject(new Error(`core worker failed: ${ev.message}`));
      this.#pending.clear();
    };
  }

  #request<T extends Reply>(msg: Omit2<WorkerRequest> & { type: WorkerRequest['type'] }, progress: Progress, transfer: Transferable[] = []): Promise<T> {
    const id = this.#next++;
    return new Promise<T>((resolve, reject) => {
      this.#pending.set(id, { resolve: resolve as (r: Reply) => void, reject, progress });
      this.#worker.postMessage({ ...msg, id } as WorkerRequest, transfer);
    });
  }

  demo(opts: Omit<Extract<WorkerRequest, { type: 'demo' }>, 'type' | 'id'>, progress: Progress): Promise<GroomPayload> {
    return this.#request<GroomPayload>({ type: 'demo', ...opts }, progress);
  }

  /** Opens a groom file (and optionally a scalp); the bytes are transferred. */
  open(opts: Omit<OpenRequest, 'type' | 'id'>, progress: Progress): Promise<GroomPayload> {
    const transfer: Transferable[] = [opts.groom.bytes.buffer as ArrayBuffer];
    const s = opts.scalp;
    if (s && 'bytes' in s) transfer.push(s.bytes.buffer as ArrayBuffer);
    if (s && 'mesh' in s) transfer.push(s.mesh.faceOffsets.buffer as ArrayBuffer, s.mesh.faceVertices.buffer as ArrayBuffer, s.mesh.positions.buffer as ArrayBuffer);
    return this.#request<GroomPayload>({ type: 'open', ...opts }, progress, transfer);
  }

  /** Reads and checks a groom file (as `open`) without showing it: `commit` shows it, `discard` drops it. */
  check(opts: Omit<OpenRequest, 'type' | 'id' | 'hold'>, progress: Progress): Promise<CheckedGroom> {
    const transfer: Transferable[] = [opts.groom.bytes.buffer as ArrayBuffer];
    const s = opts.scalp;
    if (s && 'bytes' in s) transfer.push(s.bytes.buffer as ArrayBuffer);
    if (s && 'mesh' in s) transfer.push(s.mesh.faceOffsets.buffer as ArrayBuffer, s.mesh.faceVertices.buffer as ArrayBuffer, s.mesh.positions.buffer as ArrayBuffer);
    return this.#request<CheckedGroom>({ type: 'open', ...opts, hold: true }, progress, transfer);
  }

  /** Shows the groom `check` read. */
  commit(progress: Progress): Promise<GroomPayload> {
    return this.#request<GroomPayload>({ type: 'commit' }, progress);
  }

  /** Drops the groom `check` read. */
  async discard(): Promise<void> {
    await this.#request<CheckedGroom>({ type: 'discard' }, () => {});
  }

  exportUsd(encoding: ExportRequest['encoding']): Promise<FileBytes> {
    return this.#request<FileBytes>({ type: 'export', encoding }, () => {});
  }

  /** A sculpting-session edit (stroke step, undo, style-guide change…); resolves with what changed. */
  edit(op: EditOp, progress: Progress = () => {}): Promise<EditReply> {
    return this.#request<EditReply>({ type: 'edit', ...op } as Omit2<WorkerRequest> & { type: 'edit' }, progress);
  }

  /** Starts a playback or goes to a frame (resolves with the frame to draw). */
  playback(op: Exclude<PlaybackOp, { op: 'stop' }>): Promise<FrameReply> {
    return this.#request<FrameReply>({ type: 'playback', ...op } as Omit2<WorkerRequest> & { type: 'playback' }, () => {});
  }

  /** Ends the playback: back to the rest pose (resolves with every layer to redraw). */
  stopPlayback(): Promise<EditReply> {
    return this.#request<EditReply>({ type: 'playback', op: 'stop' } as Omit2<WorkerRequest> & { type: 'playback' }, () => {});
  }

  /** Picks the curve under the cursor in the worker (the core's BVHs of what is drawn). */
  pick(view: PickCurveRequest['view'], request: PickCurveRequest['request']): Promise<PickReply> {
    return this.#request<PickReply>({ type: 'pick', view, request }, () => {});
  }

  dispose(): void {
    this.#worker.terminate();
    this.#pending.clear();
  }
}
