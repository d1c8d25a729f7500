// A worker of bench/render-hairs.mjs's pool: its own wasm instance holds the demo and binds
// the part of its render hairs each message asks for.
import { parentPort, workerData } from 'node:worker_threads';
import { Groom } from '../../tests/node/helpers.mjs';

const groom = Groom.demo({ size: workerData.size });
parentPort.postMessage({ ready: true });
parentPort.on('message', ({ count, seed, share }) => {
  const t = performance.now();
  const r = groom.renderHairs(count, seed, undefined, share);
  parentPort.postMessage({ hairs: r, ms: performance.now() - t }, [r.layerStart, r.triangle, r.uv, r.guides, r.weights].map((a) => a.buffer));
});
