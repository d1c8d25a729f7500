/**
 * The scope panel's picture of the character: an orthographic front view of
 * the scalp drawn once per groom, coloured by scope, into a small canvas.
 * Hovering a region highlights that scope in the viewport; clicking it
 * isolates the scope (shift-click selects its pickable curves).
 */
import * as THREE from 'three';
import { SCOPES, type Scope } from '../core/tuft.js';
import type { GroomPayload } from '../worker/protocol.js';
import { vertexScopes } from '../viewport/Scalp.js';

export const SCOPE_COLORS: Record<Scope, [number, number, number]> = {
  head: [226, 138, 74],
  eye: [94, 196, 255],
  face: [236, 208, 96],
  body: [140, 200, 120],
};

const vertexShader = /* glsl */ `
in float aScope;
flat out float vScope;
out vec3 vNormal;
void main() {
  vScope = aScope;
  vNormal = normal;
  gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);
}
`;

const fragmentShader = /* glsl */ `
precision highp float;
flat in float vScope;
in vec3 vNormal;
uniform vec3 uColors[4];
layout(location = 0) out highp vec4 outColor;
void main() {
  int s = int(vScope + 0.5);
  vec3 c = s >= 0 && s < 4 ? uColors[s] : vec3(0.35);
  float shade = 0.5 + 0.5 * max(normalize(vNormal).z, 0.0);
  // Alpha carries the scope code: 1 + scope, 250 for bare skin.
  outColor = vec4(c * shade, (s >= 0 && s < 4 ? float(s + 1) : 250.0) / 255.0);
}
`;

/** The figure's share of the canvas width (the labels' column takes the rest). */
const FIGURE = 0.7;

export class Silhouette {
  readonly canvas: HTMLCanvasElement;
  /** Scope code per canvas pixel (0 background). */
  #codes: Uint8Array = new Uint8Array(0);
  #hover: Scope | null = null;
  onHover: (scope: Scope | null) => void = () => {};
  onClick: (scope: Scope, e: MouseEvent) => void = () => {};

  constructor(readonly width = 220, readonly height = 220) {
    this.canvas = document.createElement('canvas');
    this.canvas.width = width;
    this.canvas.height = height;
    this.canvas.className = 'tuft-silhouette';
    this.canvas.setAttribute('role', 'img');
    this.canvas.setAttribute('aria-label', 'Scope silhouette: hover to highlight a scope, click to isolate it, shift-click to select it');
    this.canvas.addEventListener('pointermove', (e) => this.#setHover(this.scopeAt(e.offsetX, e.offsetY)));
    this.canvas.addEventListener('pointerleave', () => this.#setHover(null));
    this.canvas.addEventListener('click', (e) => {
      const s = this.scopeAt(e.offsetX, e.offsetY);
      if (s) this.onClick(s, e);
    });
  }

  #setHover(s: Scope | null): void {
    if (s === this.#hover) return;
    this.#hover = s;
    this.canvas.style.cursor = s ? 'pointer' : 'default';
    this.canvas.title = s ? `${s}: click to isolate, shift-click to select` : '';
    this.onHover(s);
  }

  /** The scope under a canvas pixel (CSS pixels of the canvas). */
  scopeAt(x: number, y: number): Scope | null {
    const sx = Math.floor((x / this.canvas.clientWidth) * this.width);
    const sy = Math.floor((y / this.canvas.clientHeight) * this.height);
    if (sx < 0 || sy < 0 || sx >= this.width || sy >= this.height) return null;
    const c = this.#codes[sy * this.width + sx];
    return c >= 1 && c <= 4 ? SCOPES[c - 1] : null;
  }

  /** Canvas pixel at the middle of a scope's region (for tests and labels), or null. */
  centerOf(scope: Scope): { x: number; y: number } | null {
    const want = SCOPES.indexOf(scope) + 1;
    let sx = 0;
    let sy = 0;
    let n = 0;
    for (let i = 0; i < this.#codes.length; i++)
      if (this.#codes[i] === want) {
        sx += i % this.width;
        sy += Math.floor(i / this.width);
        n++;
      }
    if (!n) return null;
    // The pixel of the region nearest its centroid (regions need not be convex).
    const cx = sx / n;
    const cy = sy / n;
    let best = -1;
    let bd = Infinity;
    for (let i = 0; i < this.#codes.length; i++)
      if (this.#codes[i] === want) {
        const d = (i % this.width - cx) ** 2 + (Math.floor(i / this.width) - cy) ** 2;
        if (d < bd) {
          bd = d;
          best = i;
        }
      }
    return { x: (best % this.width) + 0.5, y: Math.floor(best / this.width) + 0.5 };
  }

  /** Draws the scalp of `g` from the front with the viewport's renderer. */
  draw(renderer: THREE.WebGLRenderer, g: GroomPayload): void {
    const s = g.scalp;
    const geo = new THREE.BufferGeometry();
    geo.setAttribute('position', new THREE.BufferAttribute(s.positions, 3));
    geo.setAttribute('normal', new THREE.BufferAttribute(s.normals, 3));
    geo.setAttribute('aScope', new THREE.BufferAttribute(Float32Array.from(vertexScopes(g)), 1));
    geo.setIndex(new THREE.BufferAttribute(s.triangles, 1));
    geo.computeBoundingBox();
    const box = geo.boundingBox!;
    const mat = new THREE.ShaderMaterial({
      glslVersion: THREE.GLSL3,
      vertexShader,
      fragmentShader,
      uniforms: { uColors: { value: SCOPES.map((k) => new THREE.Vector3(...SCOPE_COLORS[k].map((c) => c / 255))) } },
      side: THREE.DoubleSide,
    });
    const scene = new THREE.Scene();
    scene.add(new THREE.Mesh(geo, mat));
    // Fit the front view (x right, y up) into the canvas's left part with a margin; the labels
    // take a column on the right, so none sits on a small region or on another label.
    const cx = (box.min.x + box.max.x) / 2;
    const cy = (box.min.y + box.max.y) / 2;
    const aspect = (this.width * FIGURE) / this.height;
    let hw = ((box.max.x - box.min.x) / 2) * 1.06;
    let hh = ((box.max.y - box.min.y) / 2) * 1.04;
    if (hw / hh > aspect) hh = hw / aspect;
    else hw = hh * aspect;
    const depth = box.max.z - box.min.z + 1;
    const cam = new THREE.OrthographicCamera(cx - hw, cx - hw + (2 * hw) / FIGURE, cy + hh, cy - hh, 0.01, depth + 1);
    cam.position.set(0, 0, box.max.z + 0.5);
    const target = new THREE.WebGLRenderTarget(this.width, this.height, { depthBuffer: true });
    const prev = renderer.getRenderTarget();
    const clear = renderer.getClearColor(new THREE.Color());
    const alpha = renderer.getClearAlpha();
    renderer.setRenderTarget(target);
    renderer.setClearColor(0x000000, 0);
    renderer.clear();
    renderer.render(scene, cam);
    const buf = new Uint8Array(this.width * this.height * 4);
    renderer.readRenderTargetPixels(target, 0, 0, this.width, this.height, buf);
    renderer.setRenderTarget(prev);
    renderer.setClearColor(clear, alpha);
    target.dispose();
    mat.dispose();
    geo.dispose();
    this.#codes = new Uint8Array(this.width * this.height);
    const ctx = this.canvas.getContext('2d')!;
    const img = ctx.createImageData(this.width, this.height);
    for (let y = 0; y < this.height; y++) {
      for (let x = 0; x < this.width; x++) {
        const src = ((this.height - 1 - y) * this.width + x) * 4;
        const dst = (y * this.width + x) * 4;
        const a = buf[src + 3];
        this.#codes[y * this.width + x] = a;
        img.data[dst] = buf[src];
        img.data[dst + 1] = buf[src + 1];
        img.data[dst + 2] = buf[src + 2];
        img.data[dst + 3] = a ? 255 : 0;
      }
    }
    ctx.clearRect(0, 0, this.width, this.height);
    ctx.putImageData(img, 0, 0);
    this.#labels(ctx);
  }

  /** Scope names in a column right of the figure, each joined by a line to its region, never overlapping. */
  #labels(ctx: CanvasRenderingContext2D): void {
    const gap = 15;
    const found = SCOPES.map((sc) => ({ sc, c: this.centerOf(sc) }))
      .filter((l): l is { sc: Scope; c: { x: number; y: number } } => l.c !== null)
      .sort((a, b) => a.c.y - b.c.y);
    const ys: number[] = [];
    for (const l of found) ys.push(Math.max(l.c.y, (ys.at(-1) ?? -Infinity) + gap, 8));
    // Pushed past the bottom: shift the column up.
    const over = (ys.at(-1) ?? 0) - (this.height - 6);
    if (over > 0) ys.forEach((_, i) => (ys[i] -= over));
    const x = Math.round(this.width * FIGURE) + 6;
    ctx.font = '11px system-ui, sans-serif';
    ctx.textAlign = 'left';
    ctx.textBaseline = 'middle';
    found.forEach((l, i) => {
      const [r, g, b] = SCOPE_COLORS[l.sc];
      ctx.strokeStyle = `rgba(${r},${g},${b},.9)`;
      ctx.lineWidth = 1;
      ctx.beginPath();
      ctx.moveTo(l.c.x, l.c.y);
      ctx.lineTo(x - 3, ys[i]);
      ctx.stroke();
      ctx.fillStyle = '#fff';
      ctx.beginPath();
      ctx.arc(l.c.x, l.c.y, 1.8, 0, Math.PI * 2);
      ctx.fill();
      ctx.fillStyle = '#e6e6e6';
      ctx.fillText(l.sc, x, ys[i]);
    });
  }
}
