/**
 * Pictures of the viewport for reviews: a PNG at the window's size or a chosen resolution, and a
 * turntable (the camera orbiting the groom once) as PNG frames or a WebM recording through
 * `MediaRecorder`. Both render at full level of detail and put the view back as it was.
 */
import * as THREE from 'three';
import type { Viewport } from './Viewport.js';

export interface ImageSize {
  /** Pixels; default the canvas's size in device pixels. */
  width?: number;
  height?: number;
}

export interface TurntableOptions extends ImageSize {
  /** Frames for one turn (default 36). */
  frames?: number;
  /** `png`: one picture per frame; `webm`: a recording (default). */
  format?: 'png' | 'webm';
  /** Frames per second of the recording (default 24). */
  fps?: number;
  /** Called after each frame with the fraction done. */
  onProgress?: (fraction: number) => void;
}

/** The largest side a picture may have on this GPU. */
function maxSide(v: Viewport): number {
  const gl = v.renderer.getContext();
  return Math.min(gl.getParameter(gl.MAX_RENDERBUFFER_SIZE) as number, gl.getParameter(gl.MAX_VIEWPORT_DIMS)[0] as number, 8192);
}

function checkedSize(v: Viewport, s: ImageSize): { width: number; height: number } {
  const css = v.cssSize();
  const pr = v.renderer.getPixelRatio();
  const max = maxSide(v);
  const side = (x: number | undefined, d: number, name: string) => {
    const n = x === undefined || x === 0 ? Math.round(d * pr) : Math.round(x);
    if (!Number.isFinite(n) || n < 16 || n > max) throw new Error(`image ${name} ${x} is out of range: 16 to ${max} pixels on this GPU`);
    return n;
  };
  return { width: side(s.width, css.x, 'width'), height: side(s.height, css.y, 'height') };
}

/** Renders at `size` (device pixels) inside `f`, then puts the canvas back. */
async function atSize<T>(v: Viewport, size: { width: number; height: number }, f: () => Promise<T>): Promise<T> {
  const r = v.renderer;
  const css = v.cssSize();
  const pr = r.getPixelRatio();
  r.setPixelRatio(1);
  r.setSize(size.width, size.height, false);
  v.camera.aspect = size.width / size.height;
  v.camera.updateProjectionMatrix();
  try {
    return await f();
  } finally {
    r.setPixelRatio(pr);
    r.setSize(css.x, css.y, false);
    v.camera.aspect = css.x / css.y;
    v.camera.updateProjectionMatrix();
    v.requestRender();
  }
}

function canvasPng(c: HTMLCanvasElement): Promise<Blob> {
  return new Promise((resolve, reject) => c.toBlob((b) => (b ? resolve(b) : reject(new Error('the browser could not encode the picture'))), 'image/png'));
}

/** The view as a PNG. */
export function saveImage(v: Viewport, size: ImageSize = {}): Promise<Blob> {
  const s = checkedSize(v, size);
  return atSize(v, s, () => {
    v.renderNow();
    return canvasPng(v.renderer.domElement);
  });
}

/** Turns the camera `angle` radians about the vertical through the target, from `from` (a copy of the position). */
function orbit(v: Viewport, from: THREE.Vector3, angle: number): void {
  const t = v.controls.target;
  v.camera.position.copy(from).sub(t).applyAxisAngle(new THREE.Vector3(0, 1, 0), angle).add(t);
  v.camera.lookAt(t);
  v.controls.update();
}

/** One turn of the camera around the groom: PNG frames, or a WebM recording. */
export async function turntable(v: Viewport, o: TurntableOptions = {}): Promise<Blob[] | Blob> {
  const frames = Math.round(o.frames ?? 36);
  if (!(frames >= 2 && frames <= 3600)) throw new Error(`a turntable needs 2 to 3600 frames, not ${o.frames}`);
  const format = o.format ?? 'webm';
  const fps = o.fps ?? 24;
  if (!(fps > 0 && fps <= 120)) throw new Error(`turntable fps ${o.fps} is out of range (0 to 120]`);
  const s = checkedSize(v, o);
  const from = v.camera.position.clone();
  const step = (k: number) => orbit(v, from, (2 * Math.PI * k) / frames);
  try {
    if (format === 'png') {
      return await atSize(v, s, async () => {
        const out: Blob[] = [];
        for (let k = 0; k < frames; k++) {
          step(k);
          v.renderNow();
          out.push(await canvasPng(v.renderer.domElement));
          o.onProgress?.((k + 1) / frames);
        }
        return out;
      });
    }
    if (format !== 'webm') throw new Error(`turntable format '${String(format)}' is unknown: expected png or webm`);
    const type = ['video/webm;codecs=vp9', 'video/webm;codecs=vp8', 'video/webm'].find((t) => typeof MediaRecorder !== 'undefined' && MediaRecorder.isTypeSupported(t));
    if (!type) throw new Error('this browser cannot record WebM (MediaRecorder): ask for format png to get the frames');
    return await atSize(v, s, async () => {
      const stream = v.renderer.domElement.captureStream(0);
      const track = stream.getVideoTracks()[0] as MediaStreamTrack & { requestFrame?: () => void };
      const rec = new MediaRecorder(stream, { mimeType: type, videoBitsPerSecond: 8_000_000 });
      const chunks: Blob[] = [];
      rec.ondataavailable = (e) => e.data.size && chunks.push(e.data);
      const stopped = new Promise<void>((r) => (rec.onstop = () => r()));
      rec.start();
      for (let k = 0; k < frames; k++) {
        const t0 = performance.now();
        step(k);
        v.renderNow();
        track.requestFrame?.();
        o.onProgress?.((k + 1) / frames);
        // The recording's clock is the wall clock: hold each frame for its share of a second.
        await new Promise((r) => setTimeout(r, Math.max(0, 1000 / fps - (performance.now() - t0))));
      }
      rec.stop();
      await stopped;
      stream.getTracks().forEach((t) => t.stop());
      return new Blob(chunks, { type: 'video/webm' });
    });
  } finally {
    v.camera.position.copy(from);
    v.camera.lookAt(v.controls.target);
    v.controls.update();
    v.requestRender();
  }
}
