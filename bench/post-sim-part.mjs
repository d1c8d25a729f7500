// One part of a post-simulation playback shared by a pool (bench/post-sim.mjs --workers): the
// demo's style guides at 5 %, every style guide sculpted (the worst case), the part's playback.

/** Style guide `g` of layer `l` of mover `m` sculpted: its tip raised 2 cm, its root kept. */
export function lift(m, l, g) {
  const r = m.styleRest(l, g);
  const n = r.length / 3;
  m.setSculpt(l, g, r.map((v, i) => (i % 3 === 1 ? v + (0.02 * Math.floor(i / 3)) / n : v)));
}

/** Every style guide lifted, as post-sim.mjs's whole-groom sculpt. */
export function sculptEvery(m, groom) {
  groom.layers.forEach((_, l) => {
    for (let g = 0; g < m.styleCount(l); g++) lift(m, l, g);
  });
}

/** Part `share` of the head turn (`frames` frames) on `groom`; `frame(f)` plays and styles frame `f`: its layers' points. */
export function sculptedPart(groom, { frames, share }) {
  groom.selectStyleGuides(5, 1);
  const m = groom.styleMover({ mode: 'post' });
  sculptEvery(m, groom);
  const pb = groom.playback({ motion: 'head-turn', fps: 24, frames, share });
  const layers = pb.layers;
  return {
    layers,
    frame: (f) => {
      pb.seek(f);
      pb.applyTo(m);
      return layers.map((layer) => ({ layer, points: m.moved(layer) }));
    },
    dispose: () => (pb.dispose(), m.dispose()),
  };
}
