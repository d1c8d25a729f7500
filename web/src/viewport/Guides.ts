/**
 * Sim guides (thin lines, per-layer tint) and style guides (wide lines, one
 * highlight colour, root dots), per layer, with selection highlights and the
 * thin id lines the GPU picker draws. Sim-guide points live in one buffer per
 * layer that moved rows are written into; style guides show their sculpt.
 */
import * as THREE from 'three';
import { LineSegments2 } from 'three/examples/jsm/lines/LineSegments2.js';
import { LineSegmentsGeometry } from 'three/examples/jsm/lines/LineSegmentsGeometry.js';
import { LineMaterial } from 'three/examples/jsm/lines/LineMaterial.js';
import type { GroomPayload } from '../worker/protocol.js';

/** Segment indices of the given curves (all when omitted). */
function segmentIndices(offsets: Uint32Array, curves?: ArrayLike<number>): Uint32Array {
  const list = curves ?? Uint32Array.from({ length: offsets.length - 1 }, (_, i) => i);
  let n = 0;
  for (let i = 0; i < list.length; i++) n += offsets[list[i] + 1] - offsets[list[i]] - 1;
  const idx = new Uint32Array(2 * n);
  let k = 0;
  for (let i = 0; i < list.length; i++) {
    const c = list[i];
    for (let p = offsets[c]; p + 1 < offsets[c + 1]; p++) {
      idx[k++] = p;
      idx[k++] = p + 1;
    }
  }
  return idx;
}

/** Per point, the index of its curve (exact in float32 below 2^24). */
function curveIds(offsets: Uint32Array): Float32Array {
  const ids = new Float32Array(offsets[offsets.length - 1]);
  for (let c = 0; c + 1 < offsets.length; c++) ids.fill(c, offsets[c], offsets[c + 1]);
  return ids;
}

/** Uniform-length curves: offsets of `count` curves of `per` points. */
function uniformOffsets(count: number, per: number): Uint32Array {
  return Uint32Array.from({ length: count + 1 }, (_, i) => i * per);
}

const SELECTED = 0xff5cc8;

export class SimGuides {
  readonly group = new THREE.Group();
  readonly layers: THREE.LineSegments[] = [];
  /** Thin lines with curve ids for the picker (share the points). */
  readonly pickLines: THREE.LineSegments[] = [];
  readonly selected: THREE.LineSegments[] = [];
  readonly counts: number[];
  readonly offsets: Uint32Array[];
  readonly #selMaterial = new THREE.LineBasicMaterial({ color: SELECTED });

  constructor(g: GroomPayload) {
    this.group.name = 'sim-guides';
    this.counts = g.curves.map((c) => c.offsets.length - 1);
    this.offsets = g.curves.map((c) => c.offsets);
    g.curves.forEach((c, l) => {
      const geo = new THREE.BufferGeometry();
      const pos = new THREE.BufferAttribute(c.points, 3);
      pos.setUsage(THREE.DynamicDrawUsage);
      geo.setAttribute('position', pos);
      geo.setAttribute('aCurve', new THREE.BufferAttribute(curveIds(c.offsets), 1));
      geo.setIndex(new THREE.BufferAttribute(segmentIndices(c.offsets), 1));
      geo.computeBoundingSphere();
      const [r, gg, b] = g.layers[l].color;
      const tint = new THREE.Color().setRGB(r, gg, b, THREE.LinearSRGBColorSpace).lerp(new THREE.Color(0x4fc3f7), 0.6);
      const mat = new THREE.LineBasicMaterial({ color: tint, transparent: true, opacity: 0.75 });
      const lines = new THREE.LineSegments(geo, mat);
      lines.name = `sim:${g.layers[l].name}`;
      this.layers.push(lines);
      this.group.add(lines);
      this.pickLines.push(new THREE.LineSegments(geo));
      const selGeo = new THREE.BufferGeometry();
      selGeo.setAttribute('position', pos);
      selGeo.setIndex(new THREE.BufferAttribute(new Uint32Array(0), 1));
      const sel = new THREE.LineSegments(selGeo, this.#selMaterial);
      sel.frustumCulled = false;
      sel.renderOrder = 2;
      this.selected.push(sel);
      lines.add(sel);
    });
  }

  /** Writes moved rows of a layer (their points concatenated). */
  updateRows(layer: number, rows: Uint32Array, points: Float32Array): void {
    const attr = this.layers[layer].geometry.getAttribute('position') as THREE.BufferAttribute;
    const off = this.offsets[layer];
    const dst = attr.array as Float32Array;
    let src = 0;
    for (const r of rows) {
      const n = 3 * (off[r + 1] - off[r]);
      dst.set(points.subarray(src, src + n), 3 * off[r]);
      attr.addUpdateRange(3 * off[r], n);
      src += n;
    }
    if (rows.length) {
      attr.needsUpdate = true;
      this.layers[layer].geometry.computeBoundingSphere();
    }
  }

  /** Points of one sim guide (a copy). */
  curvePoints(layer: number, c: number): Float32Array {
    const a = (this.layers[layer].geometry.getAttribute('position') as THREE.BufferAttribute).array as Float32Array;
    const o = this.offsets[layer];
    return a.slice(3 * o[c], 3 * o[c + 1]);
  }

  /** Every point of a layer as drawn (a copy). */
  curvePointsAll(layer: number): Float32Array {
    return ((this.layers[layer].geometry.getAttribute('position') as THREE.BufferAttribute).array as Float32Array).slice();
  }

  setSelection(layer: number, curves: Iterable<number>): void {
    const list = Uint32Array.from(curves);
    this.selected[layer].geometry.setIndex(new THREE.BufferAttribute(segmentIndices(this.offsets[layer], list), 1));
  }

  get drawn(): number {
    return this.group.visible ? this.layers.reduce((s, m, l) => s + (m.visible ? this.counts[l] : 0), 0) : 0;
  }

  dispose(): void {
    for (const m of this.layers) {
      m.geometry.dispose();
      (m.material as THREE.Material).dispose();
    }
    for (const m of this.selected) m.geometry.dispose();
    this.#selMaterial.dispose();
  }
}

interface StyleLayer {
  group: THREE.Group;
  /** Source sim guide of each style guide. */
  sources: Uint32Array;
  points: Float32Array;
  per: number;
  pick: THREE.LineSegments | null;
  selected: LineSegments2 | null;
}

export class StyleGuides {
  readonly group = new THREE.Group();
  readonly layers: StyleLayer[] = [];
  readonly material: LineMaterial;
  readonly selectedMaterial: LineMaterial;
  readonly rootMaterial: THREE.PointsMaterial;

  constructor(g: GroomPayload, resolution: THREE.Vector2) {
    this.group.name = 'style-guides';
    this.material = new LineMaterial({ color: 0xffd54f, linewidth: 2.5, worldUnits: false });
    this.selectedMaterial = new LineMaterial({ color: SELECTED, linewidth: 4, worldUnits: false });
    this.rootMaterial = new THREE.PointsMaterial({ color: 0xffb300, size: 5, sizeAttenuation: false });
    this.setResolution(resolution);
    g.curves.forEach((_, l) => {
      const group = new THREE.Group();
      group.name = `style:${g.layers[l].name}`;
      const layer: StyleLayer = { group, sources: new Uint32Array(0), points: new Float32Array(0), per: 0, pick: null, selected: null };
      this.layers.push(layer);
      this.group.add(group);
      this.setLayer(l, g.styleGuides[l], g.stylePoints[l]);
    });
  }

  get counts(): number[] {
    return this.layers.map((l) => l.sources.length);
  }

  /** Replaces a layer's style guides and their sculpts (`points` concatenated, same count each). */
  setLayer(l: number, sources: Uint32Array, points: Float32Array, selection: Iterable<number> = []): void {
    const layer = this.layers[l];
    this.#clear(layer);
    layer.sources = sources;
    layer.points = points;
    layer.per = sources.length ? points.length / 3 / sources.length : 0;
    if (!sources.length) return;
    const offsets = uniformOffsets(sources.length, layer.per);
    const seg = this.#segments(layer, Uint32Array.from({ length: sources.length }, (_, i) => i));
    const geo = new LineSegmentsGeometry();
    geo.setPositions(seg);
    layer.group.add(new LineSegments2(geo, this.material));
    const roots = new Float32Array(sources.length * 3);
    for (let i = 0; i < sources.length; i++) roots.set(points.subarray(i * layer.per * 3, i * layer.per * 3 + 3), i * 3);
    const pg = new THREE.BufferGeometry();
    pg.setAttribute('position', new THREE.BufferAttribute(roots, 3));
    layer.group.add(new THREE.Points(pg, this.rootMaterial));
    const pick = new THREE.BufferGeometry();
    pick.setAttribute('position', new THREE.BufferAttribute(points, 3));
    pick.setAttribute('aCurve', new THREE.BufferAttribute(curveIds(offsets), 1));
    pick.setIndex(new THREE.BufferAttribute(segmentIndices(offsets), 1));
    layer.pick = new THREE.LineSegments(pick);
    this.setSelection(l, selection);
  }

  #segments(layer: StyleLayer, guides: Uint32Array): Float32Array {
    const idx = segmentIndices(uniformOffsets(layer.sources.length, layer.per), guides);
    const seg = new Float32Array(idx.length * 3);
    for (let i = 0; i < idx.length; i++) seg.set(layer.points.subarray(idx[i] * 3, idx[i] * 3 + 3), i * 3);
    return seg;
  }

  /** Highlights the style guides made from these source sim guides. */
  setSelection(l: number, sources: Iterable<number>): void {
    const layer = this.layers[l];
    if (layer.selected) {
      layer.group.remove(layer.selected);
      layer.selected.geometry.dispose();
      layer.selected = null;
    }
    const want = new Set(sources);
    const guides = Uint32Array.from([...layer.sources.keys()].filter((i) => want.has(layer.sources[i])));
    if (!guides.length) return;
    const geo = new LineSegmentsGeometry();
    geo.setPositions(this.#segments(layer, guides));
    layer.selected = new LineSegments2(geo, this.selectedMaterial);
    layer.selected.renderOrder = 3;
    layer.group.add(layer.selected);
  }

  #clear(layer: StyleLayer): void {
    for (const o of [...layer.group.children]) {
      layer.group.remove(o);
      if (o instanceof THREE.Mesh || o instanceof THREE.Points) o.geometry.dispose();
    }
    layer.pick?.geometry.dispose();
    layer.pick = null;
    layer.selected = null;
  }

  setResolution(v: THREE.Vector2): void {
    this.material.resolution.copy(v);
    this.selectedMaterial.resolution.copy(v);
  }

  get drawn(): number {
    return this.group.visible ? this.layers.reduce((s, m) => s + (m.group.visible ? m.sources.length : 0), 0) : 0;
  }

  dispose(): void {
    this.layers.forEach((l) => this.#clear(l));
    this.material.dispose();
    this.selectedMaterial.dispose();
    this.rootMaterial.dispose();
  }
}
