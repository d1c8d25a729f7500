/** Loading the wasm module (once) and the check every entry point makes. */
import init, { initSync, WasmView, type WasmGroom, type WasmLayerInfo } from './pkg/tuft_wasm.js';
import type { LayerInfo, Role, Scope } from './types.js';

/**
 * What holds a groom in the core: a {@link Groom}. (The mover and playback
 * modules take this rather than `Groom`, so they need not import `groom.ts`,
 * which imports them.)
 */
export interface GroomHandle {
  /** @internal The wasm handle. */
  readonly wasm: WasmGroom;
}

let ready = false;
let memory: WebAssembly.Memory | undefined;

/**
 * Loads the wasm module. In a browser call it without arguments (the module
 * is fetched next to the glue); in Node pass the bytes of `tuft_wasm_bg.wasm`
 * (see `node.ts`).
 */
export async function initTuft(wasm?: BufferSource | WebAssembly.Module): Promise<void> {
  if (ready) return;
  memory = (wasm ? initSync({ module: wasm }) : await init()).memory;
  ready = true;
}

/**
 * The wasm core's linear memory in bytes. It only grows, so this is the peak the core has needed
 * so far in this thread (benchmarks report it as `wasm_memory_bytes`).
 */
export function wasmMemoryBytes(): number {
  requireReady();
  return memory?.buffer.byteLength ?? 0;
}

/** @internal Throws until `initTuft` has run. */
export function requireReady(): void {
  if (!ready) throw new Error('tuft: the wasm core is not loaded; await initTuft() first');
}

/** @internal The core's camera for a view (free it after the call). */
export function wasmView(view: { viewProj: ArrayLike<number>; width: number; height: number }): WasmView {
  return new WasmView(Float64Array.from(view.viewProj), view.width, view.height);
}

/** @internal Layers as the core lists them, as plain data (the core's objects are freed). */
export function layerInfos(layers: WasmLayerInfo[]): LayerInfo[] {
  return layers.map((l) => {
    try {
      const c = l.color;
      const t = l.tipColor;
      return {
        name: l.name,
        scope: l.scope as Scope,
        role: l.role as Role,
        curves: l.curves,
        points: l.points,
        color: [c[0] ?? 0, c[1] ?? 0, c[2] ?? 0],
        ...(t ? { tipColor: [t[0] ?? 0, t[1] ?? 0, t[2] ?? 0] as [number, number, number] } : {}),
        renderDensity: l.renderDensity,
      };
    } finally {
      l.free();
    }
  });
}
