/**
 * Sim guides (thin lines, per-layer tint) and style guides (wide lines,
 * one highlight colour, root dots) from the groom's curve arrays.
 */
import * as THREE from 'three';
import { LineSegments2 } from 'three/examples/jsm/lines/LineSegments2.js';
import { LineSegmentsGeometry } from 'three/examples/jsm/lines/LineSegmentsGeometry.js';
import { LineMaterial } from 'three/examples/jsm/lines/LineMaterial.js';
import type { GroomPayload } from '../worker/protocol';

function segmentIndices(offsets: Uint32Array, curves?: Uint32Array): Uint32Array {
  const list = curves ?? Uint32Array.from({ length: offsets.length - 1 }, (_, i) => i);
  let n = 0;
  for (const c of list) n += offsets[c + 1] - offsets[c] - 1;
  const idx = new Uint32Array(2 * n);
  let k = 0;
  for (const c of list) {
    for (let p = offsets[c]; p + 1 < offsets[c + 1]; p++) {
      idx[k++] = p;
      idx[k++] = p + 1;
    }
  }
  return idx;
}

export class SimGuides {
  readonly group = new THREE.Group();
  readonly layers: THREE.LineSegments[] = [];
  readonly counts: number[];

  constructor(g: GroomPayload) {
    this.group.name = 'sim-guides';
    this.counts = g.curves.map((c) => c.offsets.length - 1);
    g.curves.forEach((c, l) => {
      const geo = new THREE.BufferGeometry();
      geo.setAttribute('position', new THREE.BufferAttribute(c.points, 3));
      geo.setIndex(new THREE.BufferAttribute(segmentIndices(c.offsets), 1));
      const [r, gg, b] = g.layers[l].color;
      const tint = new THREE.Color().setRGB(r, gg, b, THREE.LinearSRGBColorSpace).lerp(new THREE.Color(0x4fc3f7), 0.6);
      const mat = new THREE.LineBasicMaterial({ color: tint, transparent: true, opacity: 0.75 });
      const lines = new THREE.LineSegments(geo, mat);
      lines.name = `sim:${g.layers[l].name}`;
      this.layers.push(lines);
      this.group.add(lines);
    });
  }

  get drawn(): number {
    return this.group.visible ? this.layers.reduce((s, m, l) => s + (m.visible ? this.counts[l] : 0), 0) : 0;
  }

  dispose(): void {
    for (const m of this.layers) {
      m.geometry.dispose();
      (m.material as THREE.Material).dispose();
    }
  }
}

export class StyleGuides {
  readonly group = new THREE.Group();
  readonly layers: THREE.Group[] = [];
  readonly counts: number[];
  readonly material: LineMaterial;
  readonly rootMaterial: THREE.PointsMaterial;

  constructor(g: GroomPayload, resolution: THREE.Vector2) {
    this.group.name = 'style-guides';
    this.counts = g.styleGuides.map((s) => s.length);
    this.material = new LineMaterial({ color: 0xffd54f, linewidth: 2.5, worldUnits: false });
    this.material.resolution.copy(resolution);
    this.rootMaterial = new THREE.PointsMaterial({ color: 0xffb300, size: 5, sizeAttenuation: false });
    g.curves.forEach((c, l) => {
      const layer = new THREE.Group();
      layer.name = `style:${g.layers[l].name}`;
      const sel = g.styleGuides[l];
      if (sel.length > 0) {
        const idx = segmentIndices(c.offsets, sel);
        const seg = new Float32Array(idx.length * 3);
        for (let i = 0; i < idx.length; i++) seg.set(c.points.subarray(idx[i] * 3, idx[i] * 3 + 3), i * 3);
        const geo = new LineSegmentsGeometry();
        geo.setPositions(seg);
        layer.add(new LineSegments2(geo, this.material));
        const roots = new Float32Array(sel.length * 3);
        sel.forEach((s, i) => roots.set(c.points.subarray(c.offsets[s] * 3, c.offsets[s] * 3 + 3), i * 3));
        const pg = new THREE.BufferGeometry();
        pg.setAttribute('position', new THREE.BufferAttribute(roots, 3));
        layer.add(new THREE.Points(pg, this.rootMaterial));
      }
      this.layers.push(layer);
      this.group.add(layer);
    });
  }

  setResolution(v: THREE.Vector2): void {
    this.material.resolution.copy(v);
  }

  get drawn(): number {
    return this.group.visible ? this.layers.reduce((s, m, l) => s + (m.visible ? this.counts[l] : 0), 0) : 0;
  }

  dispose(): void {
    for (const layer of this.layers)
      layer.traverse((o) => {
        if (o instanceof THREE.Mesh || o instanceof THREE.Points) o.geometry.dispose();
      });
    this.material.dispose();
    this.rootMaterial.dispose();
  }
}
