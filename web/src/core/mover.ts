/** The hair style mover (`StyleMover`) and the brushes' parameters. */
import { WasmStyleMover } from './pkg/tuft_wasm.js';
import type { MoverWeights } from './types.js';
import { takeWeights } from './weights.js';
import type { GroomHandle } from './wasm.js';

/** Carries sculpts of style guides to the sim guides. Call `dispose()` when done. */
export class StyleMover {
  #inner: WasmStyleMover | null;

  /** @internal Made by the core (Groom.styleMover, GroomDocument.read), not by hand. */
  constructor(inner: WasmStyleMover) {
    this.#inner = inner;
  }

  /** @internal The wasm handle (for Groom.setLayerStyleGuides). */
  get wasm(): WasmStyleMover {
    return this.#m;
  }

  get #m(): WasmStyleMover {
    if (!this.#inner) throw new Error('tuft: this style mover has been disposed');
    return this.#inner;
  }

  /**
   * Builds the scalp's floor now (idle work after load). The mover builds it
   * the first time a brush or a sculpt needs it, and shares it with every
   * other mover of the same groom, so this only moves when it is paid for.
   */
  prepareFloor(): void {
    this.#m.prepareFloor();
  }

  /**
   * The surface weights of every layer this mover set up (none for a kernel baseline): what
   * {@link Groom.styleMover} takes as `weights` in another worker holding the same groom and style
   * guides, which then solves nothing (the same bits).
   */
  surfaceWeights(): MoverWeights[] {
    return takeWeights(this.#m.surfaceWeights());
  }

  styleCount(layer: number): number {
    return this.#m.styleCount(layer);
  }
  /** Rest points (xyz) of style guide `g` of `layer`. */
  styleRest(layer: number, g: number): Float32Array {
    return this.#m.styleRest(layer, g);
  }
  /** Sets the sculpted points of a style guide; returns the sim guides whose result changes. */
  setSculpt(layer: number, g: number, points: Float32Array): Uint32Array {
    return this.#m.setSculpt(layer, g, points);
  }
  /** Sets several sculpts at once (points concatenated); each affected sim guide is refreshed once. */
  setSculpts(layer: number, guides: Uint32Array, points: Float32Array): Uint32Array {
    return this.#m.setSculpts(layer, guides, points);
  }
  /**
   * {@link setSculpts} for a step of a stroke still being dragged: the sim guides get only these
   * style guides' change (cheaper; equal to a full refresh up to rounding) until {@link settle}.
   */
  dragSculpts(layer: number, guides: Uint32Array, points: Float32Array): Uint32Array {
    return this.#m.dragSculpts(layer, guides, points);
  }
  /**
   * Ends a dragged stroke on `layer` (brush steps with `drag`, {@link dragSculpts}): the sim guides
   * it left off the exact interpolation are refreshed, the bits of a full update; those that changed
   * by it are moved again and returned (empty when none did).
   */
  settle(layer: number): Uint32Array {
    return this.#m.settle(layer);
  }
  /**
   * Sculpts every style guide of `layer` as `points` (a moved result in the
   * layer's curve layout, e.g. another mover's) has its source sim guide;
   * returns the sim guides changed. Carries a sculpt to new style guides.
   */
  sculptFrom(layer: number, points: Float32Array): Uint32Array {
    return this.#m.sculptFrom(layer, points);
  }
  /** Moves every sim guide of `layer`; returns their points (xyz, the layer's curve layout). */
  apply(layer: number): Float32Array {
    return this.#m.apply(layer);
  }
  /** Back to the rest pose after a playback (every layer moved again). */
  atRest(groom: GroomHandle): void {
    this.#m.atRest(groom.wasm);
  }
  /** Moves only `rows` of `layer` (for a brush step); read the result with `moved`. */
  applyRows(layer: number, rows: Uint32Array): void {
    this.#m.applyRows(layer, rows);
  }
  moved(layer: number): Float32Array {
    return this.#m.moved(layer);
  }
  resetSculpt(layer: number): void {
    this.#m.resetSculpt(layer);
  }
  /** Sim-guide index of each style guide of `layer`. */
  styleSources(layer: number): Uint32Array {
    return this.#m.styleSources(layer);
  }
  pointsPerStyleGuide(layer: number): number {
    return this.#m.pointsPerStyleGuide(layer);
  }
  /** Current sculpts of style guides `guides` of `layer` (xyz, concatenated). */
  sculpts(layer: number, guides: Uint32Array): Float32Array {
    return this.#m.sculpts(layer, guides);
  }
  /** Last moved points of sim guides `rows` of `layer`, concatenated. */
  movedRows(layer: number, rows: Uint32Array): Float32Array {
    return this.#m.movedRows(layer, rows);
  }
  dispose(): void {
    this.#inner?.free();
    this.#inner = null;
  }
}
