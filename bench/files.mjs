// Benchmark (wasm build in Node, one thread): writing and reading the full
// demo groom (12,000 sim guides × 32 points + 5 % style guides + a
// 19,570-vertex scalp) as USD, against Pixar's usd-core reading the same
// file in the same run (stage open + every points array).
//   node bench/files.mjs [--runs 5]
import os from 'node:os';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { Groom, GroomDocument } from '../tests/node/helpers.mjs';
import { arg, median, time } from './util.mjs';

const runs = arg('runs', 5);

const groom = Groom.demo({ size: 1 });
groom.selectStyleGuides(5, 1);
const doc = groom.toDocument();
const write = [];
const read = [];
let bytes;
for (let r = 0; r < runs; r++) {
  const [tw, b] = time(() => doc.toUsd('usda'));
  bytes = b;
  write.push(tw);
  const [tr, d] = time(() => GroomDocument.read(bytes, 'demo.usda'));
  read.push(tr);
  d.dispose();
}
const dir = mkdtempSync(join(tmpdir(), 'tuft-bench-'));
const file = join(dir, 'demo.usda');
writeFileSync(file, bytes);
const pxr = JSON.parse(
  execFileSync('python3', ['-c', `
import json, sys, time
from pxr import Usd, UsdGeom
ts = []
for _ in range(${runs}):
    t = time.perf_counter()
    stage = Usd.Stage.Open(sys.argv[1], Usd.Stage.LoadAll)
    n = 0
    for p in stage.Traverse():
        if p.IsA(UsdGeom.PointBased):
            n += len(UsdGeom.PointBased(p).GetPointsAttr().Get())
    ts.append((time.perf_counter() - t) * 1000)
    del stage
print(json.dumps({"ms": sorted(ts)[len(ts) // 2], "points": n}))
`, file], { encoding: 'utf8' }),
);
const info = GroomDocument.read(bytes, 'demo.usda').info();
const points = info.layers.reduce((s, l) => s + l.points, 0) + (info.scalp?.vertices ?? 0);
console.log(`machine: ${os.cpus()[0].model}, ${os.cpus().length} cores, Node ${process.version}`);
console.log(`file: ${(bytes.length / 1e6).toFixed(1)} MB usda, ${info.layers.length} layers, ${points} points (usd-core counts ${pxr.points})`);
console.log(`write usda (wasm): median ${median(write).toFixed(0)} ms over ${runs} runs`);
console.log(`read usda (wasm): median ${median(read).toFixed(0)} ms`);
console.log(`read usda (usd-core, same file, same run): median ${pxr.ms.toFixed(0)} ms`);
console.log(`ratio read wasm / usd-core: ${(median(read) / pxr.ms).toFixed(2)}`);
