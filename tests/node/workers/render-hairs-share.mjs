// One worker of a pool in Node: its own wasm instance makes part `share` of a groom's render hairs.
import { parentPort, workerData } from 'node:worker_threads';
import { readFileSync } from 'node:fs';
import { Groom, GroomDocument } from '../helpers.mjs';

const { source, count, seed, share } = workerData;
let groom;
if (source.kind === 'demo') groom = Groom.demo({ size: source.size, seed: source.seed });
else {
  const doc = GroomDocument.read(readFileSync(source.groom), source.groom.split('/').at(-1));
  doc.setScalp(readFileSync(source.scalp), source.scalp.split('/').at(-1));
  groom = Groom.fromDocument(doc).groom;
  doc.dispose();
}
const r = groom.renderHairs(count, seed, undefined, share);
groom.dispose();
parentPort.postMessage(r);
