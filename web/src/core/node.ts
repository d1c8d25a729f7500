/** Node entry: loads the wasm bytes from disk, then re-exports the facade. */
import { readFileSync } from 'node:fs';
import { initTuft } from './tuft.js';

export * from './tuft.js';
export * from './session.js';

/** Loads the wasm core synchronously from the package. */
export async function initTuftNode(): Promise<void> {
  await initTuft(readFileSync(new URL('./pkg/tuft_wasm_bg.wasm', import.meta.url)));
}
