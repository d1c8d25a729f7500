/**
 * Render hairs drawn as instanced line strips, one draw per layer.
 * Level of detail = instance count (hairs are stored in random-key order, so
 * every prefix is a uniform subset) and template points per hair.
 */
import * as THREE from 'three';
import type { GroomPayload } from '../worker/protocol';
import type { GroomTextures } from './GroomTextures';
import { createRenderHairMaterial } from './RenderHairMaterial';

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

export class RenderHairs {
  readonly group = new THREE.Group();
  readonly layers: THREE.LineSegments<THREE.InstancedBufferGeometry, THREE.ShaderMaterial>[] = [];
  readonly layerCounts: number[] = [];
  #fraction = 1;
  #points = 16;
  /** Bytes of per-hair instance attributes uploaded to the GPU. */
  readonly instanceBytes: number;

  constructor(g: GroomPayload, tex: GroomTextures) {
    this.group.name = 'render-hairs';
    const r = g.renderHairs;
    let bytes = 0;
    const t = strandTemplate(this.#points);
    g.layers.forEach((info, l) => {
      const s = r.layerStart[l];
      const e = r.layerStart[l + 1];
      const geo = new THREE.InstancedBufferGeometry();
      geo.setAttribute('position', t.position);
      geo.setIndex(t.index);
      const tri = new THREE.InstancedBufferAttribute(r.triangle.subarray(s, e), 1);
      tri.gpuType = THREE.IntType;
      const uv = new THREE.InstancedBufferAttribute(r.uv.subarray(2 * s, 2 * e), 2, true);
      const guides = new THREE.InstancedBufferAttribute(r.guides.subarray(4 * s, 4 * e), 4);
      guides.gpuType = THREE.IntType;
      const weights = new THREE.InstancedBufferAttribute(r.weights.subarray(4 * s, 4 * e), 4, true);
      geo.setAttribute('aTri', tri);
      geo.setAttribute('aUv', uv);
      geo.setAttribute('aGuides', guides);
      geo.setAttribute('aWeights', weights);
      bytes += tri.array.byteLength + uv.array.byteLength + guides.array.byteLength + weights.array.byteLength;
      geo.instanceCount = e - s;
      const color = new THREE.Color().setRGB(info.color[0], info.color[1], info.color[2], THREE.LinearSRGBColorSpace);
      const mesh = new THREE.LineSegments(geo, createRenderHairMaterial(tex, tex.layerBase[l], color));
      mesh.name = `render:${info.name}`;
      mesh.frustumCulled = false;
      mesh.visible = e > s;
      this.layers.push(mesh);
      this.layerCounts.push(e - s);
      this.group.add(mesh);
    });
    this.instanceBytes = bytes;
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
    this.layers.forEach((m, l) => (m.geometry.instanceCount = Math.ceil(this.layerCounts[l] * this.#fraction)));
  }

  /** Points per drawn hair, 2..64. */
  setPointsPerHair(n: number): void {
    const p = Math.min(64, Math.max(2, Math.round(n)));
    if (p === this.#points) return;
    this.#points = p;
    const t = strandTemplate(p);
    for (const m of this.layers) {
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
    for (const m of this.layers) {
      m.geometry.dispose();
      m.material.dispose();
    }
  }
}
