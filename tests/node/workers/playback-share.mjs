// One worker of a pool in Node: its own wasm instance plays part `share` of a post-simulation
// playback of the demo with every style guide sculpted, and sends its layers' styled frames.
import { parentPort, workerData } from 'node:worker_threads';
import { Groom } from '../helpers.mjs';
import { playShare } from './playback-part.mjs';

const { size, frames, share } = workerData;
const groom = Groom.demo({ size });
parentPort.postMessage(playShare(groom, frames, share));
groom.dispose();
