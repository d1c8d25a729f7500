// Loads the built TypeScript facade (build/lib) with the wasm core, once.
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
