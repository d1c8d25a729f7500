// The mover's benchmark cases, shared by bench/style-mover.mjs and bench/ab.mjs.

/** Curve `p` (xyz) turned by `a` radians about the y axis through its first point. */
export function rotY(p, a) {
  const out = new Float32Array(p.length);
  const c = Math.cos(a);
  const s = Math.sin(a);
  for (let i = 0; i < p.length; i += 3) {
    const x = p[i] - p[0];
    const z = p[i + 2] - p[2];
    out[i] = p[0] + c * x + s * z;
    out[i + 1] = p[i + 1];
    out[i + 2] = p[2] - s * x + c * z;
  }
  return out;
}

/** The brush step's style guides: the 30 of the back layer nearest its first (`rests[l][g]`: rest curves). */
export function brushed(groom, rests) {
  const back = groom.layers.findIndex((l) => l.name === 'back');
  const c = rests[back][0];
  const near = rests[back]
    .map((p, g) => [(p[0] - c[0]) ** 2 + (p[1] - c[1]) ** 2 + (p[2] - c[2]) ** 2, g])
    .sort((a, b) => a[0] - b[0])
    .slice(0, 30)
    .map((x) => x[1]);
  return { back, near };
}

/** Every style guide of every layer turned by `a` (`setSculpts`), as the full update's case. */
export function turnEvery(mover, rests, a) {
  rests.forEach((r, l) => {
    const n = r.length;
    if (n === 0) return;
    const per = r[0].length;
    const pts = new Float32Array(n * per);
    for (let g = 0; g < n; g++) pts.set(rotY(r[g], a), g * per);
    mover.setSculpts(l, Uint32Array.from({ length: n }, (_, g) => g), pts);
  });
}
