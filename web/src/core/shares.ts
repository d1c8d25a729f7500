/**
 * Whole-groom work split by layer between the workers of a pool, and the
 * parts joined back. Plain TypeScript with no wasm: the UI thread joins what
 * the workers send. Layers are independent, so a layer's data is the same
 * bits whichever worker made it; joining only lays the ranges in layer order.
 */
import type { RenderHairArrays } from './types.js';

/** Part `index` of `of` of some whole-groom work (each worker of a pool computes the same assignment of layers). */
export interface Share {
  index: number;
  of: number;
}

/**
 * The render hairs of every layer from parts made with {@link Groom.renderHairs}'s `share`
 * (any order): each layer's range from the part where it is not empty. Throws where the parts
 * disagree on the layers or two of them hold the same layer.
 */
export function joinRenderHairs(parts: RenderHairArrays[]): RenderHairArrays {
  if (parts.length === 0) throw new Error('no render-hair parts to join');
  if (parts.length === 1) return parts[0];
  const layers = parts[0].layerStart.length - 1;
  if (parts.some((p) => p.layerStart.length !== layers + 1)) throw new Error('render-hair parts of different grooms (their layer counts differ)');
  const len = (p: RenderHairArrays, l: number) => p.layerStart[l + 1] - p.layerStart[l];
  const from: (RenderHairArrays | null)[] = [];
  let total = 0;
  for (let l = 0; l < layers; l++) {
    const owners = parts.filter((p) => len(p, l) > 0);
    if (owners.length > 1) throw new Error(`render-hair layer ${l} is in ${owners.length} parts`);
    from.push(owners[0] ?? null);
    total += owners.length ? len(owners[0], l) : 0;
  }
  // Guides per hair: 24 bytes = triangle 4 + uv 4 + k × (u16 guide + unorm16 weight).
  const k = (parts[0].bytesPerHair - 8) / 4;
  const out: RenderHairArrays = {
    count: total,
    bytesPerHair: parts[0].bytesPerHair,
    maxTurnDeg: parts[0].maxTurnDeg,
    dropped: parts.reduce((n, p) => n + p.dropped, 0),
    layerStart: new Uint32Array(layers + 1),
    triangle: new Uint32Array(total),
    uv: new Uint16Array(2 * total),
    guides: new Uint16Array(k * total),
    weights: new Uint16Array(k * total),
  };
  let at = 0;
  for (let l = 0; l < layers; l++) {
    const p = from[l];
    if (p) {
      const [a, b] = [p.layerStart[l], p.layerStart[l + 1]];
      out.triangle.set(p.triangle.subarray(a, b), at);
      out.uv.set(p.uv.subarray(2 * a, 2 * b), 2 * at);
      out.guides.set(p.guides.subarray(k * a, k * b), k * at);
      out.weights.set(p.weights.subarray(k * a, k * b), k * at);
      at += b - a;
    }
    out.layerStart[l + 1] = at;
  }
  return out;
}
