/** The curve under the cursor, picked by the core (`PickScene`). */
import { WasmPickScene } from './pkg/tuft_wasm.js';
import { CURVE_KINDS, type PickRequest, type PickResult, type PickStats, type PickView } from './types.js';

/** The groom as drawn, for CPU picking (BVHs refitted after edits; see the core's `pick` module). */
export class PickScene {
  #inner: WasmPickScene | null;

  /** @internal Made by {@link Groom.pickScene}. */
  constructor(inner: WasmPickScene) {
    this.#inner = inner;
  }

  get #s(): WasmPickScene {
    if (!this.#inner) throw new Error('tuft: this pick scene has been disposed');
    return this.#inner;
  }

  /** Every sim-guide point of a layer, as drawn. */
  setPoints(layer: number, points: Float32Array): void {
    this.#s.setPoints(layer, points);
  }
  /** Some sim guides of a layer: their rows and points (concatenated). */
  setRows(layer: number, rows: Uint32Array, points: Float32Array): void {
    this.#s.setRows(layer, rows, points);
  }
  /** Root normals of a layer's sim guides, as the render-hair shader reads them. */
  setRootNormals(layer: number, normals: Float32Array): void {
    this.#s.setRootNormals(layer, normals);
  }
  /** A layer's style guides as drawn: `count` curves, points in list order. */
  setStyle(layer: number, count: number, points: Float32Array): void {
    this.#s.setStyle(layer, count, points);
  }
  /** The scalp as drawn: positions and vertex normals. */
  setScalp(positions: Float32Array, normals: Float32Array): void {
    this.#s.setScalp(positions, normals);
  }

  /** Refits every BVH now (render hairs of `pointsPerHair` points), so the next pick pays no refit. */
  prepare(pointsPerHair = 16): void {
    this.#s.prepare(pointsPerHair);
  }

  #run(scan: boolean, view: PickView, req: PickRequest): { hit: PickResult | null; stats: PickStats } {
    const flags = new Uint8Array(req.pickable.length * 3);
    req.pickable.forEach((p, l) => CURVE_KINDS.forEach((k, i) => (flags[3 * l + i] = p[k] ? 1 : 0)));
    const args = [Float32Array.from(view.viewProj), view.width, view.height, req.x, req.y, req.radius ?? 8, req.scalpOccludes ?? true, flags, Uint32Array.from(req.hairsDrawn), req.pointsPerHair ?? 16] as const;
    const r = scan ? this.#s.pickScan(...args) : this.#s.pick(...args);
    const stats: PickStats = { segments: r[5], hairChunks: r[6], candidates: r[7], rays: r[8], searchedRadius: r[9] === 1 };
    const hit = r[0] < 0 ? null : { kind: CURVE_KINDS[r[0]], layer: r[1], index: r[2], distance: r[3], depth: r[4] };
    return { hit, stats };
  }

  /**
   * The curve under the cursor: the front-most pickable curve covering the
   * cursor's pixel, else the nearest within the radius; what the scalp
   * hides does not count.
   */
  pick(view: PickView, req: PickRequest): { hit: PickResult | null; stats: PickStats } {
    return this.#run(false, view, req);
  }
  /** The same pick by a scan of every drawn segment (the reference, for tests and benchmarks). */
  pickScan(view: PickView, req: PickRequest): { hit: PickResult | null; stats: PickStats } {
    return this.#run(true, view, req);
  }
  dispose(): void {
    this.#inner?.free();
    this.#inner = null;
  }
}
