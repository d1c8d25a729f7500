/**
 * glTF / GLB scalp meshes: three.js's GLTFLoader parses the file, and every
 * mesh in the scene (world transforms applied) becomes one triangle mesh as
 * flat arrays for the core, which validates it like any other scalp.
 */
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import type { MeshArrays } from '../worker/protocol.js';

export const GLTF_EXTENSIONS = ['gltf', 'glb'];

export async function gltfScalp(bytes: Uint8Array, name: string): Promise<MeshArrays> {
  const loader = new GLTFLoader();
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer;
  let gltf;
  try {
    gltf = await loader.parseAsync(buffer, '');
  } catch (e) {
    throw new Error(`${name}: not a readable glTF file (${e instanceof Error ? e.message : String(e)}); external .bin buffers are not supported, use .glb`);
  }
  gltf.scene.updateMatrixWorld(true);
  const positions: number[] = [];
  const faceVertices: number[] = [];
  const v = new THREE.Vector3();
  gltf.scene.traverse((o) => {
    const mesh = o as THREE.Mesh;
    if (!mesh.isMesh) return;
    const g = mesh.geometry as THREE.BufferGeometry;
    const pos = g.getAttribute('position');
    if (!pos) return;
    const base = positions.length / 3;
    for (let i = 0; i < pos.count; i++) {
      v.fromBufferAttribute(pos, i).applyMatrix4(mesh.matrixWorld);
      positions.push(v.x, v.y, v.z);
    }
    const index = g.getIndex();
    const n = index ? index.count : pos.count;
    for (let i = 0; i + 2 < n; i += 3) {
      for (let k = 0; k < 3; k++) faceVertices.push(base + (index ? index.getX(i + k) : i + k));
    }
  });
  if (faceVertices.length === 0) throw new Error(`${name}: the glTF file holds no triangle meshes`);
  const faces = faceVertices.length / 3;
  const faceOffsets = new Uint32Array(faces + 1);
  for (let f = 0; f <= faces; f++) faceOffsets[f] = 3 * f;
  return { faceOffsets, faceVertices: Uint32Array.from(faceVertices), positions: Float32Array.from(positions) };
}
