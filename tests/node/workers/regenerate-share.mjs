// One worker of a pool in Node: its own wasm instance makes part `share` of a regenerate on the demo.
import { parentPort, workerData } from 'node:worker_threads';
import { Groom } from '../helpers.mjs';

const { size, percent, seed, share } = workerData;
const groom = Groom.demo({ size });
parentPort.postMessage(groom.regenerateShare(percent, seed, share));
groom.dispose();
