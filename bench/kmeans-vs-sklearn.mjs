// Benchmark: k-means for every sim layer of a groom (the full demo by default; same k per layer,
// n_init = 1, one thread), Tuft's wasm build against scikit-learn in the same run, their runs
// alternated round by round.
//   node bench/kmeans-vs-sklearn.mjs [--groom FILE [--scalp MESH]] [--percent P] [--runs 5] [--json]
//   (needs python3 with scikit-learn and threadpoolctl)
import { spawn } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import { basename, join } from 'node:path';
import { createInterface } from 'node:readline';
import { Groom, GroomDocument, kmeans } from '../tests/node/helpers.mjs';
import { arg, median, report } from './util.mjs';

const runs = arg('runs', 5);
const percent = arg('percent', 5);
const text = (k) => {
  const i = process.argv.indexOf(`--${k}`);
  return i > 0 ? process.argv[i + 1] : undefined;
};
const mean = (xs) => xs.reduce((a, b) => a + b, 0) / xs.length;
if (!(percent > 0 && percent <= 100)) {
  console.error(`bench: --percent ${text('percent')} is not a percentage in (0, 100]`);
  process.exit(2);
}

/** The groom to cluster: `--groom FILE` (with `--scalp MESH` when the file has none), else the full demo. */
function load() {
  const file = text('groom');
  if (!file) return { groom: Groom.demo({ size: 1 }), source: 'full demo' };
  const doc = GroomDocument.read(readFileSync(file), basename(file));
  try {
    const scalp = text('scalp');
    if (scalp) doc.setScalp(readFileSync(scalp), basename(scalp));
    const { groom, warnings } = Groom.fromDocument(doc);
    for (const w of warnings) console.error(`bench: ${w}`);
    return { groom, source: scalp ? `${basename(file)} + ${basename(scalp)}` : basename(file) };
  } finally {
    doc.dispose();
  }
}

const { groom, source } = load();
// Every sim layer's roots, as the style-guide selection clusters them.
const sets = groom.layers.flatMap((l, li) => {
  if (l.role !== 'sim' || l.curves === 0) return [];
  const c = groom.curves(li);
  const pts = new Float64Array(3 * l.curves);
  for (let r = 0; r < l.curves; r++) for (let d = 0; d < 3; d++) pts[3 * r + d] = c.points[3 * c.offsets[r] + d];
  return [{ name: l.name, k: Math.max(1, Math.round((percent / 100) * l.curves)), points: pts }];
});
groom.dispose();

const dir = mkdtempSync(join(os.tmpdir(), 'tuft-kmeans-'));
const file = join(dir, 'sets.json');
writeFileSync(file, JSON.stringify(sets.map((s) => ({ name: s.name, k: s.k, points: Array.from(s.points) }))));
const env = { ...process.env };
delete env.OPENBLAS_CORETYPE;
delete env.OPENBLAS_L2_SIZE;
// scikit-learn in one long-lived process, asked for one run at a time, so its
// runs and Tuft's alternate (the same seed, Tuft first on even rounds): on a
// machine whose speed drifts over minutes, both medians then sample the same
// minutes (run one after the other, the ratio went from 0.18 to 0.42 in an hour).
const py = spawn('python3', [new URL('./sklearn_kmeans.py', import.meta.url).pathname, file], { env, stdio: ['pipe', 'pipe', 'inherit'] });
py.on('error', () => {
  console.error('bench: python3 is needed for the reference (with scikit-learn and threadpoolctl)');
  process.exit(1);
});
const lines = createInterface({ input: py.stdout })[Symbol.asyncIterator]();
const answer = async () => {
  const { value, done } = await lines.next();
  if (done) {
    console.error('bench: scikit-learn is needed for the reference (pip install scikit-learn threadpoolctl)');
    process.exit(1);
  }
  return JSON.parse(value);
};
const { sklearn: sklearnVersion } = await answer();
const times = [];
const inertia = [];
const sk = { times_ms: [], inertia: [] };
const ourRun = (seed) => {
  const t = performance.now();
  let total = 0;
  for (const s of sets) total += kmeans(s.points, 3, s.k, seed).inertia;
  times.push(performance.now() - t);
  inertia.push(total);
};
const theirRun = async (seed) => {
  py.stdin.write(`${seed}\n`);
  const r = await answer();
  sk.times_ms.push(r.ms);
  sk.inertia.push(r.inertia);
};
for (let seed = 0; seed < runs; seed++) {
  if (seed % 2 === 0) {
    ourRun(seed);
    await theirRun(seed);
  } else {
    await theirRun(seed);
    ourRun(seed);
  }
}
py.stdin.end();
const ours = median(times);
const theirs = median(sk.times_ms);
await report({ tuft_ms: Math.round(ours * 10) / 10, sklearn_ms: Math.round(theirs * 10) / 10, ratio: +(ours / theirs).toFixed(3), inertia_ratio: +(mean(inertia) / mean(sk.inertia)).toFixed(4) }, () =>
  console.log(
  JSON.stringify(
    {
      machine: `${os.cpus()[0].model}, ${os.cpus().length} cores, Node ${process.version}`,
      groom: source,
      percent,
      layers: sets.length,
      points: sets.reduce((a, s) => a + s.points.length / 3, 0),
      k: sets.reduce((a, s) => a + s.k, 0),
      tuftWasmMs: Math.round(ours * 10) / 10,
      sklearnMs: Math.round(theirs * 10) / 10,
      sklearnVersion,
      timeRatio: +(ours / theirs).toFixed(3),
      targetTimeRatio: 0.2,
      inertiaRatio: +(mean(inertia) / mean(sk.inertia)).toFixed(4),
      targetInertiaRatio: 1.01,
    },
    null,
    2,
  ),
  ),
);
