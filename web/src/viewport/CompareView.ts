/**
 * An A/B comparison in the viewport: side A and side B drawn with the same camera, side by side
 * (two halves) or as a wipe across one view, and the difference map — sim guides and the scalp
 * coloured by the displacement between the sides (the core's figures; see core/compare.ts). The
 * render hairs follow each side: their shader reads that side's guide texture while it is drawn.
 */
import * as THREE from 'three';
import type { GroomDrawables } from './drawables.js';

export type CompareLayout = 'side-by-side' | 'wipe';

/** What the comparison draws: each side's sim guides (per groom layer; null: not a sim layer) and the core's maps. */
export interface CompareScene {
  a: (Float32Array | null)[];
  b: (Float32Array | null)[];
  perGuide: Float32Array[];
  scalp: Float32Array;
  /** The colour scale's top (the largest displacement), scene units. */
  scale: number;
}

/** The difference map's colour scale: dark blue (none) through teal, green and yellow to red (the largest). */
const RAMP: [number, number, number][] = [
  [0.05, 0.1, 0.35],
  [0.0, 0.45, 0.6],
  [0.2, 0.7, 0.35],
  [0.95, 0.85, 0.2],
  [0.85, 0.15, 0.1],
];

/** The ramp at t in [0, 1] (linear RGB). */
export function rampColor(t: number): [number, number, number] {
  const x = Math.min(1, Math.max(0, Number.isFinite(t) ? t : 0)) * (RAMP.length - 1);
  const i = Math.min(RAMP.length - 2, Math.floor(x));
  const f = x - i;
  return [0, 1, 2].map((c) => RAMP[i][c] + (RAMP[i + 1][c] - RAMP[i][c]) * f) as [number, number, number];
}

/** The ramp as a CSS gradient (the colour bar). */
export function rampGradient(): string {
  const css = (c: number[]) => `rgb(${c.map((x) => Math.round(255 * Math.pow(x, 1 / 2.2))).join(' ')})`;
  return `linear-gradient(to right, ${RAMP.map((c, i) => `${css(c)} ${(100 * i) / (RAMP.length - 1)}%`).join(', ')})`;
}

/** One side: its guide texture (render hairs) and its sim-guide lines. */
interface Side {
  texture: THREE.DataTexture;
  lines: THREE.Group;
}

export class CompareView {
  readonly #d: GroomDrawables;
  readonly #sides: [Side, Side];
  readonly #scalpMap: THREE.Mesh<THREE.BufferGeometry, THREE.MeshBasicMaterial>;
  readonly #group = new THREE.Group();
  layout: CompareLayout = 'side-by-side';
  /** Where the wipe is, as a fraction of the width from the left (A left of it, B right). */
  wipe = 0.5;
  /**
   * Colour guides and scalp by displacement, the render hairs out of the way (else each side as
   * the groom shows, in the layers' own colours).
   */
  map = true;
  /** The part of the canvas no panel covers, as fractions of its width from the left (the halves and the wipe are within it). */
  region: { x0: number; x1: number } | null = null;

  constructor(d: GroomDrawables, s: CompareScene) {
    this.#d = d;
    const sideOf = (points: (Float32Array | null)[]): Side => ({ texture: d.textures.withGuides(points, d.simGuides.offsets), lines: this.#lines(points, s) });
    this.#sides = [sideOf(s.a), sideOf(s.b)];
    const geo = new THREE.BufferGeometry();
    const src = d.scalp.mesh.geometry;
    geo.setAttribute('position', src.getAttribute('position'));
    geo.setIndex(src.getIndex());
    const colors = new Float32Array(s.scalp.length * 3);
    s.scalp.forEach((v, i) => colors.set(Number.isNaN(v) ? [0.03, 0.03, 0.035] : rampColor(v / (s.scale || 1)), 3 * i));
    geo.setAttribute('color', new THREE.BufferAttribute(colors, 3));
    this.#scalpMap = new THREE.Mesh(geo, new THREE.MeshBasicMaterial({ vertexColors: true }));
    this.#scalpMap.name = 'compare:scalp-map';
    this.#group.name = 'compare';
    this.#group.add(this.#scalpMap, ...this.#sides.map((x) => x.lines));
  }

  /** Sim-guide lines of one side, coloured per point by its guide's displacement (and by layer when the map is off). */
  #lines(points: (Float32Array | null)[], s: CompareScene): THREE.Group {
    const g = new THREE.Group();
    const sim = this.#d.simGuides;
    points.forEach((p, l) => {
      if (!p) return;
      const src = sim.layers[l].geometry;
      const geo = new THREE.BufferGeometry();
      geo.setAttribute('position', new THREE.BufferAttribute(p, 3));
      geo.setIndex(src.getIndex());
      const off = sim.offsets[l];
      const colors = new Float32Array(p.length);
      for (let c = 0; c + 1 < off.length; c++) {
        const col = rampColor((s.perGuide[l][c] ?? 0) / (s.scale || 1));
        for (let i = off[c]; i < off[c + 1]; i++) colors.set(col, 3 * i);
      }
      geo.setAttribute('color', new THREE.BufferAttribute(colors, 3));
      const mapped = new THREE.LineSegments(geo, new THREE.LineBasicMaterial({ vertexColors: true }));
      mapped.name = 'map';
      const plain = new THREE.LineSegments(geo, (sim.layers[l].material as THREE.LineBasicMaterial).clone());
      plain.name = 'plain';
      plain.userData.layer = mapped.userData.layer = l;
      g.add(mapped, plain);
    });
    return g;
  }

  /** Draws both sides into the renderer's canvas with `camera`. */
  render(renderer: THREE.WebGLRenderer, scene: THREE.Scene, camera: THREE.PerspectiveCamera): void {
    const d = this.#d;
    const size = renderer.getSize(new THREE.Vector2());
    const [w, h] = [size.x, size.y];
    const mats = d.renderHairs.layers.flatMap((m) => [m.material, ...m.children.map((c) => (c as THREE.Mesh).material as THREE.ShaderMaterial)]);
    const simShown = d.simGuides.group.visible;
    // The map colours a layer's guides where its sim guides or its render hairs show.
    const simLayer = d.simGuides.layers.map((m) => simShown && m.visible);
    const mapLayer = d.simGuides.layers.map((_, l) => simLayer[l] || (d.renderHairs.group.visible && !!d.renderHairs.layers[l]?.visible));
    const scalpShown = d.scalp.mesh.visible;
    const styleShown = d.styleGuides.group.visible;
    const aspect = camera.aspect;
    const zoom = camera.zoom;
    scene.add(this.#group);
    d.simGuides.group.visible = false;
    d.styleGuides.group.visible = false;
    this.#scalpMap.visible = scalpShown && this.map;
    d.scalp.mesh.visible = scalpShown && !this.map;
    renderer.setScissorTest(false);
    renderer.clear();
    renderer.setScissorTest(true);
    renderer.autoClear = false;
    const x0 = Math.max(0, Math.min(w - 2, Math.round(w * (this.region?.x0 ?? 0))));
    const x1 = Math.max(x0 + 2, Math.min(w, Math.round(w * (this.region?.x1 ?? 1))));
    const wipeX = Math.round(x0 + (x1 - x0) * Math.min(1, Math.max(0, this.wipe)));
    const hairsShown = d.renderHairs.group.visible;
    d.renderHairs.group.visible = hairsShown && !this.map;
    this.#sides.forEach((side, k) => {
      const other = this.#sides[1 - k];
      other.lines.visible = false;
      side.lines.visible = true;
      for (const c of side.lines.children) {
        const l = c.userData.layer as number;
        c.visible = c.name === 'map' ? this.map && mapLayer[l] : !this.map && simLayer[l];
      }
      for (const m of mats) m.uniforms.uGuidePoints.value = side.texture;
      if (this.layout === 'side-by-side') {
        // Each half shows what the uncovered part of the view shows, at the half's scale.
        const half = Math.floor((x1 - x0) / 2);
        const x = k === 0 ? x0 : x0 + half;
        const width = k === 0 ? half : x1 - x0 - half;
        renderer.setViewport(x, 0, width, h);
        renderer.setScissor(x, 0, width, h);
        camera.aspect = width / h;
        camera.zoom = zoom * (width / (x1 - x0));
      } else {
        renderer.setViewport(0, 0, w, h);
        if (k === 0) renderer.setScissor(0, 0, wipeX, h);
        else renderer.setScissor(wipeX, 0, w - wipeX, h);
        camera.aspect = w / h;
      }
      camera.updateProjectionMatrix();
      renderer.render(scene, camera);
    });
    for (const m of mats) m.uniforms.uGuidePoints.value = d.textures.guidePoints;
    renderer.setScissorTest(false);
    renderer.setViewport(0, 0, w, h);
    renderer.autoClear = true;
    camera.aspect = aspect;
    camera.zoom = zoom;
    camera.updateProjectionMatrix();
    d.renderHairs.group.visible = hairsShown;
    scene.remove(this.#group);
    d.simGuides.group.visible = simShown;
    d.styleGuides.group.visible = styleShown;
    d.scalp.mesh.visible = scalpShown;
  }

  dispose(): void {
    for (const s of this.#sides) {
      s.texture.dispose();
      s.lines.traverse((o) => {
        if (o instanceof THREE.LineSegments) {
          o.geometry.dispose();
          (o.material as THREE.Material).dispose();
        }
      });
    }
    this.#scalpMap.geometry.dispose();
    this.#scalpMap.material.dispose();
  }
}
