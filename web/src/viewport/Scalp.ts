/** The scalp mesh, tinted by the layer growing on each vertex (dark skin under fur; bare regions near-black). */
import * as THREE from 'three';
import type { GroomPayload } from '../worker/protocol';

export class Scalp {
  readonly mesh: THREE.Mesh<THREE.BufferGeometry, THREE.MeshStandardMaterial>;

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
    this.mesh = new THREE.Mesh(
      geo,
      new THREE.MeshStandardMaterial({ vertexColors: true, roughness: 0.55, metalness: 0.0 }),
    );
    this.mesh.name = 'scalp';
  }

  dispose(): void {
    this.mesh.geometry.dispose();
    this.mesh.material.dispose();
  }
}
