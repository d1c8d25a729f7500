// Loads the built TypeScript facade (build/lib) with the wasm core, once.
import { initTuftNode } from '../../build/lib/core/node.js';
export * from '../../build/lib/core/node.js';
await initTuftNode();
