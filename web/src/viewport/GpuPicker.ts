/**
 * Box selection by a GPU id buffer: the pickable curves are drawn, over only
 * the pixels inside a selection box (through
 * `camera.setViewOffset`), into an RGBA8 target that stores a curve id
 * (24 bits) and a kind/layer code (8 bits); the scalp is drawn as an
 * occluder. Render hairs are picked exactly as the shader draws them, so no
 * CPU copy of 2M hairs is needed; only the pick region's pixels are shaded,
 * and the readback is asynchronous so the UI thread does not wait on the GPU.
 */
import * as THREE from 'three';
import type { GroomDrawables } from './drawables.js';
import { createRenderHairMaterial, pickFragmentShader } from './RenderHairMaterial.js';

import { CURVE_KINDS, type CurveKind } from '../core/tuft.js';


/** A picked curve: for style guides `index` is the style guide's position in its layer's list. */
export interface PickHit {
  kind: CurveKind;
  layer: number;
  index: number;
  /** Distance from the cursor in CSS pixels (0 for box hits). */
  distance: number;
}

const MAX_LAYERS = 64;
const code = (kind: CurveKind, layer: number) => 1 + CURVE_KINDS.indexOf(kind) * MAX_LAYERS + layer;

const lineVertex = /* glsl */ `
in float aCurve;
flat out uint vId;
void main() {
  vId = uint(aCurve + 0.5);
  gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);
}
`;

export class GpuPicker {
  readonly #scene = new THREE.Scene();
  readonly #target = new THREE.WebGLRenderTarget(1, 1, { depthBuffer: true });
  readonly #materials = new Map<number, THREE.ShaderMaterial>();
  readonly #occluder = new THREE.MeshBasicMaterial({ color: 0x000000 });
  readonly #hairMeshes = new Map<number, THREE.LineSegments>();
  /** Milliseconds of the last pick (render + readback). */
  lastMs = 0;

  constructor(
    readonly renderer: THREE.WebGLRenderer,
    readonly camera: THREE.PerspectiveCamera,
    readonly drawables: GroomDrawables,
  ) {
    this.#target.texture.generateMipmaps = false;
    this.#target.texture.minFilter = this.#target.texture.magFilter = THREE.NearestFilter;
  }

  #lineMaterial(c: number): THREE.ShaderMaterial {
    let m = this.#materials.get(c);
    if (!m) {
      m = new THREE.ShaderMaterial({
        glslVersion: THREE.GLSL3,
        vertexShader: lineVertex,
        fragmentShader: pickFragmentShader,
        uniforms: { uPickCode: { value: c } },
      });
      this.#materials.set(c, m);
    }
    return m;
  }

  #hairMesh(layer: number): THREE.LineSegments {
    let m = this.#hairMeshes.get(layer);
    const d = this.drawables;
    if (!m) {
      const src = d.renderHairs.layers[layer];
      m = new THREE.LineSegments(src.geometry, createRenderHairMaterial(d.textures, d.textures.layerBase[layer], new THREE.Color(), code('renderHairs', layer)));
      m.frustumCulled = false;
      this.#hairMeshes.set(layer, m);
    }
    return m;
  }

  /** Fills the pick scene with what is pickable. */
  #heavy = false;

  #populate(pickable: (kind: CurveKind, layer: number) => boolean, scalpOccludes: boolean): void {
    const d = this.drawables;
    this.#scene.clear();
    this.#heavy = false;
    if (scalpOccludes) this.#scene.add(new THREE.Mesh(d.scalp.mesh.geometry, this.#occluder));
    const layers = d.simGuides.layers.length;
    for (let l = 0; l < Math.min(layers, MAX_LAYERS); l++) {
      if (pickable('renderHairs', l) && d.renderHairs.layers[l].geometry.instanceCount > 0) {
        this.#scene.add(this.#hairMesh(l));
        this.#heavy = true;
      }
      if (pickable('simGuides', l)) {
        const m = d.simGuides.pickLines[l];
        m.material = this.#lineMaterial(code('simGuides', l));
        this.#scene.add(m);
      }
      const style = d.styleGuides.layers[l].pick;
      if (pickable('styleGuides', l) && style) {
        style.material = this.#lineMaterial(code('styleGuides', l));
        this.#scene.add(style);
      }
    }
  }

  /** Renders the pick scene over a CSS-pixel rectangle of the viewport and reads it back. */
  #queue: Promise<unknown> = Promise.resolve();

  /** Picks share one target and scene: they run one after another. */
  #render(x: number, y: number, w: number, h: number, full: THREE.Vector2, populate: () => void): Promise<Uint8Array> {
    const run = () => {
      populate();
      return this.#renderNow(x, y, w, h, full);
    };
    const p = this.#queue.then(run, run);
    this.#queue = p.catch(() => {});
    return p;
  }

  async #renderNow(x: number, y: number, w: number, h: number, full: THREE.Vector2): Promise<Uint8Array> {
    const r = this.renderer;
    // Boxes larger than 1024 px a side are drawn at a reduced scale.
    const s = Math.min(1, 1024 / Math.max(w, h));
    const tw = Math.max(1, Math.round(w * s));
    const th = Math.max(1, Math.round(h * s));
    this.#target.setSize(tw, th);
    const cam = this.camera;
    cam.setViewOffset(full.x, full.y, x, y, w, h);
    const clear = r.getClearColor(new THREE.Color());
    const alpha = r.getClearAlpha();
    r.setRenderTarget(this.#target);
    r.setClearColor(0x000000, 0);
    r.clear();
    r.render(this.#scene, cam);
    r.setRenderTarget(null);
    r.setClearColor(clear, alpha);
    cam.clearViewOffset();
    const buf = new Uint8Array(tw * th * 4);
    if (this.#heavy) {
      // Render hairs in the pass: read asynchronously, so the UI thread does
      // not wait while the GPU shades every hair's vertices.
      await r.readRenderTargetPixelsAsync(this.#target, 0, 0, tw, th, buf);
    } else {
      // Guides only: the pass is small, and a synchronous read avoids the
      // fence polling of the async path (tens of ms in Chromium).
      r.readRenderTargetPixels(this.#target, 0, 0, tw, th, buf);
    }
    this.#scene.clear();
    return buf;
  }

  #decode(buf: Uint8Array, i: number): Omit<PickHit, 'distance'> | null {
    const a = buf[i + 3];
    if (a === 0) return null;
    const c = a - 1;
    const kind = CURVE_KINDS[Math.floor(c / MAX_LAYERS)];
    if (!kind) return null;
    return { kind, layer: c % MAX_LAYERS, index: buf[i] | (buf[i + 1] << 8) | (buf[i + 2] << 16) };
  }

  /** Every pickable curve visible inside a CSS-pixel box. */
  async pickBox(
    x0: number,
    y0: number,
    x1: number,
    y1: number,
    size: THREE.Vector2,
    pickable: (kind: CurveKind, layer: number) => boolean,
    scalpOccludes: boolean,
  ): Promise<PickHit[]> {
    const t0 = performance.now();
    const x = Math.round(Math.min(x0, x1));
    const y = Math.round(Math.min(y0, y1));
    const w = Math.max(1, Math.round(Math.abs(x1 - x0)));
    const h = Math.max(1, Math.round(Math.abs(y1 - y0)));
    const buf = await this.#render(x, y, w, h, size, () => this.#populate(pickable, scalpOccludes));
    const seen = new Set<string>();
    const hits: PickHit[] = [];
    for (let i = 0; i < buf.length; i += 4) {
      const hit = this.#decode(buf, i);
      if (!hit) continue;
      const key = `${hit.kind}:${hit.layer}:${hit.index}`;
      if (seen.has(key)) continue;
      seen.add(key);
      hits.push({ ...hit, distance: 0 });
    }
    this.lastMs = performance.now() - t0;
    return hits;
  }

  dispose(): void {
    this.#target.dispose();
    this.#materials.forEach((m) => m.dispose());
    this.#hairMeshes.forEach((m) => (m.material as THREE.Material).dispose());
    this.#occluder.dispose();
  }
}
