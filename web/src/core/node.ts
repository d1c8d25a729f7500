/**
 * The package's Node entry (`import … from 'tuft'` under Node): the same
 * facade and the same wasm build as in browsers; {@link initTuft} reads the
 * wasm from the package on disk instead of fetching it.
 * @module node
 */
import { readFileSync } from 'node:fs';
import { initTuft as initWith } from './tuft.js';

export * from './tuft.js';
export * from './session.js';
export * from './workbench.js';
export * from './compare.js';

/**
 * Loads the wasm core; call (and await) once before anything else.
 * Without an argument it reads `pkg/tuft_wasm_bg.wasm` next to this module.
 */
export async function initTuft(wasm?: BufferSource | WebAssembly.Module): Promise<void> {
  await initWith(wasm ?? readFileSync(new URL('./pkg/tuft_wasm_bg.wasm', import.meta.url)));
}

/** The same as {@link initTuft} with no argument (kept for older scripts). */
export const initTuftNode = (): Promise<void> => initTuft();
