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
import { equal } from '../core/sessionState.js';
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

/** Floats between two moved rows below which one upload span covers both (16 KiB). */
const SPAN_GAP = 4096;

export class SimGuides {
  readonly group = new THREE.Group();
  readonly layers: THREE.LineSegments[] = [];
  /** Thin lines with curve ids for the picker (share the points). */
  readonly pickLines: THREE.LineSegments[] = [];
  readonly selected: THREE.LineSegments[] = [];
  readonly counts: number[];
  readonly offsets: Uint32Array[];
  readonly #selMaterial = new THREE.LineBasicMaterial({ color: SELECTED });
  /** Layers whose points moved since their bounds were last fitted (drawn unculled meanwhile). */
  readonly #unfitted = new Set<number>();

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

  /**
   * Writes moved rows of a layer (their points concatenated). The upload is a few spans, not one
   * per row: rows closer than {@link SPAN_GAP} floats share a span (a gap's bytes cost less than
   * a call). The layer's bounds are not remade from every point of it each brush step: it is
   * drawn unculled until {@link fitBounds} fits them again.
   */
  updateRows(layer: number, rows: Uint32Array, points: Float32Array): void {
    if (!rows.length) return;
    const lines = this.layers[layer];
    const attr = lines.geometry.getAttribute('position') as THREE.BufferAttribute;
    const off = this.offsets[layer];
    const dst = attr.array as Float32Array;
    let src = 0;
    let spanStart = -1;
    let spanEnd = -1;
    for (let k = 0; k < rows.length; k++) {
      const r = rows[k];
      const a = 3 * off[r];
      const n = 3 * (off[r + 1] - off[r]);
      dst.set(points.subarray(src, src + n), a);
      src += n;
      if (spanStart >= 0 && a >= spanEnd && a - spanEnd <= SPAN_GAP) spanEnd = a + n;
      else {
        if (spanStart >= 0) attr.addUpdateRange(spanStart, spanEnd - spanStart);
        spanStart = a;
        spanEnd = a + n;
      }
    }
    attr.addUpdateRange(spanStart, spanEnd - spanStart);
    attr.needsUpdate = true;
    lines.frustumCulled = false;
    this.#unfitted.add(layer);
  }

  /** Fits the bounds of the layers moved since the last fit again, and culls them by it. */
  fitBounds(): void {
    for (const l of this.#unfitted) {
      this.layers[l].geometry.computeBoundingSphere();
      this.layers[l].frustumCulled = true;
    }
    this.#unfitted.clear();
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
  /** The wide lines and root dots drawn (null while the layer has no style guides). */
  lines: LineSegments2 | null;
  roots: THREE.Points | null;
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
      const layer: StyleLayer = { group, sources: new Uint32Array(0), points: new Float32Array(0), per: 0, pick: null, selected: null, lines: null, roots: null };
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
    if (layer.lines && layer.roots && layer.pick && equal(layer.sources, sources) && points.length === layer.points.length) {
      // The same style guides moved (a brush step): their points are written into the buffers drawn.
      this.#move(layer, sources, points);
      this.setSelection(l, selection);
      return;
    }
    this.#clear(layer);
    layer.sources = sources;
    layer.points = points;
    layer.per = sources.length ? points.length / 3 / sources.length : 0;
    if (!sources.length) return;
    const offsets = uniformOffsets(sources.length, layer.per);
    const seg = this.#segments(layer);
    const geo = new LineSegmentsGeometry();
    geo.setPositions(seg);
    layer.lines = new LineSegments2(geo, this.material);
    layer.group.add(layer.lines);
    const pg = new THREE.BufferGeometry();
    pg.setAttribute('position', new THREE.BufferAttribute(this.#roots(layer), 3));
    layer.roots = new THREE.Points(pg, this.rootMaterial);
    layer.group.add(layer.roots);
    const pick = new THREE.BufferGeometry();
    pick.setAttribute('position', new THREE.BufferAttribute(points.slice(), 3));
    pick.setAttribute('aCurve', new THREE.BufferAttribute(curveIds(offsets), 1));
    pick.setIndex(new THREE.BufferAttribute(segmentIndices(offsets), 1));
    layer.pick = new THREE.LineSegments(pick);
    this.setSelection(l, selection);
  }

  /** Writes the moved points of a layer's same style guides into its buffers (no new geometry). */
  #move(layer: StyleLayer, sources: Uint32Array, points: Float32Array): void {
    layer.sources = sources;
    layer.points = points;
    const geo = layer.lines!.geometry;
    const buf = (geo.getAttribute('instanceStart') as THREE.InterleavedBufferAttribute).data;
    this.#segments(layer, undefined, buf.array as Float32Array);
    buf.needsUpdate = true;
    geo.computeBoundingBox();
    geo.computeBoundingSphere();
    const roots = layer.roots!.geometry.getAttribute('position') as THREE.BufferAttribute;
    (roots.array as Float32Array).set(this.#roots(layer));
    roots.needsUpdate = true;
    layer.roots!.geometry.computeBoundingSphere();
    const pick = layer.pick!.geometry.getAttribute('position') as THREE.BufferAttribute;
    (pick.array as Float32Array).set(points);
    pick.needsUpdate = true;
  }

  /**
   * A layer's style-guide points as its drawn lines hold them (each guide's segment starts, then
   * its last segment's end): what tests compare with the core.
   */
  drawnPoints(l: number): Float32Array {
    const layer = this.layers[l];
    const per = layer.per;
    if (!layer.lines || per < 2) return layer.points.slice();
    const seg = (layer.lines.geometry.getAttribute('instanceStart') as THREE.InterleavedBufferAttribute).data.array as Float32Array;
    const out = new Float32Array(layer.sources.length * per * 3);
    for (let g = 0; g < layer.sources.length; g++) {
      for (let p = 0; p < per; p++) {
        // Point p starts segment p; the last point ends the last segment.
        const at = (g * (per - 1) + Math.min(p, per - 2)) * 6 + (p === per - 1 ? 3 : 0);
        out.set(seg.subarray(at, at + 3), (g * per + p) * 3);
      }
    }
    return out;
  }

  /** The root point of each of a layer's style guides. */
  #roots(layer: StyleLayer): Float32Array {
    const roots = new Float32Array(layer.sources.length * 3);
    for (let i = 0; i < layer.sources.length; i++) roots.set(layer.points.subarray(i * layer.per * 3, i * layer.per * 3 + 3), i * 3);
    return roots;
  }

  /**
   * The segments (start xyz, end xyz) of some of a layer's style guides (all when omitted), which
   * all have `per` points; written into `out` when given (the drawn buffer, sized for them).
   */
  #segments(layer: StyleLayer, guides?: Uint32Array, out?: Float32Array): Float32Array {
    const per = layer.per;
    const pts = layer.points;
    const count = guides ? guides.length : layer.sources.length;
    const seg = out ?? new Float32Array(count * Math.max(0, per - 1) * 6);
    let k = 0;
    for (let i = 0; i < count; i++) {
      const base = (guides ? guides[i] : i) * per * 3;
      // Segment p runs from point p to point p + 1: six floats in a row of the points.
      for (let p = 0; p + 1 < per; p++) for (let c = 0, a = base + 3 * p; c < 6; c++) seg[k++] = pts[a + c];
    }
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
    layer.lines = null;
    layer.roots = null;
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
