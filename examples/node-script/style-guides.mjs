// node style-guides.mjs GROOM [--scalp MESH] [--percent P] [-o OUT.usda]
//
// A pipeline step with Tuft's library: read a groom, pick style guides by
// k-means on the roots, sculpt them (here: lift every style guide's tip
// a little towards its root normal, like a puff), carry the sculpt to the
// sim guides with the hair style mover, and write USD. Prints one JSON
// line with what it did.
import { readFileSync, writeFileSync } from 'node:fs';
import { basename } from 'node:path';
import { parseArgs } from 'node:util';
import { initTuft, Groom, GroomDocument } from 'tuft';

const { values, positionals } = parseArgs({
  allowPositionals: true,
  options: { scalp: { type: 'string' }, percent: { type: 'string', default: '5' }, output: { type: 'string', short: 'o' } },
});
if (positionals.length !== 1) {
  console.error('usage: node style-guides.mjs GROOM [--scalp MESH] [--percent P] [-o OUT.usda]');
  process.exit(2);
}
const [file] = positionals;

await initTuft();
const doc = GroomDocument.read(readFileSync(file), basename(file));
if (values.scalp) doc.setScalp(readFileSync(values.scalp), basename(values.scalp));
const { groom, warnings } = Groom.fromDocument(doc);

const picked = groom.selectStyleGuides(Number(values.percent), 1);
const mover = groom.styleMover({ method: 'mover', mode: 'pre' });
const report = { file: basename(file), warnings, layers: [] };
groom.layers.forEach((layer, l) => {
  if (layer.role !== 'sim') return;
  const n = mover.styleCount(l);
  const per = mover.pointsPerStyleGuide(l);
  const guides = Uint32Array.from({ length: n }, (_, g) => g);
  const sculpt = new Float32Array(n * per * 3);
  for (let g = 0; g < n; g++) {
    const rest = mover.styleRest(l, g);
    // Bend the strand upward, more towards the tip (0 at the root, 2 cm at the tip).
    for (let i = 0; i < per; i++) {
      const t = i / (per - 1);
      sculpt.set([rest[3 * i], rest[3 * i + 1] + 0.02 * t * t, rest[3 * i + 2]], 3 * (g * per + i));
    }
  }
  mover.setSculpts(l, guides, sculpt);
  const moved = mover.apply(l);
  const rest = groom.curves(l).points;
  let maxShift = 0;
  for (let i = 0; i < rest.length; i += 3)
    maxShift = Math.max(maxShift, Math.hypot(moved[i] - rest[i], moved[i + 1] - rest[i + 1], moved[i + 2] - rest[i + 2]));
  report.layers.push({ name: layer.name, simGuides: layer.curves, styleGuides: picked[l].length, maxShift });
});

if (values.output) {
  const out = groom.toDocument(mover);
  writeFileSync(values.output, out.toUsd('usda'));
  report.output = values.output;
  out.dispose();
}
console.log(JSON.stringify(report));
mover.dispose();
groom.dispose();
doc.dispose();
