/**
 * Pointer handling in the viewport for the active tool: orbit (the camera
 * controls own the left button), select (click picks, drag draws a box;
 * shift adds, ctrl/cmd removes) and the sculpting brushes (drag strokes,
 * with a circle showing the radius). The right button orbits and the middle
 * button pans in every tool.
 */
import * as THREE from 'three';
import type { BrushKind } from '../core/tuft.js';
import type { SelectMode } from '../picker/PickerModel.js';

export type Tool = 'orbit' | 'select' | BrushKind;

export const TOOL_LABELS: Record<Tool, string> = {
  orbit: 'Orbit',
  select: 'Select',
  comb: 'Comb',
  grow: 'Grow/shrink',
  puff: 'Puff',
  smooth: 'Smooth',
  rotate: 'Rotate/bend',
};

export interface PointerToolHooks {
  pick(x: number, y: number, mode: SelectMode): void;
  box(x0: number, y0: number, x1: number, y1: number, mode: SelectMode): void;
  /** `pressure`: the pen's, in (0, 1]; 1 for a mouse or touch. */
  strokeBegin(kind: BrushKind, x: number, y: number, invert: boolean, pressure: number): void;
  strokeMove(x: number, y: number, pressure: number): void;
  strokeEnd(): void;
  brushRadius(): number;
  /** F / Shift+F: the value being set by dragging (radius in px, strength in [0, 1]); `done` once confirmed or cancelled. */
  adjust(what: 'radius' | 'strength', value: number, done: boolean): void;
}

/** A pen's pressure; a mouse (which reports 0.5 while pressed) or a finger counts as full. */
export const penPressure = (e: { pointerType: string; pressure: number }): number =>
  e.pointerType === 'pen' && e.pressure > 0 ? Math.min(1, e.pressure) : 1;

export const selectMode = (e: { shiftKey: boolean; ctrlKey: boolean; metaKey: boolean }): SelectMode =>
  e.shiftKey ? 'add' : e.ctrlKey || e.metaKey ? 'remove' : 'replace';

export class PointerTool {
  tool: Tool = 'orbit';
  readonly cursor: HTMLElement;
  readonly boxEl: HTMLElement;
  #down: { x: number; y: number; id: number; mode: SelectMode } | null = null;
  #stroking = false;
  /** The pointer's last position over the canvas (for F, Shift+F and the E menu). */
  last = { x: 0, y: 0 };
  #adjusting: { what: 'radius' | 'strength'; x0: number; start: number; value: number } | null = null;

  constructor(readonly canvas: HTMLCanvasElement, readonly controls: { mouseButtons: Record<string, number | null> }, readonly hooks: PointerToolHooks) {
    const parent = canvas.parentElement!;
    this.cursor = Object.assign(document.createElement('div'), { className: 'tuft-brush-cursor', hidden: true });
    this.boxEl = Object.assign(document.createElement('div'), { className: 'tuft-box', hidden: true });
    parent.append(this.cursor, this.boxEl);
    this.connect();
    this.setTool('orbit');
  }

  readonly #listeners: [keyof HTMLElementEventMap, (e: PointerEvent) => void][] = [
    ['pointerdown', (e) => this.#onDown(e)],
    ['pointermove', (e) => this.#onMove(e)],
    ['pointerup', (e) => this.#onUp(e)],
    ['pointercancel', (e) => this.#onUp(e)],
    [
      'pointerleave',
      () => {
        if (!this.#stroking) this.cursor.hidden = true;
      },
    ],
  ];
  #connected = false;

  /** Listens to the canvas's pointer events (as three.js controls' `connect`); the constructor calls it. */
  connect(): void {
    if (this.#connected) return;
    this.#connected = true;
    for (const [type, f] of this.#listeners) this.canvas.addEventListener(type, f as EventListener);
  }

  /** Stops listening (the tool keeps its state; `connect` resumes). */
  disconnect(): void {
    if (!this.#connected) return;
    this.#connected = false;
    for (const [type, f] of this.#listeners) this.canvas.removeEventListener(type, f as EventListener);
  }

  /** Disconnects and removes the brush cursor and the selection box. */
  dispose(): void {
    this.disconnect();
    this.cursor.remove();
    this.boxEl.remove();
  }

  setTool(t: Tool): void {
    this.tool = t;
    this.controls.mouseButtons.LEFT = t === 'orbit' ? THREE.MOUSE.ROTATE : -1;
    this.controls.mouseButtons.MIDDLE = THREE.MOUSE.PAN;
    this.controls.mouseButtons.RIGHT = t === 'orbit' ? THREE.MOUSE.PAN : THREE.MOUSE.ROTATE;
    this.canvas.style.cursor = t === 'orbit' ? 'grab' : t === 'select' ? 'crosshair' : 'none';
    this.cursor.hidden = true;
  }

  #local(e: PointerEvent): { x: number; y: number } {
    const r = this.canvas.getBoundingClientRect();
    return { x: e.clientX - r.left, y: e.clientY - r.top };
  }

  #showCursor(x: number, y: number): void {
    const r = this.hooks.brushRadius();
    Object.assign(this.cursor.style, { left: `${x - r}px`, top: `${y - r}px`, width: `${2 * r}px`, height: `${2 * r}px` });
    this.cursor.hidden = false;
  }

  /**
   * Blender's F / Shift+F: moving the pointer sideways sets the brush radius
   * (or strength) from `start`; a click or Enter confirms, Esc or a right
   * click restores `start`.
   */
  beginAdjust(what: 'radius' | 'strength', start: number): void {
    this.#adjusting = { what, x0: this.last.x, start, value: start };
    this.#showCursor(this.last.x, this.last.y);
  }

  endAdjust(commit: boolean): boolean {
    const a = this.#adjusting;
    if (!a) return false;
    this.#adjusting = null;
    this.hooks.adjust(a.what, commit ? a.value : a.start, true);
    return true;
  }

  get adjusting(): boolean {
    return this.#adjusting !== null;
  }

  #onDown(e: PointerEvent): void {
    if (this.#adjusting) {
      this.endAdjust(e.button === 0);
      e.preventDefault();
      return;
    }
    if (e.button !== 0 || this.tool === 'orbit') return;
    const p = this.#local(e);
    this.canvas.setPointerCapture(e.pointerId);
    if (this.tool === 'select') {
      this.#down = { ...p, id: e.pointerId, mode: selectMode(e) };
      return;
    }
    this.#stroking = true;
    this.hooks.strokeBegin(this.tool, p.x, p.y, e.ctrlKey || e.metaKey, penPressure(e));
    this.#showCursor(p.x, p.y);
  }

  #onMove(e: PointerEvent): void {
    const p = this.#local(e);
    this.last = p;
    const a = this.#adjusting;
    if (a) {
      const dx = p.x - a.x0;
      a.value = a.what === 'radius' ? Math.max(2, Math.min(1000, a.start + dx)) : Math.max(0.01, Math.min(1, a.start + dx / 300));
      this.hooks.adjust(a.what, a.value, false);
      this.#showCursor(a.x0, p.y);
      return;
    }
    if (this.tool !== 'orbit' && this.tool !== 'select') this.#showCursor(p.x, p.y);
    if (this.#stroking) {
      this.hooks.strokeMove(p.x, p.y, penPressure(e));
      return;
    }
    const d = this.#down;
    if (d && Math.hypot(p.x - d.x, p.y - d.y) > 4) {
      Object.assign(this.boxEl.style, {
        left: `${Math.min(p.x, d.x)}px`,
        top: `${Math.min(p.y, d.y)}px`,
        width: `${Math.abs(p.x - d.x)}px`,
        height: `${Math.abs(p.y - d.y)}px`,
      });
      this.boxEl.hidden = false;
    }
  }

  #onUp(e: PointerEvent): void {
    if (this.#stroking) {
      this.#stroking = false;
      this.hooks.strokeEnd();
      return;
    }
    const d = this.#down;
    this.#down = null;
    if (!d) return;
    const p = this.#local(e);
    this.boxEl.hidden = true;
    if (Math.hypot(p.x - d.x, p.y - d.y) > 4) this.hooks.box(d.x, d.y, p.x, p.y, d.mode);
    else this.hooks.pick(p.x, p.y, d.mode);
  }
}
