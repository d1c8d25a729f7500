// One worker of a pool in Node: its own wasm instance makes part `share` of a groom's mover set-up.
import { parentPort, workerData } from 'node:worker_threads';
import { Groom } from '../helpers.mjs';

const { size, seed, styleGuides, share } = workerData;
const groom = Groom.demo({ size, seed });
styleGuides.forEach((s, l) => groom.setStyleGuides(l, s));
const w = groom.moverWeights(share);
groom.dispose();
parentPort.postMessage(w);
