/** UI-side handle on the core worker: one request at a time per id, with progress. */
import type { GroomPayload, WorkerRequest, WorkerResponse } from './protocol';

export type Progress = (stage: string, fraction: number) => void;

export class CoreClient {
  #worker: Worker;
  #next = 1;
  #pending = new Map<number, { resolve: (g: GroomPayload) => void; reject: (e: Error) => void; progress: Progress }>();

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
        else p.reject(new Error(m.message));
      }
    };
    this.#worker.onerror = (ev) => {
      for (const p of this.#pending.values()) p.reject(new Error(`core worker failed: ${ev.message}`));
      this.#pending.clear();
    };
  }

  demo(opts: Omit<Extract<WorkerRequest, { type: 'demo' }>, 'type' | 'id'>, progress: Progress): Promise<GroomPayload> {
    const id = this.#next++;
    return new Promise((resolve, reject) => {
      this.#pending.set(id, { resolve, reject, progress });
      this.#worker.postMessage({ type: 'demo', id, ...opts } satisfies WorkerRequest);
    });
  }

  dispose(): void {
    this.#worker.terminate();
    this.#pending.clear();
  }
}
