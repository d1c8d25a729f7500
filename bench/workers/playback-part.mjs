// A worker of bench/post-sim.mjs's pool: its own wasm instance holds the demo with every style
// guide sculpted (post-simulation) and plays its part of the head turn: each message names a
// frame, and the reply holds its layers' styled points there.
import { parentPort, workerData } from 'node:worker_threads';
import { Groom } from '../../tests/node/helpers.mjs';
import { sculptedPart } from '../post-sim-part.mjs';

const groom = Groom.demo({ size: workerData.size });
const part = sculptedPart(groom, workerData);
parentPort.postMessage({ ready: true });
parentPort.on('message', ({ frame }) => {
  const out = part.frame(frame);
  parentPort.postMessage(out, out.map((x) => x.points.buffer));
});
