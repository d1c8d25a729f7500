// Writes a fur groom of the size issue 18 names, for the benchmarks that take `--groom FILE`:
// one layer of 48,000 strands (8 segments each) on a 40,000-triangle body (an ellipsoid with a
// wobble, as a lat-long mesh), as Cem Yuksel's .hair plus its scalp as .obj. Deterministic.
//   node bench/fur-groom.mjs [--strands 48000] [--out test-results/fur]
//   → OUT/fur.hair, OUT/body.obj
import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { arg } from './util.mjs';

const strands = arg('strands', 48000);
const outIdx = process.argv.indexOf('--out');
const out = outIdx > 0 ? process.argv[outIdx + 1] : 'test-results/fur';
// 200 × 101 quads, two triangles each, less the 400 that collapse at the poles: 40,000 triangles
// (the poles' repeated vertices and collapsed faces are left in, as exporters leave them).
const [cols, rows] = [200, 102];
const segments = 8;

/** A point of the body at longitude u, latitude v (both in [0, 1]). */
function body(u, v) {
  const th = u * 2 * Math.PI;
  const ph = v * Math.PI;
  const r = 1 + 0.06 * Math.sin(5 * th) * Math.sin(3 * ph);
  return [0.6 * r * Math.sin(ph) * Math.cos(th), 0.35 * r * Math.cos(ph), 0.35 * r * Math.sin(ph) * Math.sin(th)];
}

// The body: a lat-long grid of vertices (poles repeated per column keep the faces simple).
const positions = [];
for (let j = 0; j < rows; j++) for (let i = 0; i < cols; i++) positions.push(body(i / cols, j / (rows - 1)));
const tris = [];
for (let j = 0; j + 1 < rows; j++)
  for (let i = 0; i < cols; i++) {
    const a = j * cols + i;
    const b = j * cols + ((i + 1) % cols);
    const c = (j + 1) * cols + i;
    const d = (j + 1) * cols + ((i + 1) % cols);
    tris.push([a, c, d], [a, d, b]);
  }

const sub = (p, q) => [p[0] - q[0], p[1] - q[1], p[2] - q[2]];
const cross = (p, q) => [p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]];
const norm = (p) => {
  const l = Math.hypot(...p) || 1;
  return p.map((x) => x / l);
};
// Roots uniform by area on the triangles (a cumulative table and a fixed LCG).
const areas = tris.map(([a, b, c]) => Math.hypot(...cross(sub(positions[b], positions[a]), sub(positions[c], positions[a]))));
const cum = [];
areas.reduce((s, x, i) => (cum[i] = s + x), 0);
let state = 12345;
const rand = () => {
  state = (Math.imul(state, 1664525) + 1013904223) >>> 0;
  return state / 2 ** 32;
};
const points = new Float32Array(strands * (segments + 1) * 3);
let w = 0;
for (let s = 0; s < strands; s++) {
  const r = rand() * cum[cum.length - 1];
  let lo = 0;
  let hi = cum.length - 1;
  while (lo < hi) {
    const m = (lo + hi) >> 1;
    if (cum[m] < r) lo = m + 1;
    else hi = m;
  }
  const [a, b, c] = tris[lo].map((k) => positions[k]);
  let [x, y] = [rand(), rand()];
  if (x + y > 1) [x, y] = [1 - x, 1 - y];
  const root = [0, 1, 2].map((d) => a[d] + x * (b[d] - a[d]) + y * (c[d] - a[d]));
  // Outward (the body's faces are wound inward-facing for this winding: take the side away from the centre).
  let n = norm(cross(sub(b, a), sub(c, a)));
  if (n[0] * root[0] + n[1] * root[1] + n[2] * root[2] < 0) n = n.map((v) => -v);
  // Fur lies down towards the tail (−x) and curls a little.
  const len = 0.05 + 0.02 * rand();
  const lie = norm([n[0] - 0.8, n[1] - 0.2, n[2]]);
  for (let k = 0; k <= segments; k++) {
    const t = k / segments;
    const bend = norm([n[0] * (1 - t) + lie[0] * t, n[1] * (1 - t) + lie[1] * t, n[2] * (1 - t) + lie[2] * t]);
    for (let d = 0; d < 3; d++) points[w++] = root[d] + bend[d] * len * t;
  }
}

const header = Buffer.alloc(128);
header.write('HAIR', 0, 'latin1');
header.writeUInt32LE(strands, 4);
header.writeUInt32LE(strands * (segments + 1), 8);
header.writeUInt32LE(2, 12); // points only: every strand has the default segment count
header.writeUInt32LE(segments, 16);
header.writeFloatLE(1, 20);
header.writeFloatLE(0, 24);
header.write('Tuft bench fur: 48,000 strands on a 40,000-triangle body', 40, 'latin1');
mkdirSync(out, { recursive: true });
writeFileSync(join(out, 'fur.hair'), Buffer.concat([header, Buffer.from(points.buffer)]));
const obj = [...positions.map((p) => `v ${p.map((x) => x.toFixed(6)).join(' ')}`), ...tris.map((t) => `f ${t.map((k) => k + 1).join(' ')}`)].join('\n');
writeFileSync(join(out, 'body.obj'), `${obj}\n`);
console.error(`bench: wrote ${join(out, 'fur.hair')} (${strands.toLocaleString()} strands) and ${join(out, 'body.obj')} (${(tris.length - 2 * cols).toLocaleString()} triangles)`);
