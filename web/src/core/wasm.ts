/** Loading the wasm module (once) and the check every entry point makes. */
import init, { initSync } from './pkg/tuft_wasm.js';

let ready = false;

/**
 * Loads the wasm module. In a browser call it without arguments (the module
 * is fetched next to the glue); in Node pass the bytes of `tuft_wasm_bg.wasm`
 * (see `node.ts`).
 */
export async function initTuft(wasm?: BufferSource | WebAssembly.Module): Promise<void> {
  if (ready) return;
  if (wasm) initSync({ module: wasm });
  else await init();
  ready = true;
}

/** @internal Throws until `initTuft` has run. */
export function requireReady(): void {
  if (!ready) throw new Error('tuft: the wasm core is not loaded; await initTuft() first');
}
