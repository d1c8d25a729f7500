/**
 * `tuft` in browsers and bundlers: the facade over the wasm core (grooms,
 * files, style guides, the hair style mover and the kernel baseline, brushes,
 * render-hair binding) and the sculpting session. Call {@link initTuft} first.
 * @module tuft
 */
export * from './tuft.js';
export * from './session.js';
export * from './workbench.js';
export * from './compare.js';
