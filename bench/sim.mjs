// node bench/sim.mjs [--size 1] [--steps 120] — one strand-simulation step of
// every sim guide of the demo in the wasm build (Node), during the head shake
// at 60 steps per second with the head and body colliders.
import { Groom } from '../tests/node/helpers.mjs';
import { arg, median, report } from './util.mjs';

const size = Number(arg('size', '1'));
const steps = Number(arg('steps', '120'));
const groom = Groom.demo({ size });
const sim = groom.simulation();
const points = [...sim.layers].reduce((s, l) => s + groom.layers[l].points, 0);
const times = [];
for (let f = 0; f < steps; f++) {
  const t0 = performance.now();
  sim.step('shake', (f / 60) % 2, 1 / 60);
  times.push(performance.now() - t0);
}
const stepMs = +median(times.slice(10)).toFixed(2);
await report({ step_ms: stepMs }, () =>
  console.log(
    JSON.stringify({
      size,
      simGuides: groom.simGuideCount,
      points,
      steps,
      medianStepMs: stepMs,
      maxLengthError: sim.maxLengthError(),
    }),
  ),
);
sim.dispose();
groom.dispose();
