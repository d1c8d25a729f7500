/**
 * Tuft's TypeScript facade over the wasm core: the browser app (in its
 * worker), the Node tests and the command line all go through it. One module
 * per binding (groom, playback, pick, mover, document) over the generated
 * glue; this one gathers them.
 */
export * from './types.js';
export { initTuft, wasmMemoryBytes, type GroomHandle } from './wasm.js';
export * from './groom.js';
export { motionFrames, motionDuration, GroomSimulation, Playback } from './playback.js';
export * from './pick.js';
export * from './mover.js';
export * from './document.js';
export * from './emotes.js';
export * from './shares.js';
