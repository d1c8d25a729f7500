// A worker of bench/style-mover.mjs's pool: its own wasm instance holds the demo and makes the
// part of the mover's set-up (the surface weights of its layers) each message asks for, or with
// `regenerate`, its part of a regenerate (the style guides k-means picks on its layers, and their
// weights).
import { parentPort, workerData } from 'node:worker_threads';
import { Groom } from '../../tests/node/helpers.mjs';

const groom = Groom.demo({ size: workerData.size });
parentPort.postMessage({ ready: true });
parentPort.on('message', ({ styleGuides, share, regenerate }) => {
  if (regenerate) {
    // Each run solves, as a regenerate to a new choice does (not from the memo of the run before).
    groom.clearWeightsMemo();
    const r = groom.regenerateShare(regenerate.percent, regenerate.seed, share);
    parentPort.postMessage(r, [...r.styleGuides.map((x) => x.sources.buffer), ...buffers(r.weights)]);
    return;
  }
  styleGuides.forEach((s, l) => groom.setStyleGuides(l, s));
  const w = groom.moverWeights(share);
  parentPort.postMessage(w, buffers(w));
});

function buffers(w) {
  return w.flatMap((x) => [x.style, x.offsets, x.indices, x.real, x.complex, x.identity, x.report].map((a) => a.buffer));
}
