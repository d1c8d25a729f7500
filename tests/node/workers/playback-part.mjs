// What a pool worker of a shared post-simulation playback does (tests/node/workers/playback-share.mjs
// in another instance, the test itself for part 0): the demo's style guides at 10 %, every style
// guide sculpted (its tip raised), the frames played, and the layers this part plays sent back.

/** Part `share` of the head-turn playback of `groom`, styled at each of `frames`: `{ layers, styled }` (`styled[f][layer]`: bytes). */
export function playShare(groom, frames, share) {
  groom.selectStyleGuides(10, 1);
  const m = groom.styleMover({ mode: 'post' });
  groom.layers.forEach((_, l) => {
    for (let g = 0; g < m.styleCount(l); g++) {
      const r = m.styleRest(l, g);
      const n = r.length / 3;
      m.setSculpt(l, g, r.map((v, i) => (i % 3 === 1 ? v + (0.02 * Math.floor(i / 3)) / n : v)));
    }
  });
  const pb = groom.playback({ motion: 'head-turn', fps: 24, frames: 16, share });
  const layers = pb.layers;
  const styled = frames.map((f) => {
    pb.seek(f);
    pb.applyTo(m);
    return Object.fromEntries(layers.map((l) => [l, new Uint8Array(m.moved(l).slice().buffer)]));
  });
  pb.dispose();
  m.dispose();
  return { layers, styled };
}
