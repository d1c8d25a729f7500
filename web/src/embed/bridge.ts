/**
 * The postMessage API of an embedded Tuft (for example `<tuft-picker>` in an
 * iframe of a shot tracker): the parent page calls methods and receives the
 * element's events. Only messages from an allow-list of exact origins are
 * answered; anything else is ignored and counted, never acted on.
 *
 * Wire format (structured-cloned):
 * - request  `{ tuft: 1, id, method, args?, target? }` (target: an element id, when a page holds several)
 * - reply    `{ tuft: 1, id, result }` or `{ tuft: 1, id, error }`
 * - event    `{ tuft: 1, event, detail, source }`
 */
import type { TuftApi, TuftEventMap } from '../App.js';

/** The methods of {@link TuftApi} a parent page may call (plain data in, plain data out). */
export const BRIDGE_METHODS = [
  'state',
  'setVisible',
  'setScopeToggle',
  'setLayerToggle',
  'isolate',
  'setLod',
  'setFrameBudget',
  'setView',
  'renderInfo',
  'select',
  'selectAll',
  'selectNone',
  'invertSelection',
  'undo',
  'redo',
  'regenerateStyleGuides',
  'addSelectedAsStyleGuides',
  'removeSelectedStyleGuides',
  'resetSculpt',
  'setLayer',
  'splitLayer',
  'layerParts',
  'setMethod',
  'exportSession',
  'importSession',
  'exportUsd',
  'shareLink',
  'compare',
  'setLook',
  'saveImage',
  'turntable',
] as const satisfies readonly (keyof TuftApi)[];

export type BridgeMethod = (typeof BRIDGE_METHODS)[number];

/** The events forwarded to the parent page. */
export const BRIDGE_EVENTS = ['tuft-ready', 'tuft-selection-change', 'tuft-sculpt-change', 'tuft-error'] as const satisfies readonly (keyof TuftEventMap)[];

export interface BridgeRequest {
  tuft: 1;
  id: number | string;
  method: BridgeMethod;
  args?: unknown[];
  target?: string;
}

export type BridgeReply = { tuft: 1; id: number | string; result: unknown } | { tuft: 1; id: number | string; error: string };

export interface BridgeEvent {
  tuft: 1;
  event: keyof TuftEventMap;
  detail: unknown;
  /** The element's id ('' when it has none). */
  source: string;
}

/**
 * Parses an allow-list: origins separated by spaces or commas, each exactly
 * `scheme://host[:port]`. Throws, naming the entry, on anything else — `*`
 * included: a wildcard would let any page drive the embed.
 */
export function parseOrigins(list: string): string[] {
  const out: string[] = [];
  for (const o of list.split(/[\s,]+/).filter(Boolean)) {
    let origin: string | null = null;
    try {
      origin = new URL(o).origin;
    } catch {
      origin = null;
    }
    if (o === '*') throw new Error(`allowed-origins: '*' is not allowed; list the exact origins of the pages that may embed Tuft`);
    if (!origin || origin === 'null' || origin !== o.replace(/\/$/, ''))
      throw new Error(`allowed-origins: '${o}' is not an origin (expected scheme://host[:port], e.g. https://tracker.example.com)`);
    out.push(origin);
  }
  return out;
}

export interface BridgeOptions {
  /** The API to drive; null while the element is not ready to take calls. */
  api: () => TuftApi | null;
  origins: string[];
  /** The element's id, matched against a request's `target`. */
  id: () => string;
  /** Where the element's events are dispatched. */
  events: EventTarget;
  /** The window to listen on (the embed's own). */
  window: Window;
}

/** A running bridge: `rejected` counts messages refused for their origin. */
export interface Bridge {
  readonly rejected: number;
  close(): void;
}

const isRequest = (d: unknown): d is BridgeRequest =>
  typeof d === 'object' && d !== null && (d as BridgeRequest).tuft === 1 && typeof (d as BridgeRequest).method === 'string' && 'id' in d;

export function installBridge(o: BridgeOptions): Bridge {
  let rejected = 0;
  const allowed = new Set(o.origins);
  const onMessage = async (e: MessageEvent) => {
    if (!isRequest(e.data)) return;
    if (!allowed.has(e.origin)) {
      rejected++;
      return;
    }
    const req = e.data;
    if (req.target !== undefined && req.target !== o.id()) return;
    const source = e.source as Window | null;
    const reply = (r: BridgeReply) => source?.postMessage(r, e.origin);
    try {
      if (!(BRIDGE_METHODS as readonly string[]).includes(req.method)) throw new Error(`'${req.method}' is not a Tuft method (expected one of ${BRIDGE_METHODS.join(', ')})`);
      const api = o.api();
      if (!api) throw new Error('Tuft is not ready (the element is not connected)');
      const args = Array.isArray(req.args) ? req.args : [];
      const f = api[req.method] as (...a: unknown[]) => unknown;
      reply({ tuft: 1, id: req.id, result: await f(...args) });
    } catch (err) {
      reply({ tuft: 1, id: req.id, error: err instanceof Error ? err.message : String(err) });
    }
  };
  o.window.addEventListener('message', onMessage);
  const parent = o.window.parent !== o.window ? o.window.parent : o.window.opener;
  const forward = (ev: Event) => {
    const event: BridgeEvent = { tuft: 1, event: ev.type as keyof TuftEventMap, detail: (ev as CustomEvent).detail, source: o.id() };
    // One post per allowed origin: the browser delivers only the one the parent really has.
    for (const origin of allowed) (parent as Window | null)?.postMessage(event, origin);
  };
  if (parent) for (const t of BRIDGE_EVENTS) o.events.addEventListener(t, forward);
  return {
    get rejected() {
      return rejected;
    },
    close() {
      o.window.removeEventListener('message', onMessage);
      for (const t of BRIDGE_EVENTS) o.events.removeEventListener(t, forward);
    },
  };
}
