/**
 * The three.js viewport: renderer, camera, OrbitControls, lights and the
 * groom's drawables. Renders on demand (a change of view or state asks for a
 * frame), so an idle review session costs nothing.
 */
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import type { BrushView } from '../core/tuft.js';
import type { GroomPayload } from '../worker/protocol.js';
import type { GroomDrawables } from './drawables.js';
import { GroomTextures } from './GroomTextures.js';
import { RenderHairs } from './RenderHairs.js';
import { Scalp } from './Scalp.js';
import { SimGuides, StyleGuides } from './Guides.js';
import { GpuPicker } from './GpuPicker.js';
import { FrameBudget, GpuFrameTimer } from './FrameBudget.js';
import type { CompareView } from './CompareView.js';
import { LIGHT_RIGS, type LightPreset } from './RenderHairMaterial.js';

/** Backgrounds to judge hair against: the app's dark, a mid grey, and light. */
export type Background = 'dark' | 'grey' | 'light';
export const BACKGROUNDS: Record<Background, number> = { dark: 0x1d2126, grey: 0x60656c, light: 0xd8dce1 };

/** How the groom is lit and what it is seen against. */
export interface Look {
  light: LightPreset;
  background: Background;
}

export type { GroomDrawables } from './drawables.js';


export class Viewport {
  readonly renderer: THREE.WebGLRenderer;
  readonly scene = new THREE.Scene();
  readonly camera = new THREE.PerspectiveCamera(35, 1, 0.01, 100);
  readonly controls: OrbitControls;
  groom: GroomDrawables | null = null;
  /** The light rig and background (kept across grooms). */
  readonly look: Look = { light: 'studio', background: 'dark' };
  /** An A/B comparison drawn instead of the groom on show (two sides, one camera). */
  compare: CompareView | null = null;
  picker: GpuPicker | null = null;
  /** renderer.info of the last frame. */
  lastInfo = { calls: 0, lines: 0, points: 0, triangles: 0 };
  /** CPU time of the last frame's render call, and an exponential average. */
  lastFrameMs = 0;
  avgFrameMs = 0;
  frames = 0;
  onFrame: (() => void) | null = null;
  /** The interactive level of detail: render hairs drawn while a stroke or orbit is in progress. */
  readonly budget = new FrameBudget();
  readonly #gpuTimer: GpuFrameTimer;
  #pending = false;
  #resolution = new THREE.Vector2(1, 1);
  #frameWaiters: (() => void)[] = [];
  #raf = 0;
  #resizeObserver: ResizeObserver;
  readonly #css = new THREE.Vector2(1, 1);
  #disposed = false;

  constructor(readonly container: HTMLElement) {
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    this.renderer.outputColorSpace = THREE.SRGBColorSpace;
    this.renderer.setClearColor(BACKGROUNDS.dark);
    this.renderer.domElement.setAttribute('aria-label', 'Groom viewport');
    this.renderer.domElement.tabIndex = 0;
    container.appendChild(this.renderer.domElement);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.enableDamping = false;
    this.controls.addEventListener('change', () => this.requestRender());
    this.controls.addEventListener('start', () => this.beginInteraction());
    this.controls.addEventListener('end', () => this.endInteraction());
    this.#gpuTimer = new GpuFrameTimer(this.renderer.getContext() as WebGL2RenderingContext);
    this.camera.position.set(1.2, 0.9, 2.6);
    this.controls.target.set(0, 0.65, 0);
    this.controls.update();
    this.scene.add(new THREE.HemisphereLight(0xdfe8ff, 0x3a2a20, 1.4));
    const key = new THREE.DirectionalLight(0xffffff, 2.2);
    key.position.set(2, 3, 2.5);
    this.scene.add(key);
    this.#resizeObserver = new ResizeObserver(() => this.resize());
    this.#resizeObserver.observe(container);
    this.resize();
  }

  resize(): void {
    const w = Math.max(1, this.container.clientWidth);
    const h = Math.max(1, this.container.clientHeight);
    this.#css.set(w, h);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.renderer.getDrawingBufferSize(this.#resolution);
    this.groom?.styleGuides.setResolution(this.#resolution);
    this.requestRender();
  }

  setGroom(g: GroomPayload): GroomDrawables {
    this.clearGroom();
    const textures = new GroomTextures(g);
    const d: GroomDrawables = {
      textures,
      scalp: new Scalp(g),
      renderHairs: new RenderHairs(g, textures),
      simGuides: new SimGuides(g),
      styleGuides: new StyleGuides(g, this.#resolution),
    };
    this.scene.add(d.scalp.mesh, d.scalp.highlight, d.renderHairs.group, d.simGuides.group, d.styleGuides.group);
    this.groom = d;
    d.renderHairs.setLightRig(LIGHT_RIGS[this.look.light]);
    this.picker = new GpuPicker(this.renderer, this.camera, d);
    this.frame(d.scalp.mesh.geometry.boundingSphere!);
    this.requestRender();
    return d;
  }

  /** Sets the light rig and the background (either or both). */
  setLook(l: Partial<Look>): void {
    if (l.light !== undefined) {
      if (!(l.light in LIGHT_RIGS)) throw new Error(`light '${l.light}' is unknown: expected ${Object.keys(LIGHT_RIGS).join(', ')}`);
      this.look.light = l.light;
      this.groom?.renderHairs.setLightRig(LIGHT_RIGS[l.light]);
    }
    if (l.background !== undefined) {
      if (!(l.background in BACKGROUNDS)) throw new Error(`background '${l.background}' is unknown: expected ${Object.keys(BACKGROUNDS).join(', ')}`);
      this.look.background = l.background;
      this.renderer.setClearColor(BACKGROUNDS[l.background]);
    }
    this.requestRender();
  }

  /**
   * The viewport's size in CSS pixels, as the camera was last fitted to it (the resize observer
   * keeps it): reading the container's size would force a layout on every brush step.
   */
  cssSize(): THREE.Vector2 {
    return this.#css.clone();
  }

  /** Scratch for the camera's projection × view (each pick and brush step), allocated once. */
  readonly #viewProj = new THREE.Matrix4();

  /** The camera as the core's brushes and picks take it: projection × view (column-major) and the CSS size. */
  view(): BrushView & { viewProj: number[] } {
    const cam = this.camera;
    cam.updateMatrixWorld();
    const m = this.#viewProj.multiplyMatrices(cam.projectionMatrix, cam.matrixWorldInverse);
    const s = this.cssSize();
    return { viewProj: m.elements.slice(), width: s.x, height: s.y };
  }

  /** Where a world point is on screen, in CSS pixels from the viewport's top left. */
  toScreen(x: number, y: number, z: number): { x: number; y: number } {
    const p = new THREE.Vector3(x, y, z).project(this.camera);
    const s = this.cssSize();
    return { x: ((p.x + 1) / 2) * s.x, y: ((1 - p.y) / 2) * s.y };
  }

  /** Points the camera at a bounding sphere, keeping the view direction. */
  frame(s: THREE.Sphere): void {
    const dir = this.camera.position.clone().sub(this.controls.target).normalize();
    const dist = s.radius / Math.sin(THREE.MathUtils.degToRad(this.camera.fov / 2)) * 1.05;
    this.controls.target.copy(s.center);
    this.camera.position.copy(s.center).addScaledVector(dir, dist);
    this.camera.near = dist / 100;
    this.camera.far = dist * 10;
    this.camera.updateProjectionMatrix();
    this.controls.update();
  }

  /** Orbits the camera to an azimuth (0 = front, +z) and elevation, in degrees. */
  setView(azimuthDeg: number, elevationDeg: number): void {
    const dist = this.camera.position.distanceTo(this.controls.target);
    const az = THREE.MathUtils.degToRad(azimuthDeg);
    const el = THREE.MathUtils.degToRad(elevationDeg);
    const dir = new THREE.Vector3(Math.sin(az) * Math.cos(el), Math.sin(el), Math.cos(az) * Math.cos(el));
    this.camera.position.copy(this.controls.target).addScaledVector(dir, dist);
    this.controls.update();
    this.requestRender();
  }

  clearGroom(): void {
    const g = this.groom;
    if (!g) return;
    this.compare?.dispose();
    this.compare = null;
    this.scene.remove(g.scalp.mesh, g.scalp.highlight, g.renderHairs.group, g.simGuides.group, g.styleGuides.group);
    this.picker?.dispose();
    this.picker = null;
    g.scalp.dispose();
    g.renderHairs.dispose();
    g.simGuides.dispose();
    g.styleGuides.dispose();
    g.textures.dispose();
    this.groom = null;
  }

  requestRender(): void {
    if (this.#pending || this.#disposed) return;
    this.#pending = true;
    this.#raf = requestAnimationFrame(() => this.renderNow());
  }

  /** Resolves after the next frame has been rendered. */
  nextFrame(): Promise<void> {
    if (this.#disposed) return Promise.resolve();
    return new Promise((r) => {
      this.#frameWaiters.push(r);
      this.requestRender();
    });
  }

  /** A stroke or an orbit starts: frames keep to the budget until it ends. */
  beginInteraction(): void {
    this.budget.begin();
  }

  /** The interaction ends: the next frame draws the full level of detail. */
  endInteraction(): void {
    if (this.budget.end()) this.requestRender();
  }

  renderNow(): void {
    this.#pending = false;
    if (this.#disposed) return;
    const t0 = performance.now();
    const scale = this.budget.scale;
    this.groom?.renderHairs.setInteractiveScale(scale);
    if (this.compare) this.compare.render(this.renderer, this.scene, this.camera);
    else this.renderer.render(this.scene, this.camera);
    this.#gpuTimer.measure((ms) => this.budget.report(ms, scale));
    const i = this.renderer.info.render;
    this.lastInfo = { calls: i.calls, lines: i.lines, points: i.points, triangles: i.triangles };
    this.lastFrameMs = performance.now() - t0;
    this.avgFrameMs = this.frames === 0 ? this.lastFrameMs : 0.8 * this.avgFrameMs + 0.2 * this.lastFrameMs;
    this.frames++;
    this.onFrame?.();
    const w = this.#frameWaiters.splice(0);
    w.forEach((f) => f());
  }

  /** Geometries and textures alive on the GPU (three.js renderer.info.memory). */
  memory(): { geometries: number; textures: number } {
    const m = this.renderer.info.memory;
    return { geometries: m.geometries, textures: m.textures };
  }

  /** Frees the groom's GPU resources and the WebGL context; the viewport is unusable after. */
  dispose(): void {
    if (this.#disposed) return;
    this.#disposed = true;
    cancelAnimationFrame(this.#raf);
    this.#pending = false;
    this.#resizeObserver.disconnect();
    this.#gpuTimer.dispose();
    this.clearGroom();
    this.controls.dispose();
    this.renderer.dispose();
    this.renderer.forceContextLoss();
    this.renderer.domElement.remove();
    this.#frameWaiters.splice(0).forEach((f) => f());
  }
}
