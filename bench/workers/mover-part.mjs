// A worker of bench/style-mover.mjs's pool: its own wasm instance holds the demo and makes the
// part of the mover's set-up (the surface weights of its layers) each message asks for.
import { parentPort, workerData } from 'node:worker_threads';
import { Groom } from '../../tests/node/helpers.mjs';

const groom = Groom.demo({ size: workerData.size });
parentPort.postMessage({ ready: true });
parentPort.on('message', ({ styleGuides, share }) => {
  styleGuides.forEach((s, l) => groom.setStyleGuides(l, s));
  const w = groom.moverWeights(share);
  parentPort.postMessage(w, w.flatMap((x) => [x.style, x.offsets, x.indices, x.real, x.complex, x.identity, x.report].map((a) => a.buffer)));
});
