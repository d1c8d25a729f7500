/** The curve under the cursor, picked by the core (`PickScene`). */
import { WasmPickRequest, WasmPickScene, type WasmPickReply } from './pkg/tuft_wasm.js';
import { wasmView } from './wasm.js';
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
    const v = wasmView(view);
    const q = new WasmPickRequest(req.x, req.y);
    let r: WasmPickReply | undefined;
    try {
      q.radius = req.radius ?? 8;
      q.scalpOccludes = req.scalpOccludes ?? true;
      q.pointsPerHair = req.pointsPerHair ?? 16;
      req.pickable.forEach((p, l) => q.setPickable(l, !!p.renderHairs, !!p.simGuides, !!p.styleGuides));
      q.setHairsDrawn(Uint32Array.from(req.hairsDrawn));
      r = scan ? this.#s.pickScan(v, q) : this.#s.pick(v, q);
      const stats: PickStats = { segments: r.segments, hairChunks: r.hairChunks, candidates: r.candidates, rays: r.rays, searchedRadius: r.searchedRadius };
      const hit = r.hit ? { kind: CURVE_KINDS[r.kind], layer: r.layer, index: r.index, distance: r.distance, depth: r.depth } : null;
      return { hit, stats };
    } finally {
      v.free();
      q.free();
      r?.free();
    }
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
