/**
 * A frame budget for interaction on a slow GPU.
 *
 * The browser delivers pointer moves aligned to animation frames, so while
 * the GPU is still drawing the last frame every pointer move waits for it: on
 * a software rasteriser (SwiftShader) or a weak laptop GPU a 300 ms frame of
 * render hairs made each brush step, and each move of the mouse, wait 300 ms.
 * Like the interactive level of detail of DCC viewports, while a stroke or an
 * orbit is in progress the render hairs are drawn at a scale of their level
 * of detail chosen so that a frame fits the budget; the full level of detail
 * is drawn again as soon as the interaction ends. Hairs are stored in
 * random-key order, so the scaled prefix is a uniform subset of the same
 * hairs, in the same places.
 *
 * The GPU's time per frame is measured with a WebGL2 fence (submit to
 * signalled), not guessed from the CPU's time in `render()`, which returns
 * long before a software rasteriser has drawn anything.
 */
export class FrameBudget {
  /** Target GPU time of an interactive frame, ms. */
  budgetMs = 33;
  /** Off: every frame draws the full level of detail. */
  enabled = true;
  /** The smallest scale drawn while interacting. */
  static readonly MIN_SCALE = 1 / 64;
  /** GPU time of the last measured frame, ms, and the scale it was drawn at. */
  lastGpuMs = 0;
  lastScale = 1;
  /** GPU time of the last frame drawn at the full level of detail, ms. */
  fullGpuMs = 0;
  #scale = 1;
  #interactions = 0;

  /** The scale of the render hairs' level of detail for the next frame. */
  get scale(): number {
    return this.enabled && this.#interactions > 0 ? this.#scale : 1;
  }

  get interacting(): boolean {
    return this.#interactions > 0;
  }

  /** An interaction starts (a stroke, an orbit); nested ones are counted. */
  begin(): void {
    if (this.#interactions++ > 0) return;
    // Start from what the last full frame cost, so the first interactive frame already fits.
    this.#scale = this.fullGpuMs > this.budgetMs ? this.#clamp(this.budgetMs / this.fullGpuMs) : 1;
  }

  /** An interaction ends; returns true when the full level of detail must be drawn again. */
  end(): boolean {
    if (this.#interactions === 0) return false;
    this.#interactions--;
    return this.#interactions === 0 && this.#scale < 1;
  }

  /** The GPU time of a frame drawn at `scale`. */
  report(gpuMs: number, scale: number): void {
    if (!Number.isFinite(gpuMs) || gpuMs < 0) return;
    this.lastGpuMs = gpuMs;
    this.lastScale = scale;
    if (scale === 1) this.fullGpuMs = gpuMs;
    if (!this.interacting) return;
    // Multiplicative control: a frame over budget shrinks the scale in
    // proportion (at most 4× per frame), one well under it grows it gently.
    if (gpuMs > this.budgetMs) this.#scale = this.#clamp(scale * Math.max(0.25, this.budgetMs / gpuMs));
    else if (gpuMs < 0.6 * this.budgetMs) this.#scale = this.#clamp(scale * 1.25);
  }

  #clamp(s: number): number {
    return Math.min(1, Math.max(FrameBudget.MIN_SCALE, s));
  }
}

/**
 * Measures the GPU time of frames with WebGL2 fences: one fence in flight at
 * a time, polled without blocking. Frames submitted while a fence is in
 * flight are not measured.
 */
export class GpuFrameTimer {
  #sync: WebGLSync | null = null;
  #t0 = 0;
  #poll = 0;

  constructor(readonly gl: WebGL2RenderingContext) {}

  /** Call right after a frame's draw calls; `done(ms)` is called once the GPU has finished them. */
  measure(done: (ms: number) => void): void {
    if (this.#sync) return;
    const gl = this.gl;
    const sync = gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0);
    if (!sync) return;
    gl.flush();
    this.#sync = sync;
    this.#t0 = performance.now();
    const poll = () => {
      if (this.#sync !== sync) return;
      const status = gl.clientWaitSync(sync, 0, 0);
      if (status === gl.TIMEOUT_EXPIRED) {
        this.#poll = window.setTimeout(poll, 2);
        return;
      }
      const ms = performance.now() - this.#t0;
      gl.deleteSync(sync);
      this.#sync = null;
      if (status !== gl.WAIT_FAILED) done(ms);
    };
    this.#poll = window.setTimeout(poll, 0);
  }

  dispose(): void {
    window.clearTimeout(this.#poll);
    if (this.#sync) this.gl.deleteSync(this.#sync);
    this.#sync = null;
  }
}
