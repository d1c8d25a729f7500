/** Blending emotes on style guides: the core's per-segment log-space blend (see `tuft_core::emote`). */
import { blendSculpts as wasmBlend, unblendSculpts as wasmUnblend } from './pkg/tuft_wasm.js';
import { requireReady } from './wasm.js';

/** One emote's part in a blend: its points for the style guides (laid out like the rest) and its weight. */
export interface SculptPart {
  points: Float32Array;
  weight: number;
}

function packed(rest: Float32Array, parts: SculptPart[]): { points: Float32Array; weights: Float64Array } {
  const points = new Float32Array(rest.length * parts.length);
  parts.forEach((p, k) => {
    if (p.points.length !== rest.length) throw new Error(`tuft: emote part ${k} has ${p.points.length} coordinates; the style guides have ${rest.length}`);
    points.set(p.points, k * rest.length);
  });
  return { points, weights: Float64Array.from(parts, (p) => p.weight) };
}

/**
 * The blend of `parts` on style guides whose rest points are `rest` (xyz, `pointsPerGuide` each):
 * per segment, rotations `exp(Σ wᵢ log Rᵢ)` and lengths `exp(Σ wᵢ ln sᵢ)`. Weight 0 leaves a guide
 * at rest and a single weight 1 gives that part's points, bit for bit.
 */
export function blendSculpts(rest: Float32Array, pointsPerGuide: number, parts: SculptPart[]): Float32Array {
  requireReady();
  const p = packed(rest, parts);
  return wasmBlend(rest, pointsPerGuide, p.points, p.weights);
}

/** The correction that, blended at weight 1 with `parts`, gives `target` (the inverse of `blendSculpts`). */
export function unblendSculpts(rest: Float32Array, pointsPerGuide: number, target: Float32Array, parts: SculptPart[]): Float32Array {
  requireReady();
  const p = packed(rest, parts);
  return wasmUnblend(rest, pointsPerGuide, target, p.points, p.weights);
}
