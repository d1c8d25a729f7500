// Loads the built TypeScript facade (build/lib) with the wasm core, once.
import { Worker } from 'node:worker_threads';
import { initTuftNode } from '../../build/lib/core/node.js';
export * from '../../build/lib/core/node.js';
await initTuftNode();

/** OpenGL perspective × right-handed look-at, column-major (as three.js makes them). */
export function lookAt(eye, target, fovY, aspect, near, far) {
  const f = 1 / Math.tan(fovY / 2);
  const sub = (a, b) => a.map((v, i) => v - b[i]);
  const norm = (a) => a.map((v) => v / Math.hypot(...a));
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const fw = norm(sub(target, eye));
  const s = norm(cross(fw, [0, 1, 0]));
  const u = cross(s, fw);
  const view = [s[0], u[0], -fw[0], 0, s[1], u[1], -fw[1], 0, s[2], u[2], -fw[2], 0, -dot(s, eye), -dot(u, eye), dot(fw, eye), 1];
  const proj = [f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) / (near - far), -1, 0, 0, (2 * far * near) / (near - far), 0];
  const m = new Array(16).fill(0);
  for (let col = 0; col < 4; col++) for (let row = 0; row < 4; row++) for (let k = 0; k < 4; k++) m[col * 4 + row] += proj[k * 4 + row] * view[col * 4 + k];
  return m;
}

/** A three.js-style camera: perspective × view, column-major, looking at (0, 0.65, 0) from the front. */
export function frontView(width = 800, height = 600, eye = [0, 0.65, 2.2]) {
  const f = 1 / Math.tan((35 * Math.PI) / 360);
  const [n, fa] = [0.01, 100];
  const a = width / height;
  // proj · translate(−eye), column-major.
  const p = [f / a, 0, 0, 0, 0, f, 0, 0, 0, 0, (fa + n) / (n - fa), -1, 0, 0, (2 * fa * n) / (n - fa), 0];
  const t = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -eye[0], -eye[1], -eye[2], 1];
  const m = new Array(16).fill(0);
  for (let c = 0; c < 4; c++) for (let r = 0; r < 4; r++) for (let k = 0; k < 4; k++) m[c * 4 + r] += p[k * 4 + r] * t[c * 4 + k];
  return { viewProj: m, width, height };
}

/** Every layer's style guides, as a brush targets them. */
export const allStyle = (s) => s.groom.layers.map((_, layer) => ({ layer, sources: s.styleSources(layer) }));

/** One undoable comb stroke of six steps from (x, y) by (dx, dy) a step, seen from the front. */
export function comb(s, x, y, dx, dy) {
  s.beginStroke('comb');
  for (let i = 0; i < 6; i++) s.strokeStep(allStyle(s), { kind: 'comb', center: [x + dx * i, y + dy * i], delta: [dx, dy], radius: 150, strength: 0.8 }, frontView());
  s.endStroke();
}

/** Every layer's style-guide sculpts. */
export const style = (s) => s.groom.layers.map((_, l) => s.stylePoints(l));

/** The largest coordinate difference between two lists of arrays. */
export const maxDiff = (a, b) => a.reduce((m, x, i) => Math.max(m, ...x.map((v, k) => Math.abs(v - b[i][k]))), 0);

/**
 * The first message of `tests/node/workers/<script>` run in a worker thread (its own wasm instance,
 * as a worker of the app's pool) with `workerData`; the thread is stopped after it.
 */
export function inOtherInstance(script, workerData) {
  return new Promise((resolve, reject) => {
    const w = new Worker(new URL(`./workers/${script}`, import.meta.url), { workerData });
    w.once('message', (m) => (resolve(m), w.terminate()));
    w.once('error', reject);
  });
}
