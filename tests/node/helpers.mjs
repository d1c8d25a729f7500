// Loads the built TypeScript facade (build/lib) with the wasm core, once.
import { initTuftNode } from '../../build/lib/node.js';
export * from '../../build/lib/node.js';
await initTuftNode();
