/**
 * The parent page's side of the postMessage API: drives a Tuft embedded in
 * an iframe (see bridge.ts). Replies and events are accepted only from the
 * frame's window and the origin given here.
 */
import type { TuftApi, TuftEventMap } from '../App.js';
import type { BridgeEvent, BridgeMethod, BridgeReply } from './bridge.js';

type Result<M extends BridgeMethod> = Awaited<ReturnType<TuftApi[M]>>;

export class TuftFrame {
  #next = 1;
  #pending = new Map<number | string, { resolve: (v: unknown) => void; reject: (e: Error) => void }>();
  #listeners = new Map<string, Set<(detail: unknown, source: string) => void>>();
  #onMessage: (e: MessageEvent) => void;

  /**
   * @param frame  the iframe's window (`iframe.contentWindow`)
   * @param origin the origin the embed is served from, e.g. `https://tuft.example.com`
   * @param target an element id inside the frame, when the frame holds several
   */
  constructor(
    readonly frame: Window,
    readonly origin: string,
    readonly target?: string,
    readonly timeoutMs = 30_000,
  ) {
    this.#onMessage = (e: MessageEvent) => {
      if (e.source !== frame || e.origin !== origin) return;
      const d = e.data as BridgeReply | BridgeEvent;
      if (typeof d !== 'object' || d === null || d.tuft !== 1) return;
      if ('event' in d) {
        if (target === undefined || d.source === target) for (const f of this.#listeners.get(d.event) ?? []) f(d.detail, d.source);
        return;
      }
      const p = this.#pending.get(d.id);
      if (!p) return;
      this.#pending.delete(d.id);
      if ('error' in d) p.reject(new Error(d.error));
      else p.resolve(d.result);
    };
    window.addEventListener('message', this.#onMessage);
  }

  /** Calls a method of the embedded Tuft; rejects with its error, or after `timeoutMs` without a reply. */
  call<M extends BridgeMethod>(method: M, ...args: Parameters<TuftApi[M]>): Promise<Result<M>> {
    const id = this.#next++;
    return new Promise<Result<M>>((resolve, reject) => {
      const timer = setTimeout(() => {
        this.#pending.delete(id);
        reject(new Error(`tuft: no reply to ${method} from ${this.origin} within ${this.timeoutMs} ms (is this page's origin in the embed's allowed-origins?)`));
      }, this.timeoutMs);
      this.#pending.set(id, {
        resolve: (v) => (clearTimeout(timer), resolve(v as Result<M>)),
        reject: (e) => (clearTimeout(timer), reject(e)),
      });
      this.frame.postMessage({ tuft: 1, id, method, args, ...(this.target !== undefined ? { target: this.target } : {}) }, this.origin);
    });
  }

  /** Listens for an event of the embedded Tuft; returns a function that stops listening. */
  on<K extends keyof TuftEventMap>(event: K, f: (detail: TuftEventMap[K], source: string) => void): () => void {
    const set = this.#listeners.get(event) ?? new Set();
    this.#listeners.set(event, set);
    const g = f as (detail: unknown, source: string) => void;
    set.add(g);
    return () => set.delete(g);
  }

  close(): void {
    window.removeEventListener('message', this.#onMessage);
    for (const p of this.#pending.values()) p.reject(new Error('tuft: the frame connection was closed'));
    this.#pending.clear();
  }
}
