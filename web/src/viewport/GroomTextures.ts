/**
 * The shared float textures the render-hair shader reads: sim-guide points,
 * per-guide root normal and point count, scalp vertex positions and normals,
 * and scalp triangles. Render hairs themselves are only instance attributes.
 *
 * Layouts (named constants, mirrored in the shader):
 * - linear textures: element i at texel (i % LINEAR_WIDTH, i / LINEAR_WIDTH);
 * - guide points: guide g occupies `stride` consecutive texels of one row,
 *   `guidesPerRow = floor(LINEAR_WIDTH / stride)` guides per row; curves with
 *   fewer points repeat their last point.
 */
import * as THREE from 'three';
import type { GroomPayload } from '../worker/protocol.js';

export const LINEAR_WIDTH = 2048;

function linearTexture(values: Float32Array, itemSize: number, count: number): THREE.DataTexture {
  const h = Math.max(1, Math.ceil(count / LINEAR_WIDTH));
  const data = new Float32Array(LINEAR_WIDTH * h * 4);
  for (let i = 0; i < count; i++) for (let c = 0; c < itemSize; c++) data[i * 4 + c] = values[i * itemSize + c];
  return dataTexture(data, LINEAR_WIDTH, h);
}

function dataTexture(data: Float32Array, w: number, h: number): THREE.DataTexture {
  const t = new THREE.DataTexture(data, w, h, THREE.RGBAFormat, THREE.FloatType);
  t.minFilter = t.magFilter = THREE.NearestFilter;
  t.generateMipmaps = false;
  t.needsUpdate = true;
  return t;
}

export class GroomTextures {
  readonly guidePoints: THREE.DataTexture;
  readonly guideInfo: THREE.DataTexture;
  readonly scalpPositions: THREE.DataTexture;
  readonly scalpNormals: THREE.DataTexture;
  readonly scalpTriangles: THREE.DataTexture;
  readonly stride: number;
  readonly guidesPerRow: number;
  /** First global guide index of each layer. */
  readonly layerBase: number[];
  readonly guideCount: number;
  /** cos and sin of the most a render hair turns a guide's shape (the core's rule). */
  readonly turnCap: THREE.Vector2;

  constructor(g: GroomPayload) {
    const cap = (g.renderHairs.maxTurnDeg * Math.PI) / 180;
    this.turnCap = new THREE.Vector2(Math.cos(cap), Math.sin(cap));
    this.layerBase = [];
    let total = 0;
    let stride = 2;
    for (const c of g.curves) {
      this.layerBase.push(total);
      total += c.offsets.length - 1;
      for (let i = 0; i + 1 < c.offsets.length; i++) stride = Math.max(stride, c.offsets[i + 1] - c.offsets[i]);
    }
    this.guideCount = total;
    this.stride = stride;
    this.guidesPerRow = Math.floor(LINEAR_WIDTH / stride);
    const rows = Math.max(1, Math.ceil(total / this.guidesPerRow));
    const pts = new Float32Array(LINEAR_WIDTH * rows * 4);
    const info = new Float32Array(total * 4);
    let gi = 0;
    for (const c of g.curves) {
      const n = c.offsets.length - 1;
      for (let k = 0; k < n; k++, gi++) {
        const start = c.offsets[k];
        const count = c.offsets[k + 1] - start;
        const row = Math.floor(gi / this.guidesPerRow);
        const col = (gi % this.guidesPerRow) * stride;
        for (let i = 0; i < stride; i++) {
          const src = (start + Math.min(i, count - 1)) * 3;
          const dst = (row * LINEAR_WIDTH + col + i) * 4;
          pts[dst] = c.points[src];
          pts[dst + 1] = c.points[src + 1];
          pts[dst + 2] = c.points[src + 2];
          pts[dst + 3] = 1;
        }
        info[gi * 4] = c.rootNormals[k * 3];
        info[gi * 4 + 1] = c.rootNormals[k * 3 + 1];
        info[gi * 4 + 2] = c.rootNormals[k * 3 + 2];
        info[gi * 4 + 3] = count;
      }
    }
    this.guidePoints = dataTexture(pts, LINEAR_WIDTH, rows);
    this.guideInfo = linearTexture(info, 4, total);
    const nv = g.scalp.positions.length / 3;
    this.scalpPositions = linearTexture(g.scalp.positions, 3, nv);
    this.scalpNormals = linearTexture(g.scalp.normals, 3, nv);
    const tris = new Float32Array(g.scalp.triangles); // exact below 2^24 vertices
    this.scalpTriangles = linearTexture(tris, 3, tris.length / 3);
  }

  /**
   * Writes moved sim guides of one layer (`points`: the rows' points
   * concatenated) into the guide texture; the render hairs follow on the
   * next frame.
   */
  updateGuides(layer: number, rows: Uint32Array, points: Float32Array, offsets: Uint32Array): void {
    this.#writeGuides(this.guidePoints, layer, rows, points, offsets);
  }

  #writeGuides(tex: THREE.DataTexture, layer: number, rows: ArrayLike<number>, points: Float32Array, offsets: Uint32Array): void {
    const data = tex.image.data as Float32Array;
    // Only the moved guides' texels are uploaded: one span per texture row, from its first moved
    // guide to its last (a call costs more than the unmoved guides' bytes between them).
    const spans = new Map<number, [number, number]>();
    let src = 0;
    for (let k = 0; k < rows.length; k++) {
      const r = rows[k];
      const gi = this.layerBase[layer] + r;
      const count = offsets[r + 1] - offsets[r];
      const row = Math.floor(gi / this.guidesPerRow);
      const col = (gi % this.guidesPerRow) * this.stride;
      const span = spans.get(row);
      if (span) {
        span[0] = Math.min(span[0], col);
        span[1] = Math.max(span[1], col + this.stride);
      } else spans.set(row, [col, col + this.stride]);
      for (let i = 0; i < this.stride; i++) {
        const j = src + 3 * Math.min(i, count - 1);
        const dst = (row * LINEAR_WIDTH + col + i) * 4;
        data[dst] = points[j];
        data[dst + 1] = points[j + 1];
        data[dst + 2] = points[j + 2];
      }
      src += 3 * count;
    }
    for (const [row, [a, b]] of spans) tex.addUpdateRange((row * LINEAR_WIDTH + a) * 4, (b - a) * 4);
    if (rows.length) tex.needsUpdate = true;
  }

  /**
   * A copy of the guide texture with other sim guides (all points of each layer given; null
   * layers keep theirs): what the render hairs read to draw another state (a comparison's side).
   */
  withGuides(layers: (Float32Array | null)[], offsets: Uint32Array[]): THREE.DataTexture {
    const t = dataTexture((this.guidePoints.image.data as Float32Array).slice(), LINEAR_WIDTH, this.guidePoints.image.height);
    layers.forEach((p, l) => {
      if (p) this.#writeGuides(t, l, Uint32Array.from({ length: offsets[l].length - 1 }, (_, i) => i), p, offsets[l]);
    });
    t.clearUpdateRanges();
    t.needsUpdate = true;
    return t;
  }

  /** Root normals of a layer's guides (a playback frame turns them; the blend rotates offsets by them). */
  updateRootNormals(layer: number, normals: Float32Array): void {
    const data = this.guideInfo.image.data as Float32Array;
    const base = this.layerBase[layer];
    for (let k = 0; k < normals.length / 3; k++) {
      const i = 4 * (base + k);
      data[i] = normals[3 * k];
      data[i + 1] = normals[3 * k + 1];
      data[i + 2] = normals[3 * k + 2];
    }
    this.guideInfo.needsUpdate = true;
  }

  /** Moves the scalp the render-hair roots grow from (a playback frame). */
  updateScalp(positions: Float32Array, normals: Float32Array): void {
    for (const [t, v] of [
      [this.scalpPositions, positions],
      [this.scalpNormals, normals],
    ] as const) {
      const data = t.image.data as Float32Array;
      for (let i = 0; i < v.length / 3; i++) {
        data[4 * i] = v[3 * i];
        data[4 * i + 1] = v[3 * i + 1];
        data[4 * i + 2] = v[3 * i + 2];
      }
      t.needsUpdate = true;
    }
  }

  /** GPU bytes of the shared textures. */
  get bytes(): number {
    return [this.guidePoints, this.guideInfo, this.scalpPositions, this.scalpNormals, this.scalpTriangles].reduce(
      (s, t) => s + t.image.width * t.image.height * 16,
      0,
    );
  }

  dispose(): void {
    [this.guidePoints, this.guideInfo, this.scalpPositions, this.scalpNormals, this.scalpTriangles].forEach((t) => t.dispose());
  }
}
