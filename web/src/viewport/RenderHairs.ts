/**
 * Render hairs drawn as instanced line strips, one draw per layer.
 * Level of detail = instance count (hairs are stored in random-key order, so
 * every prefix is a uniform subset) and template points per hair.
 */
import * as THREE from 'three';
import type { GroomPayload } from '../worker/protocol.js';
import type { GroomTextures } from './GroomTextures.js';
import { applyLightRig, createRenderHairMaterial, LIGHT_RIGS, type LightRig } from './RenderHairMaterial.js';

function strandTemplate(points: number): { position: THREE.BufferAttribute; index: THREE.BufferAttribute } {
  const pos = new Float32Array(points * 3);
  for (let i = 0; i < points; i++) pos[i * 3] = i / (points - 1);
  const idx = new Uint16Array((points - 1) * 2);
  for (let i = 0; i < points - 1; i++) {
    idx[2 * i] = i;
    idx[2 * i + 1] = i + 1;
  }
  return { position: new THREE.BufferAttribute(pos, 3), index: new THREE.BufferAttribute(idx, 1) };
}

/** An instanced draw of render hairs: the strand template and the 24 bytes per hair (see render_hairs.rs). */
function hairGeometry(
  position: THREE.BufferAttribute,
  index: THREE.BufferAttribute,
  triangle: Uint32Array,
  uv: Uint16Array,
  guides: Uint16Array,
  weights: Uint16Array,
): THREE.InstancedBufferGeometry {
  const geo = new THREE.InstancedBufferGeometry();
  geo.setAttribute('position', position);
  geo.setIndex(index);
  const tri = new THREE.InstancedBufferAttribute(triangle, 1);
  tri.gpuType = THREE.IntType;
  const g = new THREE.InstancedBufferAttribute(guides, 4);
  g.gpuType = THREE.IntType;
  geo.setAttribute('aTri', tri);
  geo.setAttribute('aUv', new THREE.InstancedBufferAttribute(uv, 2, true));
  geo.setAttribute('aGuides', g);
  geo.setAttribute('aWeights', new THREE.InstancedBufferAttribute(weights, 4, true));
  geo.instanceCount = triangle.length;
  return geo;
}

export class RenderHairs {
  readonly group = new THREE.Group();
  readonly layers: THREE.LineSegments<THREE.InstancedBufferGeometry, THREE.ShaderMaterial>[] = [];
  readonly layerCounts: number[] = [];
  /** Selected hairs of each layer, drawn again in the highlight colour over the rest. */
  readonly selected: (THREE.LineSegments<THREE.InstancedBufferGeometry, THREE.ShaderMaterial> | null)[] = [];
  readonly #tex: GroomTextures;
  readonly #arrays: GroomPayload['renderHairs'];
  #fraction = 1;
  /** The frame budget's scale of the level of detail while interacting (1 otherwise). */
  #interactive = 1;
  #points = 16;
  #rig: LightRig = LIGHT_RIGS.studio;
  /** Each layer's render density (hairs per guide's area, relative): dense layers shadow their roots more. */
  readonly #density: number[];
  /** Bytes of per-hair instance attributes uploaded to the GPU. */
  readonly instanceBytes: number;

  constructor(g: GroomPayload, tex: GroomTextures) {
    this.group.name = 'render-hairs';
    this.#tex = tex;
    const r = g.renderHairs;
    this.#arrays = r;
    this.#density = g.layers.map((l) => l.renderDensity);
    let bytes = 0;
    const t = strandTemplate(this.#points);
    g.layers.forEach((info, l) => {
      const s = r.layerStart[l];
      const e = r.layerStart[l + 1];
      const geo = hairGeometry(t.position, t.index, r.triangle.subarray(s, e), r.uv.subarray(2 * s, 2 * e), r.guides.subarray(4 * s, 4 * e), r.weights.subarray(4 * s, 4 * e));
      bytes += ['aTri', 'aUv', 'aGuides', 'aWeights'].reduce((a, k) => a + (geo.getAttribute(k).array as ArrayBufferView).byteLength, 0);
      const color = new THREE.Color().setRGB(info.color[0], info.color[1], info.color[2], THREE.LinearSRGBColorSpace);
      // The file's root and tip colours where it has them; else shades of the layer's colour.
      const tip = info.tipColor ? new THREE.Color().setRGB(info.tipColor[0], info.tipColor[1], info.tipColor[2], THREE.LinearSRGBColorSpace) : undefined;
      const mesh = new THREE.LineSegments(geo, createRenderHairMaterial(tex, tex.layerBase[l], color, undefined, LIGHT_RIGS.studio, tip));
      mesh.name = `render:${info.name}`;
      mesh.frustumCulled = false;
      mesh.visible = e > s;
      this.layers.push(mesh);
      this.selected.push(null);
      this.layerCounts.push(e - s);
      this.group.add(mesh);
    });
    this.instanceBytes = bytes;
  }

  /** Highlights the given hairs (indices within the layer), whatever the level of detail. */
  setSelection(layer: number, hairs: ReadonlySet<number>): void {
    const old = this.selected[layer];
    if (old) {
      this.layers[layer].remove(old);
      old.geometry.dispose();
      old.material.dispose();
      this.selected[layer] = null;
    }
    if (!hairs.size) return;
    const r = this.#arrays;
    const base = r.layerStart[layer];
    const list = [...hairs].sort((a, b) => a - b);
    const n = list.length;
    const tri = new Uint32Array(n);
    const uv = new Uint16Array(2 * n);
    const guides = new Uint16Array(4 * n);
    const weights = new Uint16Array(4 * n);
    list.forEach((h, i) => {
      const k = base + h;
      tri[i] = r.triangle[k];
      uv.set(r.uv.subarray(2 * k, 2 * k + 2), 2 * i);
      guides.set(r.guides.subarray(4 * k, 4 * k + 4), 4 * i);
      weights.set(r.weights.subarray(4 * k, 4 * k + 4), 4 * i);
    });
    const src = this.layers[layer].geometry;
    const geo = hairGeometry(src.getAttribute('position') as THREE.BufferAttribute, src.getIndex()!, tri, uv, guides, weights);
    const pink = new THREE.Color(1, 0.25, 0.8);
    const m = new THREE.LineSegments(geo, createRenderHairMaterial(this.#tex, this.#tex.layerBase[layer], pink, undefined, this.#rig, pink));
    m.frustumCulled = false;
    m.renderOrder = 2;
    this.selected[layer] = m;
    this.layers[layer].add(m);
  }

  /** Lights every layer's render hairs with `rig` (see LIGHT_RIGS). */
  setLightRig(rig: LightRig): void {
    this.#rig = rig;
    this.layers.forEach((m, l) => applyLightRig(m.material, rig, this.#density[l]));
    this.selected.forEach((m) => m && applyLightRig(m.material, rig));
  }

  get fraction(): number {
    return this.#fraction;
  }
  get pointsPerHair(): number {
    return this.#points;
  }

  /** Fraction of render hairs drawn, in [0, 1]. */
  setFraction(f: number): void {
    this.#fraction = Math.min(1, Math.max(0, f));
    this.#applyCounts();
  }

  /** Scales the fraction drawn for the next frames (the frame budget while interacting), in (0, 1]. */
  setInteractiveScale(s: number): void {
    const v = Math.min(1, Math.max(0, s));
    if (v === this.#interactive) return;
    this.#interactive = v;
    this.#applyCounts();
  }

  #applyCounts(): void {
    const f = this.#fraction * this.#interactive;
    this.layers.forEach((m, l) => (m.geometry.instanceCount = Math.ceil(this.layerCounts[l] * f)));
  }

  /** Points per drawn hair, 2..64. */
  setPointsPerHair(n: number): void {
    const p = Math.min(64, Math.max(2, Math.round(n)));
    if (p === this.#points) return;
    this.#points = p;
    const t = strandTemplate(p);
    for (const m of [...this.layers, ...this.selected]) {
      if (!m) continue;
      m.geometry.setAttribute('position', t.position);
      m.geometry.setIndex(t.index);
    }
  }

  /** Render hairs drawn now (visible layers, after LOD). */
  get drawn(): number {
    return this.layers.reduce((s, m) => s + (m.visible && this.group.visible ? m.geometry.instanceCount : 0), 0);
  }

  get total(): number {
    return this.layerCounts.reduce((a, b) => a + b, 0);
  }

  dispose(): void {
    for (const m of [...this.layers, ...this.selected]) {
      if (!m) continue;
      m.geometry.dispose();
      m.material.dispose();
    }
  }
}
