/**
 * The tool bar (tools, Undo, Redo), the brush menu at the pointer (E) and
 * the keyboard shortcuts: Ctrl+Z / Ctrl+Shift+Z / Ctrl+Y, Escape, Enter,
 * F and Shift+F (radius and strength, as in Blender), E, 1–7 for the tools,
 * K to key the emote weights on the shot's frame and Alt+[ / Alt+] between its keys.
 */
import { PointerTool, TOOL_LABELS, type Tool } from '../sculpt/PointerTool.js';
import type { HistoryInfo } from '../worker/protocol.js';
import type { BrushSettings } from './api.js';

/** The tools in toolbar order (number keys 1–7). */
export const TOOLS = Object.keys(TOOL_LABELS) as Tool[];

export interface ToolbarActions {
  undo(): void;
  redo(): void;
  /** Escape with nothing else to close: clear the selection. */
  selectNone(): void;
  /** K: key the emote weights at the frame shown; Alt+[ / Alt+]: the shot's previous or next key. */
  shotKey(what: 'key' | 'prev' | 'next'): void;
}

export class Toolbar {
  readonly #buttons = new Map<Tool, HTMLButtonElement>();
  readonly #undo: HTMLButtonElement;
  readonly #redo: HTMLButtonElement;
  #menu: HTMLElement | null = null;

  constructor(
    readonly root: HTMLElement,
    readonly tool: PointerTool,
    readonly brush: BrushSettings,
    readonly actions: ToolbarActions,
  ) {
    const bar = document.createElement('div');
    bar.className = 'tuft-toolbar';
    bar.setAttribute('role', 'toolbar');
    bar.setAttribute('aria-label', 'Tools');
    for (const t of TOOLS) {
      const b = document.createElement('button');
      b.type = 'button';
      b.textContent = TOOL_LABELS[t];
      b.setAttribute('aria-pressed', String(t === 'orbit'));
      b.addEventListener('click', () => this.setTool(t));
      this.#buttons.set(t, b);
      bar.append(b);
    }
    const sep = document.createElement('span');
    sep.className = 'tuft-sep';
    bar.append(sep);
    this.#undo = Object.assign(document.createElement('button'), { type: 'button', textContent: 'Undo', disabled: true });
    this.#redo = Object.assign(document.createElement('button'), { type: 'button', textContent: 'Redo', disabled: true });
    this.#undo.addEventListener('click', () => actions.undo());
    this.#redo.addEventListener('click', () => actions.redo());
    bar.append(this.#undo, this.#redo);
    root.append(bar);
  }

  setTool(t: Tool): void {
    this.tool.setTool(t);
    for (const [k, b] of this.#buttons) b.setAttribute('aria-pressed', String(k === t));
  }

  /** Undo and Redo show what they would do, or are off. */
  refreshHistory(h: HistoryInfo | null): void {
    this.#undo.disabled = !h?.canUndo;
    this.#redo.disabled = !h?.canRedo;
    this.#undo.title = h?.undoLabel ? `Undo ${h.undoLabel} (Ctrl+Z)` : 'Nothing to undo';
    this.#redo.title = h?.redoLabel ? `Redo ${h.redoLabel} (Ctrl+Shift+Z)` : 'Nothing to redo';
  }

  /**
   * The shortcuts, on `target` (the page, or the embedding element);
   * returns what removes them.
   */
  installKeys(target: EventTarget): () => void {
    // Captured: lil-gui stops keydown from leaving its panel, so Ctrl+Z after
    // clicking a panel button (Reset sculpt, Regenerate) would never arrive.
    const onKey = (ev: Event) => {
      const e = ev as KeyboardEvent;
      // Inside a shadow root the event's target is the host; the real one is first in the path.
      const t = (e.composedPath()[0] ?? e.target) as HTMLElement | null;
      if (t && (t.tagName === 'INPUT' || t.tagName === 'SELECT' || t.tagName === 'TEXTAREA') && (t as HTMLInputElement).type !== 'checkbox') return;
      const mod = e.ctrlKey || e.metaKey;
      const plain = !mod && !e.altKey;
      if (mod && e.key.toLowerCase() === 'z') {
        e.preventDefault();
        if (e.shiftKey) this.actions.redo();
        else this.actions.undo();
      } else if (mod && e.key.toLowerCase() === 'y') {
        e.preventDefault();
        this.actions.redo();
      } else if (e.key === 'Escape') {
        if (!this.tool.endAdjust(false) && !this.closeBrushMenu()) this.actions.selectNone();
      } else if (e.key === 'Enter' && this.tool.adjusting) {
        this.tool.endAdjust(true);
      } else if (plain && (e.key === 'f' || e.key === 'F')) {
        // Blender's F (radius) and Shift+F (strength): move the pointer sideways, click to set.
        e.preventDefault();
        const what = e.shiftKey ? 'strength' : 'radius';
        this.tool.beginAdjust(what, this.brush[what]);
      } else if (plain && (e.key === 'e' || e.key === 'E')) {
        e.preventDefault();
        this.openBrushMenu();
      } else if (plain && (e.key === 'k' || e.key === 'K')) {
        e.preventDefault();
        this.actions.shotKey('key');
      } else if (e.altKey && !mod && (e.code === 'BracketLeft' || e.code === 'BracketRight')) {
        e.preventDefault();
        this.actions.shotKey(e.code === 'BracketLeft' ? 'prev' : 'next');
      } else if (plain && /^[1-7]$/.test(e.key)) {
        // Number keys pick the tools in toolbar order.
        this.setTool(TOOLS[Number(e.key) - 1]);
      }
    };
    target.addEventListener('keydown', onKey, true);
    return () => target.removeEventListener('keydown', onKey, true);
  }

  /** E: the brushes as a menu at the pointer (Blender's brush menu). */
  openBrushMenu(): void {
    this.closeBrushMenu();
    const menu = Object.assign(document.createElement('div'), { className: 'tuft-brush-menu' });
    menu.setAttribute('role', 'menu');
    menu.setAttribute('aria-label', 'Brushes');
    const at = this.tool.last;
    const canvas = this.tool.canvas.getBoundingClientRect();
    const host = this.root.getBoundingClientRect();
    Object.assign(menu.style, { left: `${canvas.left - host.left + at.x}px`, top: `${canvas.top - host.top + at.y}px` });
    TOOLS.forEach((t, i) => {
      const b = Object.assign(document.createElement('button'), { type: 'button', textContent: `${i + 1}  ${TOOL_LABELS[t]}` });
      b.setAttribute('role', 'menuitem');
      b.addEventListener('click', () => {
        this.setTool(t);
        this.closeBrushMenu();
      });
      menu.append(b);
    });
    this.root.append(menu);
    this.#menu = menu;
    (menu.querySelector('button') as HTMLButtonElement).focus();
  }

  /** Closes the brush menu; whether one was open. */
  closeBrushMenu(): boolean {
    const m = this.#menu;
    this.#menu = null;
    m?.remove();
    return m !== null;
  }
}
