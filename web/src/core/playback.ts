/** Simulation and playback: the demo motions, the strand simulation of a groom, a playback a timeline seeks. */
import { motionDuration as wasmMotionDuration, WasmGroomSim, WasmPlayback, WasmSimParams } from './pkg/tuft_wasm.js';
import { StyleMover } from './mover.js';
import { type MotionName, type SimParams } from './types.js';
import { requireReady, type GroomHandle } from './wasm.js';

/** Frames a playback of a demo motion has by default: its keys and half a second of settling. */
export function motionFrames(motion: MotionName, fps = 24): number {
  return Math.round(fps * (motionDuration(motion) + 0.5)) + 1;
}

/** Length of a demo motion in seconds (its keys; the hair settles after). */
export function motionDuration(motion: MotionName): number {
  requireReady();
  return wasmMotionDuration(motion);
}

/** @internal The core's solver parameters for `p` (undefined: the core's defaults); passing it to the core hands it over. */
export function wasmSimParams(p?: SimParams): WasmSimParams | undefined {
  if (!p) return undefined;
  const w = new WasmSimParams();
  w.setGravity(p.gravity[0], p.gravity[1], p.gravity[2]);
  w.damping = p.damping;
  w.bend = p.bend;
  w.shape = p.shape;
  w.ftlDamping = p.ftlDamping;
  w.margin = p.margin;
  return w;
}

/** The sim guides of a groom under a scalp motion. Call `dispose()` when done. */
export class GroomSimulation {
  #inner: WasmGroomSim | null;
  /** Groom layer index of each simulated layer. */
  readonly layers: Uint32Array;

  /** @internal Made by {@link Groom.simulation}. */
  constructor(inner: WasmGroomSim) {
    this.#inner = inner;
    this.layers = inner.layerIndices();
  }

  get #s(): WasmGroomSim {
    if (!this.#inner) throw new Error('tuft: this simulation has been disposed');
    return this.#inner;
  }

  /** One step of `dt` seconds to time `t` of `motion`. */
  step(motion: MotionName, t: number, dt: number): void {
    this.#s.step(motion, t, dt);
  }

  /** Back to rest. */
  reset(): void {
    this.#s.reset();
  }

  /** Points (xyz) of simulated layer `i` (groom layer `layers[i]`). */
  points(i: number): Float32Array {
    return this.#s.points(i);
  }

  setParams(i: number, p: SimParams): void {
    const w = wasmSimParams(p)!;
    try {
      this.#s.setParams(i, w);
    } finally {
      w.free();
    }
  }

  /** Largest relative segment-length error over every layer. */
  maxLengthError(): number {
    return this.#s.maxLengthError();
  }

  dispose(): void {
    this.#inner?.free();
    this.#inner = null;
  }
}

/**
 * Frames of a groom's sim guides over time, from the solver or from the
 * file's time samples. Call `dispose()` when done.
 */
export class Playback {
  #inner: WasmPlayback | null;
  readonly #groom: GroomHandle;

  /** @internal Made by {@link Groom.playback} and {@link Groom.cachePlayback}. */
  constructor(groom: GroomHandle, inner: WasmPlayback) {
    this.#groom = groom;
    this.#inner = inner;
  }

  get #p(): WasmPlayback {
    if (!this.#inner) throw new Error('tuft: this playback has been disposed');
    return this.#inner;
  }

  get frame(): number {
    return this.#p.frame;
  }
  get frameCount(): number {
    return this.#p.frameCount;
  }
  get fps(): number {
    return this.#p.fps;
  }
  /** Whether the frames are the file's (not Tuft's solver). */
  get isCache(): boolean {
    return this.#p.isCache;
  }
  /** The groom layers this playback plays: every sim layer, or a share's ({@link Groom.playback}). */
  get layers(): number[] {
    return Array.from(this.#p.layers());
  }
  /** Goes to `frame` (clamped to the range); returns the solver steps it took. */
  seek(frame: number): number {
    if (!Number.isInteger(frame) || frame < 0) throw new Error(`frame ${frame} is not a whole number ≥ 0`);
    return this.#p.seek(frame);
  }
  /** Sim guides of groom layer `layer` at this frame (xyz, the layer's layout; a share throws for another part's layer). */
  points(layer: number): Float32Array {
    return this.#p.points(this.#groom.wasm, layer);
  }
  /**
   * The style guides of groom layer `layer` at this frame as `mover` styles it (concatenated, in
   * its style-guide order): in post-simulation mode its tracked sculpts (after {@link applyTo}), in
   * pre-simulation mode each style guide's sim guide as the frame has it, so they move with the hair.
   */
  stylePoints(mover: StyleMover, layer: number): Float32Array {
    return this.#p.stylePoints(this.#groom.wasm, mover.wasm, layer);
  }
  /** The scalp's positions at this frame. */
  scalp(): Float32Array {
    return this.#p.scalp(this.#groom.wasm);
  }
  /** The scalp's vertex normals at this frame. */
  scalpNormals(): Float32Array {
    return this.#p.scalpNormals(this.#groom.wasm);
  }
  /** Root normals (xyz per curve) of groom layer `layer` at this frame. */
  rootNormals(layer: number): Float32Array {
    return this.#p.rootNormals(this.#groom.wasm, layer);
  }
  /** Pre-simulation: the mover's output becomes the rest the solver runs from (back to frame 0). */
  setRest(mover: StyleMover): void {
    this.#p.setRest(mover.wasm);
  }
  /**
   * Pre-simulation with a rest that changes over time (a shot's keyed emotes): the mover's output
   * becomes the rest the solver pulls toward from the next step on; the frame stays.
   */
  restyle(mover: StyleMover): void {
    this.#p.restyle(mover.wasm);
  }
  /** Solver parameters of simulated layer `i` (of the whole groom's; a share that does not play it only goes back); back to frame 0. */
  setParams(i: number, p: SimParams): void {
    const w = wasmSimParams(p)!;
    try {
      this.#p.setParams(this.#groom.wasm, i, w);
    } finally {
      w.free();
    }
  }
  /**
   * Post-simulation: the style guides track this frame's sim guides and the
   * sculpt rides on them; read the result with `mover.moved(layer)`.
   * Returns the sim guides the sculpt moved (0 for a pre-simulation mover). A share styles only
   * the layers it plays.
   */
  applyTo(mover: StyleMover): number {
    return this.#p.applyTo(this.#groom.wasm, mover.wasm);
  }
  /**
   * Post-simulation, for a share: styles groom layer `layer`, which another part plays, from
   * `points` (its sim guides at this frame, that part's {@link Playback.points}) into `mover`, with the bits
   * a playback of the whole groom gives it. Returns the sim guides the sculpt moved.
   */
  applyGiven(mover: StyleMover, layer: number, points: Float32Array): number {
    return this.#p.applyGiven(this.#groom.wasm, mover.wasm, layer, points);
  }
  dispose(): void {
    this.#inner?.free();
    this.#inner = null;
  }
}
