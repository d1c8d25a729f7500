/**
 * The scalp mesh, tinted by the layer growing on each vertex (dark skin under
 * fur; bare regions near-black), with an overlay that highlights one scope's
 * region (hovering the picker's silhouette).
 */
import * as THREE from 'three';
import { SCOPES, type Scope } from '../core/tuft.js';
import type { GroomPayload } from '../worker/protocol.js';

/** Scope index of each scalp vertex (-1 where nothing grows). */
export function vertexScopes(g: GroomPayload): Int8Array {
  const out = new Int8Array(g.scalp.regions.length);
  g.scalp.regions.forEach((l, v) => (out[v] = l === 65535 ? -1 : SCOPES.indexOf(g.layers[l].scope)));
  return out;
}

/** Triangle indices of each scope's region. */
function scopeTriangles(g: GroomPayload): Uint32Array[] {
  const s = g.scalp;
  const scopes = vertexScopes(g);
  const lists: number[][] = SCOPES.map(() => []);
  for (let t = 0; t < s.triangles.length; t += 3) {
    const sc = scopes[s.triangles[t]];
    if (sc >= 0) lists[sc].push(s.triangles[t], s.triangles[t + 1], s.triangles[t + 2]);
  }
  return lists.map((l) => Uint32Array.from(l));
}

export class Scalp {
  readonly mesh: THREE.Mesh<THREE.BufferGeometry, THREE.MeshStandardMaterial>;
  readonly highlight: THREE.Mesh<THREE.BufferGeometry, THREE.MeshBasicMaterial>;
  /** Triangle indices of each scope's region. */
  #scopeTriangles: Uint32Array[];
  #highlighted: Scope | null = null;

  constructor(g: GroomPayload) {
    const s = g.scalp;
    const geo = new THREE.BufferGeometry();
    geo.setAttribute('position', new THREE.BufferAttribute(s.positions, 3));
    geo.setAttribute('normal', new THREE.BufferAttribute(s.normals, 3));
    geo.setIndex(new THREE.BufferAttribute(s.triangles, 1));
    const colors = new Float32Array(s.regions.length * 3);
    for (let v = 0; v < s.regions.length; v++) {
      const l = s.regions[v];
      const c = l === 65535 ? [0.02, 0.015, 0.012] : g.layers[l].color.map((x) => 0.08 + 0.35 * x);
      colors.set(c, v * 3);
    }
    geo.setAttribute('color', new THREE.BufferAttribute(colors, 3));
    geo.computeBoundingSphere();
    this.mesh = new THREE.Mesh(geo, new THREE.MeshStandardMaterial({ vertexColors: true, roughness: 0.55, metalness: 0.0 }));
    this.mesh.name = 'scalp';
    this.#scopeTriangles = scopeTriangles(g);
    const hg = new THREE.BufferGeometry();
    hg.setAttribute('position', geo.getAttribute('position'));
    hg.setIndex(new THREE.BufferAttribute(new Uint32Array(0), 1));
    this.highlight = new THREE.Mesh(
      hg,
      new THREE.MeshBasicMaterial({ color: 0x7fd0ff, transparent: true, opacity: 0.45, depthWrite: false, polygonOffset: true, polygonOffsetFactor: -2 }),
    );
    this.highlight.name = 'scope-highlight';
    this.highlight.visible = false;
    this.highlight.renderOrder = 1;

  }

  /** The layers' scopes changed (a layer moved to another scope): the highlight regions follow. */
  rescope(g: GroomPayload): void {
    this.#scopeTriangles = scopeTriangles(g);
    if (this.#highlighted) this.setHighlight(this.#highlighted);
  }

  /** Moves the scalp's vertices (a playback frame, or back to rest), with the core's normals. */
  setPositions(positions: Float32Array, normals: Float32Array): void {
    const geo = this.mesh.geometry;
    for (const [name, v] of [
      ['position', positions],
      ['normal', normals],
    ] as const) {
      const a = geo.getAttribute(name) as THREE.BufferAttribute;
      (a.array as Float32Array).set(v);
      a.needsUpdate = true;
    }
    geo.computeBoundingSphere();
  }

  /** Triangles of each scope (for the silhouette). */
  get scopeTriangles(): readonly Uint32Array[] {
    return this.#scopeTriangles;
  }

  get highlighted(): Scope | null {
    return this.#highlighted;
  }

  /** Highlights one scope's region of the scalp (null: none). */
  setHighlight(scope: Scope | null): void {
    this.#highlighted = scope;
    const tris = scope ? this.#scopeTriangles[SCOPES.indexOf(scope)] : new Uint32Array(0);
    this.highlight.geometry.setIndex(new THREE.BufferAttribute(tris, 1));
    this.highlight.visible = tris.length > 0;
  }

  dispose(): void {
    this.mesh.geometry.dispose();
    this.mesh.material.dispose();
    this.highlight.geometry.dispose();
    this.highlight.material.dispose();
  }
}
